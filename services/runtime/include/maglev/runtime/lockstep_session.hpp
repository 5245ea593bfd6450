#pragma once
// The lockstep protocol as seen by one participant: its status writer and grant reader, the
// connection phase (STARTING until every endpoint is matched, then READY), progress reports,
// and the end of the run (complete, abort, failure, signal). What the participant actually
// does between grants is a LockstepTask: a hosted component, the recorder, a replay.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "maglev/core/quantile_histogram.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/launcher_notices.hpp"
#include "maglev_common.h"

namespace maglev::runtime {

enum class RunEnd { kComplete, kAborted, kFailed, kInterrupted, kTimeout };

// Called by the session with its lock held, except unmatched_connections().
class LockstepTask {
 public:
  virtual ~LockstepTask() = default;
  // What is not connected yet ("readers of bogie/truth 0/1; writer of bogie/gaps"), or "".
  virtual std::string unmatched_connections() = 0;
  // The clock granted every step <= `step`: run what has become runnable.
  virtual void grant_through(std::int64_t step) = 0;
  virtual std::int64_t completed_step() const = 0;
  virtual bool finished() const = 0;
  virtual bool blocked_on_grant() const = 0;
  virtual std::string waiting_for() const = 0;
  virtual std::uint64_t digest() const { return 0; }
  virtual std::uint64_t samples_published() const { return 0; }
  virtual std::string summary_json() const { return {}; }
  // Figures for the clock's live progress line (JSON, e.g. the rig's pacing), sent with a
  // RUNNING status; "" when there is nothing new.
  virtual std::string live_json() { return {}; }
  // Called just before each progress report: what the task reports as complete must have
  // left it (the recorder's batches).
  virtual void before_report() {}
  // The run ended (for any reason): close files, go to a safe state. Called once.
  virtual void on_end(RunEnd /*how*/, const std::string& /*why*/) {}
};

struct SessionOptions {
  std::string name;
  std::uint32_t run_id = 1;
  std::uint32_t window_steps = 64;  // progress is reported twice per window
  double ready_timeout_s = 30.0;
  double stall_timeout_s = 10.0;
  bool real_time = false;         // steps paced by the wall clock (no report when blocked)
  std::int64_t base_step_ns = 0;  // real time: to know each step's deadline
  // Nothing from the clock for this long (no grant, no heartbeat): the run ends here. Every
  // participant repeats its status as often, so the clock sees a silent one as lost.
  double liveliness_timeout_s = 0.5;
};

// Destroy the DdsContext before the session: its entities' listener threads call into it.
class LockstepSession {
 public:
  LockstepSession(DdsContext& dds, SessionOptions options, LockstepTask& task);
  ~LockstepSession();
  LockstepSession(const LockstepSession&) = delete;
  LockstepSession& operator=(const LockstepSession&) = delete;

  // Runs `change` under the session lock (typically from a DDS listener), then reports
  // progress. An exception thrown by `change` or by the report (the task's batch write) fails
  // this participant with its message: it never leaves a listener's thread (std::terminate).
  template <class F>
  void update(F&& change) {
    const std::lock_guard lock(mutex_);
    if (ended_locked()) return;
    try {
      change();
      after_change_locked();
    } catch (const std::exception& error) {
      fail_locked(error.what());
    }
  }
  void fail(const std::string& message);
  // Connect, report READY, run until the run ends; returns the process exit code.
  int run();
  const SessionOptions& options() const { return options_; }

 private:
  class GrantListener;
  bool ended_locked() const { return !failure_.empty() || aborted_; }
  void on_grant(std::int64_t through, bool complete, bool abort, const std::string& reason,
                std::uint32_t run_id, std::int64_t start_wall_ns);
  // Heartbeats: a status repeated kHeartbeatsPerTimeout times per liveliness timeout.
  static constexpr int kHeartbeatsPerTimeout = 5;
  void on_clock_lost(const std::string& how);
  void on_launcher_notice(const LostProcess& lost);
  void heartbeat_locked();
  std::chrono::steady_clock::duration heartbeat_interval() const;
  void after_change_locked();
  void report_locked(int state, const std::string& detail);
  void fail_locked(const std::string& message);
  void end_locked(RunEnd how, const std::string& why);
  void wait_for_status_delivery();
  int end_aborted_locked(std::unique_lock<std::mutex>& lock);

  SessionOptions options_;
  LockstepTask& task_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::string failure_;
  std::string abort_reason_;
  bool aborted_ = false;
  bool run_complete_ = false;
  bool done_reported_ = false;
  bool end_notified_ = false;
  std::int64_t last_reported_ = -2;
  std::int64_t next_report_at_ = 0;
  std::int64_t report_interval_ = 1;
  std::int64_t last_completed_ = -1;
  std::chrono::steady_clock::time_point last_activity_;
  // Real time: how late each completed step was against the start of the next one.
  std::int64_t start_wall_ns_ = 0;
  QuantileHistogram lateness_us_;  // bounded: an hour at 5 kHz is 18 M steps
  std::uint64_t late_steps_ = 0;
  control::ParticipantStatus last_status_;
  bool status_sent_ = false;
  std::chrono::steady_clock::time_point last_status_sent_;
  bool step_zero_granted_ = false;  // before it, the clock's ready timeout is the limit
  bool clock_heard_ = false;
  bool clock_lost_ = false;
  bool clock_gone_ = false;  // its DDS writer went away (the verdict comes a moment later)
  std::string clock_gone_how_;
  std::chrono::steady_clock::time_point clock_gone_at_;
  std::chrono::steady_clock::time_point last_grant_heard_;
  std::chrono::steady_clock::time_point last_heartbeat_check_{};
  std::unique_ptr<GrantListener> grant_listener_;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* grant_reader_ = nullptr;
  // Last: its thread calls into the session, so it stops first.
  std::unique_ptr<LauncherNotices> launcher_notices_;
};

}  // namespace maglev::runtime
