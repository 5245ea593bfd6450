#pragma once
// Helpers for the MCAP tests: a per-test temporary directory, file bytes in and out, and a
// small recording with known content.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "maglev/mcap/mcap.hpp"

namespace maglev::mcap::testing {

struct ExpectedMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::vector<std::uint8_t> data;
  bool operator==(const ExpectedMessage&) const = default;
};

inline ExpectedMessage to_expected(const MessageView& view) {
  return {view.channel_id, view.sequence, view.log_time, view.publish_time,
          std::vector<std::uint8_t>(view.data.begin(), view.data.end())};
}

// Deterministic payload, different per message, of varying length.
inline std::vector<std::uint8_t> payload_for(std::uint32_t index, std::size_t size) {
  std::vector<std::uint8_t> data(size);
  for (std::size_t i = 0; i < size; ++i)
    data[i] = static_cast<std::uint8_t>((index * 131u + i * 7u) & 0xFFu);
  return data;
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes,
                        std::size_t count) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(count));
}
inline void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  write_bytes(path, bytes, bytes.size());
}

inline std::vector<ExpectedMessage> read_all(const Reader& reader) {
  std::vector<ExpectedMessage> messages;
  reader.for_each_message([&](const MessageView& view) { messages.push_back(to_expected(view)); });
  return messages;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    // tmpfs when there is one: the damage tests write thousands of small files.
    const std::filesystem::path shm = "/dev/shm";
    const auto base =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    dir_ = base / ("maglev_mcap_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }

  std::filesystem::path dir_;
};

// A recording of `count` messages on three channels (two schemas, one schemaless channel)
// plus two metadata records; returns the messages written, in order.
struct SmallRecording {
  std::vector<ExpectedMessage> messages;
  std::uint16_t schema_a = 0;
  std::uint16_t schema_b = 0;
  std::vector<std::uint16_t> channels;
};

inline SmallRecording write_small_recording(const std::filesystem::path& path,
                                            WriterOptions options, std::uint32_t count) {
  SmallRecording recording;
  Writer writer(path, std::move(options));
  recording.schema_a = writer.add_schema("maglev.GapSample", "jsonschema", R"({"type":"object"})");
  recording.schema_b =
      writer.add_schema("maglev.Coil", "protobuf", std::string("\x0a\x03\x66\x6f\x6f", 5));
  recording.channels.push_back(
      writer.add_channel(recording.schema_a, "/bogie/gap", "json", {{"unit", "m"}}));
  recording.channels.push_back(writer.add_channel(recording.schema_b, "/bogie/coil", "protobuf"));
  recording.channels.push_back(writer.add_channel(0, "/log", "text", {}));
  writer.write_metadata("run", {{"scenario", "step1"}, {"seed", "42"}});
  for (std::uint32_t i = 0; i < count; ++i) {
    ExpectedMessage message;
    message.channel_id = recording.channels[i % recording.channels.size()];
    message.sequence = i;
    message.log_time = 1'000'000'000ull + i * 1'000'000ull;
    message.publish_time = message.log_time - 500;
    message.data = payload_for(i, 20 + (i % 7) * 5);
    writer.write_message(message.channel_id, message.sequence, message.log_time,
                         message.publish_time, message.data);
    recording.messages.push_back(std::move(message));
    if (i == count / 2) writer.write_metadata("midpoint", {{"index", std::to_string(i)}});
  }
  writer.close();
  return recording;
}

}  // namespace maglev::mcap::testing
