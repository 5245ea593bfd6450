#include "maglev/clock/lockstep_clock.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "maglev/core/digest.hpp"
#include "maglev/core/quantile_histogram.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/group_host.hpp"
#include "maglev/runtime/launcher_notices.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::clock {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using SteadyClock = std::chrono::steady_clock;
using runtime::ExitCode;

namespace {

struct ParticipantRecord {
  bool seen = false;
  bool lost = false;
  control::ParticipantState state = control::STARTING;
  std::int64_t completed = -1;
  std::uint64_t digest = 0;
  std::uint64_t samples = 0;
  std::string detail;
  std::string summary_json;
  std::string live_json;
  SteadyClock::time_point last_heard;
  std::string lost_how;           // why it counts as lost
  bool seen_by_launcher = false;  // maglev-run saw it die or stop (lost_how says how)
  bool dropped = false;           // an observer that failed or was lost: the run went on
};

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

// The real-time pacer's thread: stopped and joined however the run ends, with the clock's
// lock released meanwhile (the pacer takes it to publish).
class PacerThread {
 public:
  PacerThread(std::atomic<bool>& stop, std::unique_lock<std::mutex>& lock)
      : stop_(stop), lock_(lock) {}
  PacerThread(const PacerThread&) = delete;
  PacerThread& operator=(const PacerThread&) = delete;
  ~PacerThread() {
    stop_.store(true);
    if (!thread_.joinable()) return;
    const bool held = lock_.owns_lock();
    if (held) lock_.unlock();
    thread_.join();
    if (held) lock_.lock();
  }
  template <typename Body>
  void start(Body body) {
    thread_ = std::thread(std::move(body));
  }

 private:
  std::atomic<bool>& stop_;
  std::unique_lock<std::mutex>& lock_;
  std::thread thread_;
};

class Clock;

// One per status topic, knowing whose it is before its reader exists: a status can arrive
// while the clock is still creating the other readers.
class StatusListener final : public DataReaderListener {
 public:
  StatusListener(Clock& clock, std::string participant)
      : clock_(clock), participant_(std::move(participant)) {}
  void on_data_available(DataReader* reader) override;
  void on_liveliness_changed(DataReader* reader, const LivelinessChangedStatus& status) override;

 private:
  Clock& clock_;
  const std::string participant_;
};

class Clock final {
 public:
  explicit Clock(const ClockOptions& options) : options_(options) {
    for (const auto& name : options_.participants) table_[name];
    dds_ = std::make_unique<runtime::DdsContext>("clock", options_.dds);
    grant_writer_ = dds_->create_writer(
        dds_->topic(runtime::kGrantTopic,
                    TypeSupport(std::make_unique<control::StepGrantPubSubType>().release())),
        runtime::kControlWriterProfile);
    const TypeSupport status_type(
        std::make_unique<control::ParticipantStatusPubSubType>().release());
    for (const auto& name : options_.participants) {
      status_listeners_.push_back(std::make_unique<StatusListener>(*this, name));
      dds_->create_reader(dds_->topic(runtime::status_topic(name), status_type),
                          runtime::kControlReaderProfile, status_listeners_.back().get(),
                          StatusMask::data_available() << StatusMask::liveliness_changed());
    }
    launcher_notices_ = std::make_unique<runtime::LauncherNotices>(
        [this](const runtime::LostProcess& lost) { on_launcher_notice(lost); });
  }
  ~Clock() {
    launcher_notices_.reset();
    dds_.reset();
  }

  void on_status(DataReader* reader, const std::string& topic_owner) {
    control::ParticipantStatus status;
    SampleInfo info;
    const std::lock_guard lock(mutex_);
    while (reader->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || status.run_id() != options_.dds.run_id) continue;
      if (status.name() != topic_owner) {
        if (strangers_.insert(status.name()).second)
          spdlog::warn("status naming '{}' on {}'s status topic: ignored", status.name(),
                       topic_owner);
        continue;
      }
      ParticipantRecord& record = table_.at(topic_owner);
      record.seen = true;
      record.last_heard = SteadyClock::now();
      record.state = status.state();
      record.completed = std::max(record.completed, status.completed_step());
      record.digest = status.digest();
      record.samples = status.samples_published();
      record.detail = status.detail();
      if (!status.summary_json().empty()) {
        // RUNNING carries live figures (the rig's pacing); DONE the final partial summary.
        (status.state() == control::RUNNING ? record.live_json : record.summary_json) =
            status.summary_json();
      }
    }
    if (running_ && !options_.real_time) extend_grant_locked();
    changed_.notify_all();
  }

  // maglev-run saw a participant die or stop: it is lost now, not after its silence.
  void on_launcher_notice(const runtime::LostProcess& lost) {
    const std::lock_guard lock(mutex_);
    const auto found = table_.find(lost.name);
    if (found == table_.end()) return;
    ParticipantRecord& record = found->second;
    if (record.state == control::DONE || record.lost) return;
    record.lost = true;
    record.seen_by_launcher = true;
    record.lost_how = lost.why;
    changed_.notify_all();
  }

  // (Fast DDS 2.9 reports a lost writer only when its participant's lease ends, 5 s: the
  // heartbeat check in check_silence_locked() is what normally sees a silent participant.)
  void on_liveliness_changed(const std::string& topic_owner,
                             const LivelinessChangedStatus& status) {
    if (status.alive_count > 0 ||
        (status.not_alive_count_change <= 0 && status.alive_count_change >= 0))
      return;
    const std::lock_guard lock(mutex_);
    ParticipantRecord& record = table_.at(topic_owner);
    if (record.seen && record.state != control::DONE && !record.lost) {
      record.lost = true;
      record.lost_how = "DDS liveliness lost";
    }
    changed_.notify_all();
  }

 private:
  // A participant that said nothing for the liveliness timeout (its statuses repeat five times
  // per timeout) is lost; the clock repeats its own latest grant as often, for the same reason.
  void heartbeat_locked() {
    const auto now = SteadyClock::now();
    const auto timeout = std::chrono::duration<double>(options_.liveliness_timeout_s);
    // The clock itself did not run for a while (stopped, starved of CPU): the others' silence
    // meanwhile may be its own, so each gets a full timeout again before the verdict.
    if (last_heartbeat_check_ != SteadyClock::time_point{} &&
        now - last_heartbeat_check_ > timeout / 2)
      for (auto& [name, record] : table_) record.last_heard = std::max(record.last_heard, now);
    last_heartbeat_check_ = now;
    for (auto& [name, record] : table_)
      if (record.seen && !record.lost && record.state != control::DONE &&
          now - record.last_heard > timeout) {
        record.lost = true;
        record.lost_how = "nothing from it for " +
                          std::to_string(static_cast<int>(options_.liveliness_timeout_s * 1000)) +
                          " ms";
      }
    if (now - last_grant_sent_ > timeout / 5)
      publish_grant_locked(granted_, last_grant_complete_, last_grant_abort_, last_grant_reason_);
  }

  std::int64_t min_completed_locked() const {
    std::int64_t minimum = options_.final_step;
    for (const auto& [name, record] : table_)
      if (!record.dropped) minimum = std::min(minimum, record.completed);
    return minimum;
  }

  void publish_grant_locked(std::int64_t through, bool complete, bool abort,
                            const std::string& reason) {
    control::StepGrant grant;
    grant.real_time(options_.real_time);
    grant.start_wall_ns(start_wall_ns_);
    grant.run_id(options_.dds.run_id);
    grant.through_step(through);
    grant.final_step(options_.final_step);
    grant.complete(complete);
    grant.abort(abort);
    grant.reason(reason);
    if (!grant_writer_->write(&grant)) spdlog::error("clock: could not publish a grant");
    last_grant_sent_ = SteadyClock::now();
    last_grant_complete_ = complete;
    last_grant_abort_ = abort;
    last_grant_reason_ = reason;
  }

  void extend_grant_locked() {
    if (aborted_) return;  // the abort stays the latest grant (the heartbeats repeat it)
    const std::int64_t through =
        std::min(min_completed_locked() + static_cast<std::int64_t>(options_.window_steps),
                 options_.final_step);
    if (through > granted_) {
      granted_ = through;
      publish_grant_locked(through, false, false, "");
    }
  }

  // Everyone should hear why before the clock goes (wait_for_abort_heard_locked).
  void abort_locked(const std::string& reason, nlohmann::json& result) {
    spdlog::error("run aborted: {}", reason);
    publish_grant_locked(granted_, false, true, reason);
    aborted_ = true;
    result["status"] = "failed";
    result["message"] = reason;
  }

  std::string describe_not_ready_locked() const {
    std::string missing;
    std::string waiting;
    for (const auto& [name, record] : table_) {
      if (!record.seen) {
        missing += (missing.empty() ? "" : ", ") + name;
      } else if (record.state == control::STARTING) {
        waiting += (waiting.empty() ? "" : "; ") + name + " (" + record.detail + ")";
      }
    }
    std::string text;
    if (!missing.empty()) text += "never started: " + missing;
    if (!waiting.empty())
      text += (text.empty() ? "" : "; ") + std::string("not connected: ") + waiting;
    return text;
  }

  void print_progress(std::int64_t step, double wall_s) const {
    const std::int64_t total = options_.final_step + 1;
    const double sim_s =
        static_cast<double>(step + 1) * static_cast<double>(options_.base_step_ns) * 1e-9;
    const double steps_per_s = wall_s > 0 ? static_cast<double>(step + 1) / wall_s : 0.0;
    const double rtf = wall_s > 0 ? sim_s / wall_s : 0.0;
    if (options_.on_progress) {
      nlohmann::json line = {{"step", step + 1},           {"total", total},
                             {"sim_time_s", sim_s},        {"wall_time_s", wall_s},
                             {"steps_per_s", steps_per_s}, {"real_time_factor", rtf}};
      if (options_.real_time)
        line["pacing"] = options_.rig_drives_steps ? rig_pacing_locked(true) : pacing_json_locked();
      options_.on_progress(line);
    } else {
      spdlog::info("step {}/{} ({:.0f} %), sim {:.3f} s, {:.0f} steps/s, {:.2f}x real time",
                   step + 1, total,
                   100.0 * static_cast<double>(step + 1) / static_cast<double>(total), sim_s,
                   steps_per_s, rtf);
    }
  }

  // Real time: grants step k at its deadline; records how late each grant went out.
  void pace() {
    const auto h = std::chrono::nanoseconds(options_.base_step_ns);
    for (std::int64_t k = 0; k <= options_.final_step && !stop_pacing_.load(); ++k) {
      const auto deadline = pacing_start_ + k * h;
      std::this_thread::sleep_until(deadline);
      const double late_us =
          std::chrono::duration<double, std::micro>(SteadyClock::now() - deadline).count();
      const std::lock_guard lock(mutex_);
      if (stop_pacing_.load()) return;
      pacing_lateness_us_.add(late_us);
      if (late_us > std::chrono::duration<double, std::micro>(h).count()) ++pacing_overruns_;
      granted_ = k;
      publish_grant_locked(k, false, false, "");
    }
  }

  nlohmann::json pacing_json_locked() const {
    if (pacing_lateness_us_.count() == 0) return nlohmann::json::object();
    return {{"grants", pacing_lateness_us_.count()},
            {"jitter_p50_us", pacing_lateness_us_.quantile(0.5)},
            {"jitter_p99_us", pacing_lateness_us_.quantile(0.99)},
            {"jitter_max_us", pacing_lateness_us_.max()},
            {"overruns", pacing_overruns_}};
  }

  // With the rig driving: the bridge's account of the records' arrival (its DONE summary, or
  // while running its latest live figures).
  nlohmann::json rig_pacing_locked(bool live = false) const {
    for (const auto& [name, record] : table_) {
      const std::string& text = live ? record.live_json : record.summary_json;
      if (text.empty()) continue;
      const auto summary = nlohmann::json::parse(text, nullptr, false);
      if (summary.is_discarded() || !summary.contains("rig")) continue;
      for (const auto& [bridge, rig] : summary["rig"].items())
        if (rig.contains("pacing")) return rig["pacing"];
    }
    return nlohmann::json::object();
  }

  // What the result says before anything ran.
  nlohmann::json run_header() const {
    return {{"scenario", options_.scenario_name},
            {"run_id", options_.dds.run_id},
            {"steps", options_.final_step + 1},
            {"sim_time_s", static_cast<double>(options_.final_step + 1) *
                               static_cast<double>(options_.base_step_ns) * 1e-9},
            {"started", false}};  // true once step 0 was granted: nothing ran before
  }

  // A participant that failed or went silent ends the run, named; `started` says whether
  // step 0 was granted (the message says before the start, or at which step).
  // An observer (a shadow) that fails once a real-time run has started is dropped instead: it
  // changes no sample, and the rig run it watches must not be lost with it. (In lockstep it
  // paces the run like anyone, and the recording waits for its samples.)
  std::optional<int> abort_on_failed_participant_locked(bool started, nlohmann::json& result) {
    for (auto& [name, record] : table_) {
      if (record.dropped) continue;
      std::string reason;
      if (record.state == control::FAILED) {
        reason = "participant '" + name + "' failed" + (started ? "" : " before the start") + ": " +
                 record.detail;
      } else if (record.lost && record.seen_by_launcher) {
        reason = "participant '" + name + "' " + record.lost_how + " " +
                 (started ? "at step " + std::to_string(record.completed + 1)
                          : std::string("before the start")) +
                 " (seen by maglev-run)";
      } else if (record.lost) {
        reason = "participant '" + name + "' stopped responding " +
                 (started ? "at step " + std::to_string(record.completed + 1)
                          : std::string("before the start")) +
                 " (" + record.lost_how + ")";
      } else {
        continue;
      }
      if (started && options_.real_time && options_.observers.count(name) > 0) {
        record.dropped = true;
        spdlog::warn("observer {}; the run goes on without it",
                     reason.substr(std::string("participant ").size()));
        result["dropped_observers"][name] = reason;
        continue;
      }
      abort_locked(reason, result);
      result["failed_participant"] = name;
      return ExitCode::kExitFailed;
    }
    return std::nullopt;
  }

  int abort_not_ready_locked(nlohmann::json& result) {
    const std::string what = describe_not_ready_locked();
    abort_locked("timed out after " + std::to_string(static_cast<int>(options_.ready_timeout_s)) +
                     " s waiting for participants: " + what,
                 result);
    result["missing"] = nlohmann::json::array();
    for (const auto& [name, record] : table_)
      if (!record.seen || record.state == control::STARTING) result["missing"].push_back(name);
    return ExitCode::kExitTimeout;
  }

  // Phase 1: every participant connected (heard from, past STARTING). An exit code when the
  // run cannot start: a participant failed or went silent, an interrupt, the ready timeout.
  std::optional<int> wait_for_participants_locked(std::unique_lock<std::mutex>& lock,
                                                  SteadyClock::time_point started,
                                                  nlohmann::json& result) {
    auto last_report = started;
    for (;;) {
      const bool all_ready = std::all_of(table_.begin(), table_.end(), [](const auto& entry) {
        return entry.second.seen && entry.second.state != control::STARTING;
      });
      if (all_ready) return std::nullopt;
      heartbeat_locked();
      if (const auto failed = abort_on_failed_participant_locked(false, result)) return failed;
      if (runtime::stop_requested()) {
        abort_locked("clock interrupted before the start", result);
        return ExitCode::kExitInterrupted;
      }
      if (seconds_since(started) > options_.ready_timeout_s) return abort_not_ready_locked(result);
      if (seconds_since(last_report) > 2.0) {
        spdlog::info("waiting for participants: {}", describe_not_ready_locked());
        last_report = SteadyClock::now();
      }
      changed_.wait_for(lock, std::chrono::milliseconds(20));
    }
  }

  // Phase 2 begins: the first grants, by the mode the run is in.
  void start_granting_locked(PacerThread& pacer) {
    if (options_.real_time && options_.rig_drives_steps) {
      // Everything granted up front; no start time, so nobody measures lateness against a
      // clock the rig does not follow (the bridge measures the rig's timing instead).
      spdlog::info("the rig's sample clock drives the steps: all {} steps granted",
                   options_.final_step + 1);
      granted_ = options_.final_step;
      publish_grant_locked(options_.final_step, false, false, "");
    } else if (options_.real_time) {
      // Step 0 a little ahead, so that every participant has the start time before it is due.
      const auto lead = std::chrono::milliseconds(50);
      pacing_start_ = SteadyClock::now() + lead;
      start_wall_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           (std::chrono::system_clock::now() + lead).time_since_epoch())
                           .count();
      pacer.start([this] { pace(); });
    } else {
      extend_grant_locked();  // lockstep: on_status() extends it as participants complete
    }
  }

  int abort_stalled_locked(std::int64_t minimum, nlohmann::json& result) {
    std::string slowest;
    for (const auto& [name, record] : table_)
      if (!record.dropped && record.completed == minimum)
        slowest += (slowest.empty() ? "" : ", ") + name;
    abort_locked("run stalled at step " + std::to_string(minimum + 1) + " for " +
                     std::to_string(static_cast<int>(options_.stall_timeout_s)) +
                     " s; slowest: " + slowest,
                 result);
    return ExitCode::kExitTimeout;
  }

  // Phase 2: until every participant is DONE, with progress lines. An exit code when the run
  // ends early: a participant failed or went silent, an interrupt, a stall.
  std::optional<int> run_until_done_locked(std::unique_lock<std::mutex>& lock,
                                           SteadyClock::time_point run_started,
                                           nlohmann::json& result) {
    auto last_progress = run_started;
    auto last_change = run_started;
    std::int64_t last_min = min_completed_locked();
    for (;;) {
      changed_.wait_for(lock, std::chrono::milliseconds(20));
      heartbeat_locked();
      if (const auto failed = abort_on_failed_participant_locked(true, result)) return failed;
      if (runtime::stop_requested()) {
        abort_locked("clock interrupted at step " + std::to_string(min_completed_locked() + 1),
                     result);
        return ExitCode::kExitInterrupted;
      }
      const bool all_done = std::all_of(table_.begin(), table_.end(), [](const auto& entry) {
        return entry.second.state == control::DONE || entry.second.dropped;
      });
      if (all_done) return std::nullopt;
      const std::int64_t minimum = min_completed_locked();
      if (minimum != last_min) {
        last_min = minimum;
        last_change = SteadyClock::now();
      } else if (seconds_since(last_change) > options_.stall_timeout_s) {
        return abort_stalled_locked(minimum, result);
      }
      if (seconds_since(last_progress) >= options_.progress_interval_s) {
        print_progress(minimum, seconds_since(run_started));
        last_progress = SteadyClock::now();
      }
    }
  }

  // Phase 3: the result (digests, partial summaries, pacing), and everyone told to go.
  // Unlocks: the final grant's acknowledgements are waited for without the lock.
  void finish_locked(std::unique_lock<std::mutex>& lock, double wall_s, nlohmann::json& result) {
    print_progress(options_.final_step, wall_s);
    if (options_.real_time)
      result["realtime_clock"] =
          options_.rig_drives_steps ? rig_pacing_locked() : pacing_json_locked();
    std::map<std::string, std::uint64_t> digests;
    std::vector<std::pair<std::string, nlohmann::json>> partials;
    nlohmann::json participants = nlohmann::json::object();
    const auto add = [&](const std::string& name, std::uint64_t digest, std::uint64_t samples,
                         nlohmann::json partial) {
      // Sinks (the recorder) publish nothing, observers (a shadow) watch: the run digest is
      // about what the run produced.
      if (samples > 0 && options_.observers.count(name) == 0) digests[name] = digest;
      participants[name] = {{"digest", digest_hex(digest)}, {"samples", samples}};
      if (!partial.is_null()) partials.emplace_back(name, std::move(partial));
    };
    for (const auto& [name, record] : table_) {
      if (record.dropped) continue;  // result["dropped_observers"] says why
      auto partial = record.summary_json.empty() ? nlohmann::json()
                                                 : nlohmann::json::parse(record.summary_json);
      // A group's members are reported as if each had been a process of its own.
      if (partial.is_object() && partial.contains(runtime::kGroupMembersKey)) {
        for (const auto& [member, part] : partial[runtime::kGroupMembersKey].items())
          add(member, part.at("digest").get<std::uint64_t>(),
              part.at("samples").get<std::uint64_t>(), part.at("summary"));
        continue;
      }
      add(name, record.digest, record.samples, std::move(partial));
    }
    publish_grant_locked(options_.final_step, true, false, "");
    lock.unlock();
    grant_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    result["status"] = "ok";
    result["wall_time_s"] = wall_s;
    result["steps_per_s"] = static_cast<double>(options_.final_step + 1) / wall_s;
    result["real_time_factor"] = result["sim_time_s"].get<double>() / wall_s;
    result["digest"] = digest_hex(combine_run_digest(digests));
    result["participants"] = participants;
    result["metrics"] = merge_partial_metrics(partials);
    spdlog::info("run complete: {} steps in {:.3f} s, digest {}", options_.final_step + 1, wall_s,
                 result["digest"].get<std::string>());
  }

  // After an abort: until every participant that may still be running said it heard it (its
  // ABORTED status) or is out of the run (failed, done, lost, never heard of). Not the grant's
  // acknowledgements: a killed reader never sends them and stays matched for its 5 s lease.
  // The heartbeats meanwhile repeat the abort and mark the silent as lost, so this ends
  // within the liveliness timeout even when one died unseen.
  void wait_for_abort_heard_locked(std::unique_lock<std::mutex>& lock) {
    const auto deadline = SteadyClock::now() +
                          std::chrono::duration_cast<SteadyClock::duration>(
                              std::chrono::duration<double>(options_.liveliness_timeout_s)) +
                          std::chrono::milliseconds(100);
    for (;;) {
      heartbeat_locked();
      std::string unheard;
      for (const auto& [name, record] : table_)
        if (record.seen && !record.lost && !record.dropped && record.state != control::FAILED &&
            record.state != control::DONE && record.state != control::ABORTED)
          unheard += (unheard.empty() ? "" : ", ") + name;
      if (unheard.empty()) return;
      if (SteadyClock::now() > deadline) {
        spdlog::warn("clock: no word that {} heard the abort; leaving", unheard);
        return;
      }
      changed_.wait_for(lock, std::chrono::milliseconds(5));
    }
  }

 public:
  // The phases, then (after an abort) the wait for the others to hear it.
  int run_and_tell(nlohmann::json& result) {
    std::unique_lock lock(mutex_);
    const int code = run_locked(lock, result);
    if (!lock.owns_lock()) lock.lock();
    if (aborted_) wait_for_abort_heard_locked(lock);
    return code;
  }

 private:
  int run_locked(std::unique_lock<std::mutex>& lock, nlohmann::json& result);

  ClockOptions options_;
  std::map<std::string, ParticipantRecord> table_;
  std::atomic<bool> stop_pacing_{false};
  SteadyClock::time_point pacing_start_;
  std::int64_t start_wall_ns_ = 0;
  QuantileHistogram pacing_lateness_us_;  // bounded: an hour at 5 kHz is 18 M grants
  std::uint64_t pacing_overruns_ = 0;
  std::set<std::string> strangers_;
  std::vector<std::unique_ptr<StatusListener>> status_listeners_;  // outlive dds_'s readers
  std::mutex mutex_;
  std::condition_variable changed_;
  bool running_ = false;
  std::int64_t granted_ = -1;
  bool aborted_ = false;
  SteadyClock::time_point last_grant_sent_{};
  SteadyClock::time_point last_heartbeat_check_{};
  bool last_grant_complete_ = false;
  bool last_grant_abort_ = false;
  std::string last_grant_reason_;
  std::unique_ptr<runtime::DdsContext> dds_;
  DataWriter* grant_writer_ = nullptr;
  std::unique_ptr<runtime::LauncherNotices> launcher_notices_;  // its thread calls in: reset first
};

void StatusListener::on_data_available(DataReader* reader) {
  clock_.on_status(reader, participant_);
}

void StatusListener::on_liveliness_changed(DataReader*, const LivelinessChangedStatus& status) {
  clock_.on_liveliness_changed(participant_, status);
}

int Clock::run_locked(std::unique_lock<std::mutex>& lock, nlohmann::json& result) {
  result = run_header();
  const auto started = SteadyClock::now();
  if (const auto failed = wait_for_participants_locked(lock, started, result)) return *failed;
  spdlog::info("all {} participants connected after {:.2f} s; running {} steps", table_.size(),
               seconds_since(started), options_.final_step + 1);
  result["started"] = true;
  result["ready_after_s"] = seconds_since(started);

  const auto run_started = SteadyClock::now();
  running_ = true;
  PacerThread pacer(stop_pacing_, lock);  // joined on every return below
  start_granting_locked(pacer);
  if (const auto failed = run_until_done_locked(lock, run_started, result)) return *failed;
  finish_locked(lock, seconds_since(run_started), result);
  return ExitCode::kExitOk;
}

}  // namespace

int run_clock(const ClockOptions& options, nlohmann::json& result) {
  Clock clock(options);
  const int code = clock.run_and_tell(result);
  result["exit_code"] = code;
  if (options.on_result) options.on_result(result);
  return code;  // ~Clock deletes the DDS entities
}

}  // namespace maglev::clock
