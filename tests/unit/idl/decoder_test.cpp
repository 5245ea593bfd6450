// Decoding hand-written CDR buffers: the layout is computed by hand in each test (alignment of
// each primitive to its size, counted from the byte after the 4-byte encapsulation header).

#include "maglev/idl/decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace maglev::idl {
namespace {

using Bytes = std::vector<std::uint8_t>;

// StepStamp {run_id 7, step 0x0102030405060708, sim_time_ns -100}, little-endian:
// run_id at 0, 4 bytes of padding, step at 8, sim_time_ns at 16 (offsets after the header).
const Bytes kStampLittle = {
    0x00, 0x01, 0x00, 0x00,                          // encapsulation: plain CDR, little-endian
    0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // run_id, padding
    0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // step
    0x9c, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,  // sim_time_ns
};
const Bytes kStampBig = {
    0x00, 0x00, 0x00, 0x00,                          // plain CDR, big-endian
    0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x00,  //
    0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08,  //
    0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x9c,  //
};
const std::vector<Value> kStampValues = {std::uint64_t{7}, std::uint64_t{0x0102030405060708},
                                         std::int64_t{-100}};

// StepGrant {run_id 3, through_step 10, final_step 99, complete true, real_time false,
// start_wall_ns 5, abort false, "ok"}.
const Bytes kGrant = {
    0x00, 0x01, 0x00, 0x00,                          //
    0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 0: run_id, padding
    0x0a, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 8: through_step
    0x63, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 16: final_step
    0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 24: complete, 25: real_time, padding
    0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 32: start_wall_ns
    0x00, 0x00, 0x00, 0x00,                          // 40: abort, padding
    0x03, 0x00, 0x00, 0x00, 'o',  'k',  0x00,        // 44: reason: length 3 with the NUL
};
constexpr std::size_t kGrantCompleteOffset = 4 + 24;
constexpr std::size_t kGrantReasonNulOffset = 4 + 50;

// ParticipantStatus {"plant", 1, RUNNING, 41, 0xdeadbeef, 5, "", "{}"}.
const Bytes kStatus = {
    0x00, 0x01, 0x00, 0x00,                          //
    0x06, 0x00, 0x00, 0x00, 'p',  'l',  'a',  'n',   // 0: name length 6, 4: "plant\0"
    't',  0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,  // 10: padding, 12: run_id
    0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 16: state, padding
    0x29, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 24: completed_step
    0xef, 0xbe, 0xad, 0xde, 0x00, 0x00, 0x00, 0x00,  // 32: digest
    0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 40: samples_published
    0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 48: detail "" (length 1), padding
    0x03, 0x00, 0x00, 0x00, '{',  '}',  0x00,        // 56: summary_json "{}"
};
constexpr std::size_t kStatusStateOffset = 4 + 16;

std::string decode_error(const Decoder& decoder, const Bytes& bytes) {
  try {
    decoder.decode(bytes);
  } catch (const CdrError& error) {
    return error.what();
  }
  ADD_FAILURE() << "decoded without error";
  return {};
}

class DecoderTest : public ::testing::Test {
 protected:
  const TypeLibrary library_ = test::project_library();
  const Decoder stamp_{library_, "maglev::StepStamp"};
  const Decoder grant_{library_, "maglev::control::StepGrant"};
  const Decoder status_{library_, "maglev::control::ParticipantStatus"};
};

TEST_F(DecoderTest, StepStampLittleAndBigEndian) {
  std::vector<Value> values;
  EXPECT_EQ(stamp_.decode(kStampLittle, values), kStampLittle.size());
  EXPECT_EQ(values, kStampValues);
  EXPECT_EQ(stamp_.decode(kStampBig), kStampValues);
}

TEST_F(DecoderTest, StepGrantWithBooleansAndString) {
  EXPECT_EQ(grant_.decode(kGrant),
            (std::vector<Value>{std::uint64_t{3}, std::int64_t{10}, std::int64_t{99}, true, false,
                                std::int64_t{5}, false, std::string("ok")}));
}

TEST_F(DecoderTest, ParticipantStatusWithStringsAndEnum) {
  EXPECT_EQ(status_.decode(kStatus),
            (std::vector<Value>{std::string("plant"), std::uint64_t{1}, std::string("RUNNING"),
                                std::int64_t{41}, std::uint64_t{0xdeadbeef}, std::uint64_t{5},
                                std::string(), std::string("{}")}));
}

TEST_F(DecoderTest, EveryTruncationIsACdrError) {
  for (const auto& [decoder, bytes] :
       {std::pair{&stamp_, &kStampLittle}, {&grant_, &kGrant}, {&status_, &kStatus}}) {
    for (std::size_t size = 0; size < bytes->size(); ++size) {
      const Bytes truncated(bytes->begin(), bytes->begin() + static_cast<std::ptrdiff_t>(size));
      EXPECT_THROW(decoder->decode(truncated), CdrError)
          << decoder->type().name << " truncated to " << size;
    }
  }
}

TEST_F(DecoderTest, TruncationNamesOffsetAndColumn) {
  const Bytes truncated(kStampLittle.begin(), kStampLittle.end() - 1);
  EXPECT_EQ(decode_error(stamp_, truncated),
            "CDR offset 20: need 8 bytes for long long, 7 left (maglev::StepStamp column "
            "'sim_time_ns')");
  try {
    stamp_.decode(truncated);
  } catch (const CdrError& error) {
    EXPECT_EQ(error.offset(), 20u);
  }
  EXPECT_EQ(decode_error(stamp_, Bytes{0x00, 0x01}),
            "CDR offset 0: a sample of 2 bytes is shorter than the 4-byte encapsulation header");
}

TEST_F(DecoderTest, BadBoolean) {
  Bytes bytes = kGrant;
  bytes[kGrantCompleteOffset] = 2;
  EXPECT_EQ(decode_error(grant_, bytes),
            "CDR offset 28: boolean value 2 is not 0 or 1 (maglev::control::StepGrant column "
            "'complete')");
}

TEST_F(DecoderTest, StringWithoutNulOrTooLong) {
  Bytes bytes = kGrant;
  bytes[kGrantReasonNulOffset] = 'x';
  EXPECT_EQ(decode_error(grant_, bytes),
            "CDR offset 54: a string of length 3 is not NUL-terminated "
            "(maglev::control::StepGrant column 'reason')");
  bytes = kGrant;
  bytes[kGrantReasonNulOffset - 6] = 100;  // the length
  EXPECT_EQ(decode_error(grant_, bytes),
            "CDR offset 52: need 100 bytes for a string of 100 bytes, 3 left "
            "(maglev::control::StepGrant column 'reason')");
}

TEST_F(DecoderTest, EnumValueWithoutEnumerator) {
  Bytes bytes = kStatus;
  bytes[kStatusStateOffset] = 9;
  EXPECT_EQ(decode_error(status_, bytes),
            "CDR offset 20: value 9 of enum maglev::control::ParticipantState has no "
            "enumerator (maglev::control::ParticipantStatus column 'state')");
}

TEST_F(DecoderTest, UpToThreePaddingBytesAreAcceptedMoreAreAnError) {
  for (std::size_t padding = 1; padding <= 3; ++padding) {
    Bytes bytes = kGrant;
    bytes.resize(kGrant.size() + padding, 0);
    std::vector<Value> values;
    EXPECT_EQ(grant_.decode(bytes, values), kGrant.size());
  }
  Bytes bytes = kGrant;
  bytes.resize(kGrant.size() + 4, 0);
  EXPECT_EQ(decode_error(grant_, bytes),
            "CDR offset 55: 4 bytes after the last member of maglev::control::StepGrant (at "
            "most 3 bytes of padding are expected)");
}

TEST_F(DecoderTest, UnsupportedEncapsulation) {
  Bytes bytes = kStampLittle;
  bytes[1] = 0x07;  // XCDR2 little-endian (Fast DDS >= 2.10 with XCDR2 data representation)
  EXPECT_EQ(decode_error(stamp_, bytes),
            "CDR offset 0: unsupported encapsulation 0x00 0x07 (expected plain CDR: 0x00 0x01 "
            "little-endian or 0x00 0x00 big-endian)");
}

TEST_F(DecoderTest, UnknownTypeIsAnIdlError) {
  EXPECT_THROW(Decoder(library_, "maglev::bogie::Nope"), IdlError);
}

// Corrupting any byte either still decodes or fails with a CdrError: never a crash, never an
// exception of another kind, never an allocation driven by a corrupt length.
TEST_F(DecoderTest, CorruptBytesGiveCdrErrorsOnly) {
  for (const auto& [decoder, original] :
       {std::pair{&grant_, &kGrant}, {&status_, &kStatus}, {&stamp_, &kStampLittle}}) {
    for (std::size_t i = 0; i < original->size(); ++i) {
      for (const std::uint8_t value :
           {std::uint8_t{0x00}, std::uint8_t{0x02}, std::uint8_t{0x7f}, std::uint8_t{0xff}}) {
        Bytes bytes = *original;
        bytes[i] = value;
        try {
          decoder->decode(bytes);
        } catch (const CdrError&) {
        }
      }
    }
  }
}

TEST(DecoderSequences, RenderedAsJsonLikeLists) {
  const TypeLibrary library = TypeLibrary::parse(
      "struct Seqs { sequence<double> v; sequence<string> s; sequence<boolean> b; };", "s.idl");
  const Decoder decoder(library, "Seqs");
  const Bytes bytes = {
      0x00, 0x01, 0x00, 0x00,                          //
      0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // 0: v count 2, padding
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f,  // 8: 1.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xc0,  // 16: -2
      0x02, 0x00, 0x00, 0x00,                          // 24: s count 2
      0x02, 0x00, 0x00, 0x00, 'a',  0x00, 0x00, 0x00,  // 28: "a", padding
      0x03, 0x00, 0x00, 0x00, 'x',  '"',  0x00, 0x00,  // 36: "x\"", padding
      0x03, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01,        // 44: b count 3, 48: true false true
  };
  EXPECT_EQ(decoder.decode(bytes),
            (std::vector<Value>{std::string("[1.5,-2]"), std::string(R"(["a","x\""])"),
                                std::string("[true,false,true]")}));
}

TEST(DecoderSequences, ImpossibleCountIsRefusedBeforeAllocating) {
  const TypeLibrary library = TypeLibrary::parse("struct S { sequence<double> v; };", "s.idl");
  const Bytes bytes = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0};
  EXPECT_EQ(decode_error(Decoder(library, "S"), bytes),
            "CDR offset 8: a sequence of 4294967295 elements does not fit in the 4 bytes left "
            "(S column 'v')");
}

TEST(FormatValue, ShortestRoundTripText) {
  EXPECT_EQ(format_value(double{0.1f}, TypeKind::kFloat), "0.1");
  EXPECT_EQ(format_value(double{0.1f}, TypeKind::kDouble), "0.10000000149011612");
  EXPECT_EQ(format_value(1e-300, TypeKind::kDouble), "1e-300");
  EXPECT_EQ(format_value(std::int64_t{-3}, TypeKind::kInt32), "-3");
  EXPECT_EQ(format_value(std::uint64_t{18446744073709551615u}, TypeKind::kUInt64),
            "18446744073709551615");
  EXPECT_EQ(format_value(true, TypeKind::kBoolean), "true");
  EXPECT_EQ(format_value(std::nan(""), TypeKind::kDouble), "nan");
  EXPECT_EQ(format_value(std::string("RUNNING"), TypeKind::kEnum), "RUNNING");
}

}  // namespace
}  // namespace maglev::idl
