#pragma once
// Coil drivers: commanded voltage -> supply saturation -> R-L coil current (exact
// discretisation under a voltage held over the step) -> current limit.

#include <array>
#include <cstdint>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/coil_condition.hpp"
#include "maglev/core/component.hpp"

namespace maglev::amplifier {

struct CoilParameters {
  double resistance_ohm = 1.0;
  double inductance_h = 5.0e-3;  // τ = L/R = 5 ms
  double supply_v = 24.0;        // |applied voltage| <= supply
  double current_limit_a = 5.0;  // |current| <= limit
};

struct CoilStep {
  double mean_current_a = 0.0;  // mean over the step: what the plant holds
  double end_current_a = 0.0;   // at the end of the step: the coil's state
  double applied_voltage_v = 0.0;
  std::uint32_t status = 0;  // maglev::coil_status flags
};

// L di/dt = v − R i, v constant over h:
//   i(t+h) = v/R + (i(t) − v/R)·e^{−h/τ},  mean = v/R + (i(t) − v/R)·(τ/h)(1 − e^{−h/τ}).
class RlCoil {
 public:
  explicit RlCoil(CoilParameters params);
  CoilStep step(double commanded_voltage_v, double h_s);
  double current_a() const { return current_a_; }
  const CoilParameters& parameters() const { return params_; }
  // A coil fault (open, shorted, supply sag, lower limit) from the next step on.
  void set_condition(const CoilCondition& condition) { condition_ = condition; }

 private:
  CoilParameters params_;
  CoilCondition condition_;
  double current_a_ = 0.0;
};

struct CoilAmplifierConfig {
  std::array<CoilParameters, kPoles> coils{};
};

// Input: CoilVoltages (direct feedthrough); output: CoilCurrents for the same step.
class CoilAmplifier final : public Component, public CoilFaultTarget {
 public:
  struct Ports {
    InputPort<CoilVoltages> command_in;
    OutputPort<CoilCurrents> currents_out;
  };
  static Ports declare_ports(PortList& ports);
  explicit CoilAmplifier(const CoilAmplifierConfig& config);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  std::size_t coil_count() const override { return kPoles; }
  void set_coil_condition(std::size_t coil, const CoilCondition& condition) override {
    coils_.at(coil).set_condition(condition);
  }

 private:
  std::array<RlCoil, kPoles> coils_;
  Ports port_;
};

}  // namespace maglev::amplifier
