#pragma once
// The bogie's topics: its ports' default bindings (a scenario's remap may bind them elsewhere).
// A port is bound to its topic by role, so whatever publishes "bogie/gaps" (the simulated
// sensors or a rig bridge) feeds the same controller unchanged.

namespace maglev::topics {
inline constexpr const char* kBogieTruth = "bogie/truth";
inline constexpr const char* kBogieGaps = "bogie/gaps";
inline constexpr const char* kBogieCoilCommand = "bogie/coil_command";
inline constexpr const char* kBogieCoilCurrent = "bogie/coil_current";
}  // namespace maglev::topics
