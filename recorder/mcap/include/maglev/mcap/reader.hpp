#pragma once
// MCAP reader: summary-based metadata plus a verifying sequential message reader, and a
// non-throwing scan of what a (possibly damaged) file holds.
//
// The file is memory-mapped read-only; it must not be truncated while a Reader is open.
// Errors: McapError for anything wrong with the bytes, std::system_error when the file cannot
// be opened or mapped.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "maglev/mcap/types.hpp"

namespace maglev::mcap {

class Reader {
 public:
  // Checks the magic and the Header (throws McapError if they are not valid), then reads the
  // summary through the footer. If there is no usable summary (a recording that never closed,
  // or a damaged footer/summary), schemas, channels, metadata and chunk indexes are instead
  // collected by scanning the data section up to its first problem (which open() does not
  // report; for_each_message() and scan() do).
  static Reader open(const std::filesystem::path& path);

  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader();

  // True when the footer points at a summary whose CRC and records check out.
  bool has_summary() const noexcept;
  const Header& header() const noexcept;
  const std::map<std::uint16_t, SchemaInfo>& schemas() const noexcept;
  const std::map<std::uint16_t, ChannelInfo>& channels() const noexcept;
  // From the summary; nullopt without one.
  const std::optional<Statistics>& statistics() const noexcept;
  // From the summary, or rebuilt by the scan when there is none.
  const std::vector<ChunkIndex>& chunk_indexes() const noexcept;
  // All Metadata records, name -> values (records with the same name are merged, later wins).
  const std::map<std::string, KeyValueMap>& metadata() const noexcept;
  std::uint64_t file_size() const noexcept;

  // Reads the data section from the start in file order, decompressing chunks and verifying
  // every CRC and index, and calls `on_message` for each message (a chunk's messages only once
  // the whole chunk has been verified). Throws McapError at the first problem, after the
  // messages before it were delivered. A file that simply ends after a complete record
  // without a DataEnd (a recording whose writer was killed) is read to its end without error.
  void for_each_message(const std::function<void(const MessageView&)>& on_message) const;

 private:
  struct State;
  explicit Reader(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

struct ScanError {
  std::uint64_t offset = 0;
  std::string message;  // as McapError::what(), "byte <offset>: ..."
};

struct ScanReport {
  std::uint64_t file_size = 0;
  bool valid_header = false;  // magic and Header record readable
  Header header;
  std::uint64_t chunk_count = 0;    // complete chunks whose CRC and structure check out
  std::uint64_t message_count = 0;  // messages in those chunks (and any outside chunks)
  std::optional<std::uint64_t> message_start_time;  // over the counted messages
  std::optional<std::uint64_t> message_end_time;
  std::uint64_t valid_data_end = 0;  // file offset just after the last valid record
  bool has_data_end = false;         // the data section ended with a valid DataEnd
  bool has_footer = false;           // Footer record and closing magic at the end of the file
  bool has_summary = false;          // ...pointing at a summary that checks out
  std::optional<ScanError> error;    // the first problem, if any
};

// Reads as far as it can, never throws for bad bytes (an unopenable file is reported as an
// error at offset 0).
ScanReport scan(const std::filesystem::path& path);

}  // namespace maglev::mcap
