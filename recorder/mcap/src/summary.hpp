#pragma once
// The summary section, summary offsets and footer: building them (writer, recovery) and
// reading and checking them (reader, scan).

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "byte_buffer.hpp"
#include "maglev/mcap/types.hpp"

namespace maglev::mcap::detail {

struct SummaryContent {
  std::vector<SchemaInfo> schemas;
  std::vector<ChannelInfo> channels;
  Statistics statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
};

// Appends DataEnd, the summary grouped by opcode (Schema, Channel, Statistics, MetadataIndex,
// AttachmentIndex, ChunkIndex), one SummaryOffset per non-empty group, the Footer with the
// summary CRC, and the closing magic. `data_end_offset` is the file offset at which `out`'s
// first byte will be written (out must be empty).
void append_data_end_and_summary(ByteBuffer& out, std::uint64_t data_end_offset,
                                 std::uint32_t data_section_crc, const SummaryContent& content);

struct SummaryData {
  std::map<std::uint16_t, SchemaInfo> schemas;
  std::map<std::uint16_t, ChannelInfo> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
};

struct SummaryReadResult {
  bool has_footer = false;             // well-formed Footer and closing magic
  std::optional<SummaryData> summary;  // set when the summary checks out
  std::string problem;                 // why there is no summary, if there is none
};

// Reads the footer and the summary it points at; never throws for bad bytes. Checks the
// summary CRC, the DataEnd before the summary, record framing, and that chunk and metadata
// indexes point at records of the right type inside the data section.
SummaryReadResult read_summary(std::span<const std::uint8_t> file, std::uint64_t header_end);

// Reads the Metadata records a summary's MetadataIndex records point at. Throws McapError.
std::map<std::string, KeyValueMap> read_indexed_metadata(std::span<const std::uint8_t> file,
                                                         const std::vector<MetadataIndex>& indexes);

}  // namespace maglev::mcap::detail
