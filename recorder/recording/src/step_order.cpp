#include "maglev/recording/step_order.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace maglev::recording {

StepOrder::StepOrder(std::vector<std::uint32_t> topic_periods, std::int64_t final_step)
    : periods_(std::move(topic_periods)),
      pending_(periods_.size()),
      latest_(periods_.size(), -1),
      holds_back_(periods_.size(), true),
      final_step_(final_step) {}

std::int64_t StepOrder::latest_step() const {
  std::int64_t latest = -1;
  for (const std::int64_t step : latest_) latest = std::max(latest, step);
  return latest;
}

void StepOrder::push(std::size_t topic, std::uint64_t step, std::int64_t sim_time_ns,
                     std::vector<std::uint8_t> cdr, std::uint64_t publish_time_ns) {
  const auto signed_step = static_cast<std::int64_t>(step);
  if (signed_step <= latest_.at(topic))
    throw std::runtime_error("topic " + std::to_string(topic) + ": step " + std::to_string(step) +
                             " arrived after step " + std::to_string(latest_[topic]));
  const auto period = static_cast<std::int64_t>(periods_[topic]);
  const std::int64_t expected = latest_[topic] < 0 ? 0 : latest_[topic] + period;
  if (signed_step > expected)
    missed_ += static_cast<std::uint64_t>((signed_step - expected) / period);
  latest_[topic] = signed_step;
  pending_[topic].push_back({step, sim_time_ns, std::move(cdr), publish_time_ns});
}

std::int64_t StepOrder::complete_through() const {
  std::int64_t complete = final_step_;
  for (std::size_t t = 0; t < periods_.size(); ++t) {
    if (!holds_back_[t]) continue;
    // The latest sample at step s covers steps up to s + P − 1 (the producer's next is s + P).
    const std::int64_t covered =
        latest_[t] < 0 ? -1 : latest_[t] + static_cast<std::int64_t>(periods_[t]) - 1;
    complete = std::min(complete, covered);
  }
  return complete;
}

void StepOrder::drain(const Emit& emit) {
  const std::int64_t complete = complete_through();
  for (;;) {
    // The smallest pending step that is complete; ties by topic index.
    std::size_t best = pending_.size();
    for (std::size_t t = 0; t < pending_.size(); ++t) {
      if (pending_[t].empty()) continue;
      const auto step = static_cast<std::int64_t>(pending_[t].front().step);
      if (step > complete) continue;
      if (best == pending_.size() || pending_[t].front().step < pending_[best].front().step)
        best = t;
    }
    if (best == pending_.size()) return;
    const Sample& sample = pending_[best].front();
    emit(best, sample.step, sample.sim_time_ns, sample.cdr, sample.publish_time_ns);
    pending_[best].pop_front();
  }
}

}  // namespace maglev::recording
