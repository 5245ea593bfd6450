#pragma once
// The rig bridge's configuration (scenario message RigBridge, idl/scenario.proto) and what
// the plan sees of it: a component with the bridge's ports only. The bridge itself is the
// maglev-rig-bridge process (services/rig/app): it cannot step inside the fused runner.
//
// Ports: outputs maggy/field (FieldReadings, tesla) and maggy/pwm_applied (PwmDuties as the
// firmware reports them applied, model order), input maggy/pwm_command (PwmDuties). The
// command input is not direct feedthrough: like a plant, the rig's readings at step k do not
// depend on the command of step k, which is what closes the loop within a step.

#include <cstdint>
#include <string>

#include "maglev/core/component.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/rig/command_gate.hpp"
#include "maglev/rig/loss_detectors.hpp"
#include "maglev/rig/record_decoder.hpp"

namespace maglev::rig {

struct RigBridgeConfig {
  std::string device = "/dev/ttyACM0";
  std::uint32_t baud = 115200;                      // USB CDC ignores it; a UART adapter does not
  std::uint32_t sensor_count = 3;                   // 1 or 3 (the V2/V4 boards carry 3)
  std::int64_t sample_period_ns = 200'000;          // the firmware's 5 kHz
  std::int64_t command_timeout_ns = 20'000'000;     // no command for this long: zero duties
  std::int16_t duty_limit = kDutyFullScale;         // every command clamped to ±this
  bool latch_safe_state = false;                    // after a command timeout, zeros to the end
  std::uint32_t timestamp_tolerance_us = 20;        // decoder: record spacing 200 ± this µs
  double field_limit_t = 0.2;                       // decoder: a plausible reading is within ±this
  double sensor_range_t = 0.160;                    // readings at the range are flagged saturated
  std::int64_t silence_timeout_ns = 1'000'000'000;  // no record for this long: fail the run
  std::int64_t saturation_timeout_ns = 250'000'000;  // commands at ±duty_limit this long: lost
  // Loss of control from the readings and the deadlines (loss_detectors.hpp has the why).
  double field_band_t = 0.0075;                   // RMS over sensors of |B − B(step 0)|; 0: off
  std::uint32_t field_band_records = 50;          // that many records in a row beyond it: lost
  std::int64_t latency_tolerance_ns = 1'200'000;  // record in → command in; 0: off
  std::uint32_t deadline_miss_cycles = 50;        // that many late commands in a row: lost
};

// Throws std::invalid_argument naming the field.
void validate(const RigBridgeConfig& config);
bool supported_baud(std::uint32_t baud);

DecoderOptions decoder_options(const RigBridgeConfig& config);
GateOptions gate_options(const RigBridgeConfig& config);
FieldBandOptions field_band_options(const RigBridgeConfig& config);
DeadlineOptions deadline_options(const RigBridgeConfig& config);

// The record's field in TESLA (the firmware sends mT: this is the one conversion), per-sensor
// kSaturated when an axis reaches the sensor's range.
FieldReadings to_field_readings(const RigRecord& record, double sensor_range_t);
// The record's applied duties in the model's order, with the bridge's flags.
PwmDuties to_applied_duties(const RigRecord& record, std::uint32_t flags);

inline constexpr const char* kRunsOnlyInBridge =
    "the rig bridge runs only in maglev-rig-bridge, against the rig's serial line: a scenario "
    "with a rig_bridge cannot run --fused (run it distributed: maglev-run SCENARIO)";

class RigBridgePorts final : public Component {
 public:
  struct Ports {
    OutputPort<FieldReadings> field;
    OutputPort<PwmDuties> applied;
    InputPort<PwmDuties> command;
  };
  static Ports declare_ports(PortList& ports);
  explicit RigBridgePorts(const RigBridgeConfig& config);
  // Always throws ModelError(kRunsOnlyInBridge).
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  const RigBridgeConfig& config() const { return config_; }

 private:
  RigBridgeConfig config_;
};

}  // namespace maglev::rig
