#pragma once
// A run as a viewer sees it, from the participants' statuses and the clock's grants: the step
// everyone has finished, simulated time, steps per second and real-time factor, each
// participant's state (with its reason, its live figures and how far it lags), the rig's
// pacing and the events worth a line (a failure, an abort, the end). Pure: the caller brings
// the wall-clock time, so it is tested without a run.

#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "maglev/runtime/run_monitor.hpp"

namespace maglev::live {

class RunView {
 public:
  RunView(std::vector<std::string> participants, std::int64_t total_steps,
          std::int64_t base_step_ns);

  void on_status(const runtime::MonitoredStatus& status, double wall_s);
  void on_grant(const runtime::MonitoredGrant& grant, double wall_s);

  // Every participant has reported READY (or got further): the run's connections are made.
  bool all_ready() const;
  bool ended() const { return !outcome_.empty(); }
  // The step every participant has completed (-1: none yet).
  std::int64_t completed_step() const;
  // The snapshot the page and the run-state channel show.
  nlohmann::json snapshot(double wall_s) const;

 private:
  struct Participant {
    int state = -1;  // control::ParticipantState; -1: not heard of yet
    std::int64_t completed_step = -1;
    std::string detail;
    nlohmann::json live;  // the latest live figures of a RUNNING status
    std::uint64_t digest = 0;
    std::set<std::string> seen_events;
  };
  void add_event(double wall_s, const std::string& what);

  std::vector<std::string> order_;
  std::map<std::string, Participant> participants_;
  std::int64_t total_steps_;
  std::int64_t base_step_ns_;
  double first_running_s_ = -1;
  std::deque<std::pair<double, std::int64_t>> progress_;  // (wall, completed), the last ~2 s
  std::string outcome_;                                   // "", "complete", "aborted", "failed"
  std::deque<nlohmann::json> events_;
};

// The participant state's name as the page shows it: "starting", "ready", "running", "done",
// "failed", or "unknown" (no status yet).
std::string state_name(int state);

}  // namespace maglev::live
