#include "maglev/mcap/crc32.hpp"

#include <array>
#include <bit>
#include <cstring>

namespace maglev::mcap {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the slicing-by-8 loop reads words little-endian");

constexpr std::uint32_t kPolynomial = 0xEDB88320u;  // reflected 0x04C11DB7

using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

// tables[k][b] is the CRC contribution of byte b followed by k zero bytes, so eight bytes can
// be folded with eight independent lookups.
constexpr Tables make_tables() {
  Tables tables{};
  for (std::uint32_t byte = 0; byte < 256; ++byte) {
    std::uint32_t crc = byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? (crc >> 1) ^ kPolynomial : crc >> 1;
    tables[0][byte] = crc;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t byte = 0; byte < 256; ++byte) {
      const std::uint32_t previous = tables[k - 1][byte];
      tables[k][byte] = (previous >> 8) ^ tables[0][previous & 0xFFu];
    }
  }
  return tables;
}

constexpr Tables kTables = make_tables();

// Product of two polynomials modulo the CRC polynomial, in the reflected bit order
// (bit 31 is x^0).
std::uint32_t multiply_mod_p(std::uint32_t a, std::uint32_t b) noexcept {
  std::uint32_t product = 0;
  for (std::uint32_t mask = 1u << 31; mask != 0; mask >>= 1) {
    if ((a & mask) != 0) product ^= b;
    b = (b & 1u) ? (b >> 1) ^ kPolynomial : b >> 1;
  }
  return product;
}

// x^(8 * bytes) modulo the polynomial: appending `bytes` zero bytes multiplies the CRC by it.
std::uint32_t x_pow_8n_mod_p(std::uint64_t bytes) noexcept {
  std::uint32_t result = 1u << 31;     // x^0
  std::uint32_t square = 1u << 23;     // x^8
  while (bytes != 0) {
    if ((bytes & 1u) != 0) result = multiply_mod_p(result, square);
    square = multiply_mod_p(square, square);
    bytes >>= 1;
  }
  return result;
}

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data) noexcept {
  std::uint32_t state = ~crc;
  const std::uint8_t* bytes = data.data();
  std::size_t remaining = data.size();
  while (remaining >= 8) {
    std::uint32_t low = 0;
    std::uint32_t high = 0;
    std::memcpy(&low, bytes, 4);
    std::memcpy(&high, bytes + 4, 4);
    low ^= state;
    state = kTables[7][low & 0xFFu] ^ kTables[6][(low >> 8) & 0xFFu] ^
            kTables[5][(low >> 16) & 0xFFu] ^ kTables[4][low >> 24] ^
            kTables[3][high & 0xFFu] ^ kTables[2][(high >> 8) & 0xFFu] ^
            kTables[1][(high >> 16) & 0xFFu] ^ kTables[0][high >> 24];
    bytes += 8;
    remaining -= 8;
  }
  while (remaining-- != 0) state = (state >> 8) ^ kTables[0][(state ^ *bytes++) & 0xFFu];
  return ~state;
}

std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b,
                            std::uint64_t length_b) noexcept {
  // The init/xorout terms cancel in this form (as in zlib's crc32_combine).
  return multiply_mod_p(x_pow_8n_mod_p(length_b), crc_a) ^ crc_b;
}

}  // namespace maglev::mcap
