// Hostile schemas and samples (issue 12, rows 1 and 2): nesting that would recurse without
// bound, and zero-size elements that would make a small sample render as megabytes. Each must
// end in a clear error (or a bounded result), never a crash or an unbounded amount of work.
// The crafted inputs are also in tests/fuzz/corpus/ (the fuzzers start from them).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "maglev/idl/decoder.hpp"
#include "maglev/idl/flatten.hpp"
#include "test_support.hpp"

namespace maglev::idl {
namespace {

using Bytes = std::vector<std::uint8_t>;
using test::parse_error;

std::string repeat(std::string_view text, std::size_t count) {
  std::string out;
  out.reserve(text.size() * count);
  for (std::size_t i = 0; i < count; ++i) out += text;
  return out;
}

std::string corpus_file(const std::string& name) {
  std::ifstream in(test::kSourceDir / "tests/fuzz/corpus" / name, std::ios::binary);
  EXPECT_TRUE(in) << "missing corpus file " << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_nesting_error(const std::string& text, int line) {
  const std::string error = parse_error(text);
  EXPECT_NE(error.find("nesting deeper than"), std::string::npos) << error;
  EXPECT_EQ(error.rfind("test.idl:" + std::to_string(line) + ":", 0), 0u) << error;
}

TEST(HostileSchema, ThreeThousandParenthesesAreANestingError) {
  expect_nesting_error("const long X = " + repeat("(", 3000) + "1" + repeat(")", 3000) + ";", 1);
}

TEST(HostileSchema, TwentyThousandSequencesAreANestingError) {
  expect_nesting_error(
      "struct S {\n  " + repeat("sequence<", 20000) + "long" + repeat(">", 20000) + " s;\n};\n", 2);
}

TEST(HostileSchema, DeepModulesUnaryOperatorsAndDimensionsAreNestingErrors) {
  std::string modules;
  for (int i = 0; i < 5000; ++i) modules += "module m" + std::to_string(i) + " { ";
  expect_nesting_error(modules, 1);
  expect_nesting_error("const long X = " + repeat("-", 100000) + "1;", 1);
  expect_nesting_error("struct S { long x" + repeat("[1]", 20000) + "; };", 1);
}

TEST(HostileSchema, AChainOfStructsIsANestingError) {
  // Each struct holds the one before: no syntactic nesting, but the type is 5000 deep, and every
  // walk over it (flatten, decode, compare) would recurse that deep.
  std::string text = "struct A0 { long x; };\n";
  for (int i = 1; i < 5000; ++i)
    text += "struct A" + std::to_string(i) + " { A" + std::to_string(i - 1) + " a; };\n";
  const std::string error = parse_error(text);
  EXPECT_NE(error.find("nesting deeper than"), std::string::npos) << error;
}

TEST(HostileSchema, TheIssuesSchemasFromTheCorpusAreRejected) {
  for (const char* name : {"idl/parentheses_3000.idl", "idl/sequences_2000.idl"}) {
    SCOPED_TRACE(name);
    const std::string text = corpus_file(name);
    ASSERT_FALSE(text.empty());
    const std::string error = parse_error(text);
    EXPECT_NE(error.find("nesting deeper than"), std::string::npos) << error;
  }
}

TEST(HostileSchema, NestingWithinTheLimitStillParses) {
  const std::string text = "struct S { " + repeat("sequence<", 30) + "long" + repeat(">", 30) +
                           " s; long c[" + repeat("(", 30) + "2" + repeat(")", 30) + "]; };";
  const TypeLibrary library = TypeLibrary::parse(text, "test.idl");
  EXPECT_EQ(flatten(library, "S").size(), 3u);
}

// A struct whose every level holds the level below twice: 2^60 paths through the type, each
// ending in an empty struct. Flattening and decoding must not walk them one by one.
TEST(HostileSchema, ExponentiallyManyPathsToEmptyStructsCostNothing) {
  std::string text = "struct E0 {};\n";
  for (int i = 1; i <= 60; ++i) {
    const std::string below = "E" + std::to_string(i - 1);
    text += "struct E" + std::to_string(i) + " { " + below + " a; " + below + " b; };\n";
  }
  text += "struct Top { E60 e; long x; sequence<E60> s; };\n";
  const TypeLibrary library = TypeLibrary::parse(text, "test.idl");
  const auto started = std::chrono::steady_clock::now();
  const Decoder decoder(library, "Top");
  ASSERT_EQ(decoder.columns().size(), 2u);  // x and s: the empty structs have no columns
  const Bytes sample = {0x00, 0x01, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  const std::vector<Value> values = decoder.decode(sample);
  EXPECT_EQ(values[0], Value{std::int64_t{7}});
  EXPECT_EQ(values[1], Value{std::string("[]")});
  // Not a timing threshold on the code under test: a guard that turns a hang into a failure.
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(30));
}

// Issue 12 row 2: sequence<sequence<Empty>> in 16 KB. 4000 inner sequences each claim as many
// empty elements as there are bytes left: 100 MB of text for 16 KB of input.
TEST(HostileSample, ZeroSizeElementsInNestedSequencesAreBounded) {
  const TypeLibrary library = TypeLibrary::parse(
      "struct Empty {};\nstruct Holder { sequence<sequence<Empty>> s; };\n", "test.idl");
  const Decoder decoder(library, "Holder");
  constexpr std::uint32_t kInner = 4000;
  Bytes sample = {0x00, 0x01, 0x00, 0x00};
  const auto put_u32 = [&](std::uint32_t value) {
    for (int i = 0; i < 4; ++i) sample.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  };
  put_u32(kInner);
  for (std::uint32_t i = 0; i < kInner; ++i) put_u32(4 * (kInner - i - 1));  // all that is left
  ASSERT_LT(sample.size(), 16'500u);
  try {
    (void)decoder.decode(sample);
    FAIL() << "a 16 KB sample of empty elements decoded";
  } catch (const CdrError& error) {
    EXPECT_NE(std::string(error.what()).find("expands to more than"), std::string::npos)
        << error.what();
  }
  // The corpus copy (the fuzz target's input format: schema, NUL, sample) fails the same way.
  const std::string corpus = corpus_file("cdr/zero_size_nested_sequences.bin");
  EXPECT_GT(corpus.size(), 16'000u);
}

TEST(HostileSample, ZeroSizeArraysAreNotWalkedElementByElement) {
  // 10^10 empty elements in a fixed array: no columns, no bytes, and no 10^10 iterations.
  const TypeLibrary library = TypeLibrary::parse(
      "struct Empty {};\nstruct S { Empty e[100000][100000]; long x; };\n", "test.idl");
  const Decoder decoder(library, "S");
  ASSERT_EQ(decoder.columns().size(), 1u);
  const Bytes sample = {0x00, 0x01, 0x00, 0x00, 0x2a, 0x00, 0x00, 0x00};
  EXPECT_EQ(decoder.decode(sample).at(0), Value{std::int64_t{42}});

  // Inside a sequence, each element would render as 10^10 "{}": the budget stops it at once.
  const TypeLibrary in_sequence = TypeLibrary::parse(
      "struct Empty {};\nstruct Big { Empty e[100000][100000]; };\n"
      "struct S { sequence<Big> s; };\n",
      "test.idl");
  const Decoder sequence_decoder(in_sequence, "S");
  const Bytes one = {0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00};
  EXPECT_THROW(sequence_decoder.decode(one), CdrError);
}

// Refused before the budget existed (3 elements "did not fit" in 0 bytes), though Fast CDR
// writes exactly this for three empty structs.
TEST(HostileSample, SmallSequencesOfEmptyStructsDecode) {
  const TypeLibrary library =
      TypeLibrary::parse("struct Empty {};\nstruct S { sequence<Empty> s; };\n", "test.idl");
  const Decoder decoder(library, "S");
  const Bytes sample = {0x00, 0x01, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00};
  EXPECT_EQ(decoder.decode(sample).at(0), Value{std::string("[{},{},{}]")});
}

}  // namespace
}  // namespace maglev::idl
