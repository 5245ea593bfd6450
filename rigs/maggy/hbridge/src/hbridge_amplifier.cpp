#include "maglev/hbridge/hbridge_amplifier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::hbridge {
namespace {

amplifier::CoilParameters coil_parameters(const HBridgeChannelParameters& p) {
  if (!(p.supply_v >= 0.0) || !std::isfinite(p.supply_v))
    throw std::invalid_argument("h-bridge: supply_v must be finite and >= 0");
  amplifier::CoilParameters coil;
  coil.resistance_ohm = p.resistance_ohm;
  coil.inductance_h = p.inductance_h;
  coil.supply_v = p.supply_v;
  coil.current_limit_a = p.current_limit_a;
  return coil;  // RlCoil validates R, L and the limit
}

// HBridgeChannel has no default constructor, so the array is built element by element.
template <std::size_t... I>
std::array<HBridgeChannel, kSolenoids> make_channels(const HBridgeAmplifierConfig& config,
                                                     std::index_sequence<I...> /*channels*/) {
  return {HBridgeChannel(config.channels[I])...};
}

}  // namespace

double duty_to_voltage(std::int32_t duty, double supply_v) {
  const std::int32_t clamped = std::clamp<std::int32_t>(duty, -kPwmFullScale, kPwmFullScale);
  return static_cast<double>(clamped) / static_cast<double>(kPwmFullScale) * supply_v;
}

HBridgeChannel::HBridgeChannel(HBridgeChannelParameters params)
    : params_(params), coil_(coil_parameters(params_)) {}

// v = clamp(duty, ±4096)/4096 · V_s (the PWM average), then RlCoil's exact step:
//   i(t+h) = v/R + (i(t) − v/R)·e^{−h/τ},  ī = v/R + (i(t) − v/R)·(τ/h)(1 − e^{−h/τ}),
// current limit on both; power from the supply P = v·ī (v is constant over the step, so
// (1/h)∫ v·i dt = v·ī exactly). A duty beyond ±4096 is flagged kSupplySaturated.
HBridgeStep HBridgeChannel::step(std::int32_t duty, double h_s) {
  const double voltage_v = duty_to_voltage(duty, params_.supply_v * supply_scale_);
  const amplifier::CoilStep stepped = coil_.step(voltage_v, h_s);
  HBridgeStep result;
  result.mean_current_a = stepped.mean_current_a;
  result.end_current_a = stepped.end_current_a;
  result.voltage_v = stepped.applied_voltage_v;
  result.power_w = stepped.applied_voltage_v * stepped.mean_current_a;
  result.status = stepped.status;
  if (duty < -kPwmFullScale || duty > kPwmFullScale) result.status |= coil_status::kSupplySaturated;
  return result;
}

HBridgeAmplifier::Ports HBridgeAmplifier::declare_ports(PortList& ports) {
  return {ports.input<PwmDuties>(topics::kMaggyPwm),
          ports.output<SolenoidCurrents>(topics::kMaggyCurrent)};
}

HBridgeAmplifier::HBridgeAmplifier(const HBridgeAmplifierConfig& config)
    : channels_(make_channels(config, std::make_index_sequence<kSolenoids>{})),
      port_(declare_ports(mutable_ports())) {}

// Each channel: duty_j(t_k) → voltage → coil over [t_k, t_k + period) → mean current.
void HBridgeAmplifier::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  const PwmDuties& duties = in.get(port_.duty_in);
  const double period_s = ctx.period_s();
  SolenoidCurrents currents;
  for (std::size_t j = 0; j < kSolenoids; ++j) {
    const HBridgeStep stepped = channels_[j].step(duties.duty[j], period_s);
    currents.current_a[j] = stepped.mean_current_a;
    currents.voltage_v[j] = stepped.voltage_v;
    currents.status[j] = stepped.status;
    currents.power_w += stepped.power_w;
  }
  out.set(port_.currents_out, currents);
}

}  // namespace maglev::hbridge
