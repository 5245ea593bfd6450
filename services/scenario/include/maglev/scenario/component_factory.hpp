#pragma once
// One participant of a loaded scenario as a component, configured from its scenario entry.
// The same factory serves every service process and the fused runner.

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "maglev/core/component.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {

// Where the component runs: what a kill fault does (core/fault_layer.hpp).
enum class Hosting {
  kShared,      // beside others (the fused runner): a kill fault fails it with a ModelError
  kOwnProcess,  // its own process: a kill fault SIGKILLs the process
};

// Throws ScenarioError for an unknown participant, or naming the participant's location when
// the model rejects its configuration (or a fault's, when the model cannot take it). A
// participant with faults comes wrapped in their FaultLayer.
std::unique_ptr<maglev::Component> make_component(const LoadedScenario& loaded,
                                                  std::string_view participant_name,
                                                  Hosting hosting = Hosting::kShared);

// Builds the model of each named participant (names not in the scenario are skipped) and
// throws one ScenarioError listing every configuration a model rejects: what a launch checks
// before it starts a process. Loading a scenario builds no model (its plan lists the kinds'
// declared ports), so a host needs only the files of the participants it runs.
void check_components(const LoadedScenario& loaded, std::span<const std::string> participants);

}  // namespace maglev::scenario
