#include "maglev/rig/rig_bridge_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::rig {

namespace {
constexpr std::array<std::uint32_t, 18> kBauds = {
    9600,   19200,   38400,   57600,   115200,  230400,  460800,  500000,  576000,
    921600, 1000000, 1152000, 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};
// A 12-bit reading at the top of its range is 2047/2048 of it.
constexpr double kSaturationFraction = 0.999;
constexpr std::uint32_t kMaxLossCount = 1'000'000;
}  // namespace

bool supported_baud(std::uint32_t baud) {
  return std::find(kBauds.begin(), kBauds.end(), baud) != kBauds.end();
}

void validate(const RigBridgeConfig& config) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("rig bridge: " + what);
  };
  if (config.device.empty()) fail("device: expected a path (e.g. /dev/ttyACM0)");
  if (!supported_baud(config.baud))
    fail("baud: " + std::to_string(config.baud) + " is not a termios speed");
  if (config.sensor_count < 1 || config.sensor_count > kMaxSensors)
    fail("sensor_count: expected 1..3, got " + std::to_string(config.sensor_count));
  if (config.sample_period_ns <= 0 || config.sample_period_ns % 1000 != 0)
    fail("sample_period_s: expected a whole number of µs > 0");
  if (config.command_timeout_ns <= 0 || config.command_timeout_ns >= 1'000'000'000)
    fail("command_timeout_s: expected 0 < t < 1 s (the firmware's own watchdog is 1 s)");
  if (config.duty_limit < 1 || config.duty_limit > kDutyFullScale)
    fail("duty_limit: expected 1..4096, got " + std::to_string(config.duty_limit));
  if (config.timestamp_tolerance_us < 1 ||
      2 * static_cast<std::int64_t>(config.timestamp_tolerance_us) * 1000 >=
          config.sample_period_ns)
    fail("timestamp_tolerance_s: expected 1 µs .. half the sample period");
  if (!(config.field_limit_t > 0.0) || !std::isfinite(config.field_limit_t))
    fail("field_limit_t: expected > 0");
  if (!(config.sensor_range_t > 0.0) || !std::isfinite(config.sensor_range_t))
    fail("sensor_range_t: expected > 0");
  if (config.silence_timeout_ns <= 0) fail("silence timeout must be > 0");
  if (config.saturation_timeout_ns < 0 || config.saturation_timeout_ns > 60'000'000'000)
    fail("saturation_timeout_s: expected 0 (off) .. 60 s");
  if (!(config.field_band_t >= 0.0) || !std::isfinite(config.field_band_t))
    fail("field_band_t: expected >= 0 (0: off)");
  if (config.field_band_records < 1 || config.field_band_records > kMaxLossCount)
    fail("field_band_records: expected 1 .. 1000000");
  if (config.latency_tolerance_ns < 0 || config.latency_tolerance_ns >= 1'000'000'000)
    fail("latency_tolerance_s: expected 0 (off) up to 1 s");
  if (config.deadline_miss_cycles < 1 || config.deadline_miss_cycles > kMaxLossCount)
    fail("deadline_miss_cycles: expected 1 .. 1000000");
}

DecoderOptions decoder_options(const RigBridgeConfig& config) {
  DecoderOptions options;
  options.sensor_count = config.sensor_count;
  options.expected_increment_us = static_cast<std::uint32_t>(config.sample_period_ns / 1000);
  options.tolerance_us = config.timestamp_tolerance_us;
  options.field_limit_mt = static_cast<float>(config.field_limit_t * 1e3);
  return options;
}

GateOptions gate_options(const RigBridgeConfig& config) {
  GateOptions options;
  options.command_timeout_ns = config.command_timeout_ns;
  options.duty_limit = config.duty_limit;
  options.latch_safe_state = config.latch_safe_state;
  options.saturation_timeout_ns = config.saturation_timeout_ns;
  return options;
}

FieldBandOptions field_band_options(const RigBridgeConfig& config) {
  FieldBandOptions options;
  options.band_t = config.field_band_t;
  options.records = config.field_band_records;
  return options;
}

DeadlineOptions deadline_options(const RigBridgeConfig& config) {
  DeadlineOptions options;
  options.tolerance_ns = config.latency_tolerance_ns;
  options.cycles = config.deadline_miss_cycles;
  return options;
}

FieldReadings to_field_readings(const RigRecord& record, double sensor_range_t) {
  FieldReadings readings;
  readings.sensor_count = record.sensor_count;
  for (std::size_t s = 0; s < record.sensor_count && s < kFieldSensors; ++s)
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double tesla = static_cast<double>(record.field_mt[s][axis]) * kTeslaPerMillitesla;
      readings.field_t[s][axis] = tesla;
      if (std::fabs(tesla) >= kSaturationFraction * sensor_range_t)
        readings.status[s] |= field_status::kSaturated;
    }
  return readings;
}

PwmDuties to_applied_duties(const RigRecord& record, std::uint32_t flags) {
  PwmDuties duties;
  duties.duty = to_model_order(record.duties);
  duties.status = flags;
  return duties;
}

RigBridgePorts::Ports RigBridgePorts::declare_ports(PortList& ports) {
  return {ports.output<FieldReadings>(topics::kMaggyField),
          ports.output<PwmDuties>(topics::kMaggyPwmApplied),
          ports.input<PwmDuties>(topics::kMaggyPwm, Feedthrough::kNone)};
}

RigBridgePorts::RigBridgePorts(const RigBridgeConfig& config) : config_(config) {
  validate(config_);
  declare_ports(mutable_ports());
}

void RigBridgePorts::output(const StepContext&, const InputFrame&, OutputFrame&) {
  throw ModelError(kRunsOnlyInBridge);
}

}  // namespace maglev::rig
