#pragma once
// Executes one component's steps in lockstep order, fed with step-indexed input samples.
// Both the DDS participant host and the fused runner drive components through this class, so
// a distributed run and a fused run follow the same rules and publish the same samples.
//
// Rules (see component.hpp for the component side):
// * The component acts at steps k = 0, P, 2P, ... (P = its period in base steps).
// * Its input j at step k is the producer's sample of step floor(k / P_j)·P_j, where P_j is
//   the producer's period: the latest sample the producer made at or before k.
// * Step k may start only when k <= the granted step (the clock's flow control).
// * After advance(k) every step <= min(k + P − 1, final) is complete.
// Inputs are matched by step index, never by arrival order, which is what makes a run
// independent of scheduling. A producer's samples come in step order, except that a sample
// this component will never read (its step falls between the steps the component samples)
// may come after a later one and is then dropped: the rig bridge sends the freshest record
// of a burst first, so that a slower controller gets the one it reads without waiting.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "maglev/core/component.hpp"

namespace maglev {

struct StepEngineConfig {
  std::int64_t base_step_ns = 0;
  std::uint32_t period_steps = 1;
  std::int64_t final_step = 0;                        // last base step of the run
  std::vector<std::uint32_t> input_producer_periods;  // one per input port
  // Real time: when an input's sample for a step never comes (a rig record lost on the
  // line), skip ahead to the next step that has one instead of failing. Counted.
  bool skip_missing_steps = false;
};

// Thrown when the sample stream breaks the protocol (a missing or out-of-order step).
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StepEngine {
 public:
  using PublishFn =
      std::function<void(std::size_t output_index, const StepContext& ctx, const Signal& value)>;

  StepEngine(Component& component, StepEngineConfig config, PublishFn publish);

  // Hands in the producer's sample for `step` on input `input_index`.
  void push_input(std::size_t input_index, std::uint64_t step, Signal value);
  void grant_through(std::int64_t step);
  // Runs every phase whose grant and inputs are there; returns how many phases ran.
  std::size_t run();

  std::int64_t completed_step() const { return completed_; }
  std::uint64_t skipped_steps() const { return skipped_; }
  std::int64_t granted_step() const { return granted_; }
  bool finished() const { return finished_; }
  bool blocked_on_grant() const;
  // What the engine waits for, for status messages ("input 'bogie/gaps' step 120").
  std::string waiting_for() const;
  const Component& component() const { return component_; }

 private:
  enum class Phase { kOutput, kAdvance };
  struct InputQueue {
    std::uint32_t producer_period = 1;
    std::deque<std::pair<std::uint64_t, Signal>> samples;
    std::int64_t last_pushed = -1;
  };

  // Whether a step (or a later one) of this component will still read input j's sample of
  // producer step `step`.
  bool will_read(const InputQueue& queue, std::uint64_t step) const;
  // The sample of input j for consumer step k, or nullptr while it has not arrived.
  const Signal* input_at(std::size_t j, std::uint64_t k);
  bool gather(std::uint64_t k, bool feedthrough_only);
  // Skip mode: moves next_step_ past steps whose samples will never come; true if it did.
  bool skip_to_available(std::uint64_t k);
  StepContext context(std::uint64_t k) const;

  Component& component_;
  StepEngineConfig config_;
  PublishFn publish_;
  std::vector<InputQueue> inputs_;
  std::vector<const Signal*> frame_;
  std::vector<Signal> outputs_;
  std::unique_ptr<std::uint8_t[]> written_;
  std::int64_t next_step_ = 0;
  std::int64_t completed_ = -1;
  std::int64_t granted_ = -1;
  Phase phase_ = Phase::kOutput;
  bool finished_ = false;
  std::uint64_t skipped_ = 0;
};

}  // namespace maglev
