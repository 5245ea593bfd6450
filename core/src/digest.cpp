#include "maglev/core/digest.hpp"

namespace maglev {

std::uint64_t combine_run_digest(const std::map<std::string, std::uint64_t>& participant_digests) {
  Digest run;
  for (const auto& [name, digest] : participant_digests) {
    run.add({reinterpret_cast<const std::uint8_t*>(name.data()), name.size()});
    run.add_u64(digest);
  }
  return run.value();
}

std::string digest_hex(std::uint64_t digest) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text(16, '0');
  for (int i = 15; i >= 0; --i, digest >>= 4)
    text[static_cast<std::size_t>(i)] = kHex[digest & 0xf];
  return text;
}

}  // namespace maglev
