#pragma once
// The hostile recordings of issue 12, made with the real MCAP writer: the integration tests
// run the tools on them, and maglev-fuzz-corpus writes them to tests/fuzz/corpus/mcap/.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "maglev/core/parse_number.hpp"
#include "maglev/mcap/writer.hpp"

namespace maglev::fuzz {

inline std::string repeated(const std::string& text, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += text;
  return out;
}

// A recording as maglev-recorder writes one (a "maglev" metadata record, one omgidl schema and
// one cdr channel per topic), of whatever schema, metadata and samples the caller gives.
struct CraftedTopic {
  std::string topic;
  std::string type_name;
  std::string schema;
  std::string period_steps = "1";
  std::vector<std::vector<std::uint8_t>> samples;  // one per period, from step 0
};

struct CraftedRecording {
  std::map<std::string, std::string> run = {
      {"scenario_name", "crafted"}, {"seed", "1"},         {"run_id", "7"},
      {"base_step_ns", "100000"},   {"total_steps", "10"}, {"software_version", "test"}};
  std::vector<CraftedTopic> topics;
  std::size_t chunk_size_bytes = 1 << 20;
  mcap::Compression compression = mcap::Compression::kZstd;
};

inline void write_crafted(const std::filesystem::path& path, const CraftedRecording& recording) {
  mcap::WriterOptions options;
  options.compression = recording.compression;
  options.chunk_size_bytes = recording.chunk_size_bytes;
  options.profile = "maglev";
  mcap::Writer writer(path, options);
  writer.write_metadata("maglev", recording.run);
  // Messages are stamped with the base step when it is a number (it may be made bad on purpose).
  const std::uint64_t base =
      parse_integer<std::uint64_t>(recording.run.at("base_step_ns")).value_or(1);
  std::vector<std::uint16_t> channels;
  for (const auto& topic : recording.topics) {
    const std::uint16_t schema = writer.add_schema(topic.type_name, "omgidl", topic.schema);
    channels.push_back(
        writer.add_channel(schema, topic.topic, "cdr",
                           {{"producer", "crafted"}, {"period_steps", topic.period_steps}}));
  }
  std::size_t most = 0;
  for (const auto& topic : recording.topics) most = std::max(most, topic.samples.size());
  for (std::size_t i = 0; i < most; ++i) {
    for (std::size_t t = 0; t < recording.topics.size(); ++t) {
      const auto& samples = recording.topics[t].samples;
      if (i >= samples.size()) continue;
      const std::uint64_t time = i * std::max<std::uint64_t>(base, 1);
      writer.write_message(channels[t], static_cast<std::uint32_t>(i), time, 1'000'000 + i,
                           samples[i]);
    }
  }
  writer.write_metadata("maglev.end", {{"reason", "complete"}});
  writer.close();
}

inline std::vector<std::uint8_t> cdr_u32s(const std::vector<std::uint32_t>& words) {
  std::vector<std::uint8_t> bytes = {0x00, 0x01, 0x00, 0x00};
  for (const std::uint32_t word : words)
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(word >> (8 * i)));
  return bytes;
}

// Row 1: a schema nesting 3000 parentheses (6 KB).
inline CraftedRecording deep_schema_recording() {
  CraftedRecording recording;
  // A type name of this build, so that maglev-replay gets as far as parsing the schema.
  recording.topics.push_back(
      {"crafted/deep",
       "maglev::bogie::GapMeasurement",
       "module maglev { module bogie {\n  const long N = " + repeated("(", 3000) + "1" +
           repeated(")", 3000) + ";\n  struct GapMeasurement { long x; };\n}; };\n",
       "1",
       {cdr_u32s({1}), cdr_u32s({2})}});
  return recording;
}

// Row 2: sequence<sequence<Empty>> and one 16 KB sample whose 4000 inner sequences each claim
// every byte that is left.
inline CraftedRecording zero_size_recording() {
  CraftedRecording recording;
  std::vector<std::uint32_t> words = {4000};
  for (std::uint32_t i = 0; i < 4000; ++i) words.push_back(4 * (4000 - i - 1));
  recording.topics.push_back({"crafted/empty",
                              "crafted::Holder",
                              "module crafted {\n  struct Empty {};\n  struct Holder { "
                              "sequence<sequence<Empty>> s; };\n};\n",
                              "1",
                              {cdr_u32s(words)}});
  return recording;
}

// A well-formed recording: one topic, `samples` samples of a 16-byte struct.
inline CraftedRecording plain_recording(std::size_t samples) {
  CraftedRecording recording;
  CraftedTopic topic{"crafted/plain",
                     "crafted::Plain",
                     "module crafted {\n  struct Plain { unsigned long a; unsigned long b; "
                     "unsigned long c; };\n};\n",
                     "1",
                     {}};
  for (std::size_t i = 0; i < samples; ++i)
    topic.samples.push_back(
        cdr_u32s({static_cast<std::uint32_t>(i), 2u * static_cast<std::uint32_t>(i), 7u}));
  recording.topics.push_back(std::move(topic));
  recording.run["total_steps"] = std::to_string(samples);
  return recording;
}

// Row 3: the maglev metadata with a field that no run writes.
inline CraftedRecording bad_metadata_recording(const std::string& key, const std::string& value) {
  CraftedRecording recording = plain_recording(10);
  if (key == "period_steps") {
    recording.topics[0].period_steps = value;
  } else {
    recording.run[key] = value;
  }
  return recording;
}

}  // namespace maglev::fuzz
