#pragma once
// Watches a run from outside the lockstep: every participant's status and the clock's grants.
// It publishes nothing, so it can never slow or steer the run. maglev-run uses it on a host
// that does not run the clock (progress, and how the run ended); a viewer can use it too.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "maglev/deployment/dds_settings.hpp"

namespace maglev::runtime {

struct MonitoredStatus {
  std::string name;
  int state = 0;  // control::ParticipantState
  std::int64_t completed_step = -1;
  std::string detail;
  // RUNNING: the task's live figures (JSON, e.g. the rig's pacing; "" if none); DONE: its
  // partial summary.
  std::string summary_json;
  std::uint64_t digest = 0;
  std::uint64_t samples_published = 0;
};

struct MonitoredGrant {
  std::int64_t through_step = -1;
  std::int64_t final_step = 0;
  bool complete = false;
  bool abort = false;
  std::string reason;
};

struct MonitorCallbacks {
  // Called from DDS listener threads, one at a time.
  std::function<void(const MonitoredStatus&)> on_status;
  std::function<void(const MonitoredGrant&)> on_grant;
};

class RunMonitor {
 public:
  // `participants`: every name of the run's plan (the status topics to watch). `reader_profile`:
  // the QoS profile of its readers (maglev_control_reader; a viewer that must cost the run
  // nothing uses a best-effort one).
  RunMonitor(const deployment::DdsSettings& settings, const std::vector<std::string>& participants,
             MonitorCallbacks callbacks,
             const std::string& reader_profile = "maglev_control_reader");
  ~RunMonitor();
  RunMonitor(const RunMonitor&) = delete;
  RunMonitor& operator=(const RunMonitor&) = delete;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev::runtime
