#include "maglev/recording/replay_source.hpp"

#include <algorithm>
#include <stdexcept>

#include "maglev/recording/recording.hpp"
#include "maglev/runtime/signal_codec.hpp"

namespace maglev::recording {

namespace {
const runtime::SignalCodec& codec_named(const std::string& type_name) {
  if (const auto* codec = registry::registry().find_codec(type_name)) return *codec;
  throw std::invalid_argument("type " + type_name + " does not exist in this build");
}

// The recording, checked against the replay's configuration and this build's types.
Recording open_checked(const ReplayConfig& config) {
  if (config.topics.empty()) throw std::invalid_argument("replay: no topic to replay");
  Recording recording = [&] {
    try {
      return Recording::open(config.file);
    } catch (const std::exception& error) {
      throw std::invalid_argument("replay: " + std::string(error.what()));
    }
  }();
  try {
    check_types_match_build(recording);
  } catch (const RecordingError& error) {
    throw std::invalid_argument("replay of " + config.file.string() + " refused: " + error.what());
  }
  if (recording.base_step_ns() != config.base_step_ns)
    throw std::invalid_argument("replay: " + config.file.string() + " has a base step of " +
                                std::to_string(recording.base_step_ns()) + " ns, the scenario " +
                                std::to_string(config.base_step_ns) + " ns");
  if (recording.run_id() != config.run_id)
    throw std::invalid_argument(
        "replay: " + config.file.string() + " was recorded as run " +
        std::to_string(recording.run_id()) + "; replay it in a run with the same id (run_id: " +
        std::to_string(recording.run_id()) + ") so its samples stay byte-identical");
  return recording;
}

// One output per replayed topic, of its recorded type, in the configuration's order.
struct ReplayedTopics {
  std::map<std::uint16_t, std::size_t> output_of_channel;
  std::vector<const runtime::SignalCodec*> codecs;  // per output
};

ReplayedTopics declare_replayed(PortList& ports, const Recording& recording,
                                const ReplayConfig& config) {
  ReplayedTopics replayed;
  for (const auto& name : config.topics) {
    const RecordedTopic& topic = [&]() -> const RecordedTopic& {
      try {
        return recording.topic(name);
      } catch (const RecordingError& error) {
        throw std::invalid_argument("replay: " + std::string(error.what()));
      }
    }();
    if (topic.period_steps != config.period_steps)
      throw std::invalid_argument("replay: topic " + name + " was recorded every " +
                                  std::to_string(topic.period_steps) +
                                  " steps; the replay participant's period_steps must be that");
    const auto& codec = codec_named(topic.type_name);
    replayed.output_of_channel[topic.channel_id] = ports.output_of_type(name, codec.signal_type());
    replayed.codecs.push_back(&codec);
  }
  return replayed;
}

}  // namespace

PortList ReplaySource::ports(const ReplayConfig& config) {
  const Recording recording = open_checked(config);
  PortList ports;
  declare_replayed(ports, recording, config);
  return ports;
}

ReplaySource::ReplaySource(const ReplayConfig& config)
    : topics_(config.topics), file_(config.file) {
  Recording recording = open_checked(config);
  const ReplayedTopics replayed = declare_replayed(mutable_ports(), recording, config);
  const auto& output_of_channel = replayed.output_of_channel;
  const auto& codecs = replayed.codecs;
  samples_.resize(codecs.size());
  std::vector<std::uint8_t> reencoded;
  std::vector<std::shared_ptr<void>> buffers;
  for (const auto* codec : codecs) buffers.push_back(codec->make_sample());
  recording.for_each([&](const RecordedTopic& topic, const mcap::MessageView& message) {
    const auto found = output_of_channel.find(topic.channel_id);
    if (found == output_of_channel.end()) return;
    const std::size_t out = found->second;
    const auto& codec = *codecs[out];
    codec.deserialize(message.data.data(), message.data.size(), buffers[out].get());
    Signal value;
    const runtime::Stamp stamp = codec.decode(buffers[out].get(), value);
    codec.encode(stamp, value, buffers[out].get());
    codec.serialize(buffers[out].get(), reencoded);
    if (!std::equal(reencoded.begin(), reencoded.end(), message.data.begin(), message.data.end()))
      throw std::invalid_argument(
          "replay: the sample of " + topic.topic + " at step " + std::to_string(stamp.step) +
          " does not re-encode to its recorded bytes with this build's types");
    samples_[out].emplace(stamp.step, std::move(value));
    last_step_ = std::max(last_step_, static_cast<std::int64_t>(stamp.step));
  });
}

void ReplaySource::output(const StepContext& ctx, const InputFrame&, OutputFrame& out) {
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const auto found = samples_[i].find(ctx.step);
    if (found == samples_[i].end())
      throw ModelError("replay: " + file_.string() + " has no sample of " + topics_[i] +
                       " at step " + std::to_string(ctx.step) + " (it ends at step " +
                       std::to_string(last_step_) + ")");
    out.set_value(i, found->second);
  }
}

}  // namespace maglev::recording
