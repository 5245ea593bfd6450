#include "maglev/maggy_controller/design.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <string>
#include <utility>

#include "maglev/maggy/maggy_model.hpp"
#include "maglev/maggy/signals.hpp"
#include "plant_linearisation.hpp"

namespace maglev::maggy_controller {
namespace {

using maggy::MaggyModel;
using maggy::MagnetStateVector;

void require_positive(double value, const std::string& what) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument("controller design: " + what + " must be finite and > 0");
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::vector<std::complex<double>> eigenvalues_of(const Matrix& m) {
  const Eigen::VectorXcd values = m.eigenvalues();
  return {values.data(), values.data() + values.size()};
}

double largest_modulus(const std::vector<std::complex<double>>& values) {
  double largest = 0.0;
  for (const auto& v : values) largest = std::max(largest, std::abs(v));
  return largest;
}

// Bryson maxima of the 14 design states, in state order.
Eigen::VectorXd state_maxima(const LqrWeights& w) {
  Eigen::VectorXd s(kDesignStates);
  s << w.lateral_m, w.lateral_m, w.height_m, w.angle_rad, w.angle_rad, w.velocity_m_s,
      w.velocity_m_s, w.velocity_m_s, w.angle_rate_rad_s, w.angle_rate_rad_s, w.current_a,
      w.current_a, w.current_a, w.current_a;
  return s;
}

}  // namespace

std::string_view to_string(SolenoidFieldTiming value) {
  return value == SolenoidFieldTiming::kPreviousStepMean ? "previous_step_mean" : "instantaneous";
}

void validate(const DesignOptions& o) {
  require_positive(o.sample_rate_hz, "sample_rate_hz");
  require_positive(o.supply_v, "supply_v");
  require_positive(o.current_limit_a, "current_limit_a");
  if (o.compute_delay_samples > 16)
    throw std::invalid_argument("controller design: compute_delay_samples must be <= 16");
  if (o.equilibrium_z_m) require_positive(*o.equilibrium_z_m, "equilibrium_z_m");
  const LqrWeights& w = o.lqr;
  const std::array<std::pair<double, const char*>, 7> weights{
      {{w.lateral_m, "lqr.lateral_m"},
       {w.height_m, "lqr.height_m"},
       {w.angle_rad, "lqr.angle_rad"},
       {w.velocity_m_s, "lqr.velocity_m_s"},
       {w.angle_rate_rad_s, "lqr.angle_rate_rad_s"},
       {w.current_a, "lqr.current_a"},
       {w.duty, "lqr.duty"}}};
  for (const auto& [value, name] : weights) require_positive(value, name);
  const EstimatorNoise& e = o.estimator;
  require_positive(e.acceleration_m_s2_per_sqrt_hz, "estimator.acceleration_m_s2_per_sqrt_hz");
  require_positive(e.angular_acceleration_rad_s2_per_sqrt_hz,
                   "estimator.angular_acceleration_rad_s2_per_sqrt_hz");
  require_positive(e.current_rate_a_s_per_sqrt_hz, "estimator.current_rate_a_s_per_sqrt_hz");
  if (e.estimate_sensor_offsets)
    require_positive(e.sensor_offset_t_per_sqrt_s, "estimator.sensor_offset_t_per_sqrt_s");
  if (!(e.measurement_std_t >= 0.0) || !std::isfinite(e.measurement_std_t))
    throw std::invalid_argument("controller design: estimator.measurement_std_t must be >= 0");
  field_sensors::validate(o.sensor);
}

Discretisation delay_augmented(const Matrix& a, const Matrix& b, std::uint32_t delay) {
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  const Eigen::Index d = static_cast<Eigen::Index>(delay);
  if (d == 0) return {a, b};
  // [ξ; c_{k−1}; …; c_{k−D}]_{k+1} = [A ξ + B c_{k−D}; c_k; c_{k−1}; …; c_{k−D+1}]
  const Eigen::Index total = n + m * d;
  Matrix ad = Matrix::Zero(total, total);
  Matrix bd = Matrix::Zero(total, m);
  ad.topLeftCorner(n, n) = a;
  ad.block(0, n + m * (d - 1), n, m) = b;
  for (Eigen::Index j = 1; j < d; ++j)
    ad.block(n + m * j, n + m * (j - 1), m, m) = Matrix::Identity(m, m);
  bd.block(n, 0, m, m) = Matrix::Identity(m, m);
  return {ad, bd};
}

namespace {

// The state model: mechanics (yaw dropped) driven by the coil currents, and
//   L di/dt = v − R i,  v = d·V_s/4096   (each solenoid, d in counts),
// continuous and discretised (ZOH) at the sample period.
void add_state_model(DesignModel& dm, const maggy::MaggyParameters& params,
                     double volts_per_count) {
  constexpr int n = kDesignStates;
  dm.a_continuous = Matrix::Zero(n, n);
  dm.b_continuous = Matrix::Zero(n, kCoilStates);
  for (int r = 0; r < kMechanicalStates; ++r) {
    for (int c = 0; c < kMechanicalStates; ++c)
      dm.a_continuous(r, c) = dm.plant_a(kMechanicalStateIndices[static_cast<std::size_t>(r)],
                                         kMechanicalStateIndices[static_cast<std::size_t>(c)]);
    for (int j = 0; j < kCoilStates; ++j)
      dm.a_continuous(r, kMechanicalStates + j) =
          dm.plant_b(kMechanicalStateIndices[static_cast<std::size_t>(r)], j);
  }
  for (int j = 0; j < kCoilStates; ++j) {
    const auto& coil = params.solenoids[static_cast<std::size_t>(j)];
    dm.a_continuous(kMechanicalStates + j, kMechanicalStates + j) =
        -coil.resistance_ohm / coil.inductance_h;
    dm.b_continuous(kMechanicalStates + j, j) = volts_per_count / coil.inductance_h;
  }
  const Discretisation zoh = discretise_zoh(dm.a_continuous, dm.b_continuous, dm.sample_period_s);
  dm.a = zoh.a;
  dm.b = zoh.b;
}

// ∂y/∂η at x0 by central differences: the position and angle columns (the field does not
// depend on the rates, whose columns stay zero).
Matrix field_per_pose(const MaggyModel& model, const std::vector<Eigen::Vector3d>& sensors,
                      const MagnetStateVector& x0, const maggy::LinearisationSteps& steps) {
  Matrix c_eta = Matrix::Zero(3 * static_cast<Eigen::Index>(sensors.size()), 12);
  for (int k = 0; k < 6; ++k) {
    const double step = k < 3 ? steps.position_m : steps.angle_rad;
    MagnetStateVector plus = x0;
    MagnetStateVector minus = x0;
    plus.x(k) += step;
    minus.x(k) -= step;
    c_eta.col(k) =
        (sensor_field(model, sensors, plus, {}) - sensor_field(model, sensors, minus, {})) /
        (2.0 * step);
  }
  return c_eta;
}

// ∂y/∂i exactly: the field is linear in the currents, one unit-current evaluation per
// solenoid.
Matrix field_per_amp(const MaggyModel& model, const std::vector<Eigen::Vector3d>& sensors,
                     const MagnetStateVector& x0, const Eigen::VectorXd& y0) {
  Matrix per_amp = Matrix::Zero(y0.size(), kCoilStates);
  for (int j = 0; j < kCoilStates; ++j) {
    maggy::SolenoidCurrents unit{};
    unit[static_cast<std::size_t>(j)] = 1.0;
    per_amp.col(j) = sensor_field(model, sensors, x0, unit) - y0;
  }
  return per_amp;
}

// C and D_prev over the design state: the pose's columns, and each coil's current as the
// sensors see it (SolenoidFieldTiming).
void add_measurement_model(DesignModel& dm, const Matrix& c_eta,
                           const maggy::MaggyParameters& params, SolenoidFieldTiming timing,
                           double volts_per_count) {
  const Eigen::Index ny = dm.y0.size();
  dm.c = Matrix::Zero(ny, kDesignStates);
  dm.d_previous_duty = Matrix::Zero(ny, kCoilStates);
  for (int r = 0; r < kMechanicalStates; ++r)
    dm.c.col(r) = c_eta.col(kMechanicalStateIndices[static_cast<std::size_t>(r)]);
  const double h = dm.sample_period_s;
  for (int j = 0; j < kCoilStates; ++j) {
    const auto& coil = params.solenoids[static_cast<std::size_t>(j)];
    if (timing == SolenoidFieldTiming::kInstantaneous) {
      dm.c.col(kMechanicalStates + j) = dm.field_per_amp.col(j);
    } else {
      // ī_{k−1} = (m/a)·i_k + g(1 − m/a)·d_{k−1}: a = e^{−h/τ}, m = (τ/h)(1 − a), g = V/(4096R)
      const double tau = coil.inductance_h / coil.resistance_ohm;
      const double decay = std::exp(-h / tau);
      const double mean_factor = -std::expm1(-h / tau) * tau / h;
      const double amps_per_count = volts_per_count / coil.resistance_ohm;
      dm.c.col(kMechanicalStates + j) = (mean_factor / decay) * dm.field_per_amp.col(j);
      dm.d_previous_duty.col(j) =
          amps_per_count * (1.0 - mean_factor / decay) * dm.field_per_amp.col(j);
    }
  }
}

}  // namespace

DesignModel build_design_model(const maggy::MaggyParameters& params,
                               const maggy::MaggyModelOptions& model_options,
                               const DesignOptions& options) {
  maggy::validate(params);
  maggy::validate(model_options);
  validate(options);
  const auto& sensors = params.field_sensor_positions_m;
  if (sensors.empty() || sensors.size() > kFieldSensors)
    throw std::invalid_argument("controller design: the parameter set must place 1 to " +
                                std::to_string(kFieldSensors) + " field sensors, it has " +
                                std::to_string(sensors.size()));

  const MaggyModel model(params, model_options);
  DesignModel dm;
  dm.sample_period_s = 1.0 / options.sample_rate_hz;
  dm.sensor_positions_m = sensors;
  // A plant with no floating height is a design that failed (exit 1), not a bad option.
  try {
    dm.equilibrium =
        maggy::floating_equilibrium(model, options.equilibrium_z_m, "controller design");
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(error.what());
  }
  const MagnetStateVector x0 = maggy::rest_state_on_axis(dm.equilibrium.z_m);
  const detail::PlantLinearisation plant =
      detail::linearise_plant(model, x0, maggy::SolenoidCurrents{}, options.steps);
  dm.plant_a = plant.a;
  dm.plant_b = plant.b;
  dm.plant_eigenvalues = plant.eigenvalues;
  const double volts_per_count = options.supply_v / kPwmFullScale;
  add_state_model(dm, params, volts_per_count);

  // The measurement model, linearised at x0 with zero currents.
  dm.y0 = sensor_field(model, sensors, x0, maggy::SolenoidCurrents{});
  const Matrix c_eta = field_per_pose(model, sensors, x0, options.steps);
  dm.field_per_amp = field_per_amp(model, sensors, x0, dm.y0);
  add_measurement_model(dm, c_eta, params, options.solenoid_field_timing, volts_per_count);
  return dm;
}

namespace {

// Conditioning: the gains are solved for in scaled coordinates, ξ = S ξ̃ (S = the Bryson
// maxima), d = 4096 d̃, y = σ ỹ. Then Q̃ = I, R̃ = (4096/d_max)² I, Ṽ = I.
constexpr double kDutyScale = kPwmFullScale;

// The LQR on the delay-augmented model [ξ; d_{k−1}; …; d_{k−D}], and the scaled problem it
// was solved as (for the residual).
struct LqrDesign {
  Discretisation augmented;
  Matrix a, b, q, r;  // scaled
  DareSolution dare;
  Matrix gain;  // d_k = −K ξ_aug, in counts
};

LqrDesign design_lqr(const DesignModel& dm, const DesignOptions& options,
                     const Eigen::VectorXd& state_scale) {
  constexpr int n = kDesignStates;
  LqrDesign lqr;
  lqr.augmented = delay_augmented(dm.a, dm.b, options.compute_delay_samples);
  const Discretisation& aug = lqr.augmented;
  const Eigen::Index na = aug.a.rows();
  Eigen::VectorXd aug_scale(na);
  aug_scale.head(n) = state_scale;
  aug_scale.tail(na - n).setConstant(kDutyScale);
  const Matrix s = aug_scale.asDiagonal();
  const Matrix s_inv = aug_scale.cwiseInverse().asDiagonal();
  lqr.a = s_inv * aug.a * s;
  lqr.b = s_inv * aug.b * kDutyScale;
  lqr.q = Matrix::Zero(na, na);
  lqr.q.topLeftCorner(n, n).setIdentity();  // the delayed commands are not penalised
  const double r_weight = (kDutyScale / options.lqr.duty) * (kDutyScale / options.lqr.duty);
  lqr.r = r_weight * Matrix::Identity(kCoilStates, kCoilStates);
  lqr.dare = solve_dare_doubling(lqr.a, lqr.b, lqr.q, lqr.r);
  const Matrix k_scaled = lqr_gain(lqr.a, lqr.b, lqr.r, lqr.dare.x);
  lqr.gain = kDutyScale * k_scaled * s_inv;
  return lqr;
}

// The field sensors' noise the filter assumes: given, or the sensor's noise and quantisation.
double measurement_std_of(const DesignOptions& options) {
  const double sensor_lsb_t = field_sensors::quantisation_step_t(options.sensor);
  const double measurement_std_t =
      options.estimator.measurement_std_t > 0.0
          ? options.estimator.measurement_std_t
          : std::sqrt(options.sensor.noise_std_t * options.sensor.noise_std_t +
                      sensor_lsb_t * sensor_lsb_t / 12.0);
  if (!(measurement_std_t > 0.0))
    throw std::invalid_argument(
        "controller design: the measurement noise is zero (sensor without noise and "
        "quantisation): set estimator.measurement_std_t");
  return measurement_std_t;
}

// Estimator state: the 14 design states and, optionally, one constant offset per sensor
// axis (a random walk): ξ_e = [ξ; o], y = y0 + C ξ + o + D_prev d_{k−1}. The offsets are
// observable through the dynamics: a displaced magnet would accelerate (no mode of the
// yaw-free plant has zero stiffness, so Φ − I is invertible and PBH at z = 1 holds), so
// the currents that hold it tell where it is, and the field error left over is the offset.
struct EstimatorModel {
  Eigen::Index offsets = 0;  // 0, or one per sensor axis
  Matrix a_continuous;
  Matrix a, b, c;
  Eigen::Index states() const { return a.rows(); }
};

EstimatorModel estimator_model(const DesignModel& dm, bool estimate_sensor_offsets) {
  constexpr int n = kDesignStates;
  const Eigen::Index ny = dm.c.rows();
  EstimatorModel e;
  e.offsets = estimate_sensor_offsets ? ny : 0;
  const Eigen::Index ne = n + e.offsets;
  e.a_continuous = Matrix::Zero(ne, ne);
  e.a_continuous.topLeftCorner(n, n) = dm.a_continuous;
  e.a = Matrix::Identity(ne, ne);
  e.a.topLeftCorner(n, n) = dm.a;
  e.b = Matrix::Zero(ne, kCoilStates);
  e.b.topRows(n) = dm.b;
  e.c = Matrix::Zero(ny, ne);
  e.c.leftCols(n) = dm.c;
  if (e.offsets > 0) e.c.rightCols(e.offsets).setIdentity();
  return e;
}

// Process noise (Van Loan) on the accelerations, the coil current rates and the offsets.
Matrix process_noise(const EstimatorModel& e, const EstimatorNoise& noise, double sample_period_s) {
  const Eigen::Index n = kDesignStates;
  const Eigen::Index noise_inputs = 9 + e.offsets;
  Matrix g = Matrix::Zero(e.states(), noise_inputs);
  Eigen::VectorXd intensity(noise_inputs);
  for (int k = 0; k < 3; ++k) {  // ẍ, ÿ, z̈ (design rows 5, 6, 7)
    g(5 + k, k) = 1.0;
    intensity(k) = noise.acceleration_m_s2_per_sqrt_hz;
  }
  for (int k = 0; k < 2; ++k) {  // ψ̈, θ̈ (rows 8, 9)
    g(8 + k, 3 + k) = 1.0;
    intensity(3 + k) = noise.angular_acceleration_rad_s2_per_sqrt_hz;
  }
  for (int j = 0; j < kCoilStates; ++j) {  // di/dt (rows 10 … 13)
    g(kMechanicalStates + j, 5 + j) = 1.0;
    intensity(5 + j) = noise.current_rate_a_s_per_sqrt_hz;
  }
  for (Eigen::Index k = 0; k < e.offsets; ++k) {  // ȯ (the offsets' random walk)
    g(n + k, 9 + k) = 1.0;
    intensity(9 + k) = noise.sensor_offset_t_per_sqrt_s;
  }
  const Matrix qc = intensity.cwiseAbs2().asDiagonal();
  return discrete_process_noise(e.a_continuous, g, qc, sample_period_s);
}

// The steady-state Kalman filter, and the scaled problem it was solved as (for the residual).
struct KalmanDesign {
  Matrix a, c, w, v;  // scaled
  DareSolution dare;
  Matrix gain;  // M, the current-estimator (filtered) gain
};

KalmanDesign design_kalman(const EstimatorModel& e, const Matrix& w,
                           const Eigen::VectorXd& state_scale, double measurement_std_t) {
  const Eigen::Index n = kDesignStates;
  const Eigen::Index ny = e.c.rows();
  Eigen::VectorXd est_scale(e.states());
  est_scale.head(n) = state_scale;
  est_scale.tail(e.offsets).setConstant(measurement_std_t);
  const Matrix sx = est_scale.asDiagonal();
  const Matrix sx_inv = est_scale.cwiseInverse().asDiagonal();
  KalmanDesign kf;
  kf.a = sx_inv * e.a * sx;
  kf.c = e.c * sx / measurement_std_t;
  kf.w = sx_inv * w * sx_inv;
  kf.v = Matrix::Identity(ny, ny);
  // Dual DARE: P = A P Aᵀ − A P Cᵀ (C P Cᵀ + V)⁻¹ C P Aᵀ + W (the a-priori covariance).
  kf.dare = solve_dare_doubling(kf.a.transpose(), kf.c.transpose(), kf.w, kf.v);
  const Matrix p = kf.dare.x;
  const Matrix m_scaled =
      (kf.c * p * kf.c.transpose() + kf.v).ldlt().solve(kf.c * p).transpose();  // P Cᵀ(CPCᵀ+V)⁻¹
  kf.gain = sx * m_scaled / measurement_std_t;
  return kf;
}

DesignProvenance provenance_of(const maggy::MaggyParameters& params,
                               const maggy::MaggyModelOptions& model_options,
                               const DesignOptions& options) {
  DesignProvenance p;
  p.parameter_set = params.name;
  p.fidelity = std::string(maggy::to_string(model_options.fidelity));
  p.source_model = std::string(maggy::to_string(model_options.source_model));
  p.elliptic = std::string(maggy::to_string(model_options.elliptic));
  p.segment_rule = std::string(maggy::to_string(model_options.segment_rule));
  p.base_field = std::string(maggy::to_string(params.base_field));
  p.points = model_options.points;
  p.bias_current_a = model_options.bias_current_a;
  p.created_utc = utc_now();
  p.tool = options.tool;
  return p;
}

// The design file's description of the loop: the estimator's model, the operating point,
// the rig's limits and coils, and the weights it was designed with (the gains come after).
ControllerDesign describe_loop(const maggy::MaggyParameters& params, const DesignOptions& options,
                               const DesignModel& dm, const EstimatorModel& e) {
  ControllerDesign d;
  d.sample_period_s = dm.sample_period_s;
  d.compute_delay_samples = options.compute_delay_samples;
  d.mechanical_state_indices.assign(kMechanicalStateIndices.begin(), kMechanicalStateIndices.end());
  d.control_state_count = kDesignStates;
  d.state_names = {"x",  "y",         "z",          "roll", "pitch", "vx", "vy",
                   "vz", "roll_rate", "pitch_rate", "i1",   "i2",    "i3", "i4"};
  for (Eigen::Index k = 0; k < e.offsets; ++k)
    d.state_names.push_back("offset_s" + std::to_string(k / 3 + 1) + "_" + "xyz"[k % 3]);
  d.sensor_count = dm.sensor_positions_m.size();
  d.sensor_positions_m = dm.sensor_positions_m;
  d.solenoid_field_timing = options.solenoid_field_timing;
  d.equilibrium_z_m = dm.equilibrium.z_m;
  d.x0 = Eigen::VectorXd::Zero(e.states());
  d.x0(2) = dm.equilibrium.z_m;
  d.u0 = Eigen::VectorXd::Zero(kCoilStates);
  d.y0 = dm.y0;
  d.a = e.a;
  d.b = e.b;
  d.c = e.c;
  d.d_previous_duty = dm.d_previous_duty;
  d.duty_limit = kPwmFullScale;
  d.current_limit_a = options.current_limit_a;
  d.supply_v = options.supply_v;
  for (const auto& coil : params.solenoids) {
    d.coil_resistance_ohm.push_back(coil.resistance_ohm);
    d.coil_inductance_h.push_back(coil.inductance_h);
  }
  d.lqr = options.lqr;
  d.estimator = options.estimator;
  return d;
}

// The loop's eigenvalues and the Riccati solutions' quality; throws when the closed loop or
// the estimator is not stable.
void add_diagnostics(ControllerDesign& d, const DesignModel& dm, const LqrDesign& lqr,
                     const KalmanDesign& kf) {
  d.open_loop_eigenvalues = eigenvalues_of(dm.a);
  d.closed_loop_eigenvalues = eigenvalues_of(lqr.augmented.a - lqr.augmented.b * d.lqr_gain);
  const Matrix identity = Matrix::Identity(d.a.rows(), d.a.rows());
  d.estimator_eigenvalues = eigenvalues_of((identity - d.kalman_gain * d.c) * d.a);
  d.lqr_dare_residual = dare_relative_residual(lqr.a, lqr.b, lqr.q, lqr.r, lqr.dare.x);
  d.kalman_dare_residual =
      dare_relative_residual(kf.a.transpose(), kf.c.transpose(), kf.w, kf.v, kf.dare.x);
  d.lqr_dare_iterations = lqr.dare.iterations;
  d.kalman_dare_iterations = kf.dare.iterations;
  if (largest_modulus(d.closed_loop_eigenvalues) >= 1.0 ||
      largest_modulus(d.estimator_eigenvalues) >= 1.0)
    throw std::runtime_error(
        "controller design: the closed loop or the estimator is not stable "
        "(largest |λ| " +
        std::to_string(largest_modulus(d.closed_loop_eigenvalues)) + ", " +
        std::to_string(largest_modulus(d.estimator_eigenvalues)) + ")");
}

}  // namespace

ControllerDesign design_controller(const maggy::MaggyParameters& params,
                                   const maggy::MaggyModelOptions& model_options,
                                   const DesignOptions& options) {
  const DesignModel dm = build_design_model(params, model_options, options);
  const Eigen::VectorXd state_scale = state_maxima(options.lqr);
  const LqrDesign lqr = design_lqr(dm, options, state_scale);
  const double measurement_std_t = measurement_std_of(options);
  const EstimatorModel estimator = estimator_model(dm, options.estimator.estimate_sensor_offsets);
  const KalmanDesign kalman =
      design_kalman(estimator, process_noise(estimator, options.estimator, dm.sample_period_s),
                    state_scale, measurement_std_t);

  ControllerDesign d = describe_loop(params, options, dm, estimator);
  d.provenance = provenance_of(params, model_options, options);
  d.measurement_std_t = measurement_std_t;
  d.kalman_gain = kalman.gain;
  d.lqr_gain = lqr.gain;
  add_diagnostics(d, dm, lqr, kalman);
  return d;
}

}  // namespace maglev::maggy_controller
