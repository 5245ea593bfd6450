#pragma once
// Step numbers and simulated time from the rig's own clock: the first record placed is step
// 0; a later record's elapsed time is the sum of its timestamp increments (uint32 µs, so the
// firmware's 71.6-minute wrap is invisible), and its step is that time in base steps,
// rounded onto the participant's period grid. The rig's sample clock drives the run.

#include <cstdint>

namespace maglev::rig {

class RigTimeline {
 public:
  // `period_steps` base steps of `base_step_ns` each per rig sample (normally 1 × 200 µs).
  RigTimeline(std::int64_t base_step_ns, std::uint32_t period_steps = 1);

  struct Point {
    std::uint64_t elapsed_us = 0;  // since the first record
    std::int64_t step = 0;         // base steps, a multiple of period_steps
    std::int64_t time_ns = 0;      // elapsed_us · 1000: the rig's time, not step · base_step
  };
  // Places a record; timestamps must come in stream order (the decoder's).
  Point place(std::uint32_t timestamp_us);
  bool started() const { return started_; }

 private:
  std::int64_t base_step_ns_;
  std::uint32_t period_steps_;
  bool started_ = false;
  std::uint32_t last_us_ = 0;
  std::uint64_t elapsed_us_ = 0;
};

}  // namespace maglev::rig
