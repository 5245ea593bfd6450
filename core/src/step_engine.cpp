#include "maglev/core/step_engine.hpp"

#include <algorithm>

namespace maglev {

StepEngine::StepEngine(Component& component, StepEngineConfig config, PublishFn publish)
    : component_(component), config_(std::move(config)), publish_(std::move(publish)) {
  if (config_.period_steps == 0) throw std::invalid_argument("period_steps must be >= 1");
  if (config_.input_producer_periods.size() != component_.inputs().size())
    throw std::invalid_argument("one producer period per input port is required");
  for (const std::uint32_t period : config_.input_producer_periods) {
    if (period == 0) throw std::invalid_argument("producer period must be >= 1");
    inputs_.push_back(InputQueue{period, {}, -1});
  }
  frame_.assign(inputs_.size(), nullptr);
  outputs_.resize(component_.outputs().size());
  written_ = std::make_unique<std::uint8_t[]>(outputs_.size() + 1);
  finished_ = config_.final_step < 0;
}

void StepEngine::push_input(std::size_t input_index, std::uint64_t step, Signal value) {
  InputQueue& queue = inputs_.at(input_index);
  const auto& port = component_.inputs()[input_index];
  const auto signed_step = static_cast<std::int64_t>(step);
  if (signed_step <= queue.last_pushed && !will_read(queue, step)) return;  // never needed
  if (signed_step <= queue.last_pushed)
    throw ProtocolError("input '" + port.topic + "': sample for step " + std::to_string(step) +
                        " after step " + std::to_string(queue.last_pushed));
  if (step % queue.producer_period != 0)
    throw ProtocolError("input '" + port.topic + "': step " + std::to_string(step) +
                        " is not a multiple of the producer's period " +
                        std::to_string(queue.producer_period));
  if (value.type() != port.signal_type)
    throw ProtocolError("input '" + port.topic + "': expected " +
                        std::string(signal_name(port.signal_type)) + ", got " +
                        std::string(signal_name(value.type())));
  queue.last_pushed = signed_step;
  queue.samples.emplace_back(step, std::move(value));
}

bool StepEngine::will_read(const InputQueue& queue, std::uint64_t step) const {
  // Read at consumer step k iff floor(k / P_j)·P_j == step, i.e. some multiple of P in
  // [step, step + P_j) that is not behind the engine.
  const std::uint64_t period = config_.period_steps;
  const std::uint64_t from = std::max<std::uint64_t>(step, static_cast<std::uint64_t>(next_step_));
  const std::uint64_t first_read = (from + period - 1) / period * period;
  return first_read < step + queue.producer_period &&
         static_cast<std::int64_t>(first_read) <= config_.final_step;
}

void StepEngine::grant_through(std::int64_t step) {
  granted_ = std::max(granted_, step);
}

const Signal* StepEngine::input_at(std::size_t j, std::uint64_t k) {
  InputQueue& queue = inputs_[j];
  const std::uint64_t wanted = (k / queue.producer_period) * queue.producer_period;
  // Older samples can never be needed again: later steps want the same or a later sample.
  while (!queue.samples.empty() && queue.samples.front().first < wanted) queue.samples.pop_front();
  if (queue.samples.empty()) return nullptr;
  if (queue.samples.front().first != wanted)
    throw ProtocolError("input '" + component_.inputs()[j].topic + "': missing sample for step " +
                        std::to_string(wanted) + " (next is step " +
                        std::to_string(queue.samples.front().first) + ")");
  return &queue.samples.front().second;
}

bool StepEngine::gather(std::uint64_t k, bool feedthrough_only) {
  const auto& ports = component_.inputs();
  for (std::size_t j = 0; j < ports.size(); ++j) {
    if (feedthrough_only && ports[j].feedthrough == Feedthrough::kNone) {
      frame_[j] = nullptr;
      continue;
    }
    frame_[j] = input_at(j, k);
    if (frame_[j] == nullptr) return false;
  }
  return true;
}

StepContext StepEngine::context(std::uint64_t k) const {
  return StepContext{k, static_cast<std::int64_t>(k) * config_.base_step_ns,
                     static_cast<std::int64_t>(config_.period_steps) * config_.base_step_ns};
}

std::size_t StepEngine::run() {
  std::size_t phases = 0;
  while (!finished_) {
    const auto k = static_cast<std::uint64_t>(next_step_);
    const StepContext ctx = context(k);
    if (phase_ == Phase::kOutput) {
      if (next_step_ > granted_) break;
      if (config_.skip_missing_steps && skip_to_available(k)) continue;
      if (!gather(k, true)) break;
      std::fill_n(written_.get(), outputs_.size(), std::uint8_t{0});
      OutputFrame out(outputs_, {written_.get(), outputs_.size()});
      component_.output(ctx, InputFrame(frame_), out);
      for (std::size_t i = 0; i < outputs_.size(); ++i) {
        if (written_[i] == 0)
          throw std::logic_error("component did not set output '" + component_.outputs()[i].topic +
                                 "' at step " + std::to_string(k));
        publish_(i, ctx, outputs_[i]);
      }
      phase_ = Phase::kAdvance;
      ++phases;
    }
    // An input without feedthrough is first read here, after the step's output: its sample
    // may have been lost since (a shadow beside the rig misses one of the rig's duties).
    if (config_.skip_missing_steps && skip_to_available(k)) {
      phase_ = Phase::kOutput;
      continue;
    }
    if (!gather(k, false)) break;
    component_.advance(ctx, InputFrame(frame_));
    completed_ = std::min<std::int64_t>(next_step_ + config_.period_steps - 1, config_.final_step);
    next_step_ += config_.period_steps;
    phase_ = Phase::kOutput;
    finished_ = next_step_ > config_.final_step;
    ++phases;
  }
  return phases;
}

bool StepEngine::skip_to_available(std::uint64_t k) {
  // The earliest step any input's next sample allows, when some input has moved past k.
  std::uint64_t resume = k;
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    auto& queue = inputs_[j];
    const std::uint64_t wanted = (k / queue.producer_period) * queue.producer_period;
    while (!queue.samples.empty() && queue.samples.front().first < wanted)
      queue.samples.pop_front();
    if (!queue.samples.empty() && queue.samples.front().first > wanted)
      resume = std::max(resume, queue.samples.front().first);
  }
  if (resume == k) return false;
  // Onto this component's own period grid, at or after the sample.
  const std::uint64_t period = config_.period_steps;
  const std::uint64_t next = ((resume + period - 1) / period) * period;
  skipped_ += (next - k) / period;
  completed_ = std::min<std::int64_t>(static_cast<std::int64_t>(next) - 1, config_.final_step);
  next_step_ = static_cast<std::int64_t>(next);
  finished_ = next_step_ > config_.final_step;
  return true;
}

bool StepEngine::blocked_on_grant() const {
  return !finished_ && phase_ == Phase::kOutput && next_step_ > granted_;
}

std::string StepEngine::waiting_for() const {
  if (finished_) return "finished";
  if (blocked_on_grant()) return "grant for step " + std::to_string(next_step_);
  const auto k = static_cast<std::uint64_t>(next_step_);
  const auto& ports = component_.inputs();
  for (std::size_t j = 0; j < ports.size(); ++j) {
    if (phase_ == Phase::kOutput && ports[j].feedthrough == Feedthrough::kNone) continue;
    const InputQueue& queue = inputs_[j];
    const std::uint64_t wanted = (k / queue.producer_period) * queue.producer_period;
    const bool present = std::any_of(queue.samples.begin(), queue.samples.end(),
                                     [&](const auto& s) { return s.first == wanted; });
    if (!present) return "input '" + ports[j].topic + "' step " + std::to_string(wanted);
  }
  return "nothing (runnable at step " + std::to_string(next_step_) + ")";
}

}  // namespace maglev
