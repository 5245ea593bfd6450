#pragma once
// The electromagnet's coil driven by a voltage amplifier: command -> supply saturation ->
// R-L coil -> current limit.
//
//   L·di/dt = V − R·i     (R = Rc + Rs, the coil and its series sense resistor)
// L is the plant's (BallTruth::inductance_h), constant in the Quanser model, so the motional
// term i·(dL/dx)·ẋ is zero and left out. V is held over the step; the solution is exact (no
// integrator):
//   i(t) = V/R + (i(0) − V/R)·e^{−t/τ},  τ = L/R.
// The current limit is a driver that holds |i| at I_max once it gets there: the instant t* it
// is reached is solved for, and from t* on the applied voltage is R·I_max (what holds it).
// Energy drawn over the step: E = ∫ V_applied·i dt, exact under the same model.
//
// Source (ball_parameters.hpp): Quanser config_maglev.m, Lc = 0.4125 H, Rc = 10 Ω, Rs = 1 Ω,
// VoltPAQ amplifier VMAX_AMP = 24 V (its own IMAX_AMP = 5 A), coil maximum IC_MAX = 3 A.

#include <cstdint>

#include "maglev/ball/signals.hpp"
#include "maglev/core/coil_condition.hpp"

namespace maglev::ball {

struct CoilParameters {
  double resistance_ohm = 11.0;  // Rc + Rs
  double supply_v = 24.0;        // |applied voltage| <= supply (VMAX_AMP)
  double current_limit_a = 3.0;  // |current| <= limit (IC_MAX)
};

struct CoilStep {
  double mean_current_a = 0.0;  // mean over the step: what the plant holds
  double end_current_a = 0.0;   // at the end of the step: the coil's state
  double mean_voltage_v = 0.0;  // mean applied voltage
  double energy_j = 0.0;        // drawn from the supply over the step (negative: returned)
  std::uint32_t status = 0;     // maglev::coil_status flags
};

class RlCoil {
 public:
  // Throws std::invalid_argument on a bad parameter or |initial current| > the limit.
  explicit RlCoil(CoilParameters params, double initial_current_a = 0.0);

  // One step of h_s >= 0 holding the command; inductance_h > 0 from the plant. A NaN command
  // is not a voltage: 0 V is applied and the step is flagged kSupplySaturated.
  CoilStep step(double commanded_voltage_v, double inductance_h, double h_s);

  double current_a() const { return current_a_; }
  const CoilParameters& parameters() const { return params_; }
  // A coil fault (open, shorted, supply sag, lower limit) from the next step on; the default
  // condition changes no number.
  void set_condition(const CoilCondition& condition) { condition_ = condition; }

 private:
  CoilParameters params_;
  CoilCondition condition_;
  double current_a_ = 0.0;
};

// The signal of one coil step of length h_s > 0 (mean power = energy / h).
CoilState coil_state(const CoilStep& step, double h_s);

}  // namespace maglev::ball
