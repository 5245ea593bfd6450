// Flattening a struct into CSV columns: paths, kinds, key flags, order.

#include "maglev/idl/flatten.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.hpp"

namespace maglev::idl {
namespace {

std::vector<std::string> paths(const std::vector<Column>& columns) {
  std::vector<std::string> result;
  for (const Column& column : columns) result.push_back(column.path);
  return result;
}

TEST(Flatten, PlantStateColumns) {
  const std::vector<Column> columns = flatten(test::project_library(), "maglev::bogie::PlantState");
  const std::vector<std::string> expected = {"stamp.run_id",
                                             "stamp.step",
                                             "stamp.sim_time_ns",
                                             "z_m",
                                             "alpha_rad",
                                             "beta_rad",
                                             "z_rate_m_s",
                                             "alpha_rate_rad_s",
                                             "beta_rate_rad_s",
                                             "pole_gap_m[0]",
                                             "pole_gap_m[1]",
                                             "pole_gap_m[2]",
                                             "pole_gap_m[3]",
                                             "pole_force_n[0]",
                                             "pole_force_n[1]",
                                             "pole_force_n[2]",
                                             "pole_force_n[3]",
                                             "coil_force_n[0]",
                                             "coil_force_n[1]",
                                             "coil_force_n[2]",
                                             "coil_force_n[3]",
                                             "disturbance.force_z_n",
                                             "disturbance.torque_alpha_nm",
                                             "disturbance.torque_beta_nm",
                                             "disturbance.pole_load_n[0]",
                                             "disturbance.pole_load_n[1]",
                                             "disturbance.pole_load_n[2]",
                                             "disturbance.pole_load_n[3]"};
  EXPECT_EQ(paths(columns), expected);
  ASSERT_EQ(columns.size(), 28u);
  EXPECT_EQ(columns[0], (Column{"stamp.run_id", TypeKind::kUInt32, "unsigned long", false}));
  EXPECT_EQ(columns[1], (Column{"stamp.step", TypeKind::kUInt64, "unsigned long long", false}));
  EXPECT_EQ(columns[2], (Column{"stamp.sim_time_ns", TypeKind::kInt64, "long long", false}));
  for (std::size_t i = 3; i < columns.size(); ++i) {
    EXPECT_EQ(columns[i].kind, TypeKind::kDouble) << columns[i].path;
    EXPECT_EQ(columns[i].type, "double");
    EXPECT_FALSE(columns[i].key);
  }
}

TEST(Flatten, GapMeasurementAndParticipantStatus) {
  const TypeLibrary library = test::project_library();
  const std::vector<Column> gaps = flatten(library, "maglev::bogie::GapMeasurement");
  ASSERT_EQ(gaps.size(), 11u);
  EXPECT_EQ(gaps[3].path, "gap_m[0]");
  EXPECT_EQ(gaps[10], (Column{"status[3]", TypeKind::kUInt32, "unsigned long", false}));

  const std::vector<Column> status = flatten(library, "maglev::control::ParticipantStatus");
  EXPECT_EQ(paths(status),
            (std::vector<std::string>{"name", "run_id", "state", "completed_step", "digest",
                                      "samples_published", "detail", "summary_json"}));
  EXPECT_EQ(status[0], (Column{"name", TypeKind::kString, "string", true}));
  EXPECT_EQ(status[2],
            (Column{"state", TypeKind::kEnum, "maglev::control::ParticipantState", false}));
  EXPECT_FALSE(status[6].key);
}

TEST(Flatten, ArraysOfStructsMultiDimensionalArraysAndSequences) {
  const TypeLibrary library = TypeLibrary::parse(R"(
    module m {
      struct Id { @key long site; long unit; };
      struct Point { float x; float y; };
      struct Shape {
        @key Id id;                  // only Id's own key counts
        Point corners[2];
        double grid[2][2];
        sequence<Point, 4> path;     // one column
        string<8> label;
        char tag;
      };
    };)",
                                                 "shape.idl");
  const std::vector<Column> columns = flatten(library, "m::Shape");
  EXPECT_EQ(paths(columns),
            (std::vector<std::string>{"id.site", "id.unit", "corners[0].x", "corners[0].y",
                                      "corners[1].x", "corners[1].y", "grid[0][0]", "grid[0][1]",
                                      "grid[1][0]", "grid[1][1]", "path", "label", "tag"}));
  EXPECT_TRUE(columns[0].key);
  EXPECT_FALSE(columns[1].key);
  EXPECT_FALSE(columns[2].key);
  EXPECT_EQ(columns[2].kind, TypeKind::kFloat);
  EXPECT_EQ(columns[10], (Column{"path", TypeKind::kSequence, "sequence<m::Point, 4>", false}));
  EXPECT_EQ(columns[11].type, "string<8>");
  EXPECT_EQ(columns[12].kind, TypeKind::kChar);
}

TEST(Flatten, KeyStructWithoutOwnKeysMakesEveryNestedColumnAKey) {
  const TypeLibrary library = TypeLibrary::parse(
      "struct Id { long a; long b; }; struct T { @key Id id; double v; };", "k.idl");
  const std::vector<Column> columns = flatten(library, "T");
  ASSERT_EQ(columns.size(), 3u);
  EXPECT_TRUE(columns[0].key);
  EXPECT_TRUE(columns[1].key);
  EXPECT_FALSE(columns[2].key);
}

TEST(Flatten, UnknownTypeIsAnIdlError) {
  EXPECT_THROW(flatten(test::project_library(), "maglev::bogie::Nope"), IdlError);
}

}  // namespace
}  // namespace maglev::idl
