#pragma once
// Topic names. A port is bound to its topic by role, so whatever publishes "bogie/gaps" (the
// simulated sensors or a rig bridge) feeds the same controller unchanged.

#include <string>
#include <string_view>

namespace maglev::topics {
inline constexpr const char* kBogieTruth = "bogie/truth";
inline constexpr const char* kBogieGaps = "bogie/gaps";
inline constexpr const char* kBogieCoilCommand = "bogie/coil_command";
inline constexpr const char* kBogieCoilCurrent = "bogie/coil_current";

// Producers hand their samples to the recorder in batches on this topic (Record.transport).
inline constexpr const char* kRecordBatch = "maglev/record/batch";
// The recorder's reserved participant name (the batches' only reader).
inline constexpr const char* kRecorderParticipant = "recorder";

inline constexpr const char* kMaggyTruth = "maggy/truth";
inline constexpr const char* kMaggyField = "maggy/field";      // simulated sensors or the rig
inline constexpr const char* kMaggyPwm = "maggy/pwm_command";  // the controller's duties
inline constexpr const char* kMaggyCurrent = "maggy/solenoid_current";
// The duties the rig's firmware reports as applied (published by the rig bridge).
inline constexpr const char* kMaggyPwmApplied = "maggy/pwm_applied";

// The lockstep control topics: the clock's grants, and one status topic per participant (with
// DDS-Security, permissions let only participant NAME publish maglev/control/status/NAME, so a
// status names who sent it).
inline constexpr const char* kGrantTopic = "maglev/control/grant";
inline constexpr const char* kStatusTopicPrefix = "maglev/control/status/";
inline std::string status_topic(std::string_view participant) {
  return kStatusTopicPrefix + std::string(participant);
}
}  // namespace maglev::topics
