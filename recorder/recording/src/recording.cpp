#include "maglev/recording/recording.hpp"

#include <limits>

#include "maglev/core/parse_number.hpp"
#include "maglev/idl/compare.hpp"
#include "maglev/idl/type_library.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/runtime/embedded_idl.hpp"
#include "maglev/runtime/signal_codec.hpp"

namespace maglev::recording {

namespace {

// A metadata value as an integer in [minimum, maximum], or RecordingError naming where it is.
template <class Integer>
Integer metadata_integer(const std::map<std::string, std::string>& values, const std::string& key,
                         Integer minimum, Integer maximum, const std::string& where) {
  const auto found = values.find(key);
  if (found == values.end()) throw RecordingError(where + ": no field " + key);
  const std::optional<Integer> value = parse_integer<Integer>(found->second);
  if (!value || *value < minimum || *value > maximum) {
    throw RecordingError(where + " field " + key + ": expected an integer in [" +
                         std::to_string(minimum) + ", " + std::to_string(maximum) + "], got '" +
                         found->second + "'");
  }
  return *value;
}

}  // namespace

Recording::Recording(std::filesystem::path path, mcap::Reader reader)
    : path_(std::move(path)), reader_(std::move(reader)) {}

Recording Recording::open(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw RecordingError(path.string() + ": no such file");
  Recording recording(path, mcap::Reader::open(path));
  const mcap::Reader& reader = recording.reader_;
  std::map<std::uint16_t, std::uint64_t> counts;
  if (reader.statistics()) {
    counts = reader.statistics()->channel_message_counts;
  } else {
    // No summary (the recorder never closed the file): count what is readable.
    try {
      reader.for_each_message([&](const mcap::MessageView& m) { ++counts[m.channel_id]; });
    } catch (const mcap::McapError&) {
      // Counts stop at the damage; `info` reports it, `recover` repairs it.
    }
  }
  for (const auto& [id, channel] : reader.channels()) {
    RecordedTopic topic;
    topic.channel_id = id;
    topic.topic = channel.topic;
    if (const auto schema = reader.schemas().find(channel.schema_id);
        schema != reader.schemas().end()) {
      topic.type_name = schema->second.name;
      topic.schema_text.assign(schema->second.data.begin(), schema->second.data.end());
    }
    if (const auto p = channel.metadata.find("producer"); p != channel.metadata.end())
      topic.producer = p->second;
    if (const auto kind = channel.metadata.find("kind"); kind != channel.metadata.end())
      topic.events = kind->second == "events";
    if (channel.metadata.contains("period_steps"))
      topic.period_steps = metadata_integer<std::uint32_t>(
          channel.metadata, "period_steps", 1, std::numeric_limits<std::uint32_t>::max(),
          path.string() + ": channel " + std::to_string(id) + " '" + channel.topic + "' metadata");
    topic.message_count = counts[id];
    recording.topics_.push_back(std::move(topic));
  }
  if (const auto run = reader.metadata().find(kRunMetadata); run != reader.metadata().end())
    recording.run_ = run->second;
  else
    throw RecordingError(path.string() + ": not a maglev recording (no '" +
                         std::string(kRunMetadata) + "' metadata record)");
  // Everything downstream divides by the base step and by periods, and multiplies steps by the
  // base step into int64 nanoseconds: refuse values no run could have written.
  const std::string where = path.string() + ": metadata '" + std::string(kRunMetadata) + "'";
  constexpr auto kMaxInt64 = std::numeric_limits<std::int64_t>::max();
  recording.base_step_ns_ =
      metadata_integer<std::int64_t>(recording.run_, "base_step_ns", 1, kMaxInt64, where);
  recording.total_steps_ = metadata_integer<std::int64_t>(
      recording.run_, "total_steps", 0, kMaxInt64 / recording.base_step_ns_, where);
  recording.run_id_ = metadata_integer<std::uint32_t>(
      recording.run_, "run_id", 0, std::numeric_limits<std::uint32_t>::max(), where);
  return recording;
}

const RecordedTopic& Recording::topic(std::string_view name) const {
  for (const auto& topic : topics_)
    if (topic.topic == name) return topic;
  std::string known;
  for (const auto& topic : topics_) known += (known.empty() ? "" : ", ") + topic.topic;
  throw RecordingError("no topic '" + std::string(name) + "' in " + path_.string() +
                       " (it has: " + known + ")");
}

const RecordedTopic* Recording::topic_of_channel(std::uint16_t channel_id) const {
  for (const auto& topic : topics_)
    if (topic.channel_id == channel_id) return &topic;
  return nullptr;
}

std::string Recording::run_value(const std::string& key) const {
  const auto found = run_.find(key);
  return found == run_.end() ? std::string() : found->second;
}

const std::map<std::string, std::string>* Recording::end() const {
  const auto found = reader_.metadata().find(kEndMetadata);
  return found == reader_.metadata().end() ? nullptr : &found->second;
}

void Recording::for_each(
    const std::function<void(const RecordedTopic&, const mcap::MessageView&)>& fn) const {
  reader_.for_each_message([&](const mcap::MessageView& message) {
    if (const RecordedTopic* topic = topic_of_channel(message.channel_id)) fn(*topic, message);
  });
}

void check_types_match_build(const Recording& recording) {
  for (const auto& topic : recording.topics()) {
    const runtime::SignalCodec* codec = registry::registry().find_codec(topic.type_name);
    if (codec == nullptr)
      throw RecordingError("topic " + topic.topic + ": type " + topic.type_name +
                           " does not exist in this build");
    const auto recorded = idl::TypeLibrary::parse(topic.schema_text, schema_label(topic));
    const auto built = idl::TypeLibrary::parse(runtime::self_contained_idl(codec->idl_file()),
                                               std::string(codec->idl_file()));
    std::string difference;
    if (!idl::same_type_definition(recorded, built, topic.type_name, &difference))
      throw RecordingError("topic " + topic.topic + ": the recording's type " + topic.type_name +
                           " differs from this build's: " + difference);
  }
}

std::string schema_label(const RecordedTopic& topic) {
  return "schema of topic " + topic.topic + " (" + topic.type_name + ")";
}

std::uint64_t step_of(const Recording& recording, const mcap::MessageView& message) {
  return message.log_time / static_cast<std::uint64_t>(recording.base_step_ns());
}

}  // namespace maglev::recording
