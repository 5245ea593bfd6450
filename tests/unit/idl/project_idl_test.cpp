// The product's IDL files parse (with include resolution), define the topic types with the
// expected members, and give a self-contained schema text.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "maglev/idl/compare.hpp"
#include "maglev/idl/type_library.hpp"
#include "test_support.hpp"

namespace maglev::idl {
namespace {

using test::kBogieIdlDir;
using test::kIdlDir;
using test::project_library;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

TEST(ProjectIdl, BogieFileAndItsIncludeDefineEveryTopicType) {
  const TypeLibrary library = project_library();
  for (const char* name :
       {"maglev::StepStamp", "maglev::bogie::DisturbanceLoads", "maglev::bogie::PlantState",
        "maglev::bogie::GapMeasurement", "maglev::bogie::CoilCommand", "maglev::bogie::CoilCurrent",
        "maglev::control::ParticipantStatus", "maglev::control::StepGrant",
        "maglev::events::FaultEvent"}) {
    const StructType* type = library.find_struct(name);
    ASSERT_NE(type, nullptr) << name;
    EXPECT_EQ(type->name, name);
  }
  // StepStamp, the fault event, the two control records and the recorder's two batch types,
  // the five bogie types.
  EXPECT_EQ(library.structs().size(), 11u);
  EXPECT_EQ(library.structs().front()->name, "maglev::StepStamp");  // included file first
  EXPECT_NE(library.find_struct("::maglev::bogie::PlantState"), nullptr);
  EXPECT_EQ(library.find_struct("PlantState"), nullptr);  // fully qualified names only
  EXPECT_EQ(library.find_struct("maglev::bogie::Nope"), nullptr);
  EXPECT_NE(library.find_enum("maglev::control::ParticipantState"), nullptr);
  EXPECT_EQ(library.label(),
            std::filesystem::canonical(kBogieIdlDir / "maglev_bogie.idl").string());
}

TEST(ProjectIdl, GapMeasurementMembers) {
  const TypeLibrary library = project_library();
  const StructType& type = *library.find_struct("maglev::bogie::GapMeasurement");
  ASSERT_EQ(type.members.size(), 3u);
  EXPECT_EQ(type.members[0].name, "stamp");
  ASSERT_EQ(type.members[0].type.kind, TypeKind::kStruct);
  EXPECT_EQ(type.members[0].type.structure.get(), library.find_struct("maglev::StepStamp"));
  EXPECT_EQ(type.members[1].name, "gap_m");
  EXPECT_EQ(type.members[1].type.kind, TypeKind::kDouble);
  EXPECT_EQ(type.members[1].type.dims, std::vector<std::uint32_t>{4});
  EXPECT_EQ(type_name(type.members[2].type), "unsigned long[4]");
  EXPECT_FALSE(type.has_keys());
}

TEST(ProjectIdl, StepStampKinds) {
  const TypeLibrary library = project_library();
  const StructType& stamp = *library.find_struct("maglev::StepStamp");
  ASSERT_EQ(stamp.members.size(), 3u);
  EXPECT_EQ(stamp.members[0].type.kind, TypeKind::kUInt32);
  EXPECT_EQ(stamp.members[1].type.kind, TypeKind::kUInt64);
  EXPECT_EQ(stamp.members[2].type.kind, TypeKind::kInt64);
}

TEST(ProjectIdl, ParticipantStatusIsKeyedByNameAndUsesTheStateEnum) {
  const TypeLibrary library = project_library();
  const StructType& type = *library.find_struct("maglev::control::ParticipantStatus");
  ASSERT_EQ(type.members.size(), 8u);
  EXPECT_TRUE(type.has_keys());
  EXPECT_EQ(type.members[0].name, "name");
  EXPECT_TRUE(type.members[0].key);
  EXPECT_EQ(type.members[0].type.kind, TypeKind::kString);
  for (std::size_t i = 1; i < type.members.size(); ++i) EXPECT_FALSE(type.members[i].key) << i;
  const TypeRef& state = type.members[2].type;
  ASSERT_EQ(state.kind, TypeKind::kEnum);
  EXPECT_EQ(state.enumeration->name, "maglev::control::ParticipantState");
  EXPECT_EQ(
      state.enumeration->enumerators,
      (std::vector<std::string>{"STARTING", "READY", "RUNNING", "DONE", "FAILED", "ABORTED"}));
  EXPECT_EQ(type.members[3].type.kind, TypeKind::kInt64);  // completed_step
  EXPECT_EQ(type.members[7].name, "summary_json");
}

TEST(ProjectIdl, StepGrantMembers) {
  const TypeLibrary library = project_library();
  const StructType& type = *library.find_struct("maglev::control::StepGrant");
  std::vector<std::string> names;
  std::vector<std::string> types;
  for (const Member& member : type.members) {
    names.push_back(member.name);
    types.push_back(type_name(member.type));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"run_id", "through_step", "final_step", "complete",
                                             "real_time", "start_wall_ns", "abort", "reason"}));
  EXPECT_EQ(types, (std::vector<std::string>{"unsigned long", "long long", "long long", "boolean",
                                             "boolean", "long long", "boolean", "string"}));
  EXPECT_FALSE(type.has_keys());
}

TEST(ProjectIdl, IncludeWithoutResolverIsAnErrorAtTheDirective) {
  const std::string text = read_text(kBogieIdlDir / "maglev_bogie.idl");
  try {
    TypeLibrary::parse(text, "recording:maglev::bogie::PlantState");
    FAIL() << "parsed";
  } catch (const IdlError& error) {
    EXPECT_EQ(error.location().line, 1);
    EXPECT_EQ(error.location().column, 1);
    EXPECT_NE(std::string(error.what())
                  .find("recording:maglev::bogie::PlantState:1:1: "
                        "cannot resolve #include \"maglev_common.idl\""),
              std::string::npos)
        << error.what();
  }
}

TEST(ProjectIdl, MissingIncludeDirectoryIsReported) {
  const auto temp = std::filesystem::temp_directory_path() / "maglev_idl_missing_include";
  std::filesystem::create_directories(temp);
  const auto copy = temp / "maglev_bogie.idl";
  std::filesystem::copy_file(kBogieIdlDir / "maglev_bogie.idl", copy,
                             std::filesystem::copy_options::overwrite_existing);
  try {
    TypeLibrary::parse_file(copy);
    FAIL() << "parsed";
  } catch (const IdlError& error) {
    EXPECT_NE(std::string(error.what())
                  .find(":1:1: cannot find included file "
                        "\"maglev_common.idl\""),
              std::string::npos)
        << error.what();
  }
  std::filesystem::remove_all(temp);
}

TEST(SchemaText, BogieSchemaIsSelfContainedAndDefinesTheSameTypes) {
  const std::string schema = schema_text(kBogieIdlDir / "maglev_bogie.idl", {kIdlDir});
  // No live preprocessor line is left, the common types are inlined, comments are kept.
  std::size_t line_start = 0;
  while (line_start < schema.size()) {
    const auto first = schema.find_first_not_of(" \t", line_start);
    ASSERT_FALSE(first != std::string::npos && schema[first] == '#')
        << schema.substr(line_start, 60);
    const auto end = schema.find('\n', line_start);
    line_start = end == std::string::npos ? schema.size() : end + 1;
  }
  EXPECT_NE(schema.find("struct StepStamp"), std::string::npos);
  EXPECT_NE(schema.find("struct ParticipantStatus"), std::string::npos);
  EXPECT_NE(schema.find("// Carried by every data sample"), std::string::npos);
  EXPECT_NE(schema.find("// #include \"maglev_common.idl\""), std::string::npos);
  EXPECT_NE(schema.find("// The four-pole permanent-magnet bogie"), std::string::npos);
  EXPECT_LT(schema.find("struct StepStamp"), schema.find("struct PlantState"));

  const TypeLibrary standalone = TypeLibrary::parse(schema, "schema");  // no resolver
  const TypeLibrary project = project_library();
  ASSERT_EQ(standalone.structs().size(), project.structs().size());
  for (const auto& type : project.structs()) {
    std::string difference;
    EXPECT_TRUE(same_type_definition(project, standalone, type->name, &difference)) << difference;
  }
}

TEST(SchemaText, CommonFileHasNothingToInline) {
  const auto common = kIdlDir / "maglev_common.idl";
  EXPECT_EQ(schema_text(common, {}), read_text(common));
}

TEST(SchemaText, EachFileIsInlinedOnceAndOtherDirectivesAreCommentedOut) {
  const auto resolver = test::memory_resolver({
      {"base.idl",
       "#ifndef BASE_IDL\n#define BASE_IDL\nmodule m { struct Base { long x; }; };\n"
       "#endif\n"},
      {"left.idl", "#include \"base.idl\"\nmodule m { struct Left { Base b; }; };\n"},
      {"right.idl", "#include <base.idl>\nmodule m { struct Right { Base b; }; };"},
  });
  const std::string root =
      "#pragma once\n#include \"left.idl\"\n#include \"right.idl\"\n"
      "/* #include \"not_a_directive.idl\" */\nmodule m { struct Top { Left l; Right r; }; };\n";
  const std::string schema = schema_text(root, "root.idl", resolver);
  EXPECT_EQ(schema.find("struct Base"), schema.rfind("struct Base")) << schema;
  EXPECT_NE(schema.find("// #pragma once"), std::string::npos);
  EXPECT_NE(schema.find("// #include <base.idl>  (already inlined above)"), std::string::npos)
      << schema;
  EXPECT_NE(schema.find("/* #include \"not_a_directive.idl\" */"), std::string::npos);
  const TypeLibrary library = TypeLibrary::parse(schema, "schema");
  EXPECT_NE(library.find_struct("m::Top"), nullptr);
  // The original parses the same with its includes.
  const TypeLibrary with_includes = TypeLibrary::parse(root, "root.idl", resolver);
  std::string difference;
  EXPECT_TRUE(same_type_definition(library, with_includes, "m::Top", &difference)) << difference;
}

TEST(SchemaText, UnresolvableIncludeIsAnError) {
  try {
    schema_text("\n  #include \"nowhere.idl\"\n", "root.idl", test::memory_resolver({}));
    FAIL() << "no error";
  } catch (const IdlError& error) {
    EXPECT_STREQ(error.what(), "root.idl:2:3: cannot find included file \"nowhere.idl\"");
  }
}

}  // namespace
}  // namespace maglev::idl
