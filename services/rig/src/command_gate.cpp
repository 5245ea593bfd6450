#include "maglev/rig/command_gate.hpp"

#include <algorithm>
#include <stdexcept>

#include "maglev/maggy/signals.hpp"

namespace maglev::rig {

CommandGate::CommandGate(GateOptions options) : options_(options) {
  if (options_.command_timeout_ns <= 0 || options_.zero_repeat_ns <= 0)
    throw std::invalid_argument("command gate: timeouts must be > 0");
  if (options_.duty_limit < 1 || options_.duty_limit > kDutyFullScale)
    throw std::invalid_argument("command gate: the duty limit must be 1..4096");
}

Outgoing CommandGate::zeros(std::uint32_t flags) {
  Outgoing out;
  out.packet = encode_command(Duties{});
  out.flags = flags;
  return out;
}

Outgoing CommandGate::sanitize(const PwmDuties& command) const {
  Outgoing out;
  if ((command.status & pwm_status::kNotFinite) != 0) {
    out = zeros(pwm_status::kNotFinite);
    return out;
  }
  Duties model{};
  const std::int16_t limit = options_.duty_limit;
  for (std::size_t i = 0; i < model.size(); ++i) {
    model[i] = std::clamp(command.duty[i], static_cast<std::int16_t>(-limit), limit);
    if (model[i] != command.duty[i]) out.flags |= pwm_status::kClamped;
  }
  const Duties firmware = marker_safe(to_firmware_order(model));
  out.packet = encode_command(firmware);
  out.model_duties = to_model_order(firmware);
  return out;
}

void CommandGate::start(std::int64_t now_ns) {
  if (started_) return;
  started_ = true;
  last_command_ns_ = now_ns;
}

std::optional<Outgoing> CommandGate::on_command(const PwmDuties& command, std::int64_t now_ns) {
  if (!started_ || ended_ || (safe_ && options_.latch_safe_state)) {
    ++ignored_;
    return std::nullopt;
  }
  if (safe_) {
    safe_ = false;
    event_ = GateEvent::kResumed;
  }
  last_command_ns_ = now_ns;
  ++commands_;
  if (options_.saturation_timeout_ns > 0) {
    bool saturated = false;
    for (const std::int16_t duty : command.duty)
      saturated = saturated || duty >= options_.duty_limit || duty <= -options_.duty_limit;
    if (!saturated || (command.status & pwm_status::kNotFinite) != 0) {
      saturated_ = false;
    } else if (!saturated_) {
      saturated_ = true;
      saturated_since_ns_ = now_ns;
    } else if (now_ns - saturated_since_ns_ > options_.saturation_timeout_ns) {
      lost_control_ns_ = now_ns;
      event_ = GateEvent::kLostControl;
      return end();
    }
  }
  Outgoing out = sanitize(command);
  if ((out.flags & pwm_status::kClamped) != 0) ++clamped_;
  if ((out.flags & pwm_status::kNotFinite) != 0) ++not_finite_;
  last_flags_ = out.flags;
  return out;
}

std::optional<Outgoing> CommandGate::on_tick(std::int64_t now_ns) {
  if (!started_ || ended_ || commands_ == 0) return std::nullopt;
  if (!safe_) {
    if (now_ns - last_command_ns_ <= options_.command_timeout_ns) return std::nullopt;
    safe_ = true;
    ++timeouts_;
    event_ = GateEvent::kTimeout;
    last_zeros_ns_ = now_ns;
    return zeros();
  }
  if (now_ns - last_zeros_ns_ < options_.zero_repeat_ns) return std::nullopt;
  last_zeros_ns_ = now_ns;
  return zeros();
}

Outgoing CommandGate::end() {
  ended_ = true;
  safe_ = true;
  return zeros();
}

Outgoing CommandGate::lose_control(std::int64_t now_ns) {
  if (lost_control_ns_ == 0) lost_control_ns_ = now_ns;
  return end();
}

GateEvent CommandGate::take_event() {
  const GateEvent event = event_;
  event_ = GateEvent::kNone;
  return event;
}

std::uint32_t CommandGate::flags() const {
  return safe_ ? pwm_status::kSafeState : last_flags_;
}

}  // namespace maglev::rig
