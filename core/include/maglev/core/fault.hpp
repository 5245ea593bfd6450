#pragma once
// One fault of a scenario's `faults` block (idl/scenario.proto), resolved to base steps by the
// scenario loader. A fault acts on one participant at its communication points k with
// start_step <= k < end_step; every random draw comes from its own seeded stream, so a run
// with faults is as reproducible as one without.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace maglev {

enum class FaultKind {
  kSensorStuck,    // the channel keeps the reading it had when the fault began
  kSensorDropout,  // no fresh reading: last published value held, flagged dropout
  kSensorBias,     // an offset added (SI: m for a gap, T for a field)
  kSensorNoise,    // extra white Gaussian noise
  kCoilOpen,       // the coil's circuit open: no current
  kCoilShort,      // the coil's terminals shorted: no drive, the current decays with L/R
  kSupplySag,      // the amplifier's supply at a fraction of its voltage
  kCurrentLimit,   // the amplifier saturates at a lower current
  kTopicDelay,     // the participant's samples on a topic come `samples` samples late
  kTopicLoss,      // ... are lost with a probability: last value held, flagged
  kPause,          // the participant stops stepping for `value` seconds of wall time
  kKill,           // the participant's process dies
};

// The scenario's field name of the kind ("sensor_stuck").
std::string_view fault_kind_name(FaultKind kind);

inline constexpr std::uint64_t kToTheEnd = std::numeric_limits<std::uint64_t>::max();

struct ScheduledFault {
  std::size_t index = 0;  // its place in the scenario's faults block
  FaultKind kind = FaultKind::kSensorStuck;
  std::string participant;
  std::uint64_t start_step = 0;
  std::uint64_t end_step = kToTheEnd;  // exclusive
  std::string topic;                   // sensor and topic faults: the output's topic
  std::optional<std::size_t> channel;  // sensor and coil faults: which one (none: all)
  // Bias offset or noise std (SI), supply fraction, current limit (A), loss probability,
  // pause (wall seconds).
  double value = 0.0;
  std::uint32_t samples = 0;  // topic delay
  std::uint64_t seed = 0;     // its random stream (noise, loss)

  bool active_at(std::uint64_t step) const { return step >= start_step && step < end_step; }
  // "sensor_stuck on sensors: bogie/gaps channel 2" (events, summary, logs).
  std::string describe() const;
};

}  // namespace maglev
