#pragma once
// Rebuilds a valid, fully indexed MCAP file from what survives of a damaged or unfinished one.

#include <cstdint>
#include <filesystem>
#include <optional>

#include "maglev/mcap/reader.hpp"

namespace maglev::mcap {

struct RecoveryReport {
  std::uint64_t chunks_recovered = 0;
  std::uint64_t messages_recovered = 0;
  // Input bytes from the damage (or truncation) to the end of the file; 0 when the data section
  // was intact (the old summary is replaced, not counted).
  std::uint64_t bytes_discarded = 0;
  // Where and what the damage was: a corrupt record or a file ending inside a record. nullopt
  // when the data section read cleanly (to a DataEnd, or to a record boundary at the end of
  // the file).
  std::optional<ScanError> damage;
  bool input_had_data_end = false;
  std::optional<std::uint64_t> last_log_time;  // largest log_time among recovered messages
  std::uint64_t output_size = 0;
};

// Reads `in` sequentially (never trusting its footer or summary) and writes to `out` its header
// and every valid record of its data section up to the first damaged record or the
// truncation: complete, CRC-valid chunks verbatim (with freshly built MessageIndex records) and
// top-level Schema, Channel, Message, Metadata and Attachment records, followed by a new
// DataEnd, summary (schemas, channels, statistics, chunk/metadata/attachment indexes) and
// footer. Throws McapError if `in` does not start with a valid magic and Header, and
// std::system_error on I/O failures.
RecoveryReport recover(const std::filesystem::path& in, const std::filesystem::path& out);

}  // namespace maglev::mcap
