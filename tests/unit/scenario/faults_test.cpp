// The faults block: resolved to steps when a scenario loads, every mistake reported at its
// line and field, and the wrapped component built only for the participants it names.
// (Raw strings use the `txt` delimiter so that clang-format keeps their lines.)

#include "maglev/scenario/faults.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "maglev/core/fault_layer.hpp"
#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {
namespace {

using ::testing::HasSubstr;

// A bogie loop at 0.1 ms for 1 s: the sensors at 1 ms, the amplifier every step.
constexpr std::string_view kLoop = R"txt(name: "t"
base_step_s: 1e-4
duration_s: 1
participant { name: "plant" bogie_plant { coils { enabled: true } } }
participant { name: "sensors" period_steps: 10 gap_sensors {} }
participant { name: "controller" period_steps: 10 bogie_controller {} }
participant { name: "amplifier" coil_amplifier {} }
)txt";

std::string with(std::string_view faults) {
  return std::string(kLoop) + "faults {\n" + std::string(faults) + "\n}\n";
}

// What maglev-run reports for the scenario: load, then build every model.
std::string error_of(std::string_view faults) {
  try {
    const LoadedScenario loaded = parse_scenario(with(faults), "t.pbtxt");
    check_components(loaded, loaded.plan.names());
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(Faults, AreResolvedToStepsWithTheirTopicChannelAndSeed) {
  const LoadedScenario loaded = parse_scenario(with(R"txt(
fault { participant: "sensors" start_s: 0.25 duration_s: 0.1 sensor_stuck { channel: 2 } }
fault { participant: "amplifier" start_s: 0.5 coil_open { coil: 1 } })txt"),
                                               "t.pbtxt");
  ASSERT_EQ(loaded.faults.size(), 2U);
  const ScheduledFault& stuck = loaded.faults[0];
  EXPECT_EQ(stuck.kind, FaultKind::kSensorStuck);
  EXPECT_EQ(stuck.start_step, 2500U);
  EXPECT_EQ(stuck.end_step, 3500U);
  EXPECT_EQ(stuck.topic, "bogie/gaps") << "the sensors' only output with readings";
  EXPECT_EQ(stuck.channel, 2U);
  EXPECT_EQ(loaded.faults[1].end_step, kToTheEnd);
  EXPECT_NE(stuck.seed, loaded.faults[1].seed);
  EXPECT_EQ(faults_of(loaded, "amplifier").size(), 1U);
  EXPECT_TRUE(faults_of(loaded, "plant").empty());

  const auto events = fault_events(loaded);
  ASSERT_EQ(events.size(), 3U) << "two starts, one end (the open coil lasts to the end)";
  EXPECT_EQ(events[0].step, 2500U);
  EXPECT_EQ(events[1].step, 3500U);
  EXPECT_FALSE(events[1].active);
  EXPECT_EQ(events[2].sim_time_ns, 500'000'000);

  const auto summary = fault_summary(loaded, 3000);
  EXPECT_EQ(summary["scheduled"], 2);
  EXPECT_EQ(summary["began"], 1);
}

TEST(Faults, OnlyTheFaultedParticipantIsWrapped) {
  const LoadedScenario loaded = parse_scenario(with(R"txt(
fault { participant: "amplifier" start_s: 0.5 supply_sag { fraction: 0.5 } })txt"),
                                               "t.pbtxt");
  EXPECT_NE(dynamic_cast<FaultLayer*>(make_component(loaded, "amplifier").get()), nullptr);
  EXPECT_EQ(dynamic_cast<FaultLayer*>(make_component(loaded, "sensors").get()), nullptr);
}

TEST(Faults, MistakesAreReportedAtTheirLineAndField) {
  EXPECT_THAT(error_of(R"txt(fault { participant: "nobody" start_s: 0 kill {} })txt"),
              HasSubstr("t.pbtxt:9:9: faults.fault[0].participant: no participant 'nobody'"));
  EXPECT_THAT(error_of(R"txt(fault { participant: "sensors" start_s: 1.5 kill {} })txt"),
              HasSubstr("faults.fault[0].start_s: expected a time within the run"));
  EXPECT_THAT(error_of(R"txt(fault { participant: "sensors" start_s: 0.00005 kill {} })txt"),
              HasSubstr("expected a whole number of base steps"));
  EXPECT_THAT(error_of(R"txt(fault { participant: "sensors" start_s: 0 })txt"),
              HasSubstr("the fault has no kind: expected one of sensor_stuck"));
  EXPECT_THAT(error_of(R"txt(fault { start_s: 0 kill {} })txt"),
              HasSubstr("faults.fault[0].participant: required field is missing"));
  EXPECT_THAT(
      error_of(R"txt(fault { participant: "sensors" start_s: 0 sensor_stuck { channel: 4 } })txt"),
      HasSubstr("sensor_stuck.channel: expected a channel 0..3 of GapReadings, got 4"));
  EXPECT_THAT(error_of(R"txt(fault { participant: "controller" start_s: 0 sensor_dropout {} })txt"),
              HasSubstr("participant 'controller' has no output with sensor readings"));
  EXPECT_THAT(
      error_of(
          R"txt(fault { participant: "plant" start_s: 0 topic_loss { topic: "bogie/gaps" probability: 0.1 } })txt"),
      HasSubstr("participant 'plant' has no output on 'bogie/gaps' (it has: bogie/truth)"));
  EXPECT_THAT(
      error_of(
          R"txt(fault { participant: "sensors" start_s: 0 topic_loss { probability: 1.5 } })txt"),
      HasSubstr("topic_loss.probability"));
  EXPECT_THAT(
      error_of(R"txt(fault { participant: "sensors" start_s: 0 topic_delay { samples: 0 } })txt"),
      HasSubstr("topic_delay.samples"));
  EXPECT_THAT(error_of(R"txt(fault { participant: "sensors" start_s: 0 pause {} })txt"),
              HasSubstr("pause.wall_s: required field is missing"));
}

TEST(Faults, ACoilFaultOnAParticipantWithoutCoilsIsRejectedWhenItsModelIsBuilt) {
  const std::string error =
      error_of(R"txt(fault { participant: "sensors" start_s: 0 coil_short {} })txt");
  EXPECT_THAT(error, HasSubstr("t.pbtxt:9:1: faults.fault[0]:"));
  EXPECT_THAT(error, HasSubstr("drives no coils"));
  EXPECT_THAT(
      error_of(R"txt(fault { participant: "amplifier" start_s: 0 coil_open { coil: 4 } })txt"),
      HasSubstr("no coil 4: expected 0..3"));
}

}  // namespace
}  // namespace maglev::scenario
