#pragma once
// One participant of a loaded scenario as a component, configured from its scenario entry.
// The same factory serves every service process and the fused runner.

#include <memory>
#include <string_view>

#include "maglev/core/component.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {

// Throws ScenarioError for an unknown participant, or naming the participant's location when
// the model rejects its configuration.
std::unique_ptr<maglev::Component> make_component(const LoadedScenario& loaded,
                                                  std::string_view participant_name);

}  // namespace maglev::scenario
