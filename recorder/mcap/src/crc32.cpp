#include "maglev/mcap/crc32.hpp"

#include <zlib.h>

#include <algorithm>
#include <limits>

namespace maglev::mcap {

// zlib's CRC-32 is the same CRC (ISO-HDLC); its braided implementation measured 5.4 GB/s here
// against 2.0 GB/s for a table-driven slicing-by-8 loop (maglev-bench-mcap prints both).

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data) noexcept {
  uLong state = crc;
  const std::uint8_t* bytes = data.data();
  std::size_t remaining = data.size();
  // zlib takes uInt lengths: feed spans over 4 GiB in pieces.
  constexpr std::size_t kMaxPiece = std::numeric_limits<uInt>::max();
  while (remaining != 0) {
    const std::size_t piece = std::min(remaining, kMaxPiece);
    state = ::crc32(state, bytes, static_cast<uInt>(piece));
    bytes += piece;
    remaining -= piece;
  }
  return static_cast<std::uint32_t>(state);
}

std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b,
                            std::uint64_t length_b) noexcept {
  return static_cast<std::uint32_t>(
      ::crc32_combine64(crc_a, crc_b, static_cast<z_off64_t>(length_b)));
}

}  // namespace maglev::mcap
