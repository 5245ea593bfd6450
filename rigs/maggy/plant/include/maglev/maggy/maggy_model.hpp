#pragma once
// The levitating magnet of seed 001: a rigid n-point discretised current loop (Eq. (6)), or
// several (current sheet), in the field of the base's sources; Laplace force Eq. (11) and
// torque Eq. (13), and the Newton–Euler dynamics Eq. (1) of its 12 states (Eq. (5)).

#include <Eigen/Core>
#include <vector>

#include "maglev/maggy/field_sources.hpp"
#include "maglev/maggy/loop_field.hpp"
#include "maglev/maggy/maggy_parameters.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::maggy {

// State η = [x, y, z, ψ, θ, φ, ẋ, ẏ, ż, ψ̇, θ̇, φ̇] (seed 001 Eq. (5)): centre of mass (m),
// roll ψ about x, pitch θ about y, yaw φ about z (rad) with R = Rz(φ)·Ry(θ)·Rx(ψ), and
// their time derivatives. Named access after Drake's named vectors. (Not "MagnetState": that
// is the DDS sample of idl/maglev_maggy.idl, in this same namespace.)
struct MagnetStateVector {
  using Vector = Eigen::Matrix<double, 12, 1>;
  static constexpr int kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5;
  static constexpr int kVx = 6, kVy = 7, kVz = 8, kRollRate = 9, kPitchRate = 10, kYawRate = 11;
  Vector x = Vector::Zero();

  MagnetStateVector() = default;
  explicit MagnetStateVector(const Vector& v) : x(v) {}

  double px() const { return x(kX); }
  double py() const { return x(kY); }
  double pz() const { return x(kZ); }
  double roll() const { return x(kRoll); }
  double pitch() const { return x(kPitch); }
  double yaw() const { return x(kYaw); }
  double vx() const { return x(kVx); }
  double vy() const { return x(kVy); }
  double vz() const { return x(kVz); }
  double roll_rate() const { return x(kRollRate); }
  double pitch_rate() const { return x(kPitchRate); }
  double yaw_rate() const { return x(kYawRate); }
  double& px() { return x(kX); }
  double& py() { return x(kY); }
  double& pz() { return x(kZ); }
  double& roll() { return x(kRoll); }
  double& pitch() { return x(kPitch); }
  double& yaw() { return x(kYaw); }
  double& vx() { return x(kVx); }
  double& vy() { return x(kVy); }
  double& vz() { return x(kVz); }
  double& roll_rate() { return x(kRollRate); }
  double& pitch_rate() { return x(kPitchRate); }
  double& yaw_rate() { return x(kYawRate); }

  Eigen::Vector3d position() const { return x.segment<3>(kX); }
  Eigen::Vector3d angles() const { return x.segment<3>(kRoll); }
  Eigen::Vector3d velocity() const { return x.segment<3>(kVx); }
  Eigen::Vector3d angle_rates() const { return x.segment<3>(kRollRate); }
};

// R = Rz(φ)·Ry(θ)·Rx(ψ) (seed 001 Eq. (7) is this with φ = 0).
Eigen::Matrix3d rotation_zyx(double roll_rad, double pitch_rad, double yaw_rad);

// W with ω_body = W·[ψ̇, θ̇, φ̇] for R = Rz(φ)·Ry(θ)·Rx(ψ).
Eigen::Matrix3d euler_rate_to_body_rate(double roll_rad, double pitch_rad);

// Magnetic force on the magnet (N) and torque about its centre (N·m), world frame.
struct Wrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();
};

// The levitating magnet's rings in its body frame: points q_i and current-weighted segment
// vectors I·ℓ_i (seed Eq. (6), (12)); rings at body heights along its axis.
struct MagnetDiscretisation {
  PointBatch points_body;             // q_i (m)
  VectorBatch current_segments_body;  // I_ring·ℓ_i (A·m)
  std::vector<double> ring_heights_m;
  std::vector<double> ring_currents_a;
  int points_per_ring = 0;
};
MagnetDiscretisation discretise_magnet(const LevitatingMagnetParameters& magnet,
                                       const MaggyModelOptions& options);

// The plant: sources, magnet discretisation and equations of motion. Evaluations reuse
// internal scratch buffers: one model per thread.
class MaggyModel {
 public:
  MaggyModel(MaggyParameters params, MaggyModelOptions options);

  const MaggyParameters& params() const { return params_; }
  const MaggyModelOptions& options() const { return options_; }
  const FieldSources& sources() const { return sources_; }
  const MagnetDiscretisation& discretisation() const { return magnet_; }
  // Total equivalent current of the levitating magnet, J·l/μ0 (A).
  double magnet_current_a() const { return magnet_current_a_; }

  // Orientation used for state x (seed fidelity: φ taken as 0, as the seed does).
  Eigen::Matrix3d orientation(const MagnetStateVector& state) const;

  // Seed Eq. (11) and (13): F = Σ I·ℓ_i × B_i, τ = Σ r_i × (I·ℓ_i × B_i).
  Wrench wrench(const MagnetStateVector& state, const SolenoidCurrents& currents_a) const;
  // Same, and the magnetic energy U = −Σ I·ℓ_i·A(p_i) = −I·Φ (J) of the rigid current
  // loop(s) in the sources' field, with Φ by the same quadrature as the force.
  Wrench wrench_and_energy(const MagnetStateVector& state, const SolenoidCurrents& currents_a,
                           double& magnetic_energy_j) const;

  // η̇ = f(η, u): Newton–Euler Eq. (1) with gravity at the options' fidelity; `external`
  // (world frame, about the centre of mass) adds a disturbance to the magnetic wrench.
  MagnetStateVector::Vector derivatives(const MagnetStateVector::Vector& x,
                                        const SolenoidCurrents& currents_a,
                                        const Wrench* external = nullptr) const;

  // The state after `duration_s` at constant currents: `substeps` classical RK4 steps
  // (core/include/maglev/core/rk4.hpp). The plant's default is one step per 200 µs sample.
  MagnetStateVector::Vector advance(const MagnetStateVector::Vector& x,
                                    const SolenoidCurrents& currents_a, double duration_s,
                                    int substeps = 1, const Wrench* external = nullptr) const;

  // Kinetic + gravitational + magnetic energy (J). Kinetic: ½m|v|² + ½ωᵀIω with the body
  // rate ω = W·q̇ (full fidelity) or ω = q̇ (seed fidelity, its own approximation).
  double total_energy(const MagnetStateVector& state, const SolenoidCurrents& currents_a) const;

  // The levitating magnet's own field at p (T): each ring as a loop of its orientation.
  Eigen::Vector3d magnet_field_at(const MagnetStateVector& state, const Eigen::Vector3d& p) const;

  // Height of the magnet cylinder's lowest point (m): a host stops the run when it goes
  // below sources().top_of_base_m() over the base (the model itself has no contact).
  double lowest_point_m(const MagnetStateVector& state) const;

  // Lowest admissible centre height on the axis: the magnet's bottom face on the top of
  // the base (m).
  double lowest_centre_height_m() const;

 private:
  Wrench evaluate(const MagnetStateVector& state, const SolenoidCurrents& currents_a,
                  double* magnetic_energy_j) const;

  MaggyParameters params_;
  MaggyModelOptions options_;
  FieldSources sources_;
  MagnetDiscretisation magnet_;
  double magnet_current_a_ = 0.0;
  Eigen::Vector3d inverse_inertia_;

  // Scratch (reused, hence one model per thread).
  mutable PointBatch world_points_;
  mutable VectorBatch world_segments_;
  mutable VectorBatch field_;
  mutable VectorBatch potential_;
  mutable std::vector<double> loop_currents_;
};

// The measurement model y(η, i) = Σ_sources B(p_s; i) + B_magnet(p_s; η) at every sensor
// position p_s, stacked [B_x, B_y, B_z] per sensor (T): what the simulated plant publishes as
// the true field, the controller design linearises and the shadow plant predicts.
Eigen::VectorXd sensor_field(const MaggyModel& model, const std::vector<Eigen::Vector3d>& sensors,
                             const MagnetStateVector& state, const SolenoidCurrents& currents_a);

}  // namespace maglev::maggy
