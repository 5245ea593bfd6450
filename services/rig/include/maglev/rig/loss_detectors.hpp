#pragma once
// The bridge's loss-of-control detectors beside the command gate's own (saturation, in
// command_gate.hpp): pure, times in ns of any monotonic clock, so they are tested without a
// serial line. Each says only "lost" (or "warn"); the bridge then zeroes the duties through the
// gate (CommandGate::lose_control) and ends the run FAILED with the reason and the time.
//
// * FieldBandCheck — the field readings leave what a levitated magnet produces. Its reference
//   is the run's first record (step 0: the magnet held where it floats — the emulator's start,
//   the README's "hold it by hand near its equilibrium" — and the coils at the zeros sent at the
//   start), not the controller design's equilibrium reading: a real base field differs from
//   the design's model by several mT (fast vs accurate model: 4.9 mT; the emulator on the
//   accurate model starts 9.7 mT from the design's y0), which the rig's own reading at step 0
//   already contains. The deviation of a record is the RMS over its sensors of each sensor's
//   distance (3-vector, T) from its reference, so that one band serves 1 and 3 sensors. A
//   record beyond band_t counts; `records` of them in a row (no record within the band between)
//   is a loss. Measured on the emulated V2 rig with the 1 kHz design (docs/reliability.md,
//   "Loss of control"): levitating — command latency 0.1 to 1.2 ms (its tolerance), stalls up
//   to 30 ms, a 2 mm start — at most 6.5 mT; fallen onto the base, coils at any duty, at least
//   9.2 mT. Default 7.5 mT for 50 records (10 ms at 5 kHz).
// * DeadlineCheck — commands arrive later than the design's latency tolerance: the latency of
//   a command is from its record's bytes arriving at the bridge to the command arriving there
//   (the write adds ≈ 8 µs at p50). `cycles` late commands in a row (no command on time
//   between) is a loss; a command that never comes is the command timeout's. The 1 kHz design
//   holds the emulated magnet up to 1.2 ms of latency and drops it at 1.6 ms
//   (tests/unit/rig/rig_loop_test.cpp). It warns (at most once per warn_interval) as soon as
//   one command's latency is beyond warn_fraction of the tolerance, before any loss.

#include <cstdint>
#include <string>

#include "maglev/maggy/signals.hpp"

namespace maglev::rig {

enum class LossDetector { kSaturation, kFieldBand, kDeadline };
// "saturation", "field_band", "deadline": the summary's `lost_control.detector`.
const char* detector_name(LossDetector detector);

// At most one `true` per interval: a live warning that cannot flood the log.
class WarningLimiter {
 public:
  explicit WarningLimiter(std::int64_t interval_ns = 1'000'000'000) : interval_ns_(interval_ns) {}
  // Something worth a warning happened at now_ns: true when it is to be logged.
  bool should_warn(std::int64_t now_ns);
  std::uint64_t occurrences() const { return occurrences_; }  // every call, logged or not
  std::uint64_t warnings() const { return warnings_; }

 private:
  std::int64_t interval_ns_;
  std::int64_t last_ns_ = 0;
  std::uint64_t occurrences_ = 0;
  std::uint64_t warnings_ = 0;
};

struct FieldBandOptions {
  double band_t = 0.0075;      // RMS over the sensors of |B_s − B_s(step 0)|; 0: off
  std::uint32_t records = 50;  // in a row beyond the band: lost
};

class FieldBandCheck {
 public:
  explicit FieldBandCheck(FieldBandOptions options);
  bool enabled() const { return options_.band_t > 0.0; }
  // A record of the run, in step order; the first is the reference. True on the record that
  // completes `records` in a row beyond the band (once: later calls return false).
  bool on_record(const FieldReadings& readings);
  bool has_reference() const { return have_reference_; }
  const FieldReadings& reference() const { return reference_; }
  double last_deviation_t() const { return last_deviation_t_; }
  double peak_deviation_t() const { return peak_deviation_t_; }  // over the whole run
  std::uint32_t run_records() const { return run_; }             // the current stretch
  std::uint32_t longest_run_records() const { return longest_run_; }
  double run_peak_deviation_t() const { return run_peak_t_; }  // over the current stretch
  bool tripped() const { return tripped_; }
  const FieldBandOptions& options() const { return options_; }
  // The RMS over the sensors of |a_s − b_s| (T), for a.sensor_count sensors.
  static double deviation_t(const FieldReadings& a, const FieldReadings& b);

 private:
  FieldBandOptions options_;
  FieldReadings reference_{};
  bool have_reference_ = false;
  double last_deviation_t_ = 0.0;
  double peak_deviation_t_ = 0.0;
  double run_peak_t_ = 0.0;
  std::uint32_t run_ = 0;
  std::uint32_t longest_run_ = 0;
  bool tripped_ = false;
};

struct DeadlineOptions {
  std::int64_t tolerance_ns = 1'200'000;  // 0: off
  std::uint32_t cycles = 50;              // late commands in a row: lost
  double warn_fraction = 0.75;            // a latency beyond this share of the tolerance: warn
  std::int64_t warn_interval_ns = 1'000'000'000;
};

class DeadlineCheck {
 public:
  explicit DeadlineCheck(DeadlineOptions options);
  bool enabled() const { return options_.tolerance_ns > 0; }
  struct Verdict {
    bool lost = false;  // this command completes `cycles` late ones in a row (once)
    bool warn = false;  // log a warning now (rate-limited)
  };
  // A command, `latency_ns` after its record arrived, at now_ns.
  Verdict on_command(std::int64_t latency_ns, std::int64_t now_ns);
  std::uint64_t commands() const { return commands_; }
  std::uint64_t misses() const { return misses_; }  // late commands in all
  std::uint32_t run_cycles() const { return run_; }
  std::uint32_t longest_run_cycles() const { return longest_run_; }
  std::int64_t run_worst_latency_ns() const { return run_worst_ns_; }
  std::int64_t worst_latency_ns() const { return worst_ns_; }
  std::uint64_t near_misses() const { return warnings_.occurrences(); }  // beyond warn_fraction
  std::uint64_t warnings() const { return warnings_.warnings(); }
  bool tripped() const { return tripped_; }
  const DeadlineOptions& options() const { return options_; }

 private:
  DeadlineOptions options_;
  WarningLimiter warnings_;
  std::uint64_t commands_ = 0;
  std::uint64_t misses_ = 0;
  std::uint32_t run_ = 0;
  std::uint32_t longest_run_ = 0;
  std::int64_t run_worst_ns_ = 0;
  std::int64_t worst_ns_ = 0;
  bool tripped_ = false;
};

}  // namespace maglev::rig
