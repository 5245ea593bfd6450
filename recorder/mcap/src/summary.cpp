#include "summary.hpp"

#include <cstring>

#include "maglev/mcap/crc32.hpp"
#include "records.hpp"

namespace maglev::mcap::detail {

void append_data_end_and_summary(ByteBuffer& out, std::uint64_t data_end_offset,
                                 std::uint32_t data_section_crc, const SummaryContent& content) {
  append_data_end(out, data_section_crc);
  const std::size_t summary_position = out.size();

  struct Group {
    Opcode opcode;
    std::size_t start;
    std::size_t length;
  };
  std::vector<Group> groups;
  const auto add_group = [&](Opcode opcode, std::size_t start) {
    if (out.size() > start) groups.push_back({opcode, start, out.size() - start});
  };

  std::size_t start = out.size();
  for (const auto& schema : content.schemas) append_schema(out, schema);
  add_group(Opcode::kSchema, start);
  start = out.size();
  for (const auto& channel : content.channels) append_channel(out, channel);
  add_group(Opcode::kChannel, start);
  start = out.size();
  append_statistics(out, content.statistics);
  add_group(Opcode::kStatistics, start);
  start = out.size();
  for (const auto& index : content.metadata_indexes) append_metadata_index(out, index);
  add_group(Opcode::kMetadataIndex, start);
  start = out.size();
  for (const auto& index : content.attachment_indexes) append_attachment_index(out, index);
  add_group(Opcode::kAttachmentIndex, start);
  start = out.size();
  for (const auto& index : content.chunk_indexes) append_chunk_index(out, index);
  add_group(Opcode::kChunkIndex, start);

  const std::uint64_t summary_offset_start = data_end_offset + out.size();
  for (const Group& group : groups)
    append_summary_offset(out, group.opcode, data_end_offset + group.start, group.length);

  append_footer(out, data_end_offset + summary_position, summary_offset_start, 0);
  // The summary CRC covers the summary, the summary offsets and the footer up to (not
  // including) its summary_crc field.
  const std::size_t crc_position = out.size() - 4;
  const std::uint32_t summary_crc =
      crc32(out.span().subspan(summary_position, crc_position - summary_position));
  out.patch<std::uint32_t>(crc_position, summary_crc);
  out.append(kMagic);
}

namespace {

struct RecordHeader {
  std::uint8_t opcode;
  std::span<const std::uint8_t> content;
  std::uint64_t size;  // whole record
};

// Framing of one record that must lie within [offset, end).
RecordHeader record_at(std::span<const std::uint8_t> file, std::uint64_t offset, std::uint64_t end,
                       const char* where) {
  if (offset > end || end - offset < kRecordPrefixSize)
    fail(offset, std::string("record header runs past the end of the ") + where);
  const std::uint8_t opcode = file[offset];
  const auto length = load_le<std::uint64_t>(file.data() + offset + 1);
  if (length > end - offset - kRecordPrefixSize)
    fail(offset, describe_opcode(opcode) + " record runs past the end of the " + where);
  return {opcode, file.subspan(offset + kRecordPrefixSize, length), kRecordPrefixSize + length};
}

SummaryData parse_summary(std::span<const std::uint8_t> file, std::uint64_t header_end,
                          const FooterFields& footer, std::uint64_t footer_offset) {
  const std::uint64_t summary_start = footer.summary_start;
  if (summary_start < header_end + kDataEndRecordSize || summary_start > footer_offset)
    fail(footer_offset, "footer summary_start " + std::to_string(summary_start) +
                            " is outside the file's summary area");
  const std::uint64_t summary_end =
      footer.summary_offset_start == 0 ? footer_offset : footer.summary_offset_start;
  if (summary_end < summary_start || summary_end > footer_offset)
    fail(footer_offset, "footer summary_offset_start " +
                            std::to_string(footer.summary_offset_start) + " is out of range");

  const std::uint64_t data_end_offset = summary_start - kDataEndRecordSize;
  if (file[data_end_offset] != static_cast<std::uint8_t>(Opcode::kDataEnd) ||
      load_le<std::uint64_t>(file.data() + data_end_offset + 1) != 4)
    fail(data_end_offset, "no DataEnd record right before the summary");

  if (footer.summary_crc != 0) {
    // From the summary start through the footer's summary_offset_start field.
    const std::uint64_t covered_end = footer_offset + kRecordPrefixSize + 8 + 8;
    const std::uint32_t computed = crc32(file.subspan(summary_start, covered_end - summary_start));
    if (computed != footer.summary_crc)
      fail(summary_start, "summary CRC mismatch (stored " + hex8(footer.summary_crc) +
                              ", computed " + hex8(computed) + ")");
  }

  SummaryData summary;
  for (std::uint64_t offset = summary_start; offset < summary_end;) {
    const RecordHeader record = record_at(file, offset, summary_end, "summary section");
    switch (static_cast<Opcode>(record.opcode)) {
      case Opcode::kSchema: {
        SchemaInfo schema = parse_schema(record.content, offset);
        if (schema.id != 0) summary.schemas.insert_or_assign(schema.id, std::move(schema));
        break;
      }
      case Opcode::kChannel: {
        ChannelInfo channel = parse_channel(record.content, offset);
        summary.channels.insert_or_assign(channel.id, std::move(channel));
        break;
      }
      case Opcode::kStatistics:
        summary.statistics = parse_statistics(record.content, offset);
        break;
      case Opcode::kChunkIndex: {
        ChunkIndex index = parse_chunk_index(record.content, offset);
        if (index.chunk_start_offset < header_end || index.chunk_length < kRecordPrefixSize ||
            index.chunk_start_offset > data_end_offset ||
            index.chunk_length > data_end_offset - index.chunk_start_offset ||
            file[index.chunk_start_offset] != static_cast<std::uint8_t>(Opcode::kChunk))
          fail(offset, "ChunkIndex points at " + std::to_string(index.chunk_start_offset) +
                           ", where there is no Chunk record");
        summary.chunk_indexes.push_back(std::move(index));
        break;
      }
      case Opcode::kMetadataIndex: {
        MetadataIndex index = parse_metadata_index(record.content, offset);
        if (index.offset < header_end || index.offset > data_end_offset ||
            index.length > data_end_offset - index.offset)
          fail(offset, "MetadataIndex points outside the data section");
        summary.metadata_indexes.push_back(std::move(index));
        break;
      }
      case Opcode::kAttachmentIndex:
        summary.attachment_indexes.push_back(parse_attachment_index(record.content, offset));
        break;
      default:
        if (record.opcode < 0x80)
          fail(offset, "unexpected opcode " + describe_opcode(record.opcode) + " in the summary");
        break;
    }
    offset += record.size;
  }
  if (footer.summary_offset_start != 0) {
    for (std::uint64_t offset = footer.summary_offset_start; offset < footer_offset;) {
      const RecordHeader record = record_at(file, offset, footer_offset, "summary offset section");
      if (record.opcode != static_cast<std::uint8_t>(Opcode::kSummaryOffset))
        fail(offset,
             "expected opcode 0x0E (SummaryOffset), found " + describe_opcode(record.opcode));
      parse_summary_offset(record.content, offset);
      offset += record.size;
    }
  }
  return summary;
}

}  // namespace

SummaryReadResult read_summary(std::span<const std::uint8_t> file, std::uint64_t header_end) {
  SummaryReadResult result;
  const std::uint64_t size = file.size();
  if (size < header_end + kFooterRecordSize + kMagic.size()) {
    result.problem = "file too short for a footer";
    return result;
  }
  if (std::memcmp(file.data() + size - kMagic.size(), kMagic.data(), kMagic.size()) != 0) {
    result.problem = "no closing magic";
    return result;
  }
  const std::uint64_t footer_offset = size - kMagic.size() - kFooterRecordSize;
  if (file[footer_offset] != static_cast<std::uint8_t>(Opcode::kFooter) ||
      load_le<std::uint64_t>(file.data() + footer_offset + 1) != kFooterRecordSize - 9) {
    result.problem = "no Footer record before the closing magic";
    return result;
  }
  try {
    const FooterFields footer = parse_footer(
        file.subspan(footer_offset + kRecordPrefixSize, kFooterRecordSize - 9), footer_offset);
    result.has_footer = true;
    if (footer.summary_start == 0) {
      result.problem = "the footer says there is no summary";
      return result;
    }
    result.summary = parse_summary(file, header_end, footer, footer_offset);
  } catch (const McapError& error) {
    result.problem = error.what();
  }
  return result;
}

std::map<std::string, KeyValueMap> read_indexed_metadata(
    std::span<const std::uint8_t> file, const std::vector<MetadataIndex>& indexes) {
  std::map<std::string, KeyValueMap> metadata;
  for (const MetadataIndex& index : indexes) {
    const RecordHeader record =
        record_at(file, index.offset, index.offset + index.length, "indexed Metadata record");
    if (record.opcode != static_cast<std::uint8_t>(Opcode::kMetadata) ||
        record.size != index.length)
      fail(index.offset, "MetadataIndex does not point at a Metadata record");
    auto [name, values] = parse_metadata(record.content, index.offset);
    auto& merged = metadata[name];
    for (auto& [key, value] : values) merged.insert_or_assign(key, std::move(value));
  }
  return metadata;
}

}  // namespace maglev::mcap::detail
