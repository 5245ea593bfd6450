#pragma once
// Rebuilds a valid, fully indexed MCAP file from what survives of a damaged or unfinished one.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "maglev/mcap/reader.hpp"

namespace maglev::mcap {

// One stretch of the input that recovery had to skip: from a damaged record to the next record
// that checks out (or to the end of the file).
struct LostSpan {
  std::uint64_t begin = 0;  // file offset of the damaged record
  std::uint64_t end = 0;    // where reading went on; the file size when it never did
  ScanError damage;         // what was wrong at `begin`
  // Messages that the MessageIndex records found right after the damage list (they belong to
  // the damaged chunk; not CRC-protected, so a count, not proof). 0 when none survived.
  std::uint64_t indexed_messages = 0;
  // The largest log_time recovered before the span and the smallest after it: what was lost
  // lies between them (nullopt: nothing recovered on that side).
  std::optional<std::uint64_t> log_time_before;
  std::optional<std::uint64_t> log_time_after;
};

struct RecoveryReport {
  std::uint64_t chunks_recovered = 0;
  std::uint64_t messages_recovered = 0;
  // Input bytes skipped: every lost span together (the old summary is replaced, not counted).
  std::uint64_t bytes_discarded = 0;
  // The first damage: a corrupt record or a file ending inside a record. nullopt when the data
  // section read cleanly (to a DataEnd, or to a record boundary at the end of the file).
  std::optional<ScanError> damage;
  // Every skipped stretch, in file order (the first one starts at `damage`).
  std::vector<LostSpan> lost;
  bool input_had_data_end = false;
  std::optional<std::uint64_t> last_log_time;  // largest log_time among recovered messages
  std::uint64_t output_size = 0;
};

// Reads `in` sequentially (never trusting its footer or summary) and writes to `out` its header
// and every valid record of its data section: complete, CRC-valid chunks verbatim (with freshly
// built MessageIndex records) and top-level Schema, Channel, Message, Metadata and Attachment
// records, followed by a new DataEnd, summary (schemas, channels, statistics, chunk/metadata/
// attachment indexes) and footer. At a damaged record it resynchronises: it skips to the next
// record from which the data reads on (the damaged record's length, when believable, else a
// byte-by-byte search for a record chain that reaches a CRC-valid Chunk or the DataEnd), so one
// damaged chunk costs that chunk only; `lost` says what was skipped. Throws McapError if `in`
// does not start with a valid magic and Header, and std::system_error on I/O failures.
RecoveryReport recover(const std::filesystem::path& in, const std::filesystem::path& out);

}  // namespace maglev::mcap
