#pragma once
// Damping controller for the hybrid bogie. Reads only the four gap measurements, decouples
// them into (z, α, β) with the paper's N2 (seed 000 Eq. 12-13), runs one PID per coordinate,
// maps the generalised forces back to four pole forces (f = N2ᵀ·[F_z, τ_α, τ_β], the
// minimum-norm split since N·N2ᵀ = I) and those to coil voltages (v = R·f/k_f).

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/component.hpp"

namespace maglev::controller {

struct PidGains {
  double kp = 0.0;  // per unit of coordinate (N/m or N·m/rad)
  double ki = 0.0;
  double kd = 0.0;                      // N·s/m or N·m·s/rad
  double derivative_filter_s = 2.0e-3;  // first-order filter on the derivative
};

struct BogieControllerParameters {
  double lever_a_m = 0.300;  // geometry for N2 (Eq. 13)
  double lever_b_m = 0.185;
  PidGains z;
  PidGains alpha;
  PidGains beta;
  // Setpoints; NaN: take the first valid measurement as the setpoint (the passive equilibrium).
  double setpoint_z_m = std::numeric_limits<double>::quiet_NaN();
  double setpoint_alpha_rad = 0.0;
  double setpoint_beta_rad = 0.0;
  double force_per_amp_n_per_a = 40.0;      // k_f of the coils
  double coil_resistance_ohm = 1.0;         // v = R·i (static coil model)
  double voltage_limit_v = 24.0;            // commands are clamped to ±limit
  std::uint32_t compute_delay_samples = 0;  // command published this many periods late
};

// The pure control law, usable without the component wrapper.
class BogieControlLaw {
 public:
  explicit BogieControlLaw(BogieControllerParameters params);
  // One control period: gap readings (with status) -> coil voltages.
  CoilVoltages update(const GapReadings& gaps, double period_s);
  // Decoupled coordinates from four gaps, Eq. (12).
  std::array<double, 3> decouple(const PoleArray& gaps) const;
  // Pole forces from generalised forces [F_z, τ_α, τ_β]: f = N2ᵀ·G, so that N·f = G.
  PoleArray pole_forces(const std::array<double, 3>& generalized) const;
  const BogieControllerParameters& parameters() const { return params_; }

 private:
  struct PidState {
    double integral = 0.0;
    double filtered_derivative = 0.0;
    double previous_measurement = 0.0;  // derivative acts on the measurement (no kick)
    bool primed = false;
  };
  BogieControllerParameters params_;
  std::array<PidState, 3> pid_{};
  std::array<double, 3> setpoint_{};
  bool setpoint_known_ = false;
  PoleArray last_valid_gap_m_{};
  std::array<bool, kPoles> has_valid_{};  // per pole: a valid reading has been seen
};

class BogieController final : public Component {
 public:
  struct Ports {
    InputPort<GapReadings> gaps_in;
    OutputPort<CoilVoltages> command_out;
  };
  // With a compute delay the command of step k was computed from earlier readings, so the
  // gaps are not a direct-feedthrough input: the command goes out as soon as the step is
  // granted, and the loop needs one hop fewer per step (lookahead, issue 13).
  static Ports declare_ports(PortList& ports, std::uint32_t compute_delay_samples = 0);
  explicit BogieController(const BogieControllerParameters& params);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;

 private:
  BogieControlLaw law_;
  std::deque<CoilVoltages> delay_line_;
  Ports port_;
};

}  // namespace maglev::controller
