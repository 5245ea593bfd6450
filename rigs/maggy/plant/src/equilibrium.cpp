#include "maglev/maggy/equilibrium.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>
#include <string>

#include "maglev/maggy/signals.hpp"

namespace maglev::maggy {
namespace {

// F_z − m·g on the axis, level, at height z.
double net_vertical_force(const MaggyModel& model, const SolenoidCurrents& u, double z) {
  const Wrench w = model.wrench(rest_state_on_axis(z), u);
  return w.force_n.z() - model.params().magnet.mass_kg * model.params().gravity_m_s2;
}

}  // namespace

MagnetStateVector rest_state_on_axis(double z_m) {
  MagnetStateVector s;
  s.pz() = z_m;
  return s;
}

std::vector<VerticalEquilibrium> find_vertical_equilibria(const MaggyModel& model,
                                                          const SolenoidCurrents& currents_a,
                                                          const EquilibriumSearch& search) {
  // Solve F_z(z) = m·g (seed Eq. (1), translational z row at rest): bracket on a grid,
  // bisect; k_z = −∂F_z/∂z by a central difference.
  const double z_low = search.z_min_m > 0.0 ? search.z_min_m : model.lowest_centre_height_m();
  std::vector<VerticalEquilibrium> found;
  double z0 = z_low;
  double g0 = net_vertical_force(model, currents_a, z0);
  while (z0 < search.z_max_m) {
    const double z1 =
        std::min(search.z_max_m, z0 + std::max(search.fine_step_m, search.relative_step * z0));
    const double g1 = net_vertical_force(model, currents_a, z1);
    if (g0 == 0.0 || (g0 < 0.0) != (g1 < 0.0)) {
      double lo = z0, hi = z1, g_lo = g0;
      while (hi - lo > search.tolerance_m) {
        const double mid = 0.5 * (lo + hi);
        const double g_mid = net_vertical_force(model, currents_a, mid);
        if ((g_mid < 0.0) == (g_lo < 0.0)) {
          lo = mid;
          g_lo = g_mid;
        } else {
          hi = mid;
        }
      }
      VerticalEquilibrium eq;
      eq.z_m = 0.5 * (lo + hi);
      eq.magnetic_force_n = model.wrench(rest_state_on_axis(eq.z_m), currents_a).force_n.z();
      const double h = search.stiffness_step_m;
      eq.stiffness_n_per_m = -(net_vertical_force(model, currents_a, eq.z_m + h) -
                               net_vertical_force(model, currents_a, eq.z_m - h)) /
                             (2.0 * h);
      eq.stable_in_z = eq.stiffness_n_per_m > 0.0;
      if (found.empty() || eq.z_m - found.back().z_m > 10.0 * search.tolerance_m)
        found.push_back(eq);
    }
    z0 = z1;
    g0 = g1;
  }
  return found;
}

Linearisation linearize(const MaggyModel& model, const MagnetStateVector& x0,
                        const SolenoidCurrents& u0, const LinearisationSteps& steps) {
  // A_ij = (f_i(x + h_j e_j) − f_i(x − h_j e_j))/(2h_j); B likewise over the currents.
  Linearisation lin;
  lin.x0 = x0.x;
  lin.u0 = u0;
  const double state_steps[12] = {
      steps.position_m,   steps.position_m,       steps.position_m,       steps.angle_rad,
      steps.angle_rad,    steps.angle_rad,        steps.velocity_m_s,     steps.velocity_m_s,
      steps.velocity_m_s, steps.angle_rate_rad_s, steps.angle_rate_rad_s, steps.angle_rate_rad_s};
  for (int j = 0; j < 12; ++j) {
    MagnetStateVector::Vector plus = x0.x, minus = x0.x;
    plus(j) += state_steps[j];
    minus(j) -= state_steps[j];
    lin.a.col(j) =
        (model.derivatives(plus, u0) - model.derivatives(minus, u0)) / (2.0 * state_steps[j]);
  }
  for (std::size_t j = 0; j < kSolenoids; ++j) {
    SolenoidCurrents plus = u0, minus = u0;
    plus[j] += steps.current_a;
    minus[j] -= steps.current_a;
    lin.b.col(static_cast<Eigen::Index>(j)) =
        (model.derivatives(x0.x, plus) - model.derivatives(x0.x, minus)) / (2.0 * steps.current_a);
  }
  lin.c.setIdentity();

  const Eigen::EigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(lin.a), true);
  const Eigen::VectorXcd values = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = solver.eigenvectors();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index l, Eigen::Index r) {
    if (values(l).real() != values(r).real()) return values(l).real() > values(r).real();
    return values(l).imag() > values(r).imag();
  });
  lin.eigenvalues.resize(values.size());
  lin.eigenvectors.resize(vectors.rows(), vectors.cols());
  for (std::size_t k = 0; k < order.size(); ++k) {
    lin.eigenvalues(static_cast<Eigen::Index>(k)) = values(order[k]);
    lin.eigenvectors.col(static_cast<Eigen::Index>(k)) = vectors.col(order[k]);
  }
  return lin;
}

Eigen::Matrix3d force_position_jacobian(const MaggyModel& model, const MagnetStateVector& x0,
                                        const SolenoidCurrents& u0, double step_m) {
  // J_ik = ∂F_i/∂x_k by central differences; trace J = I·∇²Φ = 0 in free space (Earnshaw).
  Eigen::Matrix3d j;
  for (int k = 0; k < 3; ++k) {
    MagnetStateVector plus = x0, minus = x0;
    plus.x(k) += step_m;
    minus.x(k) -= step_m;
    j.col(k) = (model.wrench(plus, u0).force_n - model.wrench(minus, u0).force_n) / (2.0 * step_m);
  }
  return j;
}

std::string describe_mode(const Eigen::VectorXcd& v) {
  // Weigh positions by 1/(10 mm) and angles by 1 rad so that both count on the rig's scale;
  // name every coordinate within a factor 10 of the largest. A mode that moves no
  // coordinate (a zero eigenvalue of a held state) is named by its rates.
  static const char* const kNames[12] = {"x",  "y",  "z",  "roll",      "pitch",      "yaw",
                                         "vx", "vy", "vz", "roll_rate", "pitch_rate", "yaw_rate"};
  const auto name_range = [&](int first) {
    double weights[6];
    double largest = 0.0;
    for (int k = 0; k < 6; ++k) {
      weights[k] = std::abs(v(first + k)) * (k < 3 ? 100.0 : 1.0);
      largest = std::max(largest, weights[k]);
    }
    std::string name;
    for (int k = 0; k < 6; ++k) {
      if (largest > 1e-9 && weights[k] >= 0.1 * largest) {
        if (!name.empty()) name += "+";
        name += kNames[first + k];
      }
    }
    return name;
  };
  std::string name = name_range(0);
  if (name.empty()) name = name_range(6);
  return name.empty() ? "none" : name;
}

VerticalEquilibrium floating_equilibrium(const MaggyModel& model, std::optional<double> near_z_m,
                                         const std::string& who) {
  const auto equilibria = find_vertical_equilibria(model, SolenoidCurrents{});
  const VerticalEquilibrium* best = nullptr;
  for (const auto& e : equilibria) {
    if (!e.stable_in_z) continue;
    if (best == nullptr) best = &e;
    if (near_z_m && std::abs(e.z_m - *near_z_m) < std::abs(best->z_m - *near_z_m)) best = &e;
  }
  if (best == nullptr)
    throw std::invalid_argument(who +
                                ": no height between the base and 0.5 m where the magnet "
                                "floats stably in z with zero solenoid currents (" +
                                std::to_string(equilibria.size()) + " unstable equilibria)");
  return *best;
}

}  // namespace maglev::maggy
