#pragma once
// The clock owns simulated time. It waits until every participant the scenario names is
// connected, then grants steps: participants may run any step <= min(completed) + window.
// It never sits on the data path: with a window > 1 its grants arrive before they are needed.
// It detects failures (FAILED status, lost liveliness, stalls), aborts the run naming who,
// and at the end combines every participant's digest and partial summary into the result.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "maglev/deployment/dds_settings.hpp"

namespace maglev::clock {

struct ClockOptions {
  deployment::DdsSettings dds;
  std::vector<std::string> participants;  // every name the scenario lists
  std::set<std::string> observers;        // beside the run: left out of the run's digest
  std::int64_t base_step_ns = 0;
  std::int64_t final_step = 0;
  std::uint32_t window_steps = 64;
  double ready_timeout_s = 30.0;
  double stall_timeout_s = 10.0;
  // A participant silent this long (no status, no heartbeat) is lost: the run is aborted
  // naming it. The clock repeats its latest grant as often as participants repeat statuses.
  double liveliness_timeout_s = 0.5;
  double progress_interval_s = 1.0;
  // Real time: step k is granted at t0 + k·base_step (absolute deadlines on the monotonic
  // clock), whether or not everyone has finished step k − 1; lateness is measured and
  // reported instead of waited for.
  bool real_time = false;
  // Real time with a rig attached (a rig_bridge participant): the rig's sample clock drives
  // the steps. The clock grants every step at once and paces nothing; the bridge publishes
  // step k when the rig's record k arrives, and reports the records' arrival jitter, which
  // becomes the run's pacing figures ("realtime_clock", source "rig").
  bool rig_drives_steps = false;
  // Called with {step, total, sim_time_s, wall_time_s, steps_per_s, real_time_factor};
  // unset: progress goes to the log.
  std::function<void(const nlohmann::json&)> on_progress;
  // Called with the run's result (and its "exit_code") while the clock is still on the bus:
  // a Fast DDS teardown that hangs afterwards (seen in CI) then loses nothing.
  std::function<void(const nlohmann::json&)> on_result;
  std::string scenario_name;
};

// Runs the clock; fills `result` (status, digest, timing, metrics, exit_code), hands it to
// on_result before deleting the clock's DDS entities, and returns the exit code.
int run_clock(const ClockOptions& options, nlohmann::json& result);

}  // namespace maglev::clock
