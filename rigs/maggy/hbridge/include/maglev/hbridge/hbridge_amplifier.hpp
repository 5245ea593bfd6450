#pragma once
// The Maggy rig's solenoid drivers (A950-class H-bridges): signed 12-bit PWM duty → average
// coil voltage from the supply → R-L coil current (exact discretisation under the voltage
// held over the step) → current limit. Reuses the bogie's maglev::amplifier::RlCoil.
//
// Defaults (../shared/reference/maggy_rig.md; docs/maggy-control.md):
// * supply 12 V (PUBLISHED; 9 V when the USB-C charger cannot give 12 V: set supply_v = 9),
// * R = 4 Ω (PUBLISHED, "about 4 Ω"), L = 6.5 mH (ESTIMATE: air-core estimate, not published;
//   τ = L/R ≈ 1.6 ms), current limit 1.1 A per solenoid (PUBLISHED).
// The 20 kHz PWM ripple is not modelled: at 5 kHz sampling the coil sees the average voltage
// duty/4096·supply (the ripple's period, 50 µs, is 1/32 of τ).

#include <array>
#include <cstdint>

#include "maglev/amplifier/coil_amplifier.hpp"
#include "maglev/core/component.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::hbridge {

struct HBridgeChannelParameters {
  double supply_v = 12.0;
  double resistance_ohm = 4.0;
  double inductance_h = 6.5e-3;
  double current_limit_a = 1.1;
};

// v = duty/4096 · supply, duty clamped to ±4096 first (an int16 can hold more).
double duty_to_voltage(std::int32_t duty, double supply_v);

struct HBridgeStep {
  double mean_current_a = 0.0;  // mean over the step: what the plant holds
  double end_current_a = 0.0;   // the coil's state at the end of the step
  double voltage_v = 0.0;       // average voltage applied
  double power_w = 0.0;         // mean power drawn from the supply, v·ī (negative: returned)
  std::uint32_t status = 0;     // maglev::coil_status flags
};

// One H-bridge and its solenoid.
class HBridgeChannel {
 public:
  explicit HBridgeChannel(HBridgeChannelParameters params);
  HBridgeStep step(std::int32_t duty, double h_s);
  double current_a() const { return coil_.current_a(); }
  const HBridgeChannelParameters& parameters() const { return params_; }
  // A coil fault from the next step on; a supply sag scales the PWM average too.
  void set_condition(const CoilCondition& condition) {
    supply_scale_ = condition.supply_scale;
    coil_.set_condition(condition);
  }

 private:
  HBridgeChannelParameters params_;
  double supply_scale_ = 1.0;
  amplifier::RlCoil coil_;
};

struct HBridgeAmplifierConfig {
  std::array<HBridgeChannelParameters, kSolenoids> channels{};
};

// Input PwmDuties on maggy/pwm_command (direct feedthrough); output SolenoidCurrents on
// maggy/solenoid_current for the same step.
class HBridgeAmplifier final : public Component, public CoilFaultTarget {
 public:
  struct Ports {
    InputPort<PwmDuties> duty_in;
    OutputPort<SolenoidCurrents> currents_out;
  };
  static Ports declare_ports(PortList& ports);
  explicit HBridgeAmplifier(const HBridgeAmplifierConfig& config);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  const HBridgeChannel& channel(std::size_t i) const { return channels_.at(i); }
  std::size_t coil_count() const override { return kSolenoids; }
  void set_coil_condition(std::size_t coil, const CoilCondition& condition) override {
    channels_.at(coil).set_condition(condition);
  }

 private:
  std::array<HBridgeChannel, kSolenoids> channels_;
  Ports port_;
};

}  // namespace maglev::hbridge
