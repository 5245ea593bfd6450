#pragma once
// Serialization and bounds-checked parsing of MCAP record contents (spec "Records" and
// "Serialization"). Parsers take a record's content (after opcode and length) and the file
// offset of the record for error messages; fields past those the spec defines are ignored,
// as the spec requires for forward compatibility.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "byte_buffer.hpp"
#include "maglev/mcap/types.hpp"

namespace maglev::mcap::detail {

inline constexpr std::size_t kRecordPrefixSize = 1 + 8;  // opcode + uint64 content length
inline constexpr std::size_t kMessageFieldsSize = 2 + 4 + 8 + 8;
inline constexpr std::size_t kFooterRecordSize = kRecordPrefixSize + 8 + 8 + 4;
inline constexpr std::size_t kDataEndRecordSize = kRecordPrefixSize + 4;

[[noreturn]] void fail(std::uint64_t offset, const std::string& message);
std::string hex8(std::uint32_t value);  // "0x0000abcd"
std::string hex2(std::uint8_t value);   // "0x3a"
// "0x06 (Chunk)"
std::string describe_opcode(std::uint8_t opcode);

// ---- writing ----

// Writes the opcode and a placeholder length; end_record() fills the length in.
inline std::size_t begin_record(ByteBuffer& out, Opcode opcode) {
  const std::size_t start = out.size();
  out.put_u8(static_cast<std::uint8_t>(opcode));
  out.put_u64(0);
  return start;
}
inline void end_record(ByteBuffer& out, std::size_t start) {
  out.patch<std::uint64_t>(start + 1, out.size() - start - kRecordPrefixSize);
}

void put_string_map(ByteBuffer& out, const KeyValueMap& map);
void append_header(ByteBuffer& out, const Header& header);
void append_schema(ByteBuffer& out, const SchemaInfo& schema);
void append_channel(ByteBuffer& out, const ChannelInfo& channel);
void append_statistics(ByteBuffer& out, const Statistics& statistics);
void append_chunk_index(ByteBuffer& out, const ChunkIndex& index);
void append_metadata(ByteBuffer& out, std::string_view name, const KeyValueMap& values);
void append_metadata_index(ByteBuffer& out, const MetadataIndex& index);
void append_attachment_index(ByteBuffer& out, const AttachmentIndex& index);
void append_summary_offset(ByteBuffer& out, Opcode group, std::uint64_t start,
                           std::uint64_t length);
void append_data_end(ByteBuffer& out, std::uint32_t data_section_crc);
void append_footer(ByteBuffer& out, std::uint64_t summary_start, std::uint64_t summary_offset_start,
                   std::uint32_t summary_crc);
// Everything of a Chunk record before the compressed bytes (which follow it directly).
void append_chunk_prefix(ByteBuffer& out, std::uint64_t message_start_time,
                         std::uint64_t message_end_time, std::uint64_t uncompressed_size,
                         std::uint32_t uncompressed_crc, std::string_view compression,
                         std::uint64_t compressed_size);

// One entry of a MessageIndex record: Tuple<Timestamp, uint64 offset in the chunk records>.
struct MessageIndexEntry {
  std::uint64_t log_time;
  std::uint64_t offset;
};
static_assert(sizeof(MessageIndexEntry) == 16, "serialized by memcpy");
void append_message_index(ByteBuffer& out, std::uint16_t channel_id,
                          std::span<const MessageIndexEntry> entries);

// ---- parsing ----

// Sequential bounds-checked reads of one record's fields.
class FieldReader {
 public:
  FieldReader(std::span<const std::uint8_t> content, std::uint64_t record_offset,
              std::string_view record_name)
      : content_(content), record_offset_(record_offset), record_name_(record_name) {}

  std::uint8_t u8(std::string_view field) { return load_le<std::uint8_t>(take(1, field)); }
  std::uint16_t u16(std::string_view field) { return load_le<std::uint16_t>(take(2, field)); }
  std::uint32_t u32(std::string_view field) { return load_le<std::uint32_t>(take(4, field)); }
  std::uint64_t u64(std::string_view field) { return load_le<std::uint64_t>(take(8, field)); }
  std::string_view string(std::string_view field);
  std::span<const std::uint8_t> bytes_u32(std::string_view field);  // uint32 length-prefixed
  std::span<const std::uint8_t> bytes_u64(std::string_view field);  // uint64 length-prefixed
  KeyValueMap string_map(std::string_view field);
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(std::string_view field);
  std::span<const std::uint8_t> rest() {
    const auto rest = content_.subspan(position_);
    position_ = content_.size();
    return rest;
  }
  std::size_t position() const noexcept { return position_; }

 private:
  const std::uint8_t* take(std::uint64_t count, std::string_view field);
  [[noreturn]] void overrun(std::string_view field) const;

  std::span<const std::uint8_t> content_;
  std::size_t position_ = 0;
  std::uint64_t record_offset_;
  std::string_view record_name_;
};

Header parse_header(std::span<const std::uint8_t> content, std::uint64_t offset);
SchemaInfo parse_schema(std::span<const std::uint8_t> content, std::uint64_t offset);
ChannelInfo parse_channel(std::span<const std::uint8_t> content, std::uint64_t offset);

// Hot path: no allocation; `content` must hold at least kMessageFieldsSize bytes.
inline MessageView parse_message_unchecked(std::span<const std::uint8_t> content) noexcept {
  const std::uint8_t* const p = content.data();
  return MessageView{load_le<std::uint16_t>(p), load_le<std::uint32_t>(p + 2),
                     load_le<std::uint64_t>(p + 6), load_le<std::uint64_t>(p + 14),
                     content.subspan(kMessageFieldsSize)};
}
MessageView parse_message(std::span<const std::uint8_t> content, std::uint64_t offset);

struct ChunkFields {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string_view compression;
  std::span<const std::uint8_t> records;  // compressed as stored
  std::size_t records_position = 0;       // offset of `records` within the content
};
ChunkFields parse_chunk(std::span<const std::uint8_t> content, std::uint64_t offset);

struct MessageIndexFields {
  std::uint16_t channel_id = 0;
  std::span<const std::uint8_t> entries;  // 16 bytes each
};
MessageIndexFields parse_message_index(std::span<const std::uint8_t> content, std::uint64_t offset);

ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content, std::uint64_t offset);
Statistics parse_statistics(std::span<const std::uint8_t> content, std::uint64_t offset);
std::pair<std::string, KeyValueMap> parse_metadata(std::span<const std::uint8_t> content,
                                                   std::uint64_t offset);
MetadataIndex parse_metadata_index(std::span<const std::uint8_t> content, std::uint64_t offset);
AttachmentIndex parse_attachment_index(std::span<const std::uint8_t> content, std::uint64_t offset);

struct AttachmentFields {
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::string_view name;
  std::string_view media_type;
  std::uint64_t data_size = 0;
};
// Also verifies the attachment's CRC (when non-zero).
AttachmentFields parse_attachment(std::span<const std::uint8_t> content, std::uint64_t offset);

struct SummaryOffsetFields {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};
SummaryOffsetFields parse_summary_offset(std::span<const std::uint8_t> content,
                                         std::uint64_t offset);

std::uint32_t parse_data_end(std::span<const std::uint8_t> content, std::uint64_t offset);

struct FooterFields {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
FooterFields parse_footer(std::span<const std::uint8_t> content, std::uint64_t offset);

}  // namespace maglev::mcap::detail
