#pragma once
// Sequential, verifying walk over the data section of an MCAP file, shared by the reader,
// scan() and recover(). It checks record framing, chunk CRCs and sizes, the structure of every
// chunk, chunk time bounds, MessageIndex entries against their chunk, that messages refer to
// known channels, and the DataEnd CRC over the whole data section. A visitor only hears of a
// record once it has passed those checks (a chunk as a whole, before its messages).

#include <bitset>
#include <cstdint>
#include <span>
#include <string>

#include "byte_buffer.hpp"
#include "compression.hpp"
#include "maglev/mcap/types.hpp"
#include "records.hpp"

namespace maglev::mcap::detail {

// A record as found: `offset` is its file offset (top level) or its offset within the
// uncompressed chunk records (in_chunk); `bytes` is the whole record, opcode included.
struct RecordRef {
  std::uint64_t offset = 0;
  std::span<const std::uint8_t> bytes;
  bool in_chunk = false;
};

struct ChunkEvent {
  std::uint64_t offset = 0;             // file offset of the Chunk record
  std::span<const std::uint8_t> bytes;  // the whole Chunk record as stored
  const ChunkFields* fields = nullptr;
  std::span<const std::uint8_t> records;  // uncompressed records
  std::uint64_t message_count = 0;
};

class DataVisitor {
 public:
  virtual ~DataVisitor() = default;
  virtual void on_schema(const SchemaInfo& /*schema*/, const RecordRef& /*record*/) {}
  virtual void on_channel(const ChannelInfo& /*channel*/, const RecordRef& /*record*/) {}
  virtual void on_message(const MessageView& /*message*/, const RecordRef& /*record*/) {}
  virtual void on_chunk_begin(const ChunkEvent& /*chunk*/) {}
  virtual void on_chunk_end(const ChunkEvent& /*chunk*/) {}
  virtual void on_message_index(std::uint16_t /*channel_id*/, const RecordRef& /*record*/) {}
  virtual void on_metadata(const std::string& /*name*/, const KeyValueMap& /*values*/,
                           const RecordRef& /*record*/) {}
  virtual void on_attachment(const AttachmentFields& /*attachment*/, const RecordRef& /*record*/) {}
  // Application extension records (opcode >= 0x80), which readers skip.
  virtual void on_extension(const RecordRef& /*record*/) {}
};

// Kept current while walking, so it is meaningful after an exception too.
struct WalkProgress {
  std::uint64_t header_end = 0;  // file offset after the Header record
  std::uint64_t valid_end = 0;   // file offset after the last record that checked out
  bool reached_data_end = false;
  std::uint64_t data_end_offset = 0;
};

class DataSectionWalker {
 public:
  explicit DataSectionWalker(std::span<const std::uint8_t> file) : file_(file) {}

  // Checks the magic and parses the Header record. Throws McapError.
  Header read_header();
  // Walks from after the Header until a DataEnd or a clean end of file (the end of the last
  // record). Throws McapError at the first problem. Call read_header() first.
  void walk(DataVisitor& visitor);

  const WalkProgress& progress() const noexcept { return progress_; }
  std::span<const std::uint8_t> header_record() const noexcept {
    return file_.subspan(kMagic.size(), progress_.header_end - kMagic.size());
  }

 private:
  void handle_chunk(std::uint64_t offset, std::span<const std::uint8_t> record,
                    DataVisitor& visitor);
  std::uint64_t validate_chunk_records(std::uint64_t chunk_offset,
                                       std::span<const std::uint8_t> records,
                                       const ChunkFields& fields);
  void deliver_chunk_records(std::span<const std::uint8_t> records, DataVisitor& visitor);
  void check_message_index(std::uint64_t offset, const MessageIndexFields& index);

  std::span<const std::uint8_t> file_;
  WalkProgress progress_;
  std::uint32_t data_crc_ = 0;  // CRC of file_[0, progress_.valid_end)
  Decompressor decompressor_;
  ByteBuffer chunk_buffer_;
  std::bitset<65536> known_channels_;
  // The chunk that MessageIndex records at `next_index_offset_` belong to.
  std::span<const std::uint8_t> indexed_records_;
  std::uint64_t next_index_offset_ = 0;
};

}  // namespace maglev::mcap::detail
