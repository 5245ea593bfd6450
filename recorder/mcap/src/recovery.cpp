#include "maglev/mcap/recovery.hpp"

#include <algorithm>
#include <bitset>
#include <deque>
#include <set>
#include <stdexcept>
#include <system_error>

#include "byte_buffer.hpp"
#include "data_section.hpp"
#include "file_io.hpp"
#include "maglev/mcap/crc32.hpp"
#include "summary.hpp"

namespace maglev::mcap {

using detail::ByteBuffer;
using detail::ChunkEvent;
using detail::MessageIndexEntry;
using detail::RecordRef;

namespace {

// Copies each record the walker vouches for into the output as soon as it is vouched for, and
// keeps what the new summary needs.
class RecoveringVisitor final : public detail::DataVisitor {
 public:
  explicit RecoveringVisitor(detail::OutputFile& out) : out_(out) {}

  // Schema and Channel records from the input's summary, for the chunks whose own were lost.
  void keep_in_reserve(std::map<std::uint16_t, SchemaInfo> schemas,
                       std::map<std::uint16_t, ChannelInfo> channels) {
    reserve_schemas_ = std::move(schemas);
    reserve_channels_ = std::move(channels);
  }

  void write(std::span<const std::uint8_t> bytes) {
    out_.write(bytes);
    data_crc_ = crc32_update(data_crc_, bytes);
    offset_ += bytes.size();
  }

  void on_schema(const SchemaInfo& schema, const RecordRef& record) override {
    if (schema.id != 0) schemas_.insert_or_assign(schema.id, schema);
    if (!record.in_chunk) write(record.bytes);
  }
  void on_channel(const ChannelInfo& channel, const RecordRef& record) override {
    channels_.insert_or_assign(channel.id, channel);
    if (!record.in_chunk) write(record.bytes);
  }
  void on_message(const MessageView& message, const RecordRef& record) override {
    count_message(message);
    if (awaiting_after_ != nullptr) {
      awaiting_after_->log_time_after = message.log_time;
      awaiting_after_ = nullptr;
    }
    if (record.in_chunk) {
      auto& entries = chunk_entries_[message.channel_id];
      if (entries.empty()) chunk_channels_.push_back(message.channel_id);
      entries.push_back({message.log_time, record.offset});
    } else {
      if (!channels_.contains(message.channel_id)) declare_from_reserve(message.channel_id);
      write(record.bytes);
    }
  }
  void on_chunk_begin(const ChunkEvent& chunk) override {
    counting_lost_index_ = nullptr;
    declare_missing_channels(chunk.records);
    current_.message_start_time = chunk.fields->message_start_time;
    current_.message_end_time = chunk.fields->message_end_time;
    current_.chunk_start_offset = offset_;
    current_.chunk_length = chunk.bytes.size();
    current_.compression = std::string(chunk.fields->compression);
    current_.compressed_size = chunk.fields->records.size();
    current_.uncompressed_size = chunk.fields->uncompressed_size;
    current_.message_index_offsets.clear();
    write(chunk.bytes);
  }
  void on_chunk_end(const ChunkEvent& /*chunk*/) override {
    // Fresh MessageIndex records: the old ones are not covered by any CRC of their own.
    std::sort(chunk_channels_.begin(), chunk_channels_.end());
    indexes_.clear();
    for (const std::uint16_t channel_id : chunk_channels_) {
      auto& entries = chunk_entries_[channel_id];
      current_.message_index_offsets.emplace(channel_id, offset_ + indexes_.size());
      detail::append_message_index(indexes_, channel_id, entries);
      entries.clear();
    }
    chunk_channels_.clear();
    current_.message_index_length = indexes_.size();
    write(indexes_.span());
    summary_.chunk_indexes.push_back(current_);
  }
  void on_message_index(std::uint16_t /*channel_id*/, const RecordRef& record) override {
    // The old indexes are dropped; those of a damaged chunk still say how much it held.
    constexpr std::size_t kEntriesStart = detail::kRecordPrefixSize + 2 + 4;
    if (counting_lost_index_ != nullptr && record.bytes.size() >= kEntriesStart)
      counting_lost_index_->indexed_messages += (record.bytes.size() - kEntriesStart) / 16;
  }
  void on_metadata(const std::string& name, const KeyValueMap& /*values*/,
                   const RecordRef& record) override {
    counting_lost_index_ = nullptr;
    summary_.metadata_indexes.push_back(MetadataIndex{offset_, record.bytes.size(), name});
    write(record.bytes);
  }
  void on_attachment(const detail::AttachmentFields& attachment, const RecordRef& record) override {
    summary_.attachment_indexes.push_back(AttachmentIndex{
        offset_, record.bytes.size(), attachment.log_time, attachment.create_time,
        attachment.data_size, std::string(attachment.name), std::string(attachment.media_type)});
    write(record.bytes);
  }
  void on_extension(const RecordRef& record) override {
    if (!record.in_chunk) write(record.bytes);
  }

  // Writes DataEnd, summary and footer; returns the output size.
  std::uint64_t finish() {
    summary_.statistics.schema_count = static_cast<std::uint16_t>(schemas_.size());
    summary_.statistics.channel_count = static_cast<std::uint32_t>(channels_.size());
    summary_.statistics.attachment_count =
        static_cast<std::uint32_t>(summary_.attachment_indexes.size());
    summary_.statistics.metadata_count =
        static_cast<std::uint32_t>(summary_.metadata_indexes.size());
    summary_.statistics.chunk_count = static_cast<std::uint32_t>(summary_.chunk_indexes.size());
    for (auto& [id, schema] : schemas_) summary_.schemas.push_back(std::move(schema));
    for (auto& [id, channel] : channels_) summary_.channels.push_back(std::move(channel));
    ByteBuffer tail;
    detail::append_data_end_and_summary(tail, offset_, data_crc_, summary_);
    out_.write(tail.span());
    return offset_ + tail.size();
  }

  // Messages of this chunk on channels whose Channel record was in a lost chunk get one (and
  // its Schema) from the summary, written before the chunk, so the output is valid.
  void declare_missing_channels(std::span<const std::uint8_t> records) {
    std::set<std::uint16_t> declared_here;
    for (std::size_t position = 0; position + detail::kRecordPrefixSize <= records.size();) {
      const std::uint8_t opcode = records[position];
      const auto length =
          static_cast<std::size_t>(detail::load_le<std::uint64_t>(records.data() + position + 1));
      const auto content = records.subspan(position + detail::kRecordPrefixSize, length);
      if (opcode == static_cast<std::uint8_t>(Opcode::kChannel) && content.size() >= 2) {
        declared_here.insert(detail::load_le<std::uint16_t>(content.data()));
      } else if (opcode == static_cast<std::uint8_t>(Opcode::kMessage) && content.size() >= 2) {
        const auto id = detail::load_le<std::uint16_t>(content.data());
        if (!channels_.contains(id) && !declared_here.contains(id)) declare_from_reserve(id);
      }
      position += detail::kRecordPrefixSize + length;
    }
  }

  void declare_from_reserve(std::uint16_t channel_id) {
    const auto channel = reserve_channels_.find(channel_id);
    if (channel == reserve_channels_.end()) return;  // the walker vouched: cannot happen
    ByteBuffer records;
    const std::uint16_t schema_id = channel->second.schema_id;
    if (schema_id != 0 && !schemas_.contains(schema_id)) {
      if (const auto schema = reserve_schemas_.find(schema_id); schema != reserve_schemas_.end()) {
        detail::append_schema(records, schema->second);
        schemas_.insert_or_assign(schema_id, schema->second);
      }
    }
    detail::append_channel(records, channel->second);
    channels_.insert_or_assign(channel_id, channel->second);
    write(records.span());
  }

  // A span was skipped: the MessageIndex records that come next belong to its damaged chunk,
  // and the next message recovered bounds it.
  void skipped(LostSpan& span) {
    span.log_time_before = last_log_time();
    counting_lost_index_ = &span;
    awaiting_after_ = &span;
  }

  std::uint64_t chunks() const noexcept { return summary_.chunk_indexes.size(); }
  std::uint64_t messages() const noexcept { return summary_.statistics.message_count; }
  std::optional<std::uint64_t> last_log_time() const {
    if (messages() == 0) return std::nullopt;
    return summary_.statistics.message_end_time;
  }

 private:
  void count_message(const MessageView& message) {
    Statistics& statistics = summary_.statistics;
    if (statistics.message_count++ == 0) {
      statistics.message_start_time = message.log_time;
      statistics.message_end_time = message.log_time;
    } else {
      statistics.message_start_time = std::min(statistics.message_start_time, message.log_time);
      statistics.message_end_time = std::max(statistics.message_end_time, message.log_time);
    }
    ++statistics.channel_message_counts[message.channel_id];
  }

  detail::OutputFile& out_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::map<std::uint16_t, SchemaInfo> schemas_;
  std::map<std::uint16_t, ChannelInfo> channels_;
  detail::SummaryContent summary_;
  ChunkIndex current_;
  std::map<std::uint16_t, std::vector<MessageIndexEntry>> chunk_entries_;
  std::vector<std::uint16_t> chunk_channels_;
  ByteBuffer indexes_;
  std::map<std::uint16_t, SchemaInfo> reserve_schemas_;
  std::map<std::uint16_t, ChannelInfo> reserve_channels_;
  LostSpan* counting_lost_index_ = nullptr;
  LostSpan* awaiting_after_ = nullptr;
};

bool is_data_end_record(std::span<const std::uint8_t> bytes, std::uint64_t offset) {
  return offset < bytes.size() && bytes.size() - offset >= detail::kDataEndRecordSize &&
         bytes[offset] == static_cast<std::uint8_t>(Opcode::kDataEnd) &&
         detail::load_le<std::uint64_t>(bytes.data() + offset + 1) == 4;
}

}  // namespace

RecoveryReport recover(const std::filesystem::path& in, const std::filesystem::path& out) {
  std::error_code ignored;
  if (std::filesystem::equivalent(in, out, ignored))
    throw std::invalid_argument("recover: input and output are the same file");
  const detail::MappedFile input(in);
  const auto bytes = input.bytes();
  detail::DataSectionWalker walker(bytes);
  walker.read_header();  // no valid magic and Header: nothing to recover, throws McapError

  detail::OutputFile output(out);
  RecoveringVisitor visitor(output);
  visitor.write(bytes.first(walker.progress().header_end));  // magic + Header, verbatim
  // The summary, when its CRC checks out, still names every channel: the chunk that declared
  // them (the first, in our recordings) may be the damaged one.
  try {
    const Reader summary = Reader::open(in);
    if (summary.has_summary()) {
      std::bitset<65536> ids;
      for (const auto& [id, channel] : summary.channels()) ids.set(id);
      walker.also_know_channels(ids);
      visitor.keep_in_reserve(summary.schemas(), summary.channels());
    }
  } catch (const McapError&) {
    // no usable summary: only the channels that survive in the data section count
  }

  RecoveryReport report;
  std::deque<LostSpan> lost;  // the visitor points at its elements: they must not move
  while (true) {
    try {
      walker.walk(visitor);
      report.input_had_data_end = walker.progress().reached_data_end;
      break;
    } catch (const McapError& error) {
      if (!report.damage) report.damage = ScanError{error.offset(), error.what()};
      if (is_data_end_record(bytes, error.offset())) {
        // A data-section CRC mismatch: every record before it was copied (each chunk checked
        // out on its own); only the summary after it is left behind, and it is rebuilt.
        report.input_had_data_end = true;
        break;
      }
      const std::optional<std::uint64_t> next = walker.find_resync_point(error.offset());
      lost.push_back(LostSpan{error.offset(),
                              next.value_or(bytes.size()),
                              ScanError{error.offset(), error.what()},
                              0,
                              {},
                              {}});
      visitor.skipped(lost.back());
      report.bytes_discarded += lost.back().end - lost.back().begin;
      if (!next) break;
      walker.resume_at(*next);
    }
  }
  report.chunks_recovered = visitor.chunks();
  report.messages_recovered = visitor.messages();
  report.last_log_time = visitor.last_log_time();
  report.output_size = visitor.finish();
  output.close();
  report.lost.assign(lost.begin(), lost.end());
  return report;
}

}  // namespace maglev::mcap
