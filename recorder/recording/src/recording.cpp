#include "maglev/recording/recording.hpp"

#include "maglev/idl/compare.hpp"
#include "maglev/idl/type_library.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/runtime/embedded_idl.hpp"
#include "maglev/runtime/signal_codec.hpp"

namespace maglev::recording {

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
    if (const auto p = channel.metadata.find("period_steps"); p != channel.metadata.end())
      topic.period_steps = static_cast<std::uint32_t>(std::stoul(p->second));
    topic.message_count = counts[id];
    recording.topics_.push_back(std::move(topic));
  }
  if (const auto run = reader.metadata().find(kRunMetadata); run != reader.metadata().end())
    recording.run_ = run->second;
  else
    throw RecordingError(path.string() + ": not a maglev recording (no '" +
                         std::string(kRunMetadata) + "' metadata record)");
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

std::int64_t Recording::base_step_ns() const {
  return std::stoll(run_value("base_step_ns"));
}
std::int64_t Recording::total_steps() const {
  return std::stoll(run_value("total_steps"));
}
std::uint32_t Recording::run_id() const {
  return static_cast<std::uint32_t>(std::stoul(run_value("run_id")));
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
    const runtime::SignalCodec* codec = nullptr;
    for (std::size_t i = 0; i < std::variant_size_v<Signal>; ++i)
      if (runtime::codec_for(i).idl_type_name() == topic.type_name) codec = &runtime::codec_for(i);
    if (codec == nullptr)
      throw RecordingError("topic " + topic.topic + ": type " + topic.type_name +
                           " does not exist in this build");
    const auto recorded =
        idl::TypeLibrary::parse(topic.schema_text, "recorded schema of " + topic.type_name);
    const auto built = idl::TypeLibrary::parse(runtime::self_contained_idl(codec->idl_file()),
                                               std::string(codec->idl_file()));
    std::string difference;
    if (!idl::same_type_definition(recorded, built, topic.type_name, &difference))
      throw RecordingError("topic " + topic.topic + ": the recording's type " + topic.type_name +
                           " differs from this build's: " + difference);
  }
}

std::uint64_t step_of(const Recording& recording, const mcap::MessageView& message) {
  return message.log_time / static_cast<std::uint64_t>(recording.base_step_ns());
}

}  // namespace maglev::recording
