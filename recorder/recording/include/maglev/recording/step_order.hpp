#pragma once
// Puts samples that arrive in any interleaving of topics into the canonical order of a
// recording — by step, then by topic index — and says up to which step the record is
// complete: topic t with period P_t has delivered every step <= k once its latest sample is at
// step >= floor(k / P_t)·P_t.

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

namespace maglev::recording {

class StepOrder {
 public:
  using Emit =
      std::function<void(std::size_t topic, std::uint64_t step, std::int64_t sim_time_ns,
                         std::span<const std::uint8_t> cdr, std::uint64_t publish_time_ns)>;

  StepOrder(std::vector<std::uint32_t> topic_periods, std::int64_t final_step);

  // A sample of `topic` (samples of one topic arrive in step order).
  void push(std::size_t topic, std::uint64_t step, std::int64_t sim_time_ns,
            std::vector<std::uint8_t> cdr, std::uint64_t publish_time_ns);
  // Emits, in canonical order, every buffered sample of a step that is now complete.
  void drain(const Emit& emit);
  // `topic` is recorded as its samples come but never holds the others back: an observer's (a
  // shadow's) beside a real-time run, which may fall behind, skip steps or leave the run.
  void follow_only(std::size_t topic) { holds_back_.at(topic) = false; }
  // Every step <= this is complete (−1: none).
  std::int64_t complete_through() const;
  // The latest step any topic has a sample of (complete or not), -1 before the first.
  std::int64_t latest_step() const;
  std::int64_t final_step() const { return final_step_; }
  // Samples that never arrived: a topic's next sample came more than one period after the
  // previous one (lockstep: always 0; real time: what the recorder missed).
  std::uint64_t missed() const { return missed_; }

 private:
  struct Sample {
    std::uint64_t step;
    std::int64_t sim_time_ns;
    std::vector<std::uint8_t> cdr;
    std::uint64_t publish_time_ns;
  };
  std::vector<std::uint32_t> periods_;
  std::vector<std::deque<Sample>> pending_;
  std::vector<std::int64_t> latest_;
  std::vector<bool> holds_back_;
  std::int64_t final_step_;
  std::uint64_t missed_ = 0;
};

}  // namespace maglev::recording
