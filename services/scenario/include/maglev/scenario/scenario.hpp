#pragma once
// Loading a scenario: Protobuf text format (idl/scenario.proto) -> parsed message, validated
// field by field, and its derived plan. Every problem becomes a Diagnostic with file, line,
// column and field; they are thrown together as one ScenarioError.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/core/fault.hpp"
#include "maglev/scenario/diagnostics.hpp"
#include "maglev/scenario/plan.hpp"
#include "maglev/scenario/source_map.hpp"
#include "scenario.pb.h"

namespace maglev::scenario {

struct LoadedScenario {
  Scenario scenario;           // the parsed message (maglev::scenario::Scenario)
  std::filesystem::path path;  // as given to load_scenario (the label for parse_scenario)
  std::string file_label;      // how diagnostics name the file
  std::string text;            // the raw file text (recordings store it)
  SourceMap locations;         // where every written field is, for later diagnostics
  ScenarioPlan plan;
  std::vector<ScheduledFault> faults;  // the faults block, resolved (with the plan)
};

// Whether loading builds the plan (which constructs every component once). Tools that only
// read a scenario's settings (maglev-design, before the design file it writes exists) skip it.
enum class PlanMode { kBuild, kSkip };

// Reads, parses, validates and plans. Throws ScenarioError (a missing or unreadable file
// names the file).
LoadedScenario load_scenario(const std::filesystem::path& path, PlanMode mode = PlanMode::kBuild);
// The same from text; `file_label` names the source in diagnostics.
LoadedScenario parse_scenario(std::string_view text, std::string file_label,
                              PlanMode mode = PlanMode::kBuild);

// The lockstep settings with the schema defaults filled in.
struct LockstepSettings {
  std::uint32_t window_steps = 64;
  double ready_timeout_s = 30.0;
  double stall_timeout_s = 10.0;
  bool real_time = false;
  double liveliness_timeout_s = 0.5;
  std::int64_t ready_timeout_ns() const;
  std::int64_t stall_timeout_ns() const;
};
LockstepSettings effective_lockstep(const Scenario& scenario);

}  // namespace maglev::scenario
