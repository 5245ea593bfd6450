#pragma once
// Sequential, verifying walk over the data section of an MCAP file, shared by the reader,
// scan() and recover(). It checks record framing, chunk CRCs and sizes, the structure of every
// chunk, chunk time bounds, MessageIndex entries against their chunk, that messages refer to
// known channels, and the DataEnd CRC over the whole data section. A visitor only hears of a
// record once it has passed those checks (a chunk as a whole, before its messages).

#include <bitset>
#include <cstdint>
#include <optional>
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

  // After walk() threw at `damage_offset`: the offset of the next record from which the data
  // section reads on, or nullopt. A candidate must lead, through records that parse, to a Chunk
  // whose CRC checks out or to a DataEnd; and it must not be a Schema, Channel or Message
  // record, which are also what the inside of an uncompressed chunk looks like. Looks first
  // just past the damaged record (when its length field is plausible), then byte by byte.
  std::optional<std::uint64_t> find_resync_point(std::uint64_t damage_offset);
  // Goes on at `offset` (from find_resync_point): the next walk() starts there. The data
  // section CRC, which covers the lost bytes too, is no longer checked.
  void resume_at(std::uint64_t offset);
  // Channels known from elsewhere (recovery: the damaged file's summary, when it checks out):
  // a message on one of them is valid even when its Channel record was in a lost chunk.
  void also_know_channels(const std::bitset<65536>& channels) { fallback_channels_ = channels; }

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
  bool leads_to_valid_data(std::uint64_t offset);
  bool chunk_checks_out(std::uint64_t offset, std::span<const std::uint8_t> record);

  std::span<const std::uint8_t> file_;
  WalkProgress progress_;
  std::uint32_t data_crc_ = 0;  // CRC of file_[0, progress_.valid_end)
  bool data_crc_known_ = true;  // false once a resynchronisation skipped bytes
  Decompressor decompressor_;
  ByteBuffer chunk_buffer_;
  std::bitset<65536> known_channels_;
  std::bitset<65536> known_in_chunk_;
  std::bitset<65536> fallback_channels_;  // known_channels_ plus those of the chunk being checked
  // The chunk that MessageIndex records at `next_index_offset_` belong to.
  std::span<const std::uint8_t> indexed_records_;
  std::uint64_t next_index_offset_ = 0;
};

}  // namespace maglev::mcap::detail
