#pragma once
// Maggy's topics: its ports' default bindings (a scenario's remap may bind them elsewhere).

namespace maglev::topics {
inline constexpr const char* kMaggyTruth = "maggy/truth";
inline constexpr const char* kMaggyField = "maggy/field";      // simulated sensors or the rig
inline constexpr const char* kMaggyPwm = "maggy/pwm_command";  // the controller's duties
inline constexpr const char* kMaggyCurrent = "maggy/solenoid_current";
// The duties the rig's firmware reports as applied (published by the rig bridge).
inline constexpr const char* kMaggyPwmApplied = "maggy/pwm_applied";
// A shadow plant's predicted field readings and residuals (maggy_shadow).
inline constexpr const char* kMaggyShadow = "maggy/shadow";
}  // namespace maglev::topics
