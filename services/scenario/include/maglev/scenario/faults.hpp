#pragma once
// A scenario's `faults` block (idl/scenario.proto), resolved to base steps when it is loaded
// (LoadedScenario::faults), and what the run reports of it: the recording's events and the
// summary's count.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "maglev/core/fault.hpp"

namespace maglev::scenario {

struct LoadedScenario;

// The faults acting on one participant, in scenario order.
std::vector<ScheduledFault> faults_of(const LoadedScenario& loaded, std::string_view participant);

// One fault starting (active) or ending at a step: the recording's maglev/events channel.
struct FaultEvent {
  std::uint64_t step = 0;
  std::int64_t sim_time_ns = 0;
  const ScheduledFault* fault = nullptr;
  bool active = true;
};
// Every start and end within the run, by step (ties in scenario order).
std::vector<FaultEvent> fault_events(const LoadedScenario& loaded);

// The summary's "faults" section: each fault with its times and whether the run reached it
// (it ran through `last_step`). Empty when the scenario has none.
nlohmann::json fault_summary(const LoadedScenario& loaded, std::int64_t last_step);

}  // namespace maglev::scenario
