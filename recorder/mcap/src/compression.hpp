#pragma once
// Chunk compression: zstd (one reused context) and LZ4 *frame* format (the spec's "lz4").

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "byte_buffer.hpp"
#include "maglev/mcap/types.hpp"

namespace maglev::mcap::detail {

class Compressor {
 public:
  Compressor(Compression compression, int zstd_level);
  ~Compressor();
  Compressor(Compressor&&) noexcept;
  Compressor& operator=(Compressor&&) noexcept;

  // Replaces `out` with the compressed `input`. Not for Compression::kNone.
  void compress(std::span<const std::uint8_t> input, ByteBuffer& out);

 private:
  struct Contexts;
  Compression compression_;
  int zstd_level_;
  std::unique_ptr<Contexts> contexts_;
};

class Decompressor {
 public:
  Decompressor();
  ~Decompressor();
  Decompressor(Decompressor&&) noexcept;
  Decompressor& operator=(Decompressor&&) noexcept;

  // Replaces `out` with exactly `uncompressed_size` decompressed bytes. Returns an empty
  // string on success, else what went wrong (the caller adds the record offset).
  std::string decompress(Compression compression, std::span<const std::uint8_t> input,
                         std::uint64_t uncompressed_size, ByteBuffer& out);

 private:
  struct Contexts;
  std::unique_ptr<Contexts> contexts_;
};

}  // namespace maglev::mcap::detail
