// The IDL subset: every supported construct resolves to the expected types; errors name the
// file, line and column.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "maglev/idl/type_library.hpp"
#include "test_support.hpp"

namespace maglev::idl {
namespace {

using test::parse_error;

const Member& member(const TypeLibrary& library, std::string_view type, std::string_view name) {
  const StructType* found = library.find_struct(type);
  if (found == nullptr) throw std::runtime_error("no struct " + std::string(type));
  for (const Member& m : found->members) {
    if (m.name == name) return m;
  }
  throw std::runtime_error("no member " + std::string(name));
}

TEST(Parser, EveryPrimitiveSpelling) {
  const TypeLibrary library = TypeLibrary::parse(R"(
    struct P {
      boolean b; char c; octet o; int8 i8; uint8 u8;
      short s; int16 i16; unsigned short us; uint16 u16;
      long l; int32 i32; unsigned long ul; uint32 u32;
      long long ll; int64 i64; unsigned long long ull; uint64 u64;
      float f; double d; string str; string<12> bounded;
    };)",
                                                 "p.idl");
  const std::vector<std::pair<std::string, TypeKind>> expected = {
      {"b", TypeKind::kBoolean},  {"c", TypeKind::kChar},     {"o", TypeKind::kOctet},
      {"i8", TypeKind::kInt8},    {"u8", TypeKind::kUInt8},   {"s", TypeKind::kInt16},
      {"i16", TypeKind::kInt16},  {"us", TypeKind::kUInt16},  {"u16", TypeKind::kUInt16},
      {"l", TypeKind::kInt32},    {"i32", TypeKind::kInt32},  {"ul", TypeKind::kUInt32},
      {"u32", TypeKind::kUInt32}, {"ll", TypeKind::kInt64},   {"i64", TypeKind::kInt64},
      {"ull", TypeKind::kUInt64}, {"u64", TypeKind::kUInt64}, {"f", TypeKind::kFloat},
      {"d", TypeKind::kDouble},   {"str", TypeKind::kString}, {"bounded", TypeKind::kString}};
  const StructType& type = *library.find_struct("P");
  ASSERT_EQ(type.members.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(type.members[i].name, expected[i].first);
    EXPECT_EQ(type.members[i].type.kind, expected[i].second) << expected[i].first;
  }
  EXPECT_EQ(type.members.back().type.bound, 12u);
}

TEST(Parser, ModulesTypedefsConstantsSequencesAndScopes) {
  const TypeLibrary library = TypeLibrary::parse(R"(
    const long kBase = 0x10 >> 2;           // 4
    module outer {
      const unsigned long kRows = (kBase << 1) - 6;   /* 2 */
      typedef double Vec3[3];
      typedef Vec3 Mat[kRows];               // double[2][3]
      typedef sequence<long, kBase * 2> Longs;
      module inner {
        enum Mode { OFF, ON, };
        struct Leaf { Mode mode; };
      };
    };
    module outer {                           // reopened
      module inner {
        struct User {
          Mat m;
          Vec3 v[4];                         // double[4][3]
          sequence<sequence<inner::Leaf>> nested;
          ::outer::Longs longs;
          sequence<string<4>, 7> names;
          Leaf a, b[2];
          double _struct;                    // escaped identifier
        };
      };
    };)",
                                                 "m.idl");
  const char* user = "outer::inner::User";
  EXPECT_EQ(type_name(member(library, user, "m").type), "double[2][3]");
  EXPECT_EQ(type_name(member(library, user, "v").type), "double[4][3]");
  EXPECT_EQ(type_name(member(library, user, "nested").type),
            "sequence<sequence<outer::inner::Leaf>>");
  EXPECT_EQ(type_name(member(library, user, "longs").type), "sequence<long, 8>");
  EXPECT_EQ(type_name(member(library, user, "names").type), "sequence<string<4>, 7>");
  EXPECT_EQ(type_name(member(library, user, "a").type), "outer::inner::Leaf");
  EXPECT_EQ(type_name(member(library, user, "b").type), "outer::inner::Leaf[2]");
  EXPECT_EQ(type_name(member(library, user, "struct").type), "double");
  ASSERT_NE(library.find_enum("outer::inner::Mode"), nullptr);
  EXPECT_EQ(library.find_enum("outer::inner::Mode")->enumerators,
            (std::vector<std::string>{"OFF", "ON"}));
}

TEST(Parser, InheritancePutsBaseMembersFirstAndForwardDeclarationsAreAccepted) {
  const TypeLibrary library = TypeLibrary::parse(R"(
    module m {
      struct Later;
      struct Base { @key long id; };
      struct Derived : Base { double value; };
      struct Later { Derived d; };
    };)",
                                                 "i.idl");
  const StructType& derived = *library.find_struct("m::Derived");
  ASSERT_EQ(derived.members.size(), 2u);
  EXPECT_EQ(derived.members[0].name, "id");
  EXPECT_TRUE(derived.members[0].key);
  EXPECT_EQ(derived.members[1].name, "value");
  EXPECT_NE(library.find_struct("m::Later"), nullptr);
}

TEST(Parser, KeyAnnotationsAndIgnoredAnnotations) {
  const TypeLibrary library = TypeLibrary::parse(R"(
    @topic @extensibility(FINAL)
    struct K {
      @key long a;
      @Key(TRUE) long b;
      @key (FALSE) long c;
      @unit("m") @range(min = 0, max = 10) @default(3) double d;
      long e;
    };)",
                                                 "k.idl");
  const StructType& type = *library.find_struct("K");
  std::vector<bool> keys;
  for (const Member& m : type.members) keys.push_back(m.key);
  EXPECT_EQ(keys, (std::vector<bool>{true, true, false, false, false}));
}

TEST(Parser, IncludedFilesAreResolvedOnceAndNamedInErrors) {
  const auto resolver = test::memory_resolver({
      {"a.idl", "module m { struct A { long x; }; };\n"},
      {"b.idl", "#include \"a.idl\"\nmodule m { struct B { A a; }; };\n"},
      {"bad.idl", "module m {\n  struct Bad { long x };\n};\n"},
  });
  const TypeLibrary library =
      TypeLibrary::parse("#include \"a.idl\"\n#include \"b.idl\"\n", "root.idl", resolver);
  EXPECT_NE(library.find_struct("m::B"), nullptr);
  EXPECT_EQ(parse_error("module n {};\n#include \"bad.idl\"\n", resolver),
            "bad.idl:2:23: expected ';' after member 'x', got '}'");
}

TEST(ParserErrors, SyntaxErrorsNameLineAndColumn) {
  EXPECT_EQ(parse_error("module m {\n  struct S {\n    long a\n  };\n};\n"),
            "test.idl:4:3: expected ';' after member 'a', got '}'");
  EXPECT_EQ(parse_error("module m {\n  struct S { long a; }\n};\n"),
            "test.idl:3:1: expected ';' after struct S, got '}'");
  EXPECT_EQ(parse_error("module m {\n  struct S { long a; };\n"),
            "test.idl:3:1: expected '}' to close module m, got end of file");
  EXPECT_EQ(parse_error("struct S {\n\tlong long long x;\n};"),
            "test.idl:2:12: expected a member name, got the keyword 'long'");
  EXPECT_EQ(parse_error("struct S { long module; };"),
            "test.idl:1:17: expected a member name, got the keyword 'module'");
  EXPECT_EQ(parse_error("  /* never closed\n struct S {};"),
            "test.idl:1:3: unterminated /* comment");
  EXPECT_EQ(parse_error("const string s = \"abc;\n"), "test.idl:1:18: unterminated string literal");
  EXPECT_EQ(parse_error("struct S { long $x; };"), "test.idl:1:17: unexpected character '$'");
  EXPECT_EQ(parse_error("struct S { long x; }; foo"),
            "test.idl:1:23: expected a definition (module, struct, enum, typedef or const), "
            "got 'foo'");
}

TEST(ParserErrors, UnknownNamesAndRedefinitions) {
  EXPECT_EQ(parse_error("module m {\n  struct S { Foo f; };\n};"),
            "test.idl:2:14: unknown type 'Foo'");
  EXPECT_EQ(parse_error("module m { struct A { long x; }; };\nstruct B { A a; };"),
            "test.idl:2:12: unknown type 'A'");  // m::A is not visible from the global scope
  EXPECT_EQ(parse_error("struct S { long x; };\nstruct S { long y; };"),
            "test.idl:2:8: 'S' is already declared (as a struct at test.idl:1:8)");
  EXPECT_EQ(parse_error("struct S { long x; double x; };"),
            "test.idl:1:27: duplicate member 'x' in struct S");
  EXPECT_EQ(parse_error("struct S { S inner; };"),
            "test.idl:1:12: struct 'S' is used before its definition (recursive and "
            "forward-declared types are not supported)");
  EXPECT_EQ(parse_error("module m { };\nstruct S { m x; };"),
            "test.idl:2:12: 'm' is a module, not a type");
  EXPECT_EQ(parse_error("const long N = 3;\nstruct S { double x[M]; };"),
            "test.idl:2:21: unknown constant 'M'");
  EXPECT_EQ(parse_error("enum E { A, B, A };"),
            "test.idl:1:16: 'A' is already declared (as a constant at test.idl:1:10)");
}

TEST(ParserErrors, BadSizesAndConstants) {
  EXPECT_EQ(parse_error("struct S { double x[0]; };"),
            "test.idl:1:21: an array size must be a positive integer, got 0");
  EXPECT_EQ(parse_error("const long N = 2 - 3;\nstruct S { sequence<long, N> x; };"),
            "test.idl:2:27: a sequence bound must be a positive integer, got -1");
  EXPECT_EQ(parse_error("const octet N = 256;"),
            "test.idl:1:17: constant N of type octet cannot hold 256");
  EXPECT_EQ(parse_error("const long N = 1 / 0;"),
            "test.idl:1:18: division by zero in a constant expression");
  EXPECT_EQ(parse_error("const long N = 99999999999999999999;"),
            "test.idl:1:16: integer literal 99999999999999999999 is too large");
}

TEST(ParserErrors, UnsupportedConstructsAreRefusedClearly) {
  EXPECT_EQ(parse_error("struct S {\n  @optional double maybe;\n};"),
            "test.idl:2:3: @optional is not supported (member 'maybe'): Fast DDS 2.9 writes "
            "such a member as a plain one while other DDS implementations add a presence "
            "flag; declare it without @optional");
  EXPECT_EQ(parse_error("@mutable struct S { long x; };"),
            "test.idl:1:1: @mutable is not supported (struct S): it changes the CDR layout or "
            "is not implemented by Fast DDS 2.9");
  EXPECT_EQ(parse_error("@extensibility(APPENDABLE) struct S { long x; };"),
            "test.idl:1:1: only @extensibility(FINAL) is supported (struct S): appendable and "
            "mutable types change the CDR layout");
  EXPECT_EQ(parse_error("struct S { @frobnicate long x; };"),
            "test.idl:1:12: unknown annotation @frobnicate (member 'x')");
  EXPECT_EQ(parse_error("@key struct S { long x; };"),
            "test.idl:1:1: @key applies to struct members only (struct S)");
  EXPECT_EQ(parse_error("union U switch (long) { case 1: long x; };"),
            "test.idl:1:1: unions are not supported yet");
  EXPECT_EQ(parse_error("struct S { long double x; };"),
            "test.idl:1:12: long double is not supported");
  EXPECT_EQ(parse_error("struct S { wstring x; };"),
            "test.idl:1:12: wchar and wstring are not supported");
  EXPECT_EQ(parse_error("struct S { map<long, long> x; };"),
            "test.idl:1:12: maps are not supported yet");
  EXPECT_EQ(parse_error("#ifdef FOO\nstruct S { long x; };\n#endif\n"),
            "test.idl:1:1: preprocessor directive #ifdef is not supported (only #include, "
            "#pragma and include guards)");
  EXPECT_EQ(parse_error("#define N 4\n"),
            "test.idl:1:1: #define with a value is not supported (no macro expansion)");
  EXPECT_EQ(parse_error("struct S { long x; }; #include \"a.idl\""),
            "test.idl:1:23: '#' must start a line (preprocessor directive)");
}

TEST(ParserErrors, ErrorCarriesItsLocation) {
  try {
    TypeLibrary::parse("\n\n   struct S { Unknown u; };", "where.idl");
    FAIL() << "parsed";
  } catch (const IdlError& error) {
    EXPECT_EQ(error.location().file, "where.idl");
    EXPECT_EQ(error.location().line, 3);
    EXPECT_EQ(error.location().column, 15);
    EXPECT_EQ(error.message(), "unknown type 'Unknown'");
  }
}

TEST(ParserErrors, UnknownStructLookupNamesTheLibrary) {
  const TypeLibrary library = TypeLibrary::parse("struct S { long x; };", "lib.idl");
  try {
    library.struct_type("maglev::Missing");
    FAIL() << "found";
  } catch (const IdlError& error) {
    EXPECT_STREQ(error.what(), "lib.idl: no struct named 'maglev::Missing'");
  }
}

}  // namespace
}  // namespace maglev::idl
