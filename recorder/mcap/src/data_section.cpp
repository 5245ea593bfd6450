#include "data_section.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "maglev/mcap/crc32.hpp"

namespace maglev::mcap::detail {
namespace {

bool is_data_section_opcode(std::uint8_t opcode) {
  if (opcode >= 0x80) return true;  // application extensions
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kSchema:
    case Opcode::kChannel:
    case Opcode::kMessage:
    case Opcode::kAttachment:
    case Opcode::kChunk:
    case Opcode::kMessageIndex:
    case Opcode::kMetadata:
    case Opcode::kDataEnd:
      return true;
    default:
      return false;
  }
}

std::string record_name(std::uint8_t opcode) {
  return opcode >= 0x80 ? "extension (" + hex2(opcode) + ")" : std::string(opcode_name(opcode));
}

std::string article(const std::string& name) {
  const char first = name.front();
  const bool vowel =
      first == 'A' || first == 'E' || first == 'I' || first == 'O' || first == 'U' || first == 'e';
  return (vowel ? "an " : "a ") + name;
}

// Re-throws a problem found inside a chunk at the chunk's file offset, saying where inside.
[[noreturn]] void fail_in_chunk(std::uint64_t chunk_offset, std::uint64_t inner_offset,
                                const std::string& description) {
  fail(chunk_offset,
       "in Chunk, at uncompressed offset " + std::to_string(inner_offset) + ": " + description);
}

}  // namespace

Header DataSectionWalker::read_header() {
  const std::size_t size = file_.size();
  const std::size_t compared = std::min(size, kMagic.size());
  if (compared == 0 || std::memcmp(file_.data(), kMagic.data(), compared) != 0)
    fail(0, "not an MCAP file (bad magic)");
  if (size < kMagic.size())
    fail(0, "file ends inside the magic (needs 8 bytes, " + std::to_string(size) + " left)");

  const std::uint64_t offset = kMagic.size();
  const std::uint64_t left = size - offset;
  if (left < kRecordPrefixSize)
    fail(offset, "file ends inside the Header record (needs at least 9 bytes, " +
                     std::to_string(left) + " left)");
  const std::uint8_t opcode = file_[offset];
  if (opcode != static_cast<std::uint8_t>(Opcode::kHeader))
    fail(offset, "expected opcode 0x01 (Header), found " + describe_opcode(opcode));
  const auto length = load_le<std::uint64_t>(file_.data() + offset + 1);
  if (length > left - kRecordPrefixSize)
    fail(offset, "file ends inside a Header record (needs " +
                     std::to_string(kRecordPrefixSize + length) + " bytes, " +
                     std::to_string(left) + " left)");
  Header header = parse_header(file_.subspan(offset + kRecordPrefixSize, length), offset);
  progress_ = WalkProgress{};
  progress_.header_end = offset + kRecordPrefixSize + length;
  progress_.valid_end = progress_.header_end;
  data_crc_ = crc32(file_.first(progress_.header_end));
  return header;
}

void DataSectionWalker::walk(DataVisitor& visitor) {
  const std::uint64_t size = file_.size();
  std::uint64_t offset = progress_.valid_end;
  while (offset < size) {
    const std::uint64_t left = size - offset;
    if (left < kRecordPrefixSize)
      fail(offset,
           "file ends inside a record header (needs 9 bytes, " + std::to_string(left) + " left)");
    const std::uint8_t opcode = file_[offset];
    if (!is_data_section_opcode(opcode)) {
      const std::string_view name = opcode_name(opcode);
      fail(offset,
           "expected opcode 0x06 (Chunk) or 0x0F (DataEnd), found " + hex2(opcode) +
               (name == "unknown" ? std::string(" (not a record opcode)")
                                  : " (" + std::string(name) + ", not a data-section record)"));
    }
    const auto length = load_le<std::uint64_t>(file_.data() + offset + 1);
    if (length > left - kRecordPrefixSize)
      fail(offset, "file ends inside " + article(record_name(opcode)) + " record (needs " +
                       std::to_string(kRecordPrefixSize + length) + " bytes, " +
                       std::to_string(left) + " left)");
    const auto record = file_.subspan(offset, kRecordPrefixSize + length);
    const auto content = record.subspan(kRecordPrefixSize);
    const RecordRef ref{offset, record, false};
    const bool follows_chunk = offset == next_index_offset_;

    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kChunk:
        handle_chunk(offset, record, visitor);  // updates the CRC itself
        break;
      case Opcode::kMessageIndex: {
        const MessageIndexFields index = parse_message_index(content, offset);
        if (follows_chunk) {
          check_message_index(offset, index);
          next_index_offset_ = offset + record.size();
        }
        visitor.on_message_index(index.channel_id, ref);
        break;
      }
      case Opcode::kSchema:
        visitor.on_schema(parse_schema(content, offset), ref);
        break;
      case Opcode::kChannel: {
        const ChannelInfo channel = parse_channel(content, offset);
        known_channels_.set(channel.id);
        visitor.on_channel(channel, ref);
        break;
      }
      case Opcode::kMessage: {
        const MessageView message = parse_message(content, offset);
        if (!known_channels_.test(message.channel_id) &&
            !fallback_channels_.test(message.channel_id))
          fail(offset, "Message refers to channel " + std::to_string(message.channel_id) +
                           ", which has no Channel record before it");
        visitor.on_message(message, ref);
        break;
      }
      case Opcode::kMetadata: {
        const auto [name, values] = parse_metadata(content, offset);
        visitor.on_metadata(name, values, ref);
        break;
      }
      case Opcode::kAttachment:
        visitor.on_attachment(parse_attachment(content, offset), ref);
        break;
      case Opcode::kDataEnd: {
        const std::uint32_t stored = parse_data_end(content, offset);
        if (data_crc_known_ && stored != 0 && stored != data_crc_)
          fail(offset, "data section CRC mismatch (stored " + hex8(stored) + ", computed " +
                           hex8(data_crc_) + ")");
        progress_.reached_data_end = true;
        progress_.data_end_offset = offset;
        progress_.valid_end = offset + record.size();
        return;
      }
      default:
        visitor.on_extension(ref);
        break;
    }
    if (opcode != static_cast<std::uint8_t>(Opcode::kChunk)) {
      data_crc_ = crc32_update(data_crc_, record);
      if (opcode != static_cast<std::uint8_t>(Opcode::kMessageIndex)) next_index_offset_ = 0;
    }
    offset += record.size();
    progress_.valid_end = offset;
  }
}

void DataSectionWalker::handle_chunk(std::uint64_t offset, std::span<const std::uint8_t> record,
                                     DataVisitor& visitor) {
  const auto content = record.subspan(kRecordPrefixSize);
  const ChunkFields fields = parse_chunk(content, offset);
  const auto compression = parse_compression(fields.compression);
  if (!compression)
    fail(offset, "unsupported chunk compression '" + std::string(fields.compression) + "'");

  std::span<const std::uint8_t> records;
  if (*compression == Compression::kNone) {
    if (fields.records.size() != fields.uncompressed_size)
      fail(offset, "uncompressed chunk holds " + std::to_string(fields.records.size()) +
                       " bytes, its uncompressed_size says " +
                       std::to_string(fields.uncompressed_size));
    records = fields.records;  // straight from the mapping, no copy
  } else {
    const std::string error = decompressor_.decompress(*compression, fields.records,
                                                       fields.uncompressed_size, chunk_buffer_);
    if (!error.empty()) fail(offset, "cannot decompress Chunk: " + error);
    records = chunk_buffer_.span();
  }

  const std::uint32_t records_crc = crc32(records);
  if (fields.uncompressed_crc != 0 && records_crc != fields.uncompressed_crc)
    fail(offset, "chunk CRC mismatch (stored " + hex8(fields.uncompressed_crc) + ", computed " +
                     hex8(records_crc) + ")");

  const std::uint64_t message_count = validate_chunk_records(offset, records, fields);

  // Data-section CRC: for an uncompressed chunk the records were just CRCed, so splice that in
  // instead of reading the bytes a second time.
  if (*compression == Compression::kNone) {
    const std::size_t records_begin = kRecordPrefixSize + fields.records_position;
    data_crc_ = crc32_update(data_crc_, record.first(records_begin));
    data_crc_ = crc32_combine(data_crc_, records_crc, records.size());
    data_crc_ = crc32_update(data_crc_, record.subspan(records_begin + records.size()));
  } else {
    data_crc_ = crc32_update(data_crc_, record);
  }

  const ChunkEvent event{offset, record, &fields, records, message_count};
  visitor.on_chunk_begin(event);
  deliver_chunk_records(records, visitor);
  visitor.on_chunk_end(event);
  indexed_records_ = records;
  next_index_offset_ = offset + record.size();
}

std::uint64_t DataSectionWalker::validate_chunk_records(std::uint64_t chunk_offset,
                                                        std::span<const std::uint8_t> records,
                                                        const ChunkFields& fields) {
  std::uint64_t message_count = 0;
  // Channels the chunk declares count only once the whole chunk has checked out: a rejected
  // chunk's channels are not in any output, so later messages on them must fail.
  known_in_chunk_ = known_channels_;
  std::uint64_t earliest = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t latest = 0;
  std::size_t position = 0;
  while (position < records.size()) {
    const std::size_t left = records.size() - position;
    if (left < kRecordPrefixSize)
      fail_in_chunk(chunk_offset, position, "record header cut off by the end of the chunk");
    const std::uint8_t opcode = records[position];
    const auto length = load_le<std::uint64_t>(records.data() + position + 1);
    if (length > left - kRecordPrefixSize)
      fail_in_chunk(chunk_offset, position,
                    record_name(opcode) + " record of " +
                        std::to_string(kRecordPrefixSize + length) + " bytes overruns the chunk (" +
                        std::to_string(left) + " left)");
    const auto content = records.subspan(position + kRecordPrefixSize, length);
    try {
      switch (static_cast<Opcode>(opcode)) {
        case Opcode::kMessage: {
          const MessageView message = parse_message(content, chunk_offset);
          if (!known_in_chunk_.test(message.channel_id) &&
              !fallback_channels_.test(message.channel_id))
            fail(chunk_offset, "Message refers to channel " + std::to_string(message.channel_id) +
                                   ", which has no Channel record before it");
          ++message_count;
          earliest = std::min(earliest, message.log_time);
          latest = std::max(latest, message.log_time);
          break;
        }
        case Opcode::kSchema:
          parse_schema(content, chunk_offset);
          break;
        case Opcode::kChannel:
          known_in_chunk_.set(parse_channel(content, chunk_offset).id);
          break;
        default:
          if (opcode < 0x80)
            fail(chunk_offset, "unexpected opcode " + describe_opcode(opcode) +
                                   " (a chunk holds only Schema, Channel and Message records)");
          break;
      }
    } catch (const McapError& error) {
      if (error.description().rfind("in Chunk", 0) == 0) throw;
      fail_in_chunk(chunk_offset, position, error.description());
    }
    position += kRecordPrefixSize + static_cast<std::size_t>(length);
  }
  if (message_count != 0 &&
      (fields.message_start_time != earliest || fields.message_end_time != latest))
    fail(chunk_offset, "chunk time range [" + std::to_string(fields.message_start_time) + ", " +
                           std::to_string(fields.message_end_time) +
                           "] does not match its messages [" + std::to_string(earliest) + ", " +
                           std::to_string(latest) + "]");
  known_channels_ = known_in_chunk_;
  return message_count;
}

void DataSectionWalker::deliver_chunk_records(std::span<const std::uint8_t> records,
                                              DataVisitor& visitor) {
  // Already validated: framing and field sizes are known to be in bounds.
  std::size_t position = 0;
  while (position < records.size()) {
    const std::uint8_t opcode = records[position];
    const auto length =
        static_cast<std::size_t>(load_le<std::uint64_t>(records.data() + position + 1));
    const auto record = records.subspan(position, kRecordPrefixSize + length);
    const auto content = record.subspan(kRecordPrefixSize);
    const RecordRef ref{position, record, true};
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kMessage:
        visitor.on_message(parse_message_unchecked(content), ref);
        break;
      case Opcode::kSchema:
        visitor.on_schema(parse_schema(content, 0), ref);
        break;
      case Opcode::kChannel:
        visitor.on_channel(parse_channel(content, 0), ref);
        break;
      default:
        visitor.on_extension(ref);
        break;
    }
    position += record.size();
  }
}

void DataSectionWalker::check_message_index(std::uint64_t offset, const MessageIndexFields& index) {
  const std::size_t count = index.entries.size() / sizeof(MessageIndexEntry);
  for (std::size_t i = 0; i < count; ++i) {
    const auto* const entry = index.entries.data() + i * sizeof(MessageIndexEntry);
    const auto log_time = load_le<std::uint64_t>(entry);
    const auto message_offset = load_le<std::uint64_t>(entry + 8);
    const std::size_t size = indexed_records_.size();
    bool ok = message_offset < size &&
              size - message_offset >= kRecordPrefixSize + kMessageFieldsSize &&
              indexed_records_[message_offset] == static_cast<std::uint8_t>(Opcode::kMessage);
    if (ok) {
      const auto start = static_cast<std::size_t>(message_offset);
      const auto length = load_le<std::uint64_t>(indexed_records_.data() + start + 1);
      ok = length >= kMessageFieldsSize && length <= size - start - kRecordPrefixSize;
      if (ok) {
        const MessageView message = parse_message_unchecked(
            indexed_records_.subspan(start + kRecordPrefixSize, static_cast<std::size_t>(length)));
        ok = message.channel_id == index.channel_id && message.log_time == log_time;
      }
    }
    if (!ok)
      fail(offset, "MessageIndex for channel " + std::to_string(index.channel_id) + ": entry " +
                       std::to_string(i) + " (log_time " + std::to_string(log_time) + ", offset " +
                       std::to_string(message_offset) +
                       ") does not point at such a Message in the preceding chunk");
  }
}

bool DataSectionWalker::chunk_checks_out(std::uint64_t offset,
                                         std::span<const std::uint8_t> record) {
  try {
    const ChunkFields fields = parse_chunk(record.subspan(kRecordPrefixSize), offset);
    const auto compression = parse_compression(fields.compression);
    if (!compression || fields.uncompressed_crc == 0) return false;  // no evidence
    std::span<const std::uint8_t> records = fields.records;
    if (*compression != Compression::kNone) {
      if (!decompressor_
               .decompress(*compression, fields.records, fields.uncompressed_size, chunk_buffer_)
               .empty())
        return false;
      records = chunk_buffer_.span();
    } else if (records.size() != fields.uncompressed_size) {
      return false;
    }
    return crc32(records) == fields.uncompressed_crc;
  } catch (const McapError&) {
    return false;
  }
}

bool DataSectionWalker::leads_to_valid_data(std::uint64_t offset) {
  // A chain this long of records without a CRC of their own is not evidence enough.
  constexpr int kMaxChain = 64;
  const std::uint64_t size = file_.size();
  for (int step = 0; step < kMaxChain; ++step) {
    if (size - offset < kRecordPrefixSize || offset > size) return false;
    const std::uint8_t opcode = file_[offset];
    if (!is_data_section_opcode(opcode)) return false;
    const auto length = load_le<std::uint64_t>(file_.data() + offset + 1);
    if (length > size - offset - kRecordPrefixSize) return false;
    const auto record = file_.subspan(offset, kRecordPrefixSize + length);
    const auto content = record.subspan(kRecordPrefixSize);
    try {
      switch (static_cast<Opcode>(opcode)) {
        case Opcode::kChunk:
          return chunk_checks_out(offset, record);
        case Opcode::kDataEnd:
          return length == 4;
        case Opcode::kMessageIndex:
          parse_message_index(content, offset);
          break;
        case Opcode::kMetadata:
          parse_metadata(content, offset);
          break;
        case Opcode::kAttachment:
          parse_attachment(content, offset);  // verifies its CRC
          break;
        default:  // Schema, Channel, Message, extensions: what a chunk's inside looks like
          if (step == 0) return false;
          if (opcode == static_cast<std::uint8_t>(Opcode::kSchema)) parse_schema(content, offset);
          if (opcode == static_cast<std::uint8_t>(Opcode::kChannel)) parse_channel(content, offset);
          if (opcode == static_cast<std::uint8_t>(Opcode::kMessage)) parse_message(content, offset);
          break;
      }
    } catch (const McapError&) {
      return false;
    }
    offset += record.size();
  }
  return false;
}

std::optional<std::uint64_t> DataSectionWalker::find_resync_point(std::uint64_t damage_offset) {
  const std::uint64_t size = file_.size();
  if (damage_offset >= size) return std::nullopt;
  // The damaged record's own length, when it is believable, says where the next one starts.
  if (size - damage_offset >= kRecordPrefixSize) {
    const auto length = load_le<std::uint64_t>(file_.data() + damage_offset + 1);
    if (length <= size - damage_offset - kRecordPrefixSize) {
      const std::uint64_t next = damage_offset + kRecordPrefixSize + length;
      if (next < size && leads_to_valid_data(next)) return next;
    }
  }
  for (std::uint64_t offset = damage_offset + 1; offset + kRecordPrefixSize <= size; ++offset) {
    switch (static_cast<Opcode>(file_[offset])) {
      case Opcode::kChunk:
      case Opcode::kMessageIndex:
      case Opcode::kMetadata:
      case Opcode::kAttachment:
      case Opcode::kDataEnd:
        if (leads_to_valid_data(offset)) return offset;
        break;
      default:
        break;
    }
  }
  return std::nullopt;
}

void DataSectionWalker::resume_at(std::uint64_t offset) {
  progress_.valid_end = offset;
  progress_.reached_data_end = false;
  next_index_offset_ = 0;
  data_crc_known_ = false;
}

}  // namespace maglev::mcap::detail
