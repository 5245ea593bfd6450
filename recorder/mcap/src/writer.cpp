#include "maglev/mcap/writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "byte_buffer.hpp"
#include "compression.hpp"
#include "file_io.hpp"
#include "maglev/mcap/crc32.hpp"
#include "records.hpp"
#include "summary.hpp"

namespace maglev::mcap {

using detail::ByteBuffer;
using detail::MessageIndexEntry;

namespace {

// Index entries reserved per channel up front; after the first chunks the vectors keep the
// capacity they grew to, so steady-state writing allocates nothing.
constexpr std::size_t kInitialIndexCapacity = 1024;
// Chunk buffers start at the chunk size plus room for the record that crosses it, capped so
// a huge chunk_size_bytes does not reserve memory it may never use.
constexpr std::size_t kChunkSlack = 64 * 1024;
constexpr std::size_t kMaxInitialChunkReserve = std::size_t{64} << 20;

struct ChannelState {
  ChannelInfo info;
  std::vector<MessageIndexEntry> index;  // entries in the open chunk
  std::uint64_t message_count = 0;
};

}  // namespace

class Writer::Impl {
 public:
  Impl(const std::filesystem::path& path, WriterOptions options)
      : options_(std::move(options)),
        file_(path),
        compressor_(options_.compression, options_.zstd_level) {
    if (options_.chunk_size_bytes == 0) options_.chunk_size_bytes = 1;
    chunk_.reserve(std::min(options_.chunk_size_bytes + kChunkSlack, kMaxInitialChunkReserve));
    ByteBuffer start;
    start.append(kMagic);
    detail::append_header(start, Header{options_.profile, options_.library});
    write_out({start.span()});
  }

  std::uint16_t add_schema(std::string name, std::string encoding, std::string data) {
    require_open();
    if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max())
      throw std::length_error("MCAP files hold at most 65535 schemas");
    SchemaInfo schema;
    schema.id = static_cast<std::uint16_t>(schemas_.size() + 1);
    schema.name = std::move(name);
    schema.encoding = std::move(encoding);
    schema.data.assign(data.begin(), data.end());
    detail::append_schema(chunk_, schema);
    schemas_.push_back(std::move(schema));
    return schemas_.back().id;
  }

  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding, KeyValueMap metadata) {
    require_open();
    if (schema_id > schemas_.size())
      throw std::invalid_argument("add_channel: unknown schema id " + std::to_string(schema_id));
    if (channels_.size() >= std::numeric_limits<std::uint16_t>::max())
      throw std::length_error("MCAP files hold at most 65535 channels");
    ChannelState channel;
    channel.info.id = static_cast<std::uint16_t>(channels_.size() + 1);
    channel.info.schema_id = schema_id;
    channel.info.topic = std::move(topic);
    channel.info.message_encoding = std::move(message_encoding);
    channel.info.metadata = std::move(metadata);
    channel.index.reserve(kInitialIndexCapacity);
    detail::append_channel(chunk_, channel.info);
    channels_.push_back(std::move(channel));
    return channels_.back().info.id;
  }

  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, std::span<const std::uint8_t> data) {
    if (closed_) throw_closed();
    if (channel_id == 0 || channel_id > channels_.size())
      throw std::invalid_argument("write_message: unknown channel id " +
                                  std::to_string(channel_id));
    ChannelState& channel = channels_[channel_id - 1];

    const std::size_t offset = chunk_.size();
    std::uint8_t* const out =
        chunk_.extend(detail::kRecordPrefixSize + detail::kMessageFieldsSize + data.size());
    out[0] = static_cast<std::uint8_t>(Opcode::kMessage);
    detail::store_le<std::uint64_t>(out + 1, detail::kMessageFieldsSize + data.size());
    detail::store_le(out + 9, channel_id);
    detail::store_le(out + 11, sequence);
    detail::store_le(out + 15, log_time);
    detail::store_le(out + 23, publish_time);
    if (!data.empty()) std::memcpy(out + 31, data.data(), data.size());

    if (channel.index.empty()) chunk_channels_.push_back(channel_id);
    channel.index.push_back({log_time, offset});
    ++channel.message_count;

    if (chunk_message_count_++ == 0) {
      chunk_start_time_ = log_time;
      chunk_end_time_ = log_time;
    } else {
      chunk_start_time_ = std::min(chunk_start_time_, log_time);
      chunk_end_time_ = std::max(chunk_end_time_, log_time);
    }
    if (chunk_.size() > options_.chunk_size_bytes) write_chunk();
  }

  void write_metadata(const std::string& name, const KeyValueMap& values) {
    require_open();
    small_.clear();
    detail::append_metadata(small_, name, values);
    metadata_indexes_.push_back(MetadataIndex{offset_, small_.size(), name});
    write_out({small_.span()});
  }

  void flush() {
    require_open();
    write_chunk();
  }

  void close() {
    if (closed_) return;
    closed_ = true;  // even if what follows throws: the destructor must not retry
    write_chunk();
    detail::SummaryContent summary;
    summary.schemas = schemas_;
    for (const ChannelState& channel : channels_) summary.channels.push_back(channel.info);
    summary.statistics = statistics();
    summary.chunk_indexes = std::move(chunk_indexes_);
    summary.metadata_indexes = std::move(metadata_indexes_);
    small_.clear();
    detail::append_data_end_and_summary(small_, offset_, data_crc_, summary);
    // DataEnd and the summary are not part of the data section CRC: bypass write_out.
    write_file({small_.span()});
    offset_ += small_.size();
    file_.close();
  }

  bool is_open() const noexcept { return !closed_; }
  std::uint64_t bytes_written() const noexcept { return offset_; }

 private:
  [[noreturn]] static void throw_closed() {
    throw std::logic_error("mcap::Writer used after close()");
  }
  void require_open() const {
    if (closed_) throw_closed();
  }

  // After a failed write the file's tail is unknown: stop, rather than append to it (the
  // destructor would otherwise try to write a summary after a partial record).
  void write_file(std::initializer_list<std::span<const std::uint8_t>> pieces) {
    try {
      file_.write(pieces);
    } catch (...) {
      closed_ = true;
      throw;
    }
  }

  // Writes data-section bytes, keeping the offset and the data-section CRC.
  void write_out(std::initializer_list<std::span<const std::uint8_t>> pieces) {
    write_file(pieces);
    for (const auto& piece : pieces) {
      data_crc_ = crc32_update(data_crc_, piece);
      offset_ += piece.size();
    }
  }

  Statistics statistics() const {
    Statistics statistics;
    statistics.message_count = message_count_;
    statistics.schema_count = static_cast<std::uint16_t>(schemas_.size());
    statistics.channel_count = static_cast<std::uint32_t>(channels_.size());
    statistics.metadata_count = static_cast<std::uint32_t>(metadata_indexes_.size());
    statistics.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
    statistics.message_start_time = file_start_time_;
    statistics.message_end_time = file_end_time_;
    for (const ChannelState& channel : channels_) {
      if (channel.message_count != 0)
        statistics.channel_message_counts.emplace(channel.info.id, channel.message_count);
    }
    return statistics;
  }

  // Closes the open chunk: writes the Chunk record and its MessageIndex records with one
  // writev, so they reach the file (page cache) before this returns.
  void write_chunk() {
    if (chunk_.empty()) return;
    const auto records = chunk_.span();
    const std::uint32_t records_crc = crc32(records);
    std::span<const std::uint8_t> stored = records;
    if (options_.compression != Compression::kNone) {
      compressor_.compress(records, compressed_);
      stored = compressed_.span();
    }
    const std::string_view compression = compression_name(options_.compression);

    small_.clear();
    detail::append_chunk_prefix(small_, chunk_start_time_, chunk_end_time_, records.size(),
                                records_crc, compression, stored.size());
    const std::size_t prefix_size = small_.size();

    ChunkIndex chunk_index;
    chunk_index.message_start_time = chunk_start_time_;
    chunk_index.message_end_time = chunk_end_time_;
    chunk_index.chunk_start_offset = offset_;
    chunk_index.chunk_length = prefix_size + stored.size();
    chunk_index.compression = std::string(compression);
    chunk_index.compressed_size = stored.size();
    chunk_index.uncompressed_size = records.size();

    std::sort(chunk_channels_.begin(), chunk_channels_.end());
    const std::uint64_t indexes_start = offset_ + chunk_index.chunk_length;
    for (const std::uint16_t channel_id : chunk_channels_) {
      ChannelState& channel = channels_[channel_id - 1];
      chunk_index.message_index_offsets.emplace(channel_id,
                                                indexes_start + (small_.size() - prefix_size));
      detail::append_message_index(small_, channel_id, channel.index);
      channel.index.clear();
    }
    chunk_index.message_index_length = small_.size() - prefix_size;

    const auto prefix = small_.span().first(prefix_size);
    const auto indexes = small_.span().subspan(prefix_size);
    write_file({prefix, stored, indexes});

    // Data-section CRC: splice in the records' CRC when they were stored as they are.
    data_crc_ = crc32_update(data_crc_, prefix);
    if (options_.compression == Compression::kNone) {
      data_crc_ = crc32_combine(data_crc_, records_crc, records.size());
    } else {
      data_crc_ = crc32_update(data_crc_, stored);
    }
    data_crc_ = crc32_update(data_crc_, indexes);
    offset_ += prefix.size() + stored.size() + indexes.size();

    if (chunk_message_count_ != 0) {
      if (message_count_ == 0) {
        file_start_time_ = chunk_start_time_;
        file_end_time_ = chunk_end_time_;
      } else {
        file_start_time_ = std::min(file_start_time_, chunk_start_time_);
        file_end_time_ = std::max(file_end_time_, chunk_end_time_);
      }
      message_count_ += chunk_message_count_;
    }
    chunk_indexes_.push_back(std::move(chunk_index));
    chunk_.clear();
    chunk_channels_.clear();
    chunk_message_count_ = 0;
    chunk_start_time_ = 0;
    chunk_end_time_ = 0;
  }

  WriterOptions options_;
  detail::OutputFile file_;
  detail::Compressor compressor_;
  std::uint64_t offset_ = 0;    // bytes written so far
  std::uint32_t data_crc_ = 0;  // CRC of the data section written so far
  bool closed_ = false;

  // The open chunk.
  ByteBuffer chunk_;
  std::vector<std::uint16_t> chunk_channels_;  // channels with messages in it
  std::uint64_t chunk_message_count_ = 0;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;

  ByteBuffer compressed_;
  ByteBuffer small_;  // chunk prefix + message indexes, metadata, summary

  std::vector<SchemaInfo> schemas_;     // id - 1
  std::vector<ChannelState> channels_;  // id - 1
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::uint64_t message_count_ = 0;  // in written chunks
  std::uint64_t file_start_time_ = 0;
  std::uint64_t file_end_time_ = 0;
};

Writer::Writer(const std::filesystem::path& path, WriterOptions options)
    : impl_(std::make_unique<Impl>(path, std::move(options))) {}

Writer::~Writer() {
  if (!impl_) return;
  try {
    impl_->close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    if (impl_) {
      try {
        impl_->close();
      } catch (...) {  // NOLINT(bugprone-empty-catch): as in the destructor
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

namespace {
[[noreturn]] void throw_moved_from() {
  throw std::logic_error("mcap::Writer used after being moved from");
}
}  // namespace

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  if (!impl_) throw_moved_from();
  return impl_->add_schema(std::move(name), std::move(encoding), std::move(data));
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic,
                                  std::string message_encoding,
                                  std::map<std::string, std::string> metadata) {
  if (!impl_) throw_moved_from();
  return impl_->add_channel(schema_id, std::move(topic), std::move(message_encoding),
                            std::move(metadata));
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence,
                           std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                           std::span<const std::uint8_t> data) {
  if (!impl_) throw_moved_from();
  impl_->write_message(channel_id, sequence, log_time_ns, publish_time_ns, data);
}

void Writer::write_metadata(const std::string& name,
                            const std::map<std::string, std::string>& values) {
  if (!impl_) throw_moved_from();
  impl_->write_metadata(name, values);
}

void Writer::flush() {
  if (!impl_) throw_moved_from();
  impl_->flush();
}

void Writer::close() {
  if (impl_) impl_->close();
}

bool Writer::is_open() const noexcept {
  return impl_ && impl_->is_open();
}

std::uint64_t Writer::bytes_written() const noexcept {
  return impl_ ? impl_->bytes_written() : 0;
}

}  // namespace maglev::mcap
