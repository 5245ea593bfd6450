#include "maglev/amplifier/coil_amplifier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"

namespace maglev::amplifier {
namespace {

void validate(const CoilParameters& p) {
  if (!(p.resistance_ohm > 0.0) || !std::isfinite(p.resistance_ohm))
    throw std::invalid_argument("coil: resistance_ohm must be finite and > 0");
  if (!(p.inductance_h >= 0.0) || !std::isfinite(p.inductance_h))
    throw std::invalid_argument("coil: inductance_h must be finite and >= 0");
  if (!(p.supply_v >= 0.0) || !std::isfinite(p.supply_v))
    throw std::invalid_argument("coil: supply_v must be finite and >= 0");
  if (!(p.current_limit_a >= 0.0) || std::isnan(p.current_limit_a))
    throw std::invalid_argument("coil: current_limit_a must be >= 0");
}

// RlCoil has no default constructor, so the array is built element by element.
template <std::size_t... I>
std::array<RlCoil, kPoles> make_coils(const CoilAmplifierConfig& config,
                                      std::index_sequence<I...> /*coils*/) {
  return {RlCoil(config.coils[I])...};
}

}  // namespace

RlCoil::RlCoil(CoilParameters params) : params_(params) {
  validate(params_);
}

// L di/dt = v − R i with v held over [t, t+h], τ = L/R:
//   i(t+h) = v/R + (i(t) − v/R)·e^{−h/τ}
//   mean   = (1/h)∫ i dt = v/R + (i(t) − v/R)·(τ/h)(1 − e^{−h/τ})
// A NaN command is not a voltage: 0 V is applied and the step is flagged kSupplySaturated,
// so the host sees a fault flag instead of NaN currents spreading into the plant.
// The current limit clips the end current (the state) and the mean; it models a driver that
// holds the current at its limit, not the exact instant the limit is reached within the step.
// A coil fault (set_condition) opens the circuit (i = 0), shorts the terminals (v = 0), scales
// the supply or lowers the limit; the default condition leaves every number as it was.
CoilStep RlCoil::step(double commanded_voltage_v, double h_s) {
  if (!(h_s >= 0.0) || !std::isfinite(h_s))
    throw std::invalid_argument("coil: step length must be finite and >= 0");

  CoilStep result;
  // An open circuit carries no current: the driver's voltage has nothing to drive.
  if (condition_.open) {
    current_a_ = 0.0;
    result.status = coil_status::kOpenCircuit;
    return result;
  }
  const double supply_v = params_.supply_v * condition_.supply_scale;
  if (std::isnan(commanded_voltage_v)) {
    result.applied_voltage_v = 0.0;
    result.status |= coil_status::kSupplySaturated;
  } else {
    result.applied_voltage_v = std::clamp(commanded_voltage_v, -supply_v, supply_v);
    if (result.applied_voltage_v != commanded_voltage_v)
      result.status |= coil_status::kSupplySaturated;
  }
  // Shorted terminals: 0 V across the coil whatever the command, the current decays with τ.
  if (condition_.shorted) {
    result.applied_voltage_v = 0.0;
    result.status |= coil_status::kShorted;
  }

  const double steady_current_a = result.applied_voltage_v / params_.resistance_ohm;
  const double offset_a = current_a_ - steady_current_a;
  if (h_s == 0.0) {
    result.end_current_a = current_a_;
    result.mean_current_a = current_a_;
  } else {
    const double tau_s = params_.inductance_h / params_.resistance_ohm;
    const double ratio = h_s / tau_s;  // +inf for a purely resistive coil (τ = 0)
    const double decay = std::exp(-ratio);
    // 1 − e^{−h/τ} via expm1: no cancellation when h ≪ τ.
    const double one_minus_decay = -std::expm1(-ratio);
    // Same as v/R + (i − v/R)·e^{−h/τ}, without cancelling v/R when starting from i ≈ 0.
    result.end_current_a = current_a_ * decay + steady_current_a * one_minus_decay;
    result.mean_current_a = steady_current_a + offset_a * (one_minus_decay / ratio);
  }

  const double limit_a = std::min(params_.current_limit_a, condition_.current_limit_a);
  if (std::abs(result.end_current_a) > limit_a) {
    result.end_current_a = std::clamp(result.end_current_a, -limit_a, limit_a);
    result.status |= coil_status::kCurrentLimited;
  }
  result.mean_current_a = std::clamp(result.mean_current_a, -limit_a, limit_a);

  current_a_ = result.end_current_a;
  return result;
}

CoilAmplifier::Ports CoilAmplifier::declare_ports(PortList& ports) {
  return {ports.input<CoilVoltages>(topics::kBogieCoilCommand),
          ports.output<CoilCurrents>(topics::kBogieCoilCurrent)};
}

CoilAmplifier::CoilAmplifier(const CoilAmplifierConfig& config)
    : coils_(make_coils(config, std::make_index_sequence<kPoles>{})),
      port_(declare_ports(mutable_ports())) {}

// Each coil: command_i(t_k) → RlCoil over [t_k, t_k + period) → mean current for the plant.
void CoilAmplifier::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  const CoilVoltages& command = in.get(port_.command_in);
  const double period_s = ctx.period_s();
  CoilCurrents currents;
  for (std::size_t coil = 0; coil < kPoles; ++coil) {
    const CoilStep stepped = coils_[coil].step(command.voltage_v[coil], period_s);
    currents.current_a[coil] = stepped.mean_current_a;
    currents.voltage_v[coil] = stepped.applied_voltage_v;
    currents.status[coil] = stepped.status;
  }
  out.set(port_.currents_out, currents);
}

}  // namespace maglev::amplifier
