#include "maglev/controller/bogie_controller.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"

namespace maglev::controller {
namespace {

// Column signs of N (Eq. 9): the α row is a·[−1, 1, 1, −1], the β row b·[1, 1, −1, −1].
constexpr std::array<double, kPoles> kAlphaSign{-1.0, 1.0, 1.0, -1.0};
constexpr std::array<double, kPoles> kBetaSign{1.0, 1.0, -1.0, -1.0};

// A reading the sensor itself marks as not fresh or clipped does not describe the gap.
constexpr std::uint32_t kUnusableReading =
    gap_status::kDropout | gap_status::kSaturatedLow | gap_status::kSaturatedHigh;

void validate(const PidGains& g, const char* coordinate) {
  const std::string name = coordinate;
  if (!std::isfinite(g.kp) || !std::isfinite(g.ki) || !std::isfinite(g.kd))
    throw std::invalid_argument("controller: " + name + " gains must be finite");
  if (!(g.derivative_filter_s >= 0.0) || !std::isfinite(g.derivative_filter_s))
    throw std::invalid_argument("controller: " + name +
                                " derivative_filter_s must be finite and >= 0");
}

void validate(const BogieControllerParameters& p) {
  if (!(p.lever_a_m > 0.0) || !std::isfinite(p.lever_a_m) || !(p.lever_b_m > 0.0) ||
      !std::isfinite(p.lever_b_m))
    throw std::invalid_argument("controller: lever arms must be finite and > 0");
  validate(p.z, "z");
  validate(p.alpha, "alpha");
  validate(p.beta, "beta");
  if (std::isinf(p.setpoint_z_m) || !std::isfinite(p.setpoint_alpha_rad) ||
      !std::isfinite(p.setpoint_beta_rad))
    throw std::invalid_argument("controller: setpoints must be finite (z may be NaN)");
  if (!std::isfinite(p.force_per_amp_n_per_a) || p.force_per_amp_n_per_a == 0.0)
    throw std::invalid_argument("controller: force_per_amp_n_per_a must be finite and != 0");
  if (!(p.coil_resistance_ohm > 0.0) || !std::isfinite(p.coil_resistance_ohm))
    throw std::invalid_argument("controller: coil_resistance_ohm must be finite and > 0");
  if (!(p.voltage_limit_v >= 0.0) || std::isnan(p.voltage_limit_v))
    throw std::invalid_argument("controller: voltage_limit_v must be >= 0");
}

}  // namespace

BogieControlLaw::BogieControlLaw(BogieControllerParameters params) : params_(params) {
  validate(params_);
  setpoint_ = {params_.setpoint_z_m, params_.setpoint_alpha_rad, params_.setpoint_beta_rad};
  setpoint_known_ = !std::isnan(params_.setpoint_z_m);
}

// [z, α, β]ᵀ = N2·[Δz1 … Δz4]ᵀ,
// N2 = 1/4·[[1, 1, 1, 1], [−1/a, 1/a, 1/a, −1/a], [1/b, 1/b, −1/b, −1/b]]   (Eq. 12-13)
std::array<double, 3> BogieControlLaw::decouple(const PoleArray& gaps) const {
  double sum = 0.0;
  double alpha_sum = 0.0;
  double beta_sum = 0.0;
  for (std::size_t pole = 0; pole < kPoles; ++pole) {
    sum += gaps[pole];
    alpha_sum += kAlphaSign[pole] * gaps[pole];
    beta_sum += kBetaSign[pole] * gaps[pole];
  }
  return {0.25 * sum, 0.25 * alpha_sum / params_.lever_a_m, 0.25 * beta_sum / params_.lever_b_m};
}

// f = N2ᵀ·[F_z, τ_α, τ_β]ᵀ: f_i = F_z/4 + s_αi·τ_α/(4a) + s_βi·τ_β/(4b).
// N2ᵀ = N1·(N·N1)⁻¹ with N·N1 = diag(4, 4a², 4b²) (Eq. 15), so N·N2ᵀ = I: the poles produce
// exactly G, and with the least total squared force (the minimum-norm split).
PoleArray BogieControlLaw::pole_forces(const std::array<double, 3>& generalized) const {
  const double vertical_n = 0.25 * generalized[0];
  const double pitch_n = 0.25 * generalized[1] / params_.lever_a_m;
  const double roll_n = 0.25 * generalized[2] / params_.lever_b_m;
  PoleArray forces_n{};
  for (std::size_t pole = 0; pole < kPoles; ++pole)
    forces_n[pole] = vertical_n + kAlphaSign[pole] * pitch_n + kBetaSign[pole] * roll_n;
  return forces_n;
}

// Per coordinate q ∈ {z, α, β}, e = r − q (e > 0: gap too small, push up), T the period:
//   P_k = kp·e_k
//   I_k = I_{k−1} + ki·e_k·T                                  (backward Euler)
//   D_k = Tf/(Tf+T)·D_{k−1} + kd/(Tf+T)·(−(q_k − q_{k−1}))    (filtered, on the measurement,
//                                                              so a setpoint step cannot kick)
//   G = P + I + D,  f = N2ᵀ·G,  v_i = clamp(R·f_i/k_f, ±v_max)
// Anti-windup by conditional integration: when any coil voltage would be clamped, no
// coordinate integrates this period (I_k = I_{k−1}) and the command is recomputed with the
// held integrals. Freezing all three is the simple, safe choice: one saturated coil limits
// every coordinate, since each coil serves all three.
// Readings flagged dropout/saturated (or not finite) are replaced by the pole's last valid
// reading; before any valid one, the raw reading is used.
CoilVoltages BogieControlLaw::update(const GapReadings& gaps, double period_s) {
  if (!(period_s > 0.0) || !std::isfinite(period_s))
    throw std::invalid_argument("controller: period_s must be finite and > 0");

  PoleArray used_gap_m{};
  for (std::size_t pole = 0; pole < kPoles; ++pole) {
    const double reading_m = gaps.gap_m[pole];
    const bool valid = (gaps.status[pole] & kUnusableReading) == 0 && std::isfinite(reading_m);
    if (valid) {
      last_valid_gap_m_[pole] = reading_m;
      has_valid_[pole] = true;
      used_gap_m[pole] = reading_m;
    } else if (has_valid_[pole]) {
      used_gap_m[pole] = last_valid_gap_m_[pole];
    } else if (std::isfinite(reading_m)) {
      used_gap_m[pole] = reading_m;
    } else {
      throw ModelError("controller: no finite gap reading on pole " + std::to_string(pole + 1));
    }
  }

  const std::array<double, 3> coordinates = decouple(used_gap_m);
  if (!setpoint_known_) {
    setpoint_[0] = coordinates[0];  // the passive equilibrium found at start-up
    setpoint_known_ = true;
  }

  const std::array<const PidGains*, 3> gains{&params_.z, &params_.alpha, &params_.beta};
  std::array<double, 3> without_integral{};  // P + D
  std::array<double, 3> integrated{};        // I_{k−1} + ki·e_k·T
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const PidGains& g = *gains[axis];
    PidState& state = pid_[axis];
    const double measurement = coordinates[axis];
    const double error = setpoint_[axis] - measurement;
    if (!state.primed) {
      state.filtered_derivative = 0.0;
      state.primed = true;
    } else {
      const double denominator_s = g.derivative_filter_s + period_s;
      state.filtered_derivative =
          (g.derivative_filter_s / denominator_s) * state.filtered_derivative +
          (g.kd / denominator_s) * -(measurement - state.previous_measurement);
    }
    state.previous_measurement = measurement;
    without_integral[axis] = g.kp * error + state.filtered_derivative;
    integrated[axis] = state.integral + g.ki * error * period_s;
  }

  const auto voltages_for = [&](const std::array<double, 3>& integral, bool& clamped) {
    const std::array<double, 3> generalized{without_integral[0] + integral[0],
                                            without_integral[1] + integral[1],
                                            without_integral[2] + integral[2]};
    const PoleArray forces_n = pole_forces(generalized);
    const double limit_v = params_.voltage_limit_v;
    CoilVoltages command;
    clamped = false;
    for (std::size_t pole = 0; pole < kPoles; ++pole) {
      const double unclamped_v =
          params_.coil_resistance_ohm * forces_n[pole] / params_.force_per_amp_n_per_a;
      command.voltage_v[pole] = std::clamp(unclamped_v, -limit_v, limit_v);
      clamped = clamped || command.voltage_v[pole] != unclamped_v;
    }
    return command;
  };

  bool clamped = false;
  CoilVoltages command = voltages_for(integrated, clamped);
  if (clamped) {
    const std::array<double, 3> held{pid_[0].integral, pid_[1].integral, pid_[2].integral};
    command = voltages_for(held, clamped);
  } else {
    for (std::size_t axis = 0; axis < 3; ++axis) pid_[axis].integral = integrated[axis];
  }
  return command;
}

BogieController::Ports BogieController::declare_ports(PortList& ports,
                                                      std::uint32_t compute_delay_samples) {
  return {ports.input<GapReadings>(topics::kBogieGaps, compute_delay_samples > 0
                                                           ? Feedthrough::kNone
                                                           : Feedthrough::kDirect),
          ports.output<CoilVoltages>(topics::kBogieCoilCommand)};
}

BogieController::BogieController(const BogieControllerParameters& params)
    : law_(params), port_(declare_ports(mutable_ports(), params.compute_delay_samples)) {}

// u_k = law(y_k), published d periods later: out_k = u_{k−d}, 0 V for k < d. Without a delay
// u_k is computed and published at once; with one, output(k) publishes the line's oldest
// command and advance(k) computes u_k from y_k into it.
void BogieController::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  const std::size_t delay = law_.parameters().compute_delay_samples;
  if (delay == 0) {
    out.set(port_.command_out, law_.update(in.get(port_.gaps_in), ctx.period_s()));
    return;
  }
  CoilVoltages command{};
  if (delay_line_.size() == delay) {
    command = delay_line_.front();
    delay_line_.pop_front();
  }
  out.set(port_.command_out, command);
}

void BogieController::advance(const StepContext& ctx, const InputFrame& in) {
  if (law_.parameters().compute_delay_samples == 0) return;
  delay_line_.push_back(law_.update(in.get(port_.gaps_in), ctx.period_s()));
}

}  // namespace maglev::controller
