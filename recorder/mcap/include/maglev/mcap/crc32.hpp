#pragma once
// CRC-32/ISO-HDLC (the zlib/PNG CRC: reflected polynomial 0xEDB88320, init and final xor
// 0xFFFFFFFF), which MCAP uses for chunk, data-section, summary and attachment checksums.
// Computed by zlib, the fastest of the implementations measured (see maglev-bench-mcap).

#include <cstdint>
#include <span>

namespace maglev::mcap {

// CRC of `data` continuing from the CRC `crc` of the preceding bytes (0 for none), so that
// crc32_update(crc32(a), b) == crc32(a + b).
std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data) noexcept;

inline std::uint32_t crc32(std::span<const std::uint8_t> data) noexcept {
  return crc32_update(0, data);
}

// CRC of a + b from crc_a = crc32(a), crc_b = crc32(b) and b's length, in O(log length_b),
// without touching the bytes again.
std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b,
                            std::uint64_t length_b) noexcept;

}  // namespace maglev::mcap
