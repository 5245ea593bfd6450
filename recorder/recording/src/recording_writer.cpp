#include "maglev/recording/recording_writer.hpp"

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <map>
#include <set>

#include "maglev/runtime/embedded_idl.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::recording {

namespace {
mcap::WriterOptions writer_options(const RecordOptions& options) {
  mcap::WriterOptions out;
  out.compression = options.compression;
  out.chunk_size_bytes = options.chunk_size_bytes;
  out.profile = "maglev";
  out.library = std::string("maglev ") + runtime::software_version();
  return out;
}

std::string host_name() {
  char name[256] = {};
  return gethostname(name, sizeof name - 1) == 0 ? name : "unknown";
}

// One event as the CDR bytes of maglev::events::FaultEvent, encapsulation included.
std::vector<std::uint8_t> event_cdr(const RecordedEvent& event) {
  events::FaultEvent sample;
  sample.step(event.step);
  sample.sim_time_ns(event.sim_time_ns);
  sample.participant(event.participant);
  sample.fault(event.fault);
  sample.active(event.active);
  sample.description(event.detail);
  events::FaultEventPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload))
    throw std::runtime_error("CDR serialization of a fault event failed");
  return {payload.data, payload.data + payload.length};
}

std::string iso_utc(std::uint64_t ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1'000'000'000ULL);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}
}  // namespace

std::uint64_t wall_clock_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

RecordingWriter::RecordingWriter(const RecordOptions& options, const RecordingInfo& info)
    : options_(options),
      writer_(options.path, writer_options(options)),
      last_flush_(std::chrono::steady_clock::now()) {
  const std::uint64_t start = wall_clock_ns();
  writer_.write_metadata(kRunMetadata, {{"scenario_name", info.scenario_name},
                                        {"scenario_file", info.scenario_file},
                                        {"scenario", info.scenario_text},
                                        {"seed", std::to_string(info.seed)},
                                        {"run_id", std::to_string(info.run_id)},
                                        {"domain_id", std::to_string(info.domain_id)},
                                        {"base_step_ns", std::to_string(info.base_step_ns)},
                                        {"total_steps", std::to_string(info.total_steps)},
                                        {"mode", info.mode},
                                        {"software_version", runtime::software_version()},
                                        {"host", host_name()},
                                        {"start_time", iso_utc(start)},
                                        {"start_time_ns", std::to_string(start)}});
  std::map<std::string, std::uint16_t> schema_ids;
  for (const TopicInfo& topic : info.topics) {
    auto found = schema_ids.find(topic.type_name);
    if (found == schema_ids.end())
      found = schema_ids
                  .emplace(topic.type_name,
                           writer_.add_schema(topic.type_name, "omgidl",
                                              runtime::self_contained_idl(topic.idl_file)))
                  .first;
    channel_ids_.push_back(writer_.add_channel(
        found->second, topic.topic, "cdr",
        {{"producer", topic.producer}, {"period_steps", std::to_string(topic.period_steps)}}));
    sequences_.push_back(0);
  }
  if (!info.events.empty()) {
    events_ = info.events;
    const std::uint16_t schema = writer_.add_schema(
        kFaultEventType, "omgidl", runtime::self_contained_idl("maglev_common.idl"));
    events_channel_ = writer_.add_channel(schema, kEventsTopic, "cdr", {{"kind", "events"}});
  }
}

void RecordingWriter::write_events_through(std::int64_t step) {
  for (;
       next_event_ < events_.size() && static_cast<std::int64_t>(events_[next_event_].step) <= step;
       ++next_event_) {
    const RecordedEvent& event = events_[next_event_];
    writer_.write_message(events_channel_, event_sequence_++,
                          static_cast<std::uint64_t>(event.sim_time_ns), wall_clock_ns(),
                          event_cdr(event));
  }
}

RecordingWriter::~RecordingWriter() {
  if (!closed_) {
    try {
      close("the recorder stopped without closing the run", -1);
    } catch (...) {
      // A destructor must not throw; the file keeps every chunk written so far.
    }
  }
}

void RecordingWriter::write(std::size_t topic_index, std::uint64_t step, std::int64_t sim_time_ns,
                            std::span<const std::uint8_t> cdr, std::uint64_t publish_time_ns) {
  write_events_through(static_cast<std::int64_t>(step));
  writer_.write_message(channel_ids_.at(topic_index), sequences_[topic_index]++,
                        static_cast<std::uint64_t>(sim_time_ns), publish_time_ns, cdr);
  ++messages_;
}

void RecordingWriter::flush_if_due() {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_flush_).count() < options_.flush_interval_s) return;
  writer_.flush();
  last_flush_ = now;
}

void RecordingWriter::close(const std::string& end_reason, std::int64_t last_step,
                            std::int64_t reached_step) {
  if (closed_) return;
  closed_ = true;
  write_events_through(std::max(last_step, reached_step) + 1);
  writer_.write_metadata(kEndMetadata, {{"reason", end_reason},
                                        {"last_step", std::to_string(last_step)},
                                        {"messages", std::to_string(messages_)},
                                        {"end_time", iso_utc(wall_clock_ns())}});
  writer_.close();
}

}  // namespace maglev::recording
