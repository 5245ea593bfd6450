#pragma once
// The topics every run shares: the recorder's batches and the lockstep control topics. A rig's
// own topics are its ports' default bindings (rigs/NAME/include/maglev/NAME/topics.hpp; the
// scenario may remap them).

#include <string>
#include <string_view>

namespace maglev::topics {
// Producers hand their samples to the recorder in batches on this topic (Record.transport).
inline constexpr const char* kRecordBatch = "maglev/record/batch";
// The recorder's reserved participant name (the batches' only reader).
inline constexpr const char* kRecorderParticipant = "recorder";

// A data topic's samples, several steps per message (SampleBatch messages), when its writer
// knows them ahead of its readers (ProcessLayout::delivered_in_blocks).
inline std::string block_topic(std::string_view topic) {
  return std::string(topic) + "/blocks";
}

// The lockstep control topics: the clock's grants, and one status topic per participant (with
// DDS-Security, permissions let only participant NAME publish maglev/control/status/NAME, so a
// status names who sent it).
inline constexpr const char* kGrantTopic = "maglev/control/grant";
inline constexpr const char* kStatusTopicPrefix = "maglev/control/status/";
inline std::string status_topic(std::string_view participant) {
  return kStatusTopicPrefix + std::string(participant);
}
}  // namespace maglev::topics
