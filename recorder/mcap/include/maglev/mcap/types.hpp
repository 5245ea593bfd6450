#pragma once
// Record types, constants and the error type shared by the MCAP writer, reader and recovery.
// Field names follow the MCAP specification (https://mcap.dev/spec), major version 0.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace maglev::mcap {

// The 8 bytes an MCAP file starts and ends with: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Record name for messages, e.g. "Chunk"; "unknown" for opcodes the spec does not define.
std::string_view opcode_name(std::uint8_t opcode);

enum class Compression { kNone, kLz4, kZstd };

// The chunk `compression` string of the spec: "", "lz4" or "zstd".
std::string_view compression_name(Compression compression);
// Inverse of compression_name; nullopt for anything else (e.g. "bz2").
std::optional<Compression> parse_compression(std::string_view name);

// Thrown for malformed, truncated or corrupt files. offset() is the file offset of the record
// (or byte) where the problem was found; what() starts with "byte <offset>: ".
class McapError : public std::runtime_error {
 public:
  McapError(std::uint64_t offset, const std::string& description);
  std::uint64_t offset() const noexcept { return offset_; }
  // what() without the "byte <offset>: " prefix.
  const std::string& description() const noexcept { return description_; }

 private:
  std::uint64_t offset_;
  std::string description_;
};

using KeyValueMap = std::map<std::string, std::string>;

struct Header {
  std::string profile;
  std::string library;
  bool operator==(const Header&) const = default;
};

struct SchemaInfo {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::vector<std::uint8_t> data;
  bool operator==(const SchemaInfo&) const = default;
};

struct ChannelInfo {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;
  KeyValueMap metadata;
  bool operator==(const ChannelInfo&) const = default;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  // 0 when there are no messages
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  bool operator==(const Statistics&) const = default;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  // file offset of the Chunk record
  std::uint64_t chunk_length = 0;        // whole record, opcode and length prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> file offset
  std::uint64_t message_index_length = 0;
  std::string compression;  // as stored ("", "lz4", "zstd" or a foreign name)
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  bool operator==(const ChunkIndex&) const = default;
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
  bool operator==(const MetadataIndex&) const = default;
};

struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
  bool operator==(const AttachmentIndex&) const = default;
};

// A message as seen while reading; `data` points into the reader's buffers and is valid only
// during the callback that receives it.
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::uint8_t> data;
};

}  // namespace maglev::mcap
