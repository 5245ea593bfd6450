#include "maglev/live/run_view.hpp"

#include <algorithm>

#include "maglev_common.h"

namespace maglev::live {

namespace {
constexpr double kRateWindowS = 2.0;
constexpr std::size_t kMaxEvents = 200;
}  // namespace

std::string state_name(int state) {
  switch (state) {
    case control::STARTING:
      return "starting";
    case control::READY:
      return "ready";
    case control::RUNNING:
      return "running";
    case control::DONE:
      return "done";
    case control::FAILED:
      return "failed";
    case control::ABORTED:
      return "aborted";
    default:
      return "unknown";
  }
}

RunView::RunView(std::vector<std::string> participants, std::int64_t total_steps,
                 std::int64_t base_step_ns)
    : order_(std::move(participants)), total_steps_(total_steps), base_step_ns_(base_step_ns) {
  for (const auto& name : order_) participants_[name] = {};
}

void RunView::add_event(double wall_s, const std::string& what) {
  events_.push_back({{"wall_s", wall_s}, {"step", completed_step() + 1}, {"what", what}});
  while (events_.size() > kMaxEvents) events_.pop_front();
}

void RunView::on_status(const runtime::MonitoredStatus& status, double wall_s) {
  const auto found = participants_.find(status.name);
  if (found == participants_.end()) return;  // not a participant of this plan
  Participant& p = found->second;
  const int previous = p.state;
  p.state = status.state;
  p.detail = status.detail;
  p.completed_step = std::max(p.completed_step, status.completed_step);
  p.digest = status.digest;
  if (status.state == control::RUNNING && !status.summary_json.empty()) {
    const auto live = nlohmann::json::parse(status.summary_json, nullptr, false);
    if (!live.is_discarded()) {
      p.live = live;
      // A task may report events of its own (a rig fault, a command timeout).
      for (const char* key : {"events", "faults"})
        if (live.contains(key) && live[key].is_array())
          for (const auto& e : live[key]) {
            const std::string text = e.is_string() ? e.get<std::string>() : e.dump();
            if (p.seen_events.insert(text).second) add_event(wall_s, status.name + ": " + text);
          }
    }
  }
  if (status.state == control::RUNNING && first_running_s_ < 0) first_running_s_ = wall_s;
  if (status.state == control::FAILED && previous != control::FAILED) {
    add_event(wall_s, status.name + " failed: " + status.detail);
    if (outcome_.empty()) outcome_ = "failed";
  }
  const std::int64_t completed = completed_step();
  if (completed >= 0 && (progress_.empty() || progress_.back().second != completed))
    progress_.emplace_back(wall_s, completed);
  while (progress_.size() > 2 && progress_.front().first < wall_s - kRateWindowS)
    progress_.pop_front();
}

void RunView::on_grant(const runtime::MonitoredGrant& grant, double wall_s) {
  if (grant.abort && outcome_ != "aborted") {
    outcome_ = "aborted";
    add_event(wall_s, "run aborted: " + grant.reason);
  } else if (grant.complete && outcome_.empty()) {
    outcome_ = "complete";
    add_event(wall_s, "run complete");
  }
}

bool RunView::all_ready() const {
  return std::all_of(participants_.begin(), participants_.end(), [](const auto& entry) {
    const int s = entry.second.state;
    return s == static_cast<int>(control::READY) || s == static_cast<int>(control::RUNNING) ||
           s == static_cast<int>(control::DONE);
  });
}

std::int64_t RunView::completed_step() const {
  std::int64_t minimum = total_steps_ - 1;
  for (const auto& [name, p] : participants_) minimum = std::min(minimum, p.completed_step);
  return participants_.empty() ? -1 : minimum;
}

nlohmann::json RunView::snapshot(double wall_s) const {
  const std::int64_t completed = completed_step();
  std::int64_t fastest = -1;
  for (const auto& [name, p] : participants_) fastest = std::max(fastest, p.completed_step);
  const double step_s = static_cast<double>(base_step_ns_) * 1e-9;
  nlohmann::json out;
  out["step"] = completed + 1;
  out["total_steps"] = total_steps_;
  out["sim_time_s"] = static_cast<double>(completed + 1) * step_s;
  out["duration_s"] = static_cast<double>(total_steps_) * step_s;
  double steps_per_s = 0;
  if (progress_.size() >= 2 && outcome_.empty()) {
    const auto& [t0, k0] = progress_.front();
    const auto& [t1, k1] = progress_.back();
    // Still moving: the rate over the window, ending now (a stalled run falls to 0).
    if (t1 > t0) steps_per_s = static_cast<double>(k1 - k0) / std::max(wall_s - t0, t1 - t0);
  } else if (!outcome_.empty() && first_running_s_ >= 0 && !progress_.empty() &&
             progress_.back().first > first_running_s_) {
    steps_per_s = static_cast<double>(completed + 1) / (progress_.back().first - first_running_s_);
  }
  out["steps_per_s"] = steps_per_s;
  out["real_time_factor"] = steps_per_s * step_s;
  std::string state = outcome_;
  if (state.empty()) {
    state = "waiting";
    if (std::any_of(participants_.begin(), participants_.end(), [](const auto& e) {
          return e.second.state >= static_cast<int>(control::STARTING);
        }))
      state = "starting";
    if (first_running_s_ >= 0) state = "running";
  }
  out["state"] = state;
  nlohmann::json list = nlohmann::json::array();
  nlohmann::json pacing = nullptr;
  for (const auto& name : order_) {
    const Participant& p = participants_.at(name);
    nlohmann::json item = {{"name", name},
                           {"state", state_name(p.state)},
                           {"completed_step", p.completed_step},
                           {"lag_steps", p.completed_step < 0 ? 0 : fastest - p.completed_step},
                           {"detail", p.detail}};
    if (!p.live.is_null()) {
      item["live"] = p.live;
      if (p.live.contains("rig"))
        for (const auto& [rig, figures] : p.live["rig"].items())
          if (figures.contains("pacing"))
            pacing = {{"source", name}, {"figures", figures["pacing"]}};
    }
    list.push_back(std::move(item));
  }
  out["participants"] = std::move(list);
  // The slowest participant: the one the others wait for.
  std::string slowest;
  std::int64_t slowest_step = fastest;
  for (const auto& name : order_) {
    const Participant& p = participants_.at(name);
    if (p.state == control::RUNNING && p.completed_step < slowest_step) {
      slowest = name;
      slowest_step = p.completed_step;
    }
  }
  out["slowest"] = slowest.empty() ? nlohmann::json(nullptr) : nlohmann::json(slowest);
  out["pacing"] = pacing;
  out["events"] = nlohmann::json(std::vector<nlohmann::json>(events_.begin(), events_.end()));
  return out;
}

}  // namespace maglev::live
