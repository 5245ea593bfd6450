#include "maglev/runtime/lockstep_session.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <nlohmann/json.hpp>
#include <thread>

#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

class LockstepSession::GrantListener final : public DataReaderListener {
 public:
  explicit GrantListener(LockstepSession& session) : session_(session) {}
  void on_data_available(DataReader* reader) override {
    control::StepGrant grant;
    SampleInfo info;
    while (reader->take_next_sample(&grant, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data)
        session_.on_grant(grant.through_step(), grant.complete(), grant.abort(), grant.reason(),
                          grant.run_id(), grant.start_wall_ns());
  }
  // The clock's grant writer asserts its liveliness: losing it (the clock died, froze, or its
  // host went off the network) ends this participant's run instead of waiting for a stall.
  // (Fast DDS 2.9 reports a lost writer only when its participant's lease ends, 5 s; the
  // heartbeats below see a silent clock sooner.)
  void on_liveliness_changed(DataReader*, const LivelinessChangedStatus& status) override {
    if (status.alive_count == 0 &&
        (status.not_alive_count_change > 0 || status.alive_count_change < 0))
      session_.on_clock_lost("its DDS liveliness ended");
  }

 private:
  LockstepSession& session_;
};

LockstepSession::LockstepSession(DdsContext& dds, SessionOptions options, LockstepTask& task)
    : options_(std::move(options)),
      task_(task),
      report_interval_(std::max<std::int64_t>(1, options_.window_steps / 2)),
      last_activity_(Clock::now()),
      grant_listener_(std::make_unique<GrantListener>(*this)) {
  next_report_at_ = report_interval_ - 1;
  status_writer_ = dds.create_writer(
      dds.topic(status_topic(options_.name),
                TypeSupport(std::make_unique<control::ParticipantStatusPubSubType>().release())),
      kControlWriterProfile);
  grant_reader_ = dds.create_reader(
      dds.topic(kGrantTopic,
                TypeSupport(std::make_unique<control::StepGrantPubSubType>().release())),
      kControlReaderProfile, grant_listener_.get(),
      StatusMask::data_available() << StatusMask::liveliness_changed());
  launcher_notices_ = std::make_unique<LauncherNotices>(
      [this](const LostProcess& lost) { on_launcher_notice(lost); });
}

// maglev-run saw the clock die or stop: no grant will come, and no verdict needs to wait
// for its silence. (The others' deaths are the clock's business: it aborts the run.)
void LockstepSession::on_launcher_notice(const LostProcess& lost) {
  if (lost.name != kClockProcessName) return;
  const std::lock_guard lock(mutex_);
  if (run_complete_ || ended_locked()) return;
  clock_lost_ = true;
  fail_locked("lost the clock: " + lost.why + " (seen by maglev-run)");
}

// The clock's writer went away. Its last grant (an abort, the end) may still be on its way
// through another thread: the verdict waits a moment (heartbeat_locked).
void LockstepSession::on_clock_lost(const std::string& how) {
  const std::lock_guard lock(mutex_);
  if (run_complete_ || ended_locked() || clock_gone_) return;
  clock_gone_ = true;
  clock_gone_how_ = how;
  clock_gone_at_ = Clock::now();
  changed_.notify_all();
}

void LockstepSession::heartbeat_locked() {
  const auto now = Clock::now();
  // This thread itself did not run for a while (the process stopped, or starved of CPU): the
  // clock's silence meanwhile may be ours, so it gets a full timeout again before the verdict.
  if (last_heartbeat_check_ != Clock::time_point{} &&
      now - last_heartbeat_check_ > 2 * heartbeat_interval() + std::chrono::milliseconds(50))
    last_grant_heard_ = std::max(last_grant_heard_, now);
  last_heartbeat_check_ = now;
  if (status_sent_ && now - last_status_sent_ >= heartbeat_interval()) {
    if (!status_writer_->write(&last_status_))
      spdlog::error("{}: could not publish its status", options_.name);
    last_status_sent_ = now;
  }
  if (run_complete_ || ended_locked()) return;
  if (clock_gone_ && now - clock_gone_at_ > std::chrono::milliseconds(200)) {
    clock_lost_ = true;
    fail_locked("lost the clock: " + clock_gone_how_);
  } else if (clock_heard_ && now - last_grant_heard_ >
                                 std::chrono::duration<double>(options_.liveliness_timeout_s)) {
    clock_lost_ = true;
    fail_locked("lost the clock: nothing from it for " +
                std::to_string(static_cast<int>(options_.liveliness_timeout_s * 1000)) + " ms");
  }
}

std::chrono::steady_clock::duration LockstepSession::heartbeat_interval() const {
  return std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.liveliness_timeout_s / kHeartbeatsPerTimeout));
}

// The DdsContext that owns the session's entities must be destroyed first (see the header).
LockstepSession::~LockstepSession() = default;

void LockstepSession::on_grant(std::int64_t through, bool complete, bool abort,
                               const std::string& reason, std::uint32_t run_id,
                               std::int64_t start_wall_ns) {
  const std::lock_guard lock(mutex_);
  if (run_id != options_.run_id) return;
  clock_heard_ = true;
  last_grant_heard_ = Clock::now();
  if (start_wall_ns != 0) start_wall_ns_ = start_wall_ns;
  if (abort) {
    aborted_ = true;
    abort_reason_ = reason;
    changed_.notify_all();
    return;
  }
  if (complete) {
    run_complete_ = true;
    changed_.notify_all();
    return;
  }
  if (ended_locked() || through < 0) return;  // through < 0: the clock's heartbeat before step 0
  step_zero_granted_ = true;
  try {
    task_.grant_through(through);
    after_change_locked();
  } catch (const std::exception& error) {
    fail_locked(error.what());
  }
}

void LockstepSession::after_change_locked() {
  const std::int64_t completed = task_.completed_step();
  if (completed != last_completed_) {
    if (options_.real_time && start_wall_ns_ != 0 && completed >= 0) {
      // Step `completed` should be done by the time step completed + 1 starts.
      const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
      const double late_us =
          static_cast<double>(now_ns - start_wall_ns_ - (completed + 1) * options_.base_step_ns) *
          1e-3;
      lateness_us_.add(late_us);
      if (late_us > 0) ++late_steps_;
    }
    last_completed_ = completed;
    last_activity_ = Clock::now();
  }
  if (task_.finished()) {
    if (!done_reported_) {
      done_reported_ = true;
      task_.before_report();
      report_locked(control::DONE, "finished");
      changed_.notify_all();
    }
    return;
  }
  // Twice per window, and whenever blocked on the grant, so the clock can always extend the
  // window (no deadlock) while few status messages are sent.
  // (In real time every step waits for its grant: reporting then would be a status per step.)
  const bool report_blocked = task_.blocked_on_grant() && !options_.real_time;
  if (completed > last_reported_ && (completed >= next_report_at_ || report_blocked)) {
    task_.before_report();
    report_locked(control::RUNNING, "");
    next_report_at_ = completed + report_interval_;
  }
}

void LockstepSession::report_locked(int state, const std::string& detail) {
  control::ParticipantStatus status;
  status.name(options_.name);
  status.run_id(options_.run_id);
  status.state(static_cast<control::ParticipantState>(state));
  status.completed_step(task_.completed_step());
  status.digest(task_.digest());
  status.samples_published(task_.samples_published());
  status.detail(detail);
  if (state == control::DONE) {
    nlohmann::json summary = nlohmann::json::object();
    if (const std::string task_summary = task_.summary_json(); !task_summary.empty())
      summary = nlohmann::json::parse(task_summary);
    if (options_.real_time && lateness_us_.count() > 0) {
      summary["realtime"][options_.name] = {{"steps", lateness_us_.count()},
                                            {"late_steps", late_steps_},
                                            {"lateness_p50_us", lateness_us_.quantile(0.5)},
                                            {"lateness_p99_us", lateness_us_.quantile(0.99)},
                                            {"lateness_max_us", lateness_us_.max()}};
    }
    status.summary_json(summary.dump());
  } else if (state == control::RUNNING) {
    status.summary_json(task_.live_json());
  }
  last_reported_ = task_.completed_step();
  if (!status_writer_->write(&status))
    spdlog::error("{}: could not publish its status", options_.name);
  // Repeated while nothing newer is said: the clock takes silence as a dead participant.
  last_status_ = std::move(status);
  last_status_sent_ = Clock::now();
  status_sent_ = true;
}

void LockstepSession::fail(const std::string& message) {
  const std::lock_guard lock(mutex_);
  fail_locked(message);
}

void LockstepSession::fail_locked(const std::string& message) {
  if (!failure_.empty()) return;
  failure_ = message;
  spdlog::error("{} failed at step {}: {}", options_.name, task_.completed_step() + 1, message);
  // The task's safe state (a rig's zero duties, a closed recording) before anyone hears of it.
  end_locked(RunEnd::kFailed, message);
  report_locked(control::FAILED, message);
  changed_.notify_all();
}

void LockstepSession::end_locked(RunEnd how, const std::string& why) {
  if (end_notified_) return;
  end_notified_ = true;
  try {
    task_.on_end(how, why);
  } catch (const std::exception& error) {
    spdlog::error("{}: while ending the run: {}", options_.name, error.what());
  }
}

void LockstepSession::wait_for_status_delivery() {
  // A live clock acknowledges within milliseconds; a dead or frozen one never does, and its
  // reader stays matched until its lease ends: stop waiting once its heartbeat grants have
  // been missing for two intervals (a killed clock cost every participant 2 s here).
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (Clock::now() < deadline) {
    if (status_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 50'000'000)) ==
        ReturnCode_t::RETCODE_OK)
      return;
    const std::lock_guard lock(mutex_);
    if (clock_heard_ && Clock::now() - last_grant_heard_ > 2 * heartbeat_interval()) return;
  }
}

// The clock waits for every live participant to say it heard the abort (its ABORTED
// status) instead of for acknowledgements a dead one would never send.
int LockstepSession::end_aborted_locked(std::unique_lock<std::mutex>& lock) {
  end_locked(RunEnd::kAborted, abort_reason_);
  report_locked(control::ABORTED, abort_reason_);
  lock.unlock();
  wait_for_status_delivery();
  return kExitAborted;
}

int LockstepSession::run() {
  const auto started = Clock::now();
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  // Connect: every data reader and writer the scenario implies, and the clock.
  std::string reported_missing = "?";
  for (;;) {
    std::string missing = task_.unmatched_connections();
    SubscriptionMatchedStatus grant_status;
    grant_reader_->get_subscription_matched_status(grant_status);
    if (grant_status.current_count < 1)
      missing += std::string(missing.empty() ? "" : "; ") + "the clock";
    if (missing.empty()) break;
    {
      std::unique_lock lock(mutex_);
      if (aborted_) {
        spdlog::warn("{}: run aborted before the start: {}", options_.name, abort_reason_);
        return end_aborted_locked(lock);
      }
      if (missing != reported_missing) {
        report_locked(control::STARTING, "waiting for " + missing);
        reported_missing = missing;
        spdlog::debug("{}: waiting for {}", options_.name, missing);
      }
      heartbeat_locked();
    }
    if (stop_requested()) {
      const std::lock_guard lock(mutex_);
      end_locked(RunEnd::kInterrupted, "stopped by signal");
      return kExitInterrupted;
    }
    if (seconds_since(started) > options_.ready_timeout_s + 10.0) {
      spdlog::error("{}: gave up after {:.0f} s waiting for {}", options_.name,
                    seconds_since(started), missing);
      const std::lock_guard lock(mutex_);
      end_locked(RunEnd::kTimeout, "never connected: " + missing);
      return kExitTimeout;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  {
    const std::lock_guard lock(mutex_);
    report_locked(control::READY, "");
    last_activity_ = Clock::now();
  }
  spdlog::debug("{}: ready after {:.3f} s", options_.name, seconds_since(started));

  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait_for(
        lock, std::min<Clock::duration>(heartbeat_interval(), std::chrono::milliseconds(50)));
    heartbeat_locked();
    if (!failure_.empty()) {
      lock.unlock();
      // The clock should hear why we stop, unless it is the clock we lost.
      if (!clock_lost_) wait_for_status_delivery();
      return kExitFailed;
    }
    if (aborted_) {
      spdlog::warn("{}: run aborted: {}", options_.name, abort_reason_);
      return end_aborted_locked(lock);
    }
    if (run_complete_ && task_.finished()) break;
    if (stop_requested()) {
      const std::string why = "stopped by signal " + std::to_string(stop_signal());
      report_locked(control::FAILED, why);
      end_locked(RunEnd::kInterrupted, why);
      lock.unlock();
      wait_for_status_delivery();
      return kExitInterrupted;
    }
    const double idle_s = seconds_since(last_activity_);
    // Before step 0 the clock is still waiting for others (its ready timeout decides, and its
    // heartbeats say it is alive): a READY participant waits as long as the clock would.
    const double limit_s = !step_zero_granted_
                               ? options_.ready_timeout_s + 10.0
                               : options_.stall_timeout_s + (task_.finished() ? 10.0 : 5.0);
    if (idle_s > limit_s) {
      const std::string waiting =
          task_.finished() ? "the clock to end the run" : task_.waiting_for();
      failure_ = "no progress for " + std::to_string(static_cast<int>(idle_s)) +
                 " s, waiting for " + waiting;
      spdlog::error("{}: {}", options_.name, failure_);
      report_locked(control::FAILED, failure_);
      end_locked(RunEnd::kTimeout, failure_);
      lock.unlock();
      wait_for_status_delivery();
      return kExitTimeout;
    }
  }
  end_locked(RunEnd::kComplete, "");
  return kExitOk;
}

}  // namespace maglev::runtime
