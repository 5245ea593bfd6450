#pragma once
// Running digest of published samples: 64-bit FNV-1a over the samples' serialized bytes, in
// publication order. Equal digests mean the runs published identical bytes.

#include <cstdint>
#include <map>
#include <span>
#include <string>

namespace maglev {

class Digest {
 public:
  static constexpr std::uint64_t kOffset = 0xcbf29ce484222325ULL;
  void add(std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t b : bytes) {
      value_ ^= b;
      value_ *= 0x100000001b3ULL;
    }
  }
  void add_u64(std::uint64_t v) {
    std::uint8_t bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<std::uint8_t>(v >> (8 * i));
    add(bytes);
  }
  std::uint64_t value() const { return value_; }

 private:
  std::uint64_t value_ = kOffset;
};

// One run digest from every participant's digest (ordered by participant name).
std::uint64_t combine_run_digest(const std::map<std::string, std::uint64_t>& participant_digests);

// 16 lowercase hex digits.
std::string digest_hex(std::uint64_t digest);

}  // namespace maglev
