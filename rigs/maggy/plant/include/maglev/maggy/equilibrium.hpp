#pragma once
// Vertical equilibria of the levitating magnet on the axis (x = y = 0, level), numerical
// linearisation η̇ ≈ A·δη + B·δu, y = C·δη about one, and the Earnshaw check.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "maglev/maggy/maggy_model.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::maggy {

struct VerticalEquilibrium {
  double z_m = 0.0;                // centre height
  double magnetic_force_n = 0.0;   // F_z there (= m·g)
  double stiffness_n_per_m = 0.0;  // k_z = −∂F_z/∂z (positive: stable in z)
  bool stable_in_z = false;
};

struct EquilibriumSearch {
  double z_min_m = 0.0;  // 0: the lowest admissible height (magnet resting on the base)
  double z_max_m = 0.5;
  double fine_step_m = 2.5e-4;     // grid step near the base...
  double relative_step = 0.01;     // ...growing to 1 % of the height further up
  double tolerance_m = 1e-12;      // root bracket width
  double stiffness_step_m = 1e-6;  // central difference for k_z
};

// Every height in [z_min, z_max] where F_z = m·g on the axis, level, at the given solenoid
// currents (the options' bias is added), lowest first. Roots are bracketed on a grid and
// refined by bisection; two roots closer than the grid step can be missed.
std::vector<VerticalEquilibrium> find_vertical_equilibria(const MaggyModel& model,
                                                          const SolenoidCurrents& currents_a,
                                                          const EquilibriumSearch& search = {});

// Central-difference steps (documented in docs/maggy-physics.md): the force is evaluated
// to ~1e-15 relative, varies on the ~10 mm scale of the geometry, is linear in the
// currents and (full fidelity) quadratic in the rates, so these steps put both the
// truncation and the rounding error near 1e-9 relative.
struct LinearisationSteps {
  double position_m = 1e-6;
  double angle_rad = 1e-6;
  double velocity_m_s = 1e-4;
  double angle_rate_rad_s = 1e-4;
  double current_a = 1e-3;
};

struct Linearisation {
  MagnetStateVector::Vector x0 = MagnetStateVector::Vector::Zero();
  SolenoidCurrents u0{};
  Eigen::Matrix<double, 12, 12> a;
  Eigen::Matrix<double, 12, 4> b;
  Eigen::Matrix<double, 12, 12> c;  // full-state output, seed Eq. (16b)
  Eigen::VectorXcd eigenvalues;
  Eigen::MatrixXcd eigenvectors;
};

// A = ∂f/∂η, B = ∂f/∂u at (x0, u0) by central differences; eigenvalues of A
// (Eigen::EigenSolver), sorted by descending real part.
Linearisation linearize(const MaggyModel& model, const MagnetStateVector& x0,
                        const SolenoidCurrents& u0, const LinearisationSteps& steps = {});

// ∂F/∂x_m (3×3), orientation held: for a static field in free space its trace is 0
// (Earnshaw: ∇·F = I·∇²Φ = 0).
Eigen::Matrix3d force_position_jacobian(const MaggyModel& model, const MagnetStateVector& x0,
                                        const SolenoidCurrents& u0, double step_m = 1e-6);

// Names of the coordinates an eigenvector moves most (e.g. "x+pitch", "z", "yaw").
std::string describe_mode(const Eigen::VectorXcd& eigenvector);

// The equilibrium a plant starts from: the lowest stable-in-z height with zero currents, or
// the stable one nearest `near_z_m`. std::invalid_argument when there is none; `who` starts
// its message ("maggy plant").
VerticalEquilibrium floating_equilibrium(const MaggyModel& model, std::optional<double> near_z_m,
                                         const std::string& who);

// State of the magnet at rest, level, on the axis at height z.
MagnetStateVector rest_state_on_axis(double z_m);

}  // namespace maglev::maggy
