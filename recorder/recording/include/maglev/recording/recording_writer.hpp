#pragma once
// One run's MCAP recording: a "maglev" metadata record (scenario text, seeds, software
// version, host, start time), one schema per DDS type (encoding "omgidl", the self-contained
// IDL text, named by its fully qualified IDL name), one channel per topic (encoding "cdr"),
// and every sample as the CDR bytes DDS serialised, with log_time = simulated time (ns) and
// publish_time = wall-clock time (ns). Messages are written in a canonical order — by step,
// then by topic in scenario order — so two runs of one scenario give identical recordings,
// wall-clock fields aside.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "maglev/mcap/writer.hpp"

namespace maglev::recording {

struct TopicInfo {
  std::string topic;
  std::string type_name;  // fully qualified IDL name
  std::string idl_file;   // the build's IDL file that defines it
  std::string producer;   // participant name
  std::uint32_t period_steps = 1;
};

// A fault starting or ending (scenario/faults.hpp): one message on the events channel.
struct RecordedEvent {
  std::uint64_t step = 0;
  std::int64_t sim_time_ns = 0;
  std::string participant;
  std::string fault;  // its kind: "sensor_stuck"
  bool active = true;
  std::string detail;
};

// The channel of a run's fault events (maglev::events::FaultEvent, idl/maglev_common.idl);
// no participant produces it, so digests and summaries leave it out.
inline constexpr const char* kEventsTopic = "maglev/events";
inline constexpr const char* kFaultEventType = "maglev::events::FaultEvent";

struct RecordingInfo {
  std::string scenario_name;
  std::string scenario_file;
  std::string scenario_text;
  std::uint64_t seed = 0;
  std::uint32_t run_id = 0;
  std::uint32_t domain_id = 0;
  std::int64_t base_step_ns = 0;
  std::int64_t total_steps = 0;
  std::string mode;  // "distributed" or "fused"
  std::vector<TopicInfo> topics;
  std::vector<RecordedEvent> events;  // by step
};

struct RecordOptions {
  std::filesystem::path path;
  mcap::Compression compression = mcap::Compression::kZstd;
  std::size_t chunk_size_bytes = 1 << 20;
  double flush_interval_s = 1.0;
};

// Names in the recording's metadata.
inline constexpr const char* kRunMetadata = "maglev";
inline constexpr const char* kEndMetadata = "maglev.end";

class RecordingWriter {
 public:
  RecordingWriter(const RecordOptions& options, const RecordingInfo& info);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // The sample of topic `topic_index` (its index in info.topics) at `step`. Samples come in
  // step order; the events of a step are written before its first sample.
  void write(std::size_t topic_index, std::uint64_t step, std::int64_t sim_time_ns,
             std::span<const std::uint8_t> cdr, std::uint64_t publish_time_ns);
  // Writes the open chunk if flush_interval_s has passed since the last one (crash safety).
  void flush_if_due();
  // Ends the recording: the events through the step after the latest sample received
  // (`reached_step`, at least last_step: where a run that ended early stopped, a kill fault's
  // step), a "maglev.end" metadata record (why, last step, counts), the summary.
  void close(const std::string& end_reason, std::int64_t last_step, std::int64_t reached_step = -1);
  std::uint64_t messages() const { return messages_; }
  std::uint64_t bytes_written() const { return writer_.bytes_written(); }
  const std::filesystem::path& path() const { return options_.path; }

 private:
  void write_events_through(std::int64_t step);

  RecordOptions options_;
  std::vector<RecordedEvent> events_;
  std::size_t next_event_ = 0;
  std::uint16_t events_channel_ = 0;
  std::uint32_t event_sequence_ = 0;
  mcap::Writer writer_;
  std::vector<std::uint16_t> channel_ids_;
  std::vector<std::uint32_t> sequences_;
  std::uint64_t messages_ = 0;
  std::chrono::steady_clock::time_point last_flush_;
  bool closed_ = false;
};

// Wall-clock time now, ns since the Unix epoch.
std::uint64_t wall_clock_ns();

}  // namespace maglev::recording
