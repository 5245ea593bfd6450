// Shipped scenarios load and plan; each bad fixture fails with its file, line and field.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {
namespace {

const std::filesystem::path kSourceDir = MAGLEV_SOURCE_DIR;
const std::filesystem::path kDataDir = kSourceDir / "tests/unit/scenario/data";

std::vector<std::filesystem::path> shipped_scenarios() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(kSourceDir / "scenarios")) {
    if (entry.path().extension() != ".pbtxt") continue;
    // A scenario that replays a recording needs that recording, and one with a Maggy
    // controller its design file: the integration tests make them and run these
    // (tests/integration/recording_test.cpp, maggy_test.cpp).
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    if (text.find("replay {") != std::string::npos) continue;
    if (text.find("maggy_controller {") != std::string::npos) continue;
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool same_ports(const std::vector<PortDecl>& a, const std::vector<PortDecl>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const PortDecl& x, const PortDecl& y) {
                      return x.topic == y.topic && x.signal_type == y.signal_type &&
                             x.feedthrough == y.feedthrough;
                    });
}

// The plan lists each participant's ports from its kind, without the model; the model the
// process builds must declare exactly those (the same declare_ports, remapped the same way).
TEST(ShippedScenarios, ThePlansPortsAreTheBuiltComponentsPorts) {
  for (const auto& file : shipped_scenarios()) {
    SCOPED_TRACE(file.string());
    const LoadedScenario loaded = load_scenario(file);
    for (const ParticipantPlan& participant : loaded.plan.participants) {
      SCOPED_TRACE(participant.name);
      if (participant.kind == "rig_bridge") continue;  // ports only, built by its process
      const auto component = make_component(loaded, participant.name);
      EXPECT_TRUE(same_ports(component->inputs(), participant.inputs));
      EXPECT_TRUE(same_ports(component->outputs(), participant.outputs));
    }
  }
}

// Maggy's scenarios plan without their controllers' design files (a host that runs only the
// plant needs none); building the controller is what needs it.
TEST(ShippedScenarios, MaggyScenariosPlanWithoutTheirDesignFiles) {
  int planned = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(kSourceDir / "scenarios")) {
    if (entry.path().extension() != ".pbtxt") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    if (text.find("maggy_controller {") == std::string::npos) continue;
    SCOPED_TRACE(entry.path().string());
    LoadedScenario loaded;
    ASSERT_NO_THROW(loaded = load_scenario(entry.path()));
    const ParticipantPlan& controller = loaded.plan.participant("controller");
    EXPECT_EQ(controller.kind, "maggy_controller");
    EXPECT_FALSE(controller.inputs.empty());
    ASSERT_EQ(controller.outputs.size(), 1U);
    EXPECT_EQ(controller.outputs[0].topic, "maggy/pwm_command");
    ++planned;
  }
  EXPECT_GE(planned, 3);
}

// The error text of loading `file`, or a failure when it loads.
std::string load_error(const std::filesystem::path& file) {
  try {
    load_scenario(file);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  ADD_FAILURE() << file << " loaded, expected a ScenarioError";
  return {};
}

TEST(ShippedScenarios, EveryScenarioLoadsAndPlans) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 4u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    LoadedScenario loaded;
    ASSERT_NO_THROW(loaded = load_scenario(file));
    EXPECT_EQ(loaded.path, file);
    EXPECT_FALSE(loaded.text.empty());
    EXPECT_EQ(loaded.scenario.name(), file.stem().string());
    EXPECT_EQ(loaded.plan.base_step_ns, 100'000);
    EXPECT_EQ(loaded.plan.participants.size(),
              static_cast<std::size_t>(loaded.scenario.participant_size()));
    EXPECT_EQ(loaded.plan.feedthrough_order.size(), loaded.plan.participants.size());
  }
}

TEST(ShippedScenarios, ExpectedDurationsAndParticipants) {
  struct Expected {
    const char* file;
    std::int64_t total_steps;
    std::vector<std::string> participants;
  };
  const std::vector<Expected> expected = {
      {"bogie_passive.pbtxt", 30'000, {"plant", "sensors"}},
      {"bogie_damped.pbtxt", 30'000, {"plant", "sensors", "controller", "amplifier"}},
      {"bogie_step1.pbtxt", 70'000, {"plant", "sensors"}},
      {"bogie_step2.pbtxt", 90'000, {"plant", "sensors"}},
  };
  for (const auto& want : expected) {
    SCOPED_TRACE(want.file);
    const LoadedScenario loaded = load_scenario(kSourceDir / "scenarios" / want.file);
    EXPECT_EQ(loaded.plan.total_steps, want.total_steps);
    std::vector<std::string> names;
    for (const auto& participant : loaded.plan.participants) names.push_back(participant.name);
    EXPECT_EQ(names, want.participants);
  }
}

struct BadFixture {
  const char* file;
  const char* location;  // "file:line:" (and the column where it matters)
  const char* field;
  const char* message;
};

class BadFixtures : public ::testing::TestWithParam<BadFixture> {};

TEST_P(BadFixtures, FailWithFileLineAndField) {
  const BadFixture& fixture = GetParam();
  const std::string text = load_error(kDataDir / fixture.file);
  EXPECT_NE(text.find(fixture.file), std::string::npos) << text;
  EXPECT_NE(text.find(std::string(fixture.location)), std::string::npos) << text;
  EXPECT_NE(text.find(fixture.field), std::string::npos) << text;
  EXPECT_NE(text.find(fixture.message), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, BadFixtures,
    ::testing::Values(
        BadFixture{"unknown_field.pbtxt", "unknown_field.pbtxt:9:7: ",
                   "participant[0] \"plant\" bogie_plant.parameters.mas_kg: ",
                   "has no field named \"mas_kg\""},
        BadFixture{"negative_mass.pbtxt", "negative_mass.pbtxt:9:7: ",
                   "participant[0] \"plant\" bogie_plant.parameters.mass_kg: ",
                   "expected a value > 0, got -64.4"},
        BadFixture{"zero_step.pbtxt",
                   "zero_step.pbtxt:4:1: ", "base_step_s: ", "expected a value > 0, got 0"},
        BadFixture{"step_not_whole_ns.pbtxt", "step_not_whole_ns.pbtxt:4:1: ", "base_step_s: ",
                   "expected a whole number of nanoseconds, got 0.0001000005 s"},
        // Reported on the value's line, not on the `}` after it where the parser stopped.
        BadFixture{"unknown_enum.pbtxt",
                   "unknown_enum.pbtxt:8:17: ", "participant[0] \"plant\" bogie_plant.convention: ",
                   "Unknown enumeration value of \"PAPER_EQ21\""},
        BadFixture{"missing_name.pbtxt",
                   "missing_name.pbtxt:1:1: ", "name: ", "required field is missing"},
        BadFixture{"duplicate_participant.pbtxt",
                   "duplicate_participant.pbtxt:10:3: ", "participant[1] \"plant\" name: ",
                   "duplicate participant name 'plant' (first defined at line 6)"},
        BadFixture{"input_without_producer.pbtxt",
                   "input_without_producer.pbtxt:11:1: ", "participant[1] \"plant\": ",
                   "participant 'plant' input 'bogie/coil_current' has no producer in the "
                   "scenario (expected a coil_amplifier)"},
        BadFixture{"pole_5.pbtxt", "pole_5.pbtxt:10:7: ",
                   "participant[0] \"plant\" bogie_plant.disturbance[0].pole: ",
                   "expected a pole in 1..4, got 5"}),
    [](const ::testing::TestParamInfo<BadFixture>& param_info) {
      return std::filesystem::path(param_info.param.file).stem().string();
    });

TEST(BadFixtures, AllProblemsAreReportedTogether) {
  try {
    load_scenario(kDataDir / "several_errors.pbtxt");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& error) {
    const auto& diagnostics = error.diagnostics();
    ASSERT_EQ(diagnostics.size(), 3u) << error.what();
    EXPECT_EQ(diagnostics[0].line, 8);
    EXPECT_EQ(diagnostics[0].field, "participant[0] \"plant\" bogie_plant.parameters.mass_kg");
    EXPECT_EQ(diagnostics[0].message, "expected a value > 0, got -1");
    EXPECT_EQ(diagnostics[1].line, 13);
    EXPECT_EQ(diagnostics[1].field, "participant[1] \"sensors\" period_steps");
    EXPECT_EQ(diagnostics[2].line, 15);
    EXPECT_EQ(diagnostics[2].field,
              "participant[1] \"sensors\" gap_sensors.all.dropout_probability");
    EXPECT_EQ(diagnostics[2].message, "expected a value in [0, 1], got 1.5");
    // One line per diagnostic.
    const std::string text = error.what();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);
  }
}

TEST(LoadScenario, MissingFileNamesTheFile) {
  const auto missing = kDataDir / "does_not_exist.pbtxt";
  const std::string text = load_error(missing);
  EXPECT_NE(text.find(missing.string()), std::string::npos) << text;
  EXPECT_NE(text.find("cannot read scenario file"), std::string::npos) << text;
}

TEST(LoadScenario, DirectoryIsNotReadable) {
  const std::string text = load_error(kDataDir);
  EXPECT_NE(text.find(kDataDir.string()), std::string::npos) << text;
}

}  // namespace
}  // namespace maglev::scenario
