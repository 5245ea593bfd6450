#include "maglev/launcher/summary.hpp"

#include <fmt/format.h>

#include "maglev/registry/registry.hpp"
#include "maglev/registry/summary_text.hpp"

namespace maglev::launcher {

using registry::number;

std::string format_summary(const nlohmann::json& result) {
  std::string text;
  const double steps = number(result, "steps");
  text += fmt::format(
      "run '{}' ({}): {:.0f} steps, {:.3f} s simulated in {:.3f} s wall — "
      "{:.0f} steps/s, {:.2f}x real time\n",
      result.value("scenario", std::string("?")), result.value("mode", std::string("distributed")),
      steps, number(result, "sim_time_s"), number(result, "wall_time_s"),
      number(result, "steps_per_s"), number(result, "real_time_factor"));
  text += fmt::format("digest {}\n", result.value("digest", std::string("-")));
  if (result.contains("realtime_clock") && result["realtime_clock"].contains("jitter_p99_us")) {
    const auto& pacing = result["realtime_clock"];
    text += fmt::format(
        "  real time: step start jitter p50 {:.0f} µs, p99 {:.0f} µs, max {:.0f} µs; {:.0f} "
        "overruns\n",
        number(pacing, "jitter_p50_us"), number(pacing, "jitter_p99_us"),
        number(pacing, "jitter_max_us"), number(pacing, "overruns"));
  }
  if (result.contains("metrics") && result["metrics"].contains("realtime")) {
    for (const auto& [name, late] : result["metrics"]["realtime"].items())
      text += fmt::format(
          "  real time: {} finished {:.0f} of {:.0f} steps late (lateness p50 {:.0f} µs, p99 "
          "{:.0f} µs, max {:.0f} µs)\n",
          name, number(late, "late_steps"), number(late, "steps"), number(late, "lateness_p50_us"),
          number(late, "lateness_p99_us"), number(late, "lateness_max_us"));
  }
  const auto& metrics = result.contains("metrics") ? result["metrics"] : nlohmann::json::object();
  // Each rig's sections, in registration order (services/registry).
  // A section two participants of one kind reported is SECTION:PARTICIPANT (two plants).
  for (const auto& section : registry::registry().summary_sections()) {
    if (metrics.contains(section.name)) text += section.format(metrics[section.name]);
    for (const auto& [key, value] : metrics.items())
      if (key.starts_with(section.name + ":"))
        text +=
            fmt::format("  [{}]\n", key.substr(section.name.size() + 1)) + section.format(value);
  }
  if (result.contains("faults") && result["faults"].contains("list")) {
    const auto& faults = result["faults"];
    text += fmt::format("  faults: {:.0f} of {:.0f} began\n", number(faults, "began"),
                        number(faults, "scheduled"));
    for (const auto& fault : faults["list"]) {
      // "*" it began, "-" the run ended before it; a pause or a kill happens once.
      std::string until = " to the end";
      if (fault.value("once", false)) until.clear();
      if (fault.contains("end_s")) until = fmt::format(" to {:.4g} s", number(fault, "end_s"));
      text += fmt::format("    {} {} at {:.4g} s{}\n", fault.value("began", false) ? "*" : "-",
                          fault.value("detail", std::string("?")), number(fault, "start_s"), until);
    }
  }
  if (result.contains("dropped_observers"))
    for (const auto& [name, why] : result["dropped_observers"].items())
      text += fmt::format("  observer {} left the run (the run went on without it): {}\n", name,
                          why.get<std::string>());
  if (metrics.contains("recording")) {
    const auto& recording = metrics["recording"];
    text += fmt::format("  recording: {} ({:.0f} messages, {:.0f} missed, {:.1f} kB)\n",
                        recording.value("path", std::string("?")), number(recording, "messages"),
                        number(recording, "missed"), number(recording, "bytes") / 1e3);
  }
  return text;
}

nlohmann::json summary_json(const nlohmann::json& result) {
  nlohmann::json out;
  for (const char* key :
       {"scenario", "mode", "run_id", "status", "message", "failed_participant", "steps",
        "sim_time_s", "wall_time_s", "steps_per_s", "real_time_factor", "digest", "ready_after_s",
        "participants", "metrics", "realtime_clock", "faults", "dropped_observers"})
    if (result.contains(key)) out[key] = result[key];
  return out;
}

}  // namespace maglev::launcher
