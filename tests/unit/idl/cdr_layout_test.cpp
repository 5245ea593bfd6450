// Every supported construct (tests/unit/idl/data/cdr_layout.idl), serialised by
// fastddsgen-generated code through Fast CDR 1.0 and decoded with the parsed IDL. Variants
// change string and sequence lengths so that each member meets every alignment situation.

#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include "cdr_layoutPubSubTypes.h"
#include "maglev/idl/decoder.hpp"
#include "published_bytes.hpp"
#include "test_support.hpp"

namespace maglev::idl {
namespace {

using test::Bytes;

TypeLibrary layout_library() {
  return TypeLibrary::parse_file(test::kSourceDir / "tests/unit/idl/data/cdr_layout.idl");
}

using test::publish;
using test::publish_big_endian;

std::string number(double value) {
  char text[64];
  return {text, std::to_chars(text, text + sizeof text, value).ptr};
}

template <class T, class Format>
std::string list(const std::vector<T>& items, Format format) {
  std::string text = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i != 0) text += ',';
    text += format(items[i]);
  }
  return text + "]";
}

std::string quoted(const std::string& text) {
  return "\"" + text + "\"";
}

const char* color_name(layout::inner::Color color) {
  switch (color) {
    case layout::inner::RED:
      return "RED";
    case layout::inner::GREEN:
      return "GREEN";
    case layout::inner::BLUE:
      return "BLUE";
  }
  return "?";
}

// A sample whose lengths depend on `n` (0..3).
layout::Everything make_everything(int n) {
  const auto count = static_cast<std::size_t>(n);
  layout::Everything e;
  e.id(1000u + static_cast<std::uint32_t>(n));
  e.flag(n % 2 == 0);
  e.after_bool(1.25);
  e.empty_doubles(std::vector<double>(count, 0.5));
  e.after_empty_doubles(0xCAFEu);
  e.u64s(std::vector<std::uint64_t>(count, 0x1122334455667788ull));
  e.after_u64s(-2.5);
  e.small().o(0xAB);
  e.after_small(0xBEEF);
  e.text(std::string(count * 3 + 1, 't'));
  e.after_text(3.75);
  e.bounded_text(std::string(count, 'b'));
  e.letter('Z');
  e.i8(-2);
  e.u8(250);
  e.i16(-3);
  e.u16(65000);
  e.i32(-4);
  e.u32(4000000000u);
  e.i64(-5);
  e.u64(18446744073709551615ull);
  e.s(-32768);
  e.us(1);
  e.l(-2147483647 - 1);
  e.ul(2);
  e.ll(-9000000000LL);
  e.ull(3);
  e.f(0.1f);
  e.matrix({{{1, 2, 3}, {4, 5, 6}}});
  e.vec({7, 8, 9});
  e.vecs({{{10, 11, 12}, {13, 14, 15}}});
  e.color(layout::inner::BLUE);
  e.colors({layout::inner::GREEN, layout::inner::RED});
  e.names(std::vector<std::string>(count, "nm"));
  e.bounded_longs(std::vector<std::int32_t>(count, -7));
  e.labels({std::string(count, 'x'), "yy"});
  e.bools({true, false, true});
  e.bool_seq(std::vector<bool>(count, true));
  e.pairs()[0].tag(1);
  e.pairs()[0].value(1.5);
  e.pairs()[1].tag(2);
  e.pairs()[1].value(2.5);
  e.pair_seq(std::vector<layout::inner::Pair>(count));
  for (std::size_t i = 0; i < count; ++i) {
    e.pair_seq()[i].tag(static_cast<std::uint8_t>(i));
    e.pair_seq()[i].value(static_cast<double>(i) + 0.25);
  }
  e.typedef_seq(std::vector<double>(count, 6.5));
  e.nested_seq(std::vector<std::vector<std::int16_t>>(count, std::vector<std::int16_t>(count, 9)));
  e.color_seq(std::vector<layout::inner::Color>(count, layout::inner::GREEN));
  e.chars(std::vector<char>(count, 'c'));
  e.tail(0xEE);
  return e;
}

std::vector<Value> expected_values(const layout::Everything& e) {
  std::vector<Value> v;
  v.emplace_back(std::uint64_t{e.id()});
  v.emplace_back(e.flag());
  v.emplace_back(e.after_bool());
  v.emplace_back(list(e.empty_doubles(), number));
  v.emplace_back(std::uint64_t{e.after_empty_doubles()});
  v.emplace_back(list(e.u64s(), [](std::uint64_t x) { return std::to_string(x); }));
  v.emplace_back(e.after_u64s());
  v.emplace_back(std::uint64_t{e.small().o()});
  v.emplace_back(std::uint64_t{e.after_small()});
  v.emplace_back(e.text());
  v.emplace_back(e.after_text());
  v.emplace_back(std::string(e.bounded_text().c_str()));  // string<8> is a fixed_string<8>
  v.emplace_back(std::string(1, e.letter()));
  v.emplace_back(std::int64_t{e.i8()});
  v.emplace_back(std::uint64_t{e.u8()});
  v.emplace_back(std::int64_t{e.i16()});
  v.emplace_back(std::uint64_t{e.u16()});
  v.emplace_back(std::int64_t{e.i32()});
  v.emplace_back(std::uint64_t{e.u32()});
  v.emplace_back(std::int64_t{e.i64()});
  v.emplace_back(std::uint64_t{e.u64()});
  v.emplace_back(std::int64_t{e.s()});
  v.emplace_back(std::uint64_t{e.us()});
  v.emplace_back(std::int64_t{e.l()});
  v.emplace_back(std::uint64_t{e.ul()});
  v.emplace_back(std::int64_t{e.ll()});
  v.emplace_back(std::uint64_t{e.ull()});
  v.emplace_back(double{e.f()});
  for (const auto& row : e.matrix()) {
    for (const double x : row) v.emplace_back(x);
  }
  for (const double x : e.vec()) v.emplace_back(x);
  for (const auto& row : e.vecs()) {
    for (const double x : row) v.emplace_back(x);
  }
  v.emplace_back(std::string(color_name(e.color())));
  for (const auto c : e.colors()) v.emplace_back(std::string(color_name(c)));
  v.emplace_back(list(e.names(), quoted));
  v.emplace_back(list(e.bounded_longs(), [](std::int32_t x) { return std::to_string(x); }));
  for (const auto& label : e.labels()) v.emplace_back(label);
  for (const bool b : e.bools()) v.emplace_back(b);
  v.emplace_back(list(e.bool_seq(), [](bool b) { return std::string(b ? "true" : "false"); }));
  for (const auto& pair : e.pairs()) {
    v.emplace_back(std::uint64_t{pair.tag()});
    v.emplace_back(pair.value());
  }
  v.emplace_back(list(e.pair_seq(), [](const layout::inner::Pair& p) {
    return "{\"tag\":" + std::to_string(p.tag()) + ",\"value\":" + number(p.value()) + "}";
  }));
  v.emplace_back(list(e.typedef_seq(), number));
  v.emplace_back(list(e.nested_seq(), [](const std::vector<std::int16_t>& inner) {
    return list(inner, [](std::int16_t x) { return std::to_string(x); });
  }));
  v.emplace_back(list(e.color_seq(), [](layout::inner::Color c) { return quoted(color_name(c)); }));
  v.emplace_back(list(e.chars(), [](char c) { return quoted(std::string(1, c)); }));
  v.emplace_back(std::uint64_t{e.tail()});
  return v;
}

TEST(CdrLayout, EveryConstructMatchesFastCdr) {
  const TypeLibrary library = layout_library();
  const Decoder decoder(library, "layout::Everything");
  for (int n = 0; n <= 3; ++n) {
    SCOPED_TRACE("variant " + std::to_string(n));
    layout::Everything sample = make_everything(n);
    const std::vector<Value> expected = expected_values(sample);
    ASSERT_EQ(expected.size(), decoder.columns().size());

    const Bytes little = publish<layout::EverythingPubSubType>(sample);
    std::vector<Value> values;
    EXPECT_EQ(decoder.decode(little, values), little.size());
    ASSERT_EQ(values.size(), expected.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      EXPECT_EQ(values[i], expected[i]) << decoder.columns()[i].path;
    }
    EXPECT_EQ(decoder.decode(publish_big_endian(sample)), expected);
  }
}

TEST(CdrLayout, ColumnsOfEverything) {
  const std::vector<Column> columns = flatten(layout_library(), "layout::Everything");
  ASSERT_EQ(columns.size(), 64u);
  EXPECT_EQ(columns.back(), (Column{"tail", TypeKind::kOctet, "octet", false}));
  EXPECT_EQ(columns[0], (Column{"id", TypeKind::kUInt32, "unsigned long", true}));
  EXPECT_EQ(columns[3], (Column{"empty_doubles", TypeKind::kSequence, "sequence<double>", false}));
  EXPECT_EQ(columns[7].path, "small.o");
  EXPECT_EQ(columns[28].path, "matrix[0][0]");
  EXPECT_EQ(columns[33].path, "matrix[1][2]");
  EXPECT_EQ(columns[39].path, "vecs[0][2]");
  EXPECT_EQ(columns[43], (Column{"color", TypeKind::kEnum, "layout::inner::Color", false}));
  EXPECT_EQ(columns[47].type, "sequence<long, 5>");
  EXPECT_EQ(columns[54].path, "pairs[0].tag");
  EXPECT_EQ(columns[60].type, "sequence<sequence<short>>");
}

TEST(CdrLayout, SequencesOfArraysAndArraysOfSequences) {
  layout::Shapes shapes;
  shapes.vec_seq({{1.0, 2.0, 3.0}, {4.0, 5.0, 6.5}});
  shapes.seq_array({std::vector<std::int32_t>{5}, std::vector<std::int32_t>{6, -7}});
  shapes.short_names({"ab", "", "wxyz"});
  shapes.after(9);
  const TypeLibrary library = layout_library();
  const Decoder decoder(library, "layout::Shapes");
  EXPECT_EQ(decoder.columns().size(), 5u);
  const std::vector<Value> expected = {std::string("[[1,2,3],[4,5,6.5]]"), std::string("[5]"),
                                       std::string("[6,-7]"), std::string(R"(["ab","","wxyz"])"),
                                       std::uint64_t{9}};
  const Bytes bytes = publish<layout::ShapesPubSubType>(shapes);
  std::vector<Value> values;
  EXPECT_EQ(decoder.decode(bytes, values), bytes.size());
  EXPECT_EQ(values, expected);
  EXPECT_EQ(decoder.decode(publish_big_endian(shapes)), expected);
}

// Members of 1, 2, 4 and 8 bytes after one another: the padding Fast CDR writes is exactly
// that of plain CDR (each primitive aligned to its size from the end of the header).
TEST(CdrLayout, OddStructOffsets) {
  layout::Odd odd;
  odd.a(0xA1);
  odd.b(0xB2B2B2B2B2B2B2B2ull);
  odd.c('c');
  odd.d(-4);
  odd.e(0xE5);
  odd.f(-0.75f);
  odd.g(true);
  odd.h(1e300);
  const Bytes bytes = publish<layout::OddPubSubType>(odd);
  // a@0, b@8, c@16, d@18, e@20, f@24, g@28, h@32..40.
  ASSERT_EQ(bytes.size(), 4u + 40u);
  EXPECT_EQ(bytes[4 + 0], 0xA1);
  EXPECT_EQ(bytes[4 + 8], 0xB2);
  EXPECT_EQ(bytes[4 + 16], 'c');
  EXPECT_EQ(bytes[4 + 20], 0xE5);
  EXPECT_EQ(bytes[4 + 28], 1);
  const TypeLibrary library = layout_library();
  EXPECT_EQ(Decoder(library, "layout::Odd").decode(bytes),
            (std::vector<Value>{std::uint64_t{0xA1}, std::uint64_t{0xB2B2B2B2B2B2B2B2ull},
                                std::string("c"), std::int64_t{-4}, std::uint64_t{0xE5}, -0.75,
                                true, 1e300}));
}

}  // namespace
}  // namespace maglev::idl
