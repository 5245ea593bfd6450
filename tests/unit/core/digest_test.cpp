// Digest (64-bit FNV-1a), the run digest and its hex form.
#include "maglev/core/digest.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace maglev {
namespace {

std::uint64_t fnv1a(std::string_view text) {
  Digest digest;
  digest.add({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  return digest.value();
}

TEST(Digest, MatchesFnv1a64TestVectors) {
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Digest{}.value(), Digest::kOffset);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ULL);
}

TEST(Digest, AddU64IsLittleEndianBytes) {
  const std::uint64_t value = 0x0102030405060708ULL;
  Digest from_u64;
  from_u64.add_u64(value);
  Digest from_bytes;
  const std::array<std::uint8_t, 8> bytes{8, 7, 6, 5, 4, 3, 2, 1};
  from_bytes.add(bytes);
  EXPECT_EQ(from_u64.value(), from_bytes.value());
}

TEST(Digest, IsOrderSensitiveAcrossAdds) {
  EXPECT_NE(fnv1a("ab"), fnv1a("ba"));
  Digest split;
  split.add({reinterpret_cast<const std::uint8_t*>("foo"), 3});
  split.add({reinterpret_cast<const std::uint8_t*>("bar"), 3});
  EXPECT_EQ(split.value(), fnv1a("foobar"));  // adds concatenate
}

TEST(CombineRunDigest, IndependentOfInsertionOrder) {
  std::map<std::string, std::uint64_t> forward;
  forward["controller"] = 0x1111;
  forward["plant"] = 0x2222;
  forward["sensors"] = 0x3333;
  std::map<std::string, std::uint64_t> backward;
  backward["sensors"] = 0x3333;
  backward["plant"] = 0x2222;
  backward["controller"] = 0x1111;
  EXPECT_EQ(combine_run_digest(forward), combine_run_digest(backward));
}

TEST(CombineRunDigest, SensitiveToAnyDigestOrName) {
  const std::map<std::string, std::uint64_t> base{{"plant", 1}, {"sensors", 2}};
  const std::uint64_t reference = combine_run_digest(base);
  EXPECT_NE(combine_run_digest({{"plant", 1}, {"sensors", 3}}), reference);
  EXPECT_NE(combine_run_digest({{"plant", 0}, {"sensors", 2}}), reference);
  EXPECT_NE(combine_run_digest({{"plant", 1}, {"sensor", 2}}), reference);
  // Swapping digests between participants is a different run.
  EXPECT_NE(combine_run_digest({{"plant", 2}, {"sensors", 1}}), reference);
}

TEST(CombineRunDigest, IsFnvOverNamesAndLittleEndianDigests) {
  Digest expected;
  const std::string name = "plant";
  expected.add({reinterpret_cast<const std::uint8_t*>(name.data()), name.size()});
  expected.add_u64(0xabcdefULL);
  EXPECT_EQ(combine_run_digest({{"plant", 0xabcdefULL}}), expected.value());
  EXPECT_EQ(combine_run_digest({}), Digest::kOffset);
}

TEST(DigestHex, SixteenLowercaseDigits) {
  EXPECT_EQ(digest_hex(0), "0000000000000000");
  EXPECT_EQ(digest_hex(0xaf63dc4c8601ec8cULL), "af63dc4c8601ec8c");
  EXPECT_EQ(digest_hex(0xABCULL), "0000000000000abc");
  EXPECT_EQ(digest_hex(~0ULL), "ffffffffffffffff");
}

}  // namespace
}  // namespace maglev
