#include "maglev/maggy/maggy_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "maglev/core/component.hpp"
#include "maglev/core/rk4.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::maggy {

Eigen::Matrix3d rotation_zyx(double roll_rad, double pitch_rad, double yaw_rad) {
  // R = Rz(φ)·Ry(θ)·Rx(ψ) (seed 001 Eq. (7) with φ = 0).
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  Eigen::Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

Eigen::Matrix3d euler_rate_to_body_rate(double roll_rad, double pitch_rad) {
  // ω_body = ψ̇·x̂ + Rx(ψ)ᵀ·θ̇·ŷ + Rx(ψ)ᵀRy(θ)ᵀ·φ̇·ẑ for R = Rz(φ)Ry(θ)Rx(ψ).
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  Eigen::Matrix3d w;
  w << 1.0, 0.0, -sp,    //
      0.0, cr, sr * cp,  //
      0.0, -sr, cr * cp;
  return w;
}

MagnetDiscretisation discretise_magnet(const LevitatingMagnetParameters& magnet,
                                       const MaggyModelOptions& options) {
  // Seed Eq. (6): q_i = (r cos(2πi/n), r sin(2πi/n), h) in the body frame, one ring per
  // sheet loop (accurate model: Gauss–Legendre heights over the length). Segment vector
  // ℓ_i by the chosen rule (seed Eq. (12) and its corrections, maggy_parameters.hpp).
  const int n = options.points;
  const int rings =
      options.source_model == SourceModel::kAccurate ? options.levitating_sheet_loops : 1;
  const QuadratureRule rule = gauss_legendre(rings);
  const double total_current = equivalent_current_a(magnet.polarisation_t, magnet.length_m);
  const double dtheta = 2.0 * std::numbers::pi / n;
  double segment_scale = 0.0;  // |ℓ_i| / r
  switch (options.segment_rule) {
    case SegmentRule::kExactTangent:
      segment_scale = dtheta;
      break;
    case SegmentRule::kCentralDifference:
      segment_scale = std::sin(dtheta);
      break;
    case SegmentRule::kSeedEq12:
      segment_scale = 0.5 * std::sin(dtheta);
      break;
  }

  MagnetDiscretisation out;
  out.points_per_ring = n;
  const std::size_t total = static_cast<std::size_t>(n) * rule.nodes.size();
  out.points_body.resize(total);
  out.current_segments_body.resize(total);
  std::size_t k = 0;
  for (std::size_t j = 0; j < rule.nodes.size(); ++j) {
    const double height = 0.5 * magnet.length_m * rule.nodes[j];
    const double current = total_current * 0.5 * rule.weights[j];
    out.ring_heights_m.push_back(height);
    out.ring_currents_a.push_back(current);
    for (int i = 0; i < n; ++i, ++k) {
      const double theta = dtheta * i;
      const double c = std::cos(theta), s = std::sin(theta);
      out.points_body.x[k] = magnet.radius_m * c;
      out.points_body.y[k] = magnet.radius_m * s;
      out.points_body.z[k] = height;
      // (p_{i+1} − p_{i−1})/2 = r·sin(Δθ)·(−sin θ_i, cos θ_i, 0) exactly.
      out.current_segments_body.x[k] = -current * magnet.radius_m * segment_scale * s;
      out.current_segments_body.y[k] = current * magnet.radius_m * segment_scale * c;
      out.current_segments_body.z[k] = 0.0;
    }
  }
  return out;
}

MaggyModel::MaggyModel(MaggyParameters params, MaggyModelOptions options)
    : params_(std::move(params)),
      options_(options),
      sources_(params_, options_),
      magnet_(discretise_magnet(params_.magnet, options_)),
      magnet_current_a_(
          equivalent_current_a(params_.magnet.polarisation_t, params_.magnet.length_m)),
      inverse_inertia_(params_.magnet.inertia_kg_m2.cwiseInverse()) {
  const std::size_t n = magnet_.points_body.size();
  world_points_.resize(n);
  world_segments_.resize(n);
  field_.resize(n);
  potential_.resize(n);
}

Eigen::Matrix3d MaggyModel::orientation(const MagnetStateVector& state) const {
  const double yaw = options_.fidelity == Fidelity::kSeed ? 0.0 : state.yaw();
  return rotation_zyx(state.roll(), state.pitch(), yaw);
}

Wrench MaggyModel::wrench(const MagnetStateVector& state,
                          const SolenoidCurrents& currents_a) const {
  return evaluate(state, currents_a, nullptr);
}

Wrench MaggyModel::wrench_and_energy(const MagnetStateVector& state,
                                     const SolenoidCurrents& currents_a,
                                     double& magnetic_energy_j) const {
  return evaluate(state, currents_a, &magnetic_energy_j);
}

Wrench MaggyModel::evaluate(const MagnetStateVector& state, const SolenoidCurrents& currents_a,
                            double* magnetic_energy_j) const {
  // World points p_i = R·q_i + x_m (Eq. (6)), world segments R·ℓ_i; B_i summed over every
  // source in one batch per source (Eq. (10)); then Eq. (11), (13) and U = −Σ I·ℓ_i·A_i.
  const Eigen::Matrix3d r = orientation(state);
  const Eigen::Vector3d centre = state.position();
  const std::size_t n = magnet_.points_body.size();
  {
    const double* qx = magnet_.points_body.x.data();
    const double* qy = magnet_.points_body.y.data();
    const double* qz = magnet_.points_body.z.data();
    const double* sx = magnet_.current_segments_body.x.data();
    const double* sy = magnet_.current_segments_body.y.data();
    const double* sz = magnet_.current_segments_body.z.data();
    for (std::size_t i = 0; i < n; ++i) {
      world_points_.x[i] = centre.x() + r(0, 0) * qx[i] + r(0, 1) * qy[i] + r(0, 2) * qz[i];
      world_points_.y[i] = centre.y() + r(1, 0) * qx[i] + r(1, 1) * qy[i] + r(1, 2) * qz[i];
      world_points_.z[i] = centre.z() + r(2, 0) * qx[i] + r(2, 1) * qy[i] + r(2, 2) * qz[i];
      world_segments_.x[i] = r(0, 0) * sx[i] + r(0, 1) * sy[i] + r(0, 2) * sz[i];
      world_segments_.y[i] = r(1, 0) * sx[i] + r(1, 1) * sy[i] + r(1, 2) * sz[i];
      world_segments_.z[i] = r(2, 0) * sx[i] + r(2, 1) * sy[i] + r(2, 2) * sz[i];
    }
  }
  field_.set_zero();
  if (magnetic_energy_j != nullptr) potential_.set_zero();
  sources_.loop_currents(currents_a, loop_currents_);
  const bool reference = options_.elliptic == EllipticMethod::kStdEllint;
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    const double current = loop_currents_[k];
    if (current == 0.0) continue;  // an idle solenoid adds nothing
    const LoopSource& loop = sources_.loops()[k];
    if (reference) {
      add_loop_field_reference(loop, current, world_points_, field_);
      if (magnetic_energy_j != nullptr) {
        for (std::size_t i = 0; i < n; ++i) {
          const Eigen::Vector3d d =
              Eigen::Vector3d(world_points_.x[i], world_points_.y[i], world_points_.z[i]) -
              loop.centre_m;
          const double rho = std::hypot(d.x(), d.y());
          if (rho == 0.0) continue;
          const double a_phi = loop_vector_potential_reference(loop.radius_m, current, rho, d.z());
          potential_.x[i] -= a_phi * d.y() / rho;
          potential_.y[i] += a_phi * d.x() / rho;
        }
      }
    } else if (magnetic_energy_j != nullptr) {
      add_loop_field_and_potential(loop, current, world_points_, field_, potential_);
    } else {
      add_loop_field(loop, current, world_points_, field_);
    }
  }

  double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, flux_current = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double lx = world_segments_.x[i], ly = world_segments_.y[i], lz = world_segments_.z[i];
    const double bx = field_.x[i], by = field_.y[i], bz = field_.z[i];
    // dF = I·ℓ × B
    const double dfx = ly * bz - lz * by;
    const double dfy = lz * bx - lx * bz;
    const double dfz = lx * by - ly * bx;
    fx += dfx;
    fy += dfy;
    fz += dfz;
    // dτ = r × dF with r = p − x_m (Eq. (14))
    const double rx = world_points_.x[i] - centre.x();
    const double ry = world_points_.y[i] - centre.y();
    const double rz = world_points_.z[i] - centre.z();
    tx += ry * dfz - rz * dfy;
    ty += rz * dfx - rx * dfz;
    tz += rx * dfy - ry * dfx;
  }
  if (magnetic_energy_j != nullptr) {
    for (std::size_t i = 0; i < n; ++i)
      flux_current += world_segments_.x[i] * potential_.x[i] +
                      world_segments_.y[i] * potential_.y[i] +
                      world_segments_.z[i] * potential_.z[i];
    *magnetic_energy_j = -flux_current;
  }
  return {Eigen::Vector3d(fx, fy, fz), Eigen::Vector3d(tx, ty, tz)};
}

MagnetStateVector::Vector MaggyModel::derivatives(const MagnetStateVector::Vector& x,
                                                  const SolenoidCurrents& currents_a,
                                                  const Wrench* external) const {
  // Seed 001 Eq. (1): m·a = F + m·g, I·α + ω × Iω = τ (body frame for `full`).
  const MagnetStateVector state(x);
  Wrench w = evaluate(state, currents_a, nullptr);
  if (external != nullptr) {
    w.force_n += external->force_n;
    w.torque_nm += external->torque_nm;
  }
  MagnetStateVector::Vector dx;
  dx.segment<3>(MagnetStateVector::kX) = state.velocity();
  dx.segment<3>(MagnetStateVector::kVx) = w.force_n / params_.magnet.mass_kg;
  dx(MagnetStateVector::kVz) -= params_.gravity_m_s2;

  const Eigen::Vector3d q_dot = state.angle_rates();
  if (options_.fidelity == Fidelity::kSeed) {
    // Seed Eq. (16)-(18): the Euler rates are the body rates, the world torque drives them
    // directly, ω × Iω is dropped and φ is held at 0.
    dx.segment<3>(MagnetStateVector::kRoll) = q_dot;
    dx.segment<3>(MagnetStateVector::kRollRate) = inverse_inertia_.cwiseProduct(w.torque_nm);
    dx(MagnetStateVector::kYaw) = 0.0;
    dx(MagnetStateVector::kYawRate) = 0.0;
    return dx;
  }

  // Full: ω = W(ψ,θ)·q̇, ω̇ = I⁻¹(Rᵀτ − ω × Iω), q̈ = W⁻¹(ω̇ − Ẇ·q̇).
  const double roll = state.roll(), pitch = state.pitch();
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  if (std::abs(cp) < 1e-9)
    throw ModelError("maggy: pitch " + std::to_string(pitch) +
                     " rad is at the Euler-angle singularity (|θ| = π/2); the magnet has "
                     "turned on its side");
  const Eigen::Matrix3d r = orientation(state);
  const Eigen::Matrix3d w_matrix = euler_rate_to_body_rate(roll, pitch);
  const Eigen::Vector3d omega = w_matrix * q_dot;
  const Eigen::Vector3d inertia = params_.magnet.inertia_kg_m2;
  const Eigen::Vector3d torque_body = r.transpose() * w.torque_nm;
  const Eigen::Vector3d omega_dot =
      inverse_inertia_.cwiseProduct(torque_body - omega.cross(inertia.cwiseProduct(omega)));
  const double roll_rate = q_dot.x(), pitch_rate = q_dot.y();
  Eigen::Matrix3d w_dot;
  w_dot << 0.0, 0.0, -cp * pitch_rate,                                   //
      0.0, -sr * roll_rate, cr * cp * roll_rate - sr * sp * pitch_rate,  //
      0.0, -cr * roll_rate, -sr * cp * roll_rate - cr * sp * pitch_rate;
  const Eigen::Vector3d v = omega_dot - w_dot * q_dot;
  // W⁻¹·v in closed form.
  const double yaw_acc = (sr * v.y() + cr * v.z()) / cp;
  const double pitch_acc = cr * v.y() - sr * v.z();
  const double roll_acc = v.x() + sp * yaw_acc;
  dx.segment<3>(MagnetStateVector::kRoll) = q_dot;
  dx.segment<3>(MagnetStateVector::kRollRate) = Eigen::Vector3d(roll_acc, pitch_acc, yaw_acc);
  return dx;
}

MagnetStateVector::Vector MaggyModel::advance(const MagnetStateVector::Vector& x,
                                              const SolenoidCurrents& currents_a, double duration_s,
                                              int substeps, const Wrench* external) const {
  const auto f = [&](double /*t*/, const MagnetStateVector::Vector& state) {
    return derivatives(state, currents_a, external);
  };
  return rk4_integrate(f, 0.0, x, duration_s / substeps, substeps);
}

double MaggyModel::total_energy(const MagnetStateVector& state,
                                const SolenoidCurrents& currents_a) const {
  // E = ½m|v|² + ½ωᵀIω + m·g·z − Σ I·ℓ_i·A(p_i): conserved by Eq. (1) for a conservative
  // wrench (full fidelity).
  double magnetic = 0.0;
  evaluate(state, currents_a, &magnetic);
  const Eigen::Vector3d omega =
      options_.fidelity == Fidelity::kSeed
          ? state.angle_rates()
          : Eigen::Vector3d(euler_rate_to_body_rate(state.roll(), state.pitch()) *
                            state.angle_rates());
  const double kinetic = 0.5 * params_.magnet.mass_kg * state.velocity().squaredNorm() +
                         0.5 * omega.dot(params_.magnet.inertia_kg_m2.cwiseProduct(omega));
  const double gravitational = params_.magnet.mass_kg * params_.gravity_m_s2 * state.pz();
  return kinetic + gravitational + magnetic;
}

Eigen::Vector3d MaggyModel::magnet_field_at(const MagnetStateVector& state,
                                            const Eigen::Vector3d& p) const {
  // Seed Eq. (4) for each ring, in the ring's own frame (oriented_loop_field_at).
  const Eigen::Matrix3d r = orientation(state);
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < magnet_.ring_heights_m.size(); ++j) {
    const Eigen::Vector3d centre =
        state.position() + r * Eigen::Vector3d(0.0, 0.0, magnet_.ring_heights_m[j]);
    b += oriented_loop_field_at(centre, r, params_.magnet.radius_m, magnet_.ring_currents_a[j], p);
  }
  return b;
}

double MaggyModel::lowest_point_m(const MagnetStateVector& state) const {
  // Cylinder of radius r, length l, axis a = R·ẑ: lowest point z − (l/2)|a_z| − r·√(1 − a_z²).
  const double axis_z = orientation(state)(2, 2);
  return state.pz() - 0.5 * params_.magnet.length_m * std::abs(axis_z) -
         params_.magnet.radius_m * std::sqrt(std::max(0.0, 1.0 - axis_z * axis_z));
}

double MaggyModel::lowest_centre_height_m() const {
  return sources_.top_of_base_m() + 0.5 * params_.magnet.length_m;
}

Eigen::VectorXd sensor_field(const MaggyModel& model, const std::vector<Eigen::Vector3d>& sensors,
                             const MagnetStateVector& state, const SolenoidCurrents& currents_a) {
  Eigen::VectorXd y(3 * static_cast<Eigen::Index>(sensors.size()));
  for (std::size_t s = 0; s < sensors.size(); ++s)
    y.segment<3>(3 * static_cast<Eigen::Index>(s)) =
        model.sources().field_at(sensors[s], currents_a) + model.magnet_field_at(state, sensors[s]);
  return y;
}

}  // namespace maglev::maggy
