#include "maglev/rig/rig_timeline.hpp"

#include <stdexcept>

namespace maglev::rig {

RigTimeline::RigTimeline(std::int64_t base_step_ns, std::uint32_t period_steps)
    : base_step_ns_(base_step_ns), period_steps_(period_steps) {
  if (base_step_ns_ <= 0 || period_steps_ == 0)
    throw std::invalid_argument("rig timeline: base step and period must be > 0");
}

RigTimeline::Point RigTimeline::place(std::uint32_t timestamp_us) {
  if (started_) {
    elapsed_us_ += timestamp_us - last_us_;  // uint32 difference: wrap-safe
  } else {
    started_ = true;
  }
  last_us_ = timestamp_us;
  Point point;
  point.elapsed_us = elapsed_us_;
  point.time_ns = static_cast<std::int64_t>(elapsed_us_) * 1000;
  const std::int64_t period_ns = base_step_ns_ * period_steps_;
  const std::int64_t periods = (point.time_ns + period_ns / 2) / period_ns;  // rounded
  point.step = periods * period_steps_;
  return point;
}

}  // namespace maglev::rig
