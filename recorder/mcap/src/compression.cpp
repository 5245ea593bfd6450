#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <new>
#include <stdexcept>

namespace maglev::mcap::detail {
namespace {

// Refuse chunk sizes no writer produces before allocating for them (a flipped size field).
constexpr std::uint64_t kMaxUncompressedChunk = std::uint64_t{1} << 32;

struct ZstdCctxDeleter {
  void operator()(ZSTD_CCtx* context) const noexcept { ZSTD_freeCCtx(context); }
};
struct ZstdDctxDeleter {
  void operator()(ZSTD_DCtx* context) const noexcept { ZSTD_freeDCtx(context); }
};
struct Lz4DctxDeleter {
  void operator()(LZ4F_dctx* context) const noexcept { LZ4F_freeDecompressionContext(context); }
};

std::string compress_lz4(std::span<const std::uint8_t> input, ByteBuffer& out) {
  LZ4F_preferences_t preferences{};
  preferences.frameInfo.contentSize = input.size();  // lets readers check the size up front
  const std::size_t bound = LZ4F_compressFrameBound(input.size(), &preferences);
  out.resize(bound);
  const std::size_t written =
      LZ4F_compressFrame(out.data(), bound, input.data(), input.size(), &preferences);
  if (LZ4F_isError(written) != 0) return LZ4F_getErrorName(written);
  out.resize(written);
  return {};
}

}  // namespace

struct Compressor::Contexts {
  std::unique_ptr<ZSTD_CCtx, ZstdCctxDeleter> zstd;
};

Compressor::Compressor(Compression compression, int zstd_level)
    : compression_(compression), zstd_level_(zstd_level), contexts_(std::make_unique<Contexts>()) {
  if (compression_ == Compression::kZstd) {
    contexts_->zstd.reset(ZSTD_createCCtx());
    if (!contexts_->zstd) throw std::bad_alloc();
  }
}
Compressor::~Compressor() = default;
Compressor::Compressor(Compressor&&) noexcept = default;
Compressor& Compressor::operator=(Compressor&&) noexcept = default;

void Compressor::compress(std::span<const std::uint8_t> input, ByteBuffer& out) {
  std::string error;
  switch (compression_) {
    case Compression::kNone:
      out.clear();
      out.append(input);
      return;
    case Compression::kLz4:
      error = compress_lz4(input, out);
      break;
    case Compression::kZstd: {
      const std::size_t bound = ZSTD_compressBound(input.size());
      out.resize(bound);
      const std::size_t written = ZSTD_compressCCtx(contexts_->zstd.get(), out.data(), bound,
                                                    input.data(), input.size(), zstd_level_);
      if (ZSTD_isError(written) != 0) {
        error = ZSTD_getErrorName(written);
      } else {
        out.resize(written);
      }
      break;
    }
  }
  if (!error.empty())
    throw std::runtime_error(std::string(compression_name(compression_)) +
                             " compression failed: " + error);
}

struct Decompressor::Contexts {
  std::unique_ptr<ZSTD_DCtx, ZstdDctxDeleter> zstd;
  std::unique_ptr<LZ4F_dctx, Lz4DctxDeleter> lz4;
};

Decompressor::Decompressor() : contexts_(std::make_unique<Contexts>()) {}
Decompressor::~Decompressor() = default;
Decompressor::Decompressor(Decompressor&&) noexcept = default;
Decompressor& Decompressor::operator=(Decompressor&&) noexcept = default;

namespace {

std::string decompress_zstd(ZSTD_DCtx* context, std::span<const std::uint8_t> input,
                            std::uint64_t uncompressed_size, ByteBuffer& out) {
  const unsigned long long frame_size = ZSTD_getFrameContentSize(input.data(), input.size());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR) return "not a zstd frame";
  if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size)
    return "zstd frame holds " + std::to_string(frame_size) + " bytes, chunk says " +
           std::to_string(uncompressed_size);
  const std::size_t produced =
      ZSTD_decompressDCtx(context, out.data(), out.size(), input.data(), input.size());
  if (ZSTD_isError(produced) != 0) return std::string("zstd: ") + ZSTD_getErrorName(produced);
  if (produced != uncompressed_size)
    return "zstd data holds " + std::to_string(produced) + " bytes, chunk says " +
           std::to_string(uncompressed_size);
  return {};
}

std::string decompress_lz4(LZ4F_dctx* context, std::span<const std::uint8_t> input,
                           std::uint64_t uncompressed_size, ByteBuffer& out) {
  LZ4F_resetDecompressionContext(context);
  std::size_t in_position = 0;
  std::size_t out_position = 0;
  {
    LZ4F_frameInfo_t info{};
    std::size_t consumed = input.size();
    const std::size_t result = LZ4F_getFrameInfo(context, &info, input.data(), &consumed);
    if (LZ4F_isError(result) != 0) return std::string("lz4: ") + LZ4F_getErrorName(result);
    if (info.contentSize != 0 && info.contentSize != uncompressed_size)
      return "lz4 frame holds " + std::to_string(info.contentSize) + " bytes, chunk says " +
             std::to_string(uncompressed_size);
    in_position = consumed;
  }
  while (true) {
    std::size_t out_room = out.size() - out_position;
    std::size_t in_left = input.size() - in_position;
    const std::size_t hint = LZ4F_decompress(context, out.data() + out_position, &out_room,
                                             input.data() + in_position, &in_left, nullptr);
    if (LZ4F_isError(hint) != 0) return std::string("lz4: ") + LZ4F_getErrorName(hint);
    in_position += in_left;
    out_position += out_room;
    if (hint == 0) {
      if (in_position == input.size()) break;
      continue;  // another concatenated frame follows
    }
    if (in_left == 0 && out_room == 0) {
      return in_position == input.size() ? "lz4 frame is truncated"
                                         : "lz4 data exceeds the chunk's uncompressed_size";
    }
  }
  if (out_position != uncompressed_size)
    return "lz4 data holds " + std::to_string(out_position) + " bytes, chunk says " +
           std::to_string(uncompressed_size);
  return {};
}

}  // namespace

std::string Decompressor::decompress(Compression compression, std::span<const std::uint8_t> input,
                                     std::uint64_t uncompressed_size, ByteBuffer& out) {
  if (compression == Compression::kNone) {
    if (input.size() != uncompressed_size)
      return "uncompressed chunk holds " + std::to_string(input.size()) +
             " bytes, uncompressed_size says " + std::to_string(uncompressed_size);
    out.clear();
    out.append(input);
    return {};
  }
  if (uncompressed_size > kMaxUncompressedChunk)
    return "implausible uncompressed_size " + std::to_string(uncompressed_size);
  // Found by fuzz_mcap: a chunk of a few bytes claiming gigabytes got them allocated before
  // anything was decompressed. No LZ4 frame expands more than 255 times, no zstd block more
  // than 128 KiB from 4 bytes; and a zstd frame that states its size must state this one.
  const std::uint64_t max_ratio = compression == Compression::kLz4 ? 256 : 32768;
  if (uncompressed_size > input.size() * max_ratio + 4096)
    return "uncompressed_size " + std::to_string(uncompressed_size) + " is more than " +
           std::string(compression_name(compression)) + " can make of " +
           std::to_string(input.size()) + " bytes";
  if (compression == Compression::kZstd) {
    const unsigned long long frame_size = ZSTD_getFrameContentSize(input.data(), input.size());
    if (frame_size == ZSTD_CONTENTSIZE_ERROR) return "not a zstd frame";
    if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size)
      return "zstd frame holds " + std::to_string(frame_size) + " bytes, chunk says " +
             std::to_string(uncompressed_size);
  }
  try {
    out.reserve(static_cast<std::size_t>(uncompressed_size) + 1);  // +1: never a null buffer
  } catch (const std::bad_alloc&) {
    return "cannot allocate " + std::to_string(uncompressed_size) + " bytes for the chunk";
  }
  out.resize(static_cast<std::size_t>(uncompressed_size));
  if (compression == Compression::kZstd) {
    if (!contexts_->zstd) {
      contexts_->zstd.reset(ZSTD_createDCtx());
      if (!contexts_->zstd) throw std::bad_alloc();
    }
    return decompress_zstd(contexts_->zstd.get(), input, uncompressed_size, out);
  }
  if (!contexts_->lz4) {
    LZ4F_dctx* context = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION)) != 0)
      throw std::bad_alloc();
    contexts_->lz4.reset(context);
  }
  return decompress_lz4(contexts_->lz4.get(), input, uncompressed_size, out);
}

}  // namespace maglev::mcap::detail
