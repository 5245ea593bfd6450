#pragma once
// Chunked, indexed MCAP writer.
//
// Layout written:
//   Magic Header
//   { Chunk(Schema* Channel* Message*) MessageIndex* | Metadata }*
//   DataEnd  Schema* Channel* Statistics MetadataIndex* ChunkIndex*  SummaryOffset*  Footer Magic
// Schema and Channel records go into the open chunk when they are added, so every chunk that
// uses them comes after them and a file cut anywhere decodes up to its last complete chunk.
// Every record reaches the file with write(2) as soon as it is complete (chunks when they are
// full or on flush()), with no user-space buffering, so a SIGKILLed process leaves every
// flushed chunk in the file.
//
// Errors: std::system_error for I/O failures, std::invalid_argument for unknown schema or
// channel ids, std::logic_error for use after close().

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "maglev/mcap/types.hpp"

namespace maglev::mcap {

struct WriterOptions {
  Compression compression = Compression::kZstd;
  // A chunk is closed once its uncompressed records exceed this size.
  std::size_t chunk_size_bytes = 1 << 20;
  std::string profile;
  std::string library = "maglev";
  int zstd_level = 1;
};

class Writer {
 public:
  // Creates (truncates) the file and writes the magic and the Header record.
  Writer(const std::filesystem::path& path, WriterOptions options);
  ~Writer();  // close()s if still open; errors are swallowed (call close() to see them)
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids are assigned from 1 upwards.
  std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
  // schema_id 0 means "no schema".
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding,
                            std::map<std::string, std::string> metadata = {});

  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);

  // Written as a top-level Metadata record at once (chunks may hold only schemas, channels and
  // messages).
  void write_metadata(const std::string& name, const std::map<std::string, std::string>& values);

  // Closes the open chunk (if it has records) and writes it and its MessageIndex records.
  void flush();

  // Writes the last chunk, DataEnd, the summary, the Footer and the closing magic, and closes
  // the file. Further calls to close() do nothing.
  void close();

  bool is_open() const noexcept;
  // Bytes written to the file so far.
  std::uint64_t bytes_written() const noexcept;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev::mcap
