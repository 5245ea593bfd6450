#pragma once
// Design of the Maggy rig's controller (docs/maggy-control.md): the plant linearised at its
// levitation equilibrium, augmented with the four coil currents, discretised exactly at the
// controller's sample period; a discrete LQR on it and a steady-state Kalman filter on the
// field sensors' linearised measurement model. The result, ControllerDesign, is everything
// the controller needs: `maglev-design` writes it as JSON and MaggyController reads it at
// start, so the controller itself carries no model of the plant beyond that file.
//
// Design state (n = 14), deviations from the equilibrium:
//   ξ = [x, y, z, ψ, θ, ẋ, ẏ, ż, ψ̇, θ̇, i1, i2, i3, i4]
// (seed 001's η without the yaw φ and its rate: the axisymmetric magnet has no yaw stiffness,
// no solenoid current acts on yaw at the equilibrium and the field at the sensors does not
// depend on it, so the pair is neither controllable nor observable and is dropped).
// Input: the four signed PWM duties d (counts, −4096 … 4096), v = d·V_s/4096.
// With a computation delay of D samples the LQR's state also carries the last D commands.

#include <Eigen/Core>
#include <array>
#include <complex>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "maglev/field_sensors/field_sensor.hpp"
#include "maglev/maggy/equilibrium.hpp"
#include "maglev/maggy/maggy_parameters.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy_controller/riccati.hpp"

namespace maglev::maggy_controller {

inline constexpr int kDesignFormatVersion = 1;
inline constexpr int kMechanicalStates = 10;
inline constexpr int kCoilStates = 4;
inline constexpr int kDesignStates = kMechanicalStates + kCoilStates;
// η indices of the mechanical design states (yaw φ = 5 and φ̇ = 11 dropped).
inline constexpr std::array<int, kMechanicalStates> kMechanicalStateIndices = {0, 1, 2, 3, 4,
                                                                               6, 7, 8, 9, 10};

// Which current the solenoids' field at the sensors belongs to at a sample.
enum class SolenoidFieldTiming {
  // The simulated plant publishes the field with the current it held over the previous step
  // (the amplifier's mean over it): ī_{k−1} = (m/a)·i_k + g(1 − m/a)·d_{k−1} per coil
  // (a = e^{−h/τ}, m = (τ/h)(1 − a), g = V_s/(4096 R)), exact for the R-L coil.
  kPreviousStepMean,
  // A sensor sampling the instantaneous coil current i_k (the rig, PWM ripple aside).
  kInstantaneous,
};

// LQR weights as Bryson's rule: Q = diag(1/max²), R = diag(1/max²) with the largest
// acceptable deviation of each state and duty.
struct LqrWeights {
  double lateral_m = 1.0e-3;      // x, y
  double height_m = 1.0e-3;       // z
  double angle_rad = 0.05;        // ψ, θ
  double velocity_m_s = 0.05;     // ẋ, ẏ, ż
  double angle_rate_rad_s = 2.0;  // ψ̇, θ̇
  double current_a = 0.5;         // i1 … i4
  // d1 … d4. Below full scale on purpose: with 0.1 mT sensor noise a cheaper duty makes the
  // coils chase the noise (V2: steady duty RMS 181 at 4096, 125 at 1000; docs/maggy-control.md).
  double duty = 1000.0;
};

// Continuous white-noise intensities of the Kalman filter's process model (the tuning) and
// the measurement noise. Units: (m/s²)²/Hz etc. given as their square roots.
// Defaults tuned on the closed loop with the default sensors (docs/maggy-control.md): a
// larger acceleration noise makes the filter faster and the coil currents noisier (V2 steady
// current RMS 0.33 A at 0.3 m/s²/√Hz, 0.075 A at 0.03), a smaller one slows the recovery.
struct EstimatorNoise {
  double acceleration_m_s2_per_sqrt_hz = 0.03;           // on ẍ, ÿ, z̈
  double angular_acceleration_rad_s2_per_sqrt_hz = 1.0;  // on ψ̈, θ̈
  double current_rate_a_s_per_sqrt_hz = 0.1;             // on di/dt (supply, R, L errors)
  // Per-axis measurement standard deviation (T); 0: from the sensor parameters,
  // √(σ_noise² + LSB²/12).
  double measurement_std_t = 0.0;
  // Estimate a constant offset per sensor axis (sensor bias, base-field model error) as
  // random-walk states; without them a 0.2 mT offset holds the V2 magnet 0.4 mm off centre
  // on a constant current and 1 mT loses it (docs/maggy-control.md).
  bool estimate_sensor_offsets = true;
  double sensor_offset_t_per_sqrt_s = 1.0e-4;  // random-walk intensity of the offsets
};

struct DesignOptions {
  double sample_rate_hz = 5000.0;
  std::uint32_t compute_delay_samples = 0;  // command published this many periods late
  double supply_v = 12.0;                   // H-bridge supply the duties are scaled to
  double current_limit_a = 1.1;             // the driver's limit (the estimator clips at it)
  std::optional<double> equilibrium_z_m;    // unset: the lowest stable-in-z height (as the plant)
  LqrWeights lqr;
  EstimatorNoise estimator;
  field_sensors::FieldSensorParameters sensor;  // what the filter assumes of the sensors
  SolenoidFieldTiming solenoid_field_timing = SolenoidFieldTiming::kPreviousStepMean;
  maggy::LinearisationSteps steps;
  std::string tool = "maglev_maggy_controller";  // provenance: who designed it
};

void validate(const DesignOptions& options);

// The linear design model at the equilibrium (deviation coordinates), before any gain.
struct DesignModel {
  maggy::VerticalEquilibrium equilibrium;
  // The 12-state linearisation (inputs: solenoid currents), seed Eq. (5) order.
  Eigen::Matrix<double, 12, 12> plant_a;
  Eigen::Matrix<double, 12, 4> plant_b;
  std::vector<std::complex<double>> plant_eigenvalues;
  Matrix a_continuous;     // 14×14: [[A_m, B_m], [0, −R/L]]
  Matrix b_continuous;     // 14×4:  [[0], [V_s/(4096 L)]]
  Matrix a;                // Φ = e^{A h}
  Matrix b;                // Γ (ZOH)
  Matrix c;                // ny×14: ∂y/∂ξ (mechanical columns and the coil currents)
  Matrix d_previous_duty;  // ny×4: the previous step's duty (SolenoidFieldTiming)
  Matrix field_per_amp;    // ny×4: ∂y/∂i, the solenoids' own field at the sensors
  Eigen::VectorXd y0;      // field at the equilibrium, zero currents (T)
  std::vector<Eigen::Vector3d> sensor_positions_m;
  double sample_period_s = 0.0;
};

DesignModel build_design_model(const maggy::MaggyParameters& params,
                               const maggy::MaggyModelOptions& model_options,
                               const DesignOptions& options);

// The measurement model y(η, i): maggy::sensor_field (maggy_model.hpp), found by ADL.
using maggy::sensor_field;

struct DesignProvenance {
  std::string parameter_set;
  std::string fidelity;
  std::string source_model;
  std::string elliptic;
  std::string segment_rule;
  std::string base_field;
  int points = 0;
  double bias_current_a = 0.0;
  std::string created_utc;
  std::string tool;
};

// Everything the controller needs (and what it was made from). Units SI; duties in counts.
struct ControllerDesign {
  int format_version = kDesignFormatVersion;
  DesignProvenance provenance;
  double sample_period_s = 0.0;
  std::uint32_t compute_delay_samples = 0;
  std::vector<int> mechanical_state_indices;  // η index of design state i (i < 10)
  std::vector<std::string> state_names;
  std::size_t sensor_count = 0;
  std::vector<Eigen::Vector3d> sensor_positions_m;  // informational
  SolenoidFieldTiming solenoid_field_timing = SolenoidFieldTiming::kPreviousStepMean;
  double equilibrium_z_m = 0.0;
  Eigen::VectorXd x0;  // estimator state at the equilibrium (offsets 0)
  Eigen::VectorXd u0;  // duties at the equilibrium (4)
  Eigen::VectorXd y0;  // field at the equilibrium (3·sensor_count)
  // Estimator model, deviations from (x0, u0, y0), state ξ_e = [ξ (control_state_count);
  // sensor offsets (0 or 3·sensor_count)]:
  //   ξ_e,k+1 = A ξ_e,k + B d_k,  y_k = C ξ_e,k + D_prev d_{k−1}
  Matrix a, b, c, d_previous_duty;
  std::size_t control_state_count = kDesignStates;  // the leading states the LQR acts on
  // Current-estimator (filtered) Kalman gain: ξ̂_{k|k} = ξ̂_{k|k−1} + M (y_k − ŷ_k).
  Matrix kalman_gain;
  // d_k = u0 − K [ξ̂_{k|k} − x0 (the control states); d_{k−1} − u0; …; d_{k−D} − u0].
  Matrix lqr_gain;
  double duty_limit = kPwmFullScale;
  double current_limit_a = 1.1;
  double supply_v = 12.0;
  std::vector<double> coil_resistance_ohm;
  std::vector<double> coil_inductance_h;
  double measurement_std_t = 0.0;
  LqrWeights lqr;
  EstimatorNoise estimator;
  // Diagnostics (z-plane eigenvalues and the Riccati solutions' quality).
  std::vector<std::complex<double>> open_loop_eigenvalues;
  std::vector<std::complex<double>> closed_loop_eigenvalues;  // A_D − B_D K (with the delay chain)
  std::vector<std::complex<double>> estimator_eigenvalues;    // (I − M C) A, offsets included
  double lqr_dare_residual = 0.0;
  double kalman_dare_residual = 0.0;
  int lqr_dare_iterations = 0;
  int kalman_dare_iterations = 0;

  std::size_t state_count() const { return static_cast<std::size_t>(a.rows()); }  // estimator
  std::size_t output_count() const { return static_cast<std::size_t>(c.rows()); }
};

// Design at the lowest stable-in-z equilibrium with zero currents (or the one nearest
// options.equilibrium_z_m). Throws std::invalid_argument for bad inputs, std::runtime_error
// when the design fails (no equilibrium, no stabilising solution).
ControllerDesign design_controller(const maggy::MaggyParameters& params,
                                   const maggy::MaggyModelOptions& model_options,
                                   const DesignOptions& options);

// The LQR's model with a delay chain of `delay` samples: state [ξ; d_{k−1}; …; d_{k−D}],
// input the command d_k, applied D samples later.
Discretisation delay_augmented(const Matrix& a, const Matrix& b, std::uint32_t delay);

nlohmann::json to_json(const ControllerDesign& design);
// Checks the format version and every dimension; throws std::invalid_argument naming the
// field.
ControllerDesign design_from_json(const nlohmann::json& json);
void save_design(const ControllerDesign& design, const std::string& path);
ControllerDesign load_design(const std::string& path);

std::string_view to_string(SolenoidFieldTiming value);

}  // namespace maglev::maggy_controller
