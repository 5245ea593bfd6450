#include "maglev/mcap/reader.hpp"

#include <algorithm>
#include <system_error>

#include "data_section.hpp"
#include "file_io.hpp"
#include "summary.hpp"

namespace maglev::mcap {

using detail::ChunkEvent;
using detail::DataSectionWalker;
using detail::RecordRef;

namespace {

// Collects what the summary would have said, for files without a usable one.
class CollectingVisitor final : public detail::DataVisitor {
 public:
  std::map<std::uint16_t, SchemaInfo> schemas;
  std::map<std::uint16_t, ChannelInfo> channels;
  std::map<std::string, KeyValueMap> metadata;
  std::vector<ChunkIndex> chunk_indexes;

  void on_schema(const SchemaInfo& schema, const RecordRef& /*record*/) override {
    if (schema.id != 0) schemas.insert_or_assign(schema.id, schema);
  }
  void on_channel(const ChannelInfo& channel, const RecordRef& /*record*/) override {
    channels.insert_or_assign(channel.id, channel);
  }
  void on_metadata(const std::string& name, const KeyValueMap& values,
                   const RecordRef& /*record*/) override {
    auto& merged = metadata[name];
    for (const auto& [key, value] : values) merged.insert_or_assign(key, value);
  }
  void on_chunk_begin(const ChunkEvent& chunk) override {
    ChunkIndex index;
    index.message_start_time = chunk.fields->message_start_time;
    index.message_end_time = chunk.fields->message_end_time;
    index.chunk_start_offset = chunk.offset;
    index.chunk_length = chunk.bytes.size();
    index.compression = std::string(chunk.fields->compression);
    index.compressed_size = chunk.fields->records.size();
    index.uncompressed_size = chunk.fields->uncompressed_size;
    chunk_indexes.push_back(std::move(index));
  }
  void on_message_index(std::uint16_t channel_id, const RecordRef& record) override {
    if (chunk_indexes.empty()) return;
    ChunkIndex& last = chunk_indexes.back();
    // Only the run of MessageIndex records right after the chunk belongs to it.
    if (record.offset != last.chunk_start_offset + last.chunk_length + last.message_index_length)
      return;
    last.message_index_offsets.insert_or_assign(channel_id, record.offset);
    last.message_index_length += record.bytes.size();
  }
};

class MessageVisitor final : public detail::DataVisitor {
 public:
  explicit MessageVisitor(const std::function<void(const MessageView&)>& callback)
      : callback_(callback) {}
  void on_message(const MessageView& message, const RecordRef& /*record*/) override {
    callback_(message);
  }

 private:
  const std::function<void(const MessageView&)>& callback_;
};

class CountingVisitor final : public detail::DataVisitor {
 public:
  std::uint64_t chunks = 0;
  std::uint64_t messages = 0;
  std::optional<std::uint64_t> start_time;
  std::optional<std::uint64_t> end_time;

  void on_chunk_end(const ChunkEvent& /*chunk*/) override { ++chunks; }
  void on_message(const MessageView& message, const RecordRef& /*record*/) override {
    ++messages;
    start_time = std::min(start_time.value_or(message.log_time), message.log_time);
    end_time = std::max(end_time.value_or(message.log_time), message.log_time);
  }
};

}  // namespace

struct Reader::State {
  detail::MappedFile file;
  Header header;
  std::uint64_t header_end = 0;
  bool has_summary = false;
  std::map<std::uint16_t, SchemaInfo> schemas;
  std::map<std::uint16_t, ChannelInfo> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::map<std::string, KeyValueMap> metadata;

  explicit State(const std::filesystem::path& path) : file(path) {}
};

Reader::Reader(std::unique_ptr<State> state) : state_(std::move(state)) {}
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;
Reader::~Reader() = default;

Reader Reader::open(const std::filesystem::path& path) {
  auto state = std::make_unique<State>(path);
  const auto bytes = state->file.bytes();
  DataSectionWalker walker(bytes);
  state->header = walker.read_header();
  state->header_end = walker.progress().header_end;

  detail::SummaryReadResult found = detail::read_summary(bytes, state->header_end);
  if (found.summary) {
    try {
      state->metadata = detail::read_indexed_metadata(bytes, found.summary->metadata_indexes);
      state->schemas = std::move(found.summary->schemas);
      state->channels = std::move(found.summary->channels);
      state->statistics = std::move(found.summary->statistics);
      state->chunk_indexes = std::move(found.summary->chunk_indexes);
      state->has_summary = true;
    } catch (const McapError&) {
      state->metadata.clear();  // an index pointing at garbage: do not trust the summary
    }
  }
  if (!state->has_summary) {
    CollectingVisitor collected;
    try {
      walker.walk(collected);
    } catch (const McapError&) {
      // Keep what came before the problem; for_each_message()/scan() report it.
    }
    state->schemas = std::move(collected.schemas);
    state->channels = std::move(collected.channels);
    state->metadata = std::move(collected.metadata);
    state->chunk_indexes = std::move(collected.chunk_indexes);
  }
  return Reader(std::move(state));
}

bool Reader::has_summary() const noexcept {
  return state_->has_summary;
}
const Header& Reader::header() const noexcept {
  return state_->header;
}
const std::map<std::uint16_t, SchemaInfo>& Reader::schemas() const noexcept {
  return state_->schemas;
}
const std::map<std::uint16_t, ChannelInfo>& Reader::channels() const noexcept {
  return state_->channels;
}
const std::optional<Statistics>& Reader::statistics() const noexcept {
  return state_->statistics;
}
const std::vector<ChunkIndex>& Reader::chunk_indexes() const noexcept {
  return state_->chunk_indexes;
}
const std::map<std::string, KeyValueMap>& Reader::metadata() const noexcept {
  return state_->metadata;
}
std::uint64_t Reader::file_size() const noexcept {
  return state_->file.bytes().size();
}

void Reader::for_each_message(const std::function<void(const MessageView&)>& on_message) const {
  DataSectionWalker walker(state_->file.bytes());
  walker.read_header();
  MessageVisitor visitor(on_message);
  walker.walk(visitor);
}

ScanReport scan(const std::filesystem::path& path) {
  ScanReport report;
  std::optional<detail::MappedFile> file;
  try {
    file.emplace(path);
  } catch (const std::system_error& error) {
    report.error = ScanError{0, error.what()};
    return report;
  }
  const auto bytes = file->bytes();
  report.file_size = bytes.size();
  DataSectionWalker walker(bytes);
  CountingVisitor counted;
  try {
    report.header = walker.read_header();
    report.valid_header = true;
    walker.walk(counted);
  } catch (const McapError& error) {
    report.error = ScanError{error.offset(), error.what()};
  }
  report.chunk_count = counted.chunks;
  report.message_count = counted.messages;
  report.message_start_time = counted.start_time;
  report.message_end_time = counted.end_time;
  report.valid_data_end = walker.progress().valid_end;
  report.has_data_end = walker.progress().reached_data_end;
  if (report.valid_header) {
    const detail::SummaryReadResult summary =
        detail::read_summary(bytes, walker.progress().header_end);
    report.has_footer = summary.has_footer;
    if (summary.summary) {
      try {
        detail::read_indexed_metadata(bytes, summary.summary->metadata_indexes);
        report.has_summary = true;
      } catch (const McapError&) {
        report.has_summary = false;
      }
    }
  }
  return report;
}

}  // namespace maglev::mcap
