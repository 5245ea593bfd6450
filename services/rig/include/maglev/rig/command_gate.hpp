#pragma once
// What the bridge lets through to the rig's H-bridges: the safety logic, pure (times are
// given in ns of any monotonic clock), so it is tested without a serial line.
//
// * Every command is clamped to ±duty_limit (flag kClamped); a command its producer flagged
//   kNotFinite (the controller replaces a NaN or infinite output by zeros) goes out as zeros
//   with that flag. On the wire the duties are int16: a NaN cannot reach the bridge itself.
// * Commands are mapped to the firmware's order and made marker-safe (protocol.hpp).
// * When no command has come for command_timeout (default 20 ms) the gate sends zero duties
//   once (an event: kTimeout, flag kSafeState) and repeats them every zero_repeat, so that a
//   byte lost on the line cannot leave the coils on. A later command resumes (kResumed),
//   unless latch_safe_state: then the rest of the run stays at zero.
// * Loss of control: a command at or beyond ±duty_limit on any coil, without a break, for
//   longer than saturation_timeout (0: off) ends the gate (kLostControl): zeros, and every later
//   command is ignored. A levitated magnet needs a fraction of full duty.
// * lose_control(): the same end for a loss another detector saw (loss_detectors.hpp: the field
//   readings, deadline misses).
// * end(): zeros, and every later command is ignored. The firmware's own 1 s watchdog is the
//   last line of defence, not the first.

#include <cstdint>
#include <optional>

#include "maglev/maggy/signals.hpp"
#include "maglev/rig/protocol.hpp"

namespace maglev::rig {

struct GateOptions {
  std::int64_t command_timeout_ns = 20'000'000;
  std::int16_t duty_limit = kDutyFullScale;
  bool latch_safe_state = false;
  std::int64_t zero_repeat_ns = 50'000'000;
  std::int64_t saturation_timeout_ns = 0;  // 0: no loss-of-control check
};

struct Outgoing {
  CommandPacket packet{};
  Duties model_duties{};    // what the packet carries, in the model's order
  std::uint32_t flags = 0;  // maglev::pwm_status
};

enum class GateEvent { kNone, kTimeout, kResumed, kLostControl };

class CommandGate {
 public:
  explicit CommandGate(GateOptions options);

  static Outgoing zeros(std::uint32_t flags = pwm_status::kSafeState);
  // The duties that would go out for `command` (clamped, ordered, marker-safe).
  Outgoing sanitize(const PwmDuties& command) const;

  // The run starts: commands pass from now. The timeout is armed by the first command: until
  // then the coils are at the zeros sent at the start, and a controller slow to its first step
  // (its first sample, its estimator's start) must not trip — or, latched, end — the run. A
  // controller that never commands is the clock's stall timeout's to catch.
  void start(std::int64_t now_ns);
  // A command from the controller: the packet to write, or nothing (not started, ended, or
  // latched in the safe state).
  std::optional<Outgoing> on_command(const PwmDuties& command, std::int64_t now_ns);
  // Called every millisecond or so: the zeros to write when commands stopped, and repeats.
  std::optional<Outgoing> on_tick(std::int64_t now_ns);
  // The run ended: zeros; nothing passes afterwards.
  Outgoing end();
  // Loss of control seen elsewhere (loss_detectors.hpp) at now_ns: end() and lost_control_ns().
  Outgoing lose_control(std::int64_t now_ns);

  // The event of the last on_command/on_tick call, cleared by reading it.
  GateEvent take_event();
  bool started() const { return started_; }
  bool safe_state() const { return safe_; }
  bool ended() const { return ended_; }
  // Flags of what is applied now: kSafeState while at zero, else the last command's.
  std::uint32_t flags() const;
  std::int64_t last_command_ns() const { return last_command_ns_; }
  // Loss of control: when it was declared (0: not), and since when the commands were saturated
  // (the latest such stretch).
  std::int64_t lost_control_ns() const { return lost_control_ns_; }
  std::int64_t saturated_since_ns() const { return saturated_since_ns_; }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t timeouts() const { return timeouts_; }
  std::uint64_t clamped_commands() const { return clamped_; }
  std::uint64_t not_finite_commands() const { return not_finite_; }
  std::uint64_t ignored_commands() const { return ignored_; }
  const GateOptions& options() const { return options_; }

 private:
  GateOptions options_;
  bool started_ = false;
  bool safe_ = false;
  bool ended_ = false;
  std::int64_t last_command_ns_ = 0;
  std::int64_t last_zeros_ns_ = 0;
  bool saturated_ = false;  // the commands have been at the duty limit since saturated_since_ns_
  std::int64_t saturated_since_ns_ = 0;
  std::int64_t lost_control_ns_ = 0;
  std::uint32_t last_flags_ = 0;
  GateEvent event_ = GateEvent::kNone;
  std::uint64_t commands_ = 0;
  std::uint64_t timeouts_ = 0;
  std::uint64_t clamped_ = 0;
  std::uint64_t not_finite_ = 0;
  std::uint64_t ignored_ = 0;
};

}  // namespace maglev::rig
