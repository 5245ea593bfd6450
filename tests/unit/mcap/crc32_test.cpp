// CRC-32/ISO-HDLC: check value, incremental updates, combination without rereading.
#include "maglev/mcap/crc32.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string_view>
#include <vector>

namespace maglev::mcap {
namespace {

std::span<const std::uint8_t> bytes(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

// Bitwise reference implementation, straight from the definition.
std::uint32_t reference_crc(std::span<const std::uint8_t> data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const std::uint8_t byte : data) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return ~crc;
}

std::vector<std::uint8_t> pseudo_random(std::size_t size, std::uint32_t seed) {
  std::vector<std::uint8_t> data(size);
  std::uint32_t state = seed;
  for (auto& byte : data) {
    state = state * 1664525u + 1013904223u;
    byte = static_cast<std::uint8_t>(state >> 24);
  }
  return data;
}

TEST(Crc32, CheckValue) {
  EXPECT_EQ(crc32(bytes("123456789")), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
  EXPECT_EQ(crc32(bytes("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
}

TEST(Crc32, MatchesBitwiseReferenceAtEveryLengthAndAlignment) {
  const auto data = pseudo_random(300, 7);
  for (std::size_t start = 0; start < 9; ++start) {
    for (std::size_t length = 0; start + length <= data.size(); length += 13) {
      const std::span<const std::uint8_t> piece(data.data() + start, length);
      ASSERT_EQ(crc32(piece), reference_crc(piece)) << "start " << start << " length " << length;
    }
  }
}

TEST(Crc32, UpdateContinuesAcrossSplits) {
  const auto data = pseudo_random(1000, 3);
  const std::uint32_t whole = crc32(data);
  for (std::size_t split : {0u, 1u, 7u, 8u, 9u, 500u, 999u, 1000u}) {
    const std::span<const std::uint8_t> all(data);
    EXPECT_EQ(crc32_update(crc32(all.first(split)), all.subspan(split)), whole) << split;
  }
}

TEST(Crc32, CombineEqualsCrcOfConcatenation) {
  const auto data = pseudo_random(70'000, 11);
  const std::span<const std::uint8_t> all(data);
  for (std::size_t split : {0u, 1u, 3u, 64u, 4096u, 65'537u, 70'000u}) {
    const auto a = all.first(split);
    const auto b = all.subspan(split);
    EXPECT_EQ(crc32_combine(crc32(a), crc32(b), b.size()), crc32(all)) << split;
  }
}

}  // namespace
}  // namespace maglev::mcap
