#pragma once
// A recording opened for reading: its topics (type, schema, producer, period, message count),
// the run's metadata, and its messages in file order. Bad files raise mcap::McapError with the
// byte offset and what was expected; metadata that no run could have written (a base step or
// a period of 0, a step count that overflows the simulated time) raises RecordingError naming
// the record and the field, before anything divides by it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "maglev/mcap/reader.hpp"

namespace maglev::recording {

struct RecordedTopic {
  std::uint16_t channel_id = 0;
  std::string topic;
  std::string type_name;    // the schema name: a fully qualified IDL type
  std::string schema_text;  // the IDL the recording was made with
  std::string producer;     // channel metadata
  std::uint32_t period_steps = 1;
  std::uint64_t message_count = 0;
  // The scenario's fault events (channel metadata `kind: events`), no participant's samples:
  // not in the digest, nor in a run's expected message count.
  bool events = false;
};

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Recording {
 public:
  static Recording open(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  const mcap::Reader& mcap() const { return reader_; }
  bool has_summary() const { return reader_.has_summary(); }
  const std::vector<RecordedTopic>& topics() const { return topics_; }
  // Throws RecordingError naming the topics there are.
  const RecordedTopic& topic(std::string_view name) const;
  const RecordedTopic* topic_of_channel(std::uint16_t channel_id) const;
  // The "maglev" metadata record (scenario, seed, run_id, base_step_ns, total_steps, …).
  const std::map<std::string, std::string>& run() const { return run_; }
  std::string run_value(const std::string& key) const;         // "" when absent
  std::int64_t base_step_ns() const { return base_step_ns_; }  // > 0
  std::int64_t total_steps() const { return total_steps_; }    // >= 0
  std::uint32_t run_id() const { return run_id_; }
  // The "maglev.end" record, absent when the recorder never closed the file (a crash).
  const std::map<std::string, std::string>* end() const;

  // Every message in file order; `topic` is the message's topic.
  void for_each(
      const std::function<void(const RecordedTopic& topic, const mcap::MessageView&)>& fn) const;

 private:
  Recording(std::filesystem::path path, mcap::Reader reader);
  std::filesystem::path path_;
  mcap::Reader reader_;
  std::vector<RecordedTopic> topics_;
  std::map<std::string, std::string> run_;
  std::int64_t base_step_ns_ = 1;
  std::int64_t total_steps_ = 0;
  std::uint32_t run_id_ = 0;
};

// Every recorded type must be defined exactly as in this build's IDL; otherwise a
// RecordingError names the type and the difference.
void check_types_match_build(const Recording& recording);

// How errors name a topic's recorded IDL: "schema of topic bogie/truth
// (maglev::bogie::PlantState)".
std::string schema_label(const RecordedTopic& topic);

// The step of a recorded sample (from its log_time and the recording's base step).
std::uint64_t step_of(const Recording& recording, const mcap::MessageView& message);

}  // namespace maglev::recording
