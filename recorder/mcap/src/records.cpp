#include "records.hpp"

#include <array>
#include <cstring>

#include "maglev/mcap/crc32.hpp"

namespace maglev::mcap::detail {

void fail(std::uint64_t offset, const std::string& message) {
  throw McapError(offset, message);
}

namespace {
std::string to_hex(std::uint64_t value, int digits) {
  static constexpr std::array<char, 16> kDigits = {'0', '1', '2', '3', '4', '5', '6', '7',
                                                   '8', '9', 'a', 'b', 'c', 'd', 'e', 'f'};
  std::string text = "0x";
  for (int shift = (digits - 1) * 4; shift >= 0; shift -= 4)
    text += kDigits[(value >> shift) & 0xFu];
  return text;
}
}  // namespace

std::string hex8(std::uint32_t value) {
  return to_hex(value, 8);
}
std::string hex2(std::uint8_t value) {
  return to_hex(value, 2);
}
std::string describe_opcode(std::uint8_t opcode) {
  return hex2(opcode) + " (" + std::string(opcode_name(opcode)) + ")";
}

// ---- writing ----

void put_string_map(ByteBuffer& out, const KeyValueMap& map) {
  const std::size_t length_position = out.size();
  out.put_u32(0);
  for (const auto& [key, value] : map) {
    out.put_string(key);
    out.put_string(value);
  }
  out.patch<std::uint32_t>(length_position,
                           static_cast<std::uint32_t>(out.size() - length_position - 4));
}

namespace {
void put_u16_u64_map(ByteBuffer& out, const std::map<std::uint16_t, std::uint64_t>& map) {
  out.put_u32(static_cast<std::uint32_t>(map.size() * (2 + 8)));
  for (const auto& [key, value] : map) {
    out.put_u16(key);
    out.put_u64(value);
  }
}
}  // namespace

void append_header(ByteBuffer& out, const Header& header) {
  const std::size_t start = begin_record(out, Opcode::kHeader);
  out.put_string(header.profile);
  out.put_string(header.library);
  end_record(out, start);
}

void append_schema(ByteBuffer& out, const SchemaInfo& schema) {
  const std::size_t start = begin_record(out, Opcode::kSchema);
  out.put_u16(schema.id);
  out.put_string(schema.name);
  out.put_string(schema.encoding);
  out.put_u32(static_cast<std::uint32_t>(schema.data.size()));
  out.append(schema.data);
  end_record(out, start);
}

void append_channel(ByteBuffer& out, const ChannelInfo& channel) {
  const std::size_t start = begin_record(out, Opcode::kChannel);
  out.put_u16(channel.id);
  out.put_u16(channel.schema_id);
  out.put_string(channel.topic);
  out.put_string(channel.message_encoding);
  put_string_map(out, channel.metadata);
  end_record(out, start);
}

void append_statistics(ByteBuffer& out, const Statistics& statistics) {
  const std::size_t start = begin_record(out, Opcode::kStatistics);
  out.put_u64(statistics.message_count);
  out.put_u16(statistics.schema_count);
  out.put_u32(statistics.channel_count);
  out.put_u32(statistics.attachment_count);
  out.put_u32(statistics.metadata_count);
  out.put_u32(statistics.chunk_count);
  out.put_u64(statistics.message_start_time);
  out.put_u64(statistics.message_end_time);
  put_u16_u64_map(out, statistics.channel_message_counts);
  end_record(out, start);
}

void append_chunk_index(ByteBuffer& out, const ChunkIndex& index) {
  const std::size_t start = begin_record(out, Opcode::kChunkIndex);
  out.put_u64(index.message_start_time);
  out.put_u64(index.message_end_time);
  out.put_u64(index.chunk_start_offset);
  out.put_u64(index.chunk_length);
  put_u16_u64_map(out, index.message_index_offsets);
  out.put_u64(index.message_index_length);
  out.put_string(index.compression);
  out.put_u64(index.compressed_size);
  out.put_u64(index.uncompressed_size);
  end_record(out, start);
}

void append_metadata(ByteBuffer& out, std::string_view name, const KeyValueMap& values) {
  const std::size_t start = begin_record(out, Opcode::kMetadata);
  out.put_string(name);
  put_string_map(out, values);
  end_record(out, start);
}

void append_metadata_index(ByteBuffer& out, const MetadataIndex& index) {
  const std::size_t start = begin_record(out, Opcode::kMetadataIndex);
  out.put_u64(index.offset);
  out.put_u64(index.length);
  out.put_string(index.name);
  end_record(out, start);
}

void append_attachment_index(ByteBuffer& out, const AttachmentIndex& index) {
  const std::size_t start = begin_record(out, Opcode::kAttachmentIndex);
  out.put_u64(index.offset);
  out.put_u64(index.length);
  out.put_u64(index.log_time);
  out.put_u64(index.create_time);
  out.put_u64(index.data_size);
  out.put_string(index.name);
  out.put_string(index.media_type);
  end_record(out, start);
}

void append_summary_offset(ByteBuffer& out, Opcode group, std::uint64_t start_offset,
                           std::uint64_t length) {
  const std::size_t start = begin_record(out, Opcode::kSummaryOffset);
  out.put_u8(static_cast<std::uint8_t>(group));
  out.put_u64(start_offset);
  out.put_u64(length);
  end_record(out, start);
}

void append_data_end(ByteBuffer& out, std::uint32_t data_section_crc) {
  const std::size_t start = begin_record(out, Opcode::kDataEnd);
  out.put_u32(data_section_crc);
  end_record(out, start);
}

void append_footer(ByteBuffer& out, std::uint64_t summary_start, std::uint64_t summary_offset_start,
                   std::uint32_t summary_crc) {
  const std::size_t start = begin_record(out, Opcode::kFooter);
  out.put_u64(summary_start);
  out.put_u64(summary_offset_start);
  out.put_u32(summary_crc);
  end_record(out, start);
}

void append_chunk_prefix(ByteBuffer& out, std::uint64_t message_start_time,
                         std::uint64_t message_end_time, std::uint64_t uncompressed_size,
                         std::uint32_t uncompressed_crc, std::string_view compression,
                         std::uint64_t compressed_size) {
  out.put_u8(static_cast<std::uint8_t>(Opcode::kChunk));
  out.put_u64(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + compressed_size);
  out.put_u64(message_start_time);
  out.put_u64(message_end_time);
  out.put_u64(uncompressed_size);
  out.put_u32(uncompressed_crc);
  out.put_string(compression);
  out.put_u64(compressed_size);
}

void append_message_index(ByteBuffer& out, std::uint16_t channel_id,
                          std::span<const MessageIndexEntry> entries) {
  const std::size_t bytes = entries.size() * sizeof(MessageIndexEntry);
  std::uint8_t* p = out.extend(kRecordPrefixSize + 2 + 4 + bytes);
  *p = static_cast<std::uint8_t>(Opcode::kMessageIndex);
  store_le<std::uint64_t>(p + 1, 2 + 4 + bytes);
  store_le<std::uint16_t>(p + 9, channel_id);
  store_le<std::uint32_t>(p + 11, static_cast<std::uint32_t>(bytes));
  if (bytes != 0) std::memcpy(p + 15, entries.data(), bytes);  // two little-endian u64s each
}

// ---- parsing ----

const std::uint8_t* FieldReader::take(std::uint64_t count, std::string_view field) {
  if (count > content_.size() - position_) overrun(field);
  const std::uint8_t* const p = content_.data() + position_;
  position_ += static_cast<std::size_t>(count);
  return p;
}

void FieldReader::overrun(std::string_view field) const {
  fail(record_offset_, "malformed " + std::string(record_name_) + " record: field '" +
                           std::string(field) + "' runs past the end of the record");
}

std::string_view FieldReader::string(std::string_view field) {
  const std::uint32_t length = u32(field);
  const std::uint8_t* const p = take(length, field);
  return {reinterpret_cast<const char*>(p), length};
}

std::span<const std::uint8_t> FieldReader::bytes_u32(std::string_view field) {
  const std::uint32_t length = u32(field);
  return {take(length, field), length};
}

std::span<const std::uint8_t> FieldReader::bytes_u64(std::string_view field) {
  const std::uint64_t length = u64(field);
  const std::uint8_t* const p = take(length, field);
  return {p, static_cast<std::size_t>(length)};
}

KeyValueMap FieldReader::string_map(std::string_view field) {
  FieldReader entries(bytes_u32(field), record_offset_, record_name_);
  KeyValueMap map;
  while (entries.position() < entries.content_.size()) {
    std::string key(entries.string(field));
    map.insert_or_assign(std::move(key), std::string(entries.string(field)));
  }
  return map;
}

std::map<std::uint16_t, std::uint64_t> FieldReader::u16_u64_map(std::string_view field) {
  FieldReader entries(bytes_u32(field), record_offset_, record_name_);
  std::map<std::uint16_t, std::uint64_t> map;
  while (entries.position() < entries.content_.size()) {
    const std::uint16_t key = entries.u16(field);
    map.insert_or_assign(key, entries.u64(field));
  }
  return map;
}

Header parse_header(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Header");
  Header header;
  header.profile = fields.string("profile");
  header.library = fields.string("library");
  return header;
}

SchemaInfo parse_schema(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Schema");
  SchemaInfo schema;
  schema.id = fields.u16("id");
  schema.name = fields.string("name");
  schema.encoding = fields.string("encoding");
  const auto data = fields.bytes_u32("data");
  schema.data.assign(data.begin(), data.end());
  return schema;
}

ChannelInfo parse_channel(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Channel");
  ChannelInfo channel;
  channel.id = fields.u16("id");
  channel.schema_id = fields.u16("schema_id");
  channel.topic = fields.string("topic");
  channel.message_encoding = fields.string("message_encoding");
  channel.metadata = fields.string_map("metadata");
  return channel;
}

MessageView parse_message(std::span<const std::uint8_t> content, std::uint64_t offset) {
  if (content.size() < kMessageFieldsSize)
    fail(offset, "malformed Message record: " + std::to_string(content.size()) +
                     " bytes, shorter than its fixed fields (22 bytes)");
  return parse_message_unchecked(content);
}

ChunkFields parse_chunk(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Chunk");
  ChunkFields chunk;
  chunk.message_start_time = fields.u64("message_start_time");
  chunk.message_end_time = fields.u64("message_end_time");
  chunk.uncompressed_size = fields.u64("uncompressed_size");
  chunk.uncompressed_crc = fields.u32("uncompressed_crc");
  chunk.compression = fields.string("compression");
  chunk.records_position = fields.position() + 8;
  chunk.records = fields.bytes_u64("records");
  return chunk;
}

MessageIndexFields parse_message_index(std::span<const std::uint8_t> content,
                                       std::uint64_t offset) {
  FieldReader fields(content, offset, "MessageIndex");
  MessageIndexFields index;
  index.channel_id = fields.u16("channel_id");
  index.entries = fields.bytes_u32("records");
  if (index.entries.size() % sizeof(MessageIndexEntry) != 0)
    fail(offset, "malformed MessageIndex record: records array of " +
                     std::to_string(index.entries.size()) + " bytes is not a multiple of 16");
  return index;
}

ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "ChunkIndex");
  ChunkIndex index;
  index.message_start_time = fields.u64("message_start_time");
  index.message_end_time = fields.u64("message_end_time");
  index.chunk_start_offset = fields.u64("chunk_start_offset");
  index.chunk_length = fields.u64("chunk_length");
  index.message_index_offsets = fields.u16_u64_map("message_index_offsets");
  index.message_index_length = fields.u64("message_index_length");
  index.compression = fields.string("compression");
  index.compressed_size = fields.u64("compressed_size");
  index.uncompressed_size = fields.u64("uncompressed_size");
  return index;
}

Statistics parse_statistics(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Statistics");
  Statistics statistics;
  statistics.message_count = fields.u64("message_count");
  statistics.schema_count = fields.u16("schema_count");
  statistics.channel_count = fields.u32("channel_count");
  statistics.attachment_count = fields.u32("attachment_count");
  statistics.metadata_count = fields.u32("metadata_count");
  statistics.chunk_count = fields.u32("chunk_count");
  statistics.message_start_time = fields.u64("message_start_time");
  statistics.message_end_time = fields.u64("message_end_time");
  statistics.channel_message_counts = fields.u16_u64_map("channel_message_counts");
  return statistics;
}

std::pair<std::string, KeyValueMap> parse_metadata(std::span<const std::uint8_t> content,
                                                   std::uint64_t offset) {
  FieldReader fields(content, offset, "Metadata");
  std::string name(fields.string("name"));
  return {std::move(name), fields.string_map("metadata")};
}

MetadataIndex parse_metadata_index(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "MetadataIndex");
  MetadataIndex index;
  index.offset = fields.u64("offset");
  index.length = fields.u64("length");
  index.name = fields.string("name");
  return index;
}

AttachmentIndex parse_attachment_index(std::span<const std::uint8_t> content,
                                       std::uint64_t offset) {
  FieldReader fields(content, offset, "AttachmentIndex");
  AttachmentIndex index;
  index.offset = fields.u64("offset");
  index.length = fields.u64("length");
  index.log_time = fields.u64("log_time");
  index.create_time = fields.u64("create_time");
  index.data_size = fields.u64("data_size");
  index.name = fields.string("name");
  index.media_type = fields.string("media_type");
  return index;
}

AttachmentFields parse_attachment(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Attachment");
  AttachmentFields attachment;
  attachment.log_time = fields.u64("log_time");
  attachment.create_time = fields.u64("create_time");
  attachment.name = fields.string("name");
  attachment.media_type = fields.string("media_type");
  attachment.data_size = fields.bytes_u64("data").size();
  const std::size_t covered = fields.position();
  const std::uint32_t stored = fields.u32("crc");
  if (stored != 0) {
    const std::uint32_t computed = crc32(content.first(covered));
    if (computed != stored)
      fail(offset, "attachment CRC mismatch (stored " + hex8(stored) + ", computed " +
                       hex8(computed) + ")");
  }
  return attachment;
}

SummaryOffsetFields parse_summary_offset(std::span<const std::uint8_t> content,
                                         std::uint64_t offset) {
  FieldReader fields(content, offset, "SummaryOffset");
  SummaryOffsetFields summary_offset;
  summary_offset.group_opcode = fields.u8("group_opcode");
  summary_offset.group_start = fields.u64("group_start");
  summary_offset.group_length = fields.u64("group_length");
  return summary_offset;
}

std::uint32_t parse_data_end(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "DataEnd");
  return fields.u32("data_section_crc");
}

FooterFields parse_footer(std::span<const std::uint8_t> content, std::uint64_t offset) {
  FieldReader fields(content, offset, "Footer");
  FooterFields footer;
  footer.summary_start = fields.u64("summary_start");
  footer.summary_offset_start = fields.u64("summary_offset_start");
  footer.summary_crc = fields.u32("summary_crc");
  return footer;
}

}  // namespace maglev::mcap::detail
