#pragma once
// A run watched live over DDS, fed to the hub: one channel per data topic (the topic's IDL as
// an omgidl schema, the samples' CDR bytes), and maglev/live/run, a JSON channel with the
// run's state (RunView) about five times a second.
//
// It observes and never steers: it publishes nothing on DDS, and every reader it makes is
// BEST_EFFORT (profile maglev_observer_reader), so a writer never waits for it or keeps
// samples for it. Its data readers are made only once every participant is READY, so they
// can never stand in for a missing consumer in a producer's readiness check. The samples come
// from the producers' sample batches (one DDS message per producer and half window: what the
// recorder reads, and what `maglev-run --live` asks the participants to publish); a producer
// that sends no batches (a run started without --live or --record) is read topic by topic.

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "maglev/deployment/dds_settings.hpp"
#include "maglev/live/hub.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/runtime/dds_context.hpp"

namespace maglev::live {

inline constexpr const char* kRunStateTopic = "maglev/live/run";
using runtime::kObserverReaderProfile;
inline constexpr const char* kObserverControlReaderProfile = "maglev_observer_control_reader";

// The JSON Schema of the run-state channel's messages.
const std::string& run_state_schema();

enum class Feed {
  kAuto,     // batches; topic readers for a producer that sends none
  kBatches,  // batches only
  kTopics,   // one reader per data topic
};

struct LiveRunOptions {
  deployment::DdsSettings dds;
  std::string scenario_name;
  std::vector<std::string> participants;     // every process of the run (a group is one)
  std::vector<recording::TopicInfo> topics;  // its data topics, with types and producers
  // A producer in a group: its group, whose batches carry its samples (process_layout.hpp).
  std::map<std::string, std::string> producer_process;
  // The data topics the run sends in blocks (ProcessLayout::delivered_in_blocks): read on
  // their block topics when reading topic by topic.
  std::set<std::string> block_topics;
  std::int64_t total_steps = 0;
  std::int64_t base_step_ns = 0;
  Feed feed = Feed::kAuto;
};

class LiveRun {
 public:
  LiveRun(Hub& hub, LiveRunOptions options);
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  // From the main loop, every ≈ 50 ms: makes the data readers once the run is connected,
  // falls back to topic readers where needed, publishes the run state.
  void tick();
  // What the feed has received (batches, samples per topic, foreign run ids).
  nlohmann::json feed_stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev::live
