// Field validation, one rule at a time, on scenarios written inline. (Raw strings use the
// `txt` delimiter so that clang-format keeps their lines, which the tests count.)

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {
namespace {

using ::testing::HasSubstr;

// Lines 1-3 of every scenario below: 0.1 ms steps, 1 s.
constexpr std::string_view kHeader = R"txt(name: "t"
base_step_s: 1e-4
duration_s: 1
)txt";

std::vector<Diagnostic> diagnostics_of(std::string_view text) {
  try {
    parse_scenario(text, "t.pbtxt");
  } catch (const ScenarioError& error) {
    return error.diagnostics();
  }
  return {};
}

// The what() text of a scenario made of the header and `participants` (from line 4).
std::string error_of(std::string_view participants) {
  const std::string text = std::string(kHeader) + std::string(participants);
  try {
    // As maglev-run loads it: parse, validate, plan, then build every model.
    const LoadedScenario loaded = parse_scenario(text, "t.pbtxt");
    check_components(loaded, loaded.plan.names());
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(Validation, MinimalScenarioIsValid) {
  EXPECT_EQ(error_of(R"txt(participant { name: "p" bogie_plant {} })txt"), "(no error)");
}

TEST(Validation, DiagnosticFormat) {
  const Diagnostic diagnostic{"scenarios/bad.pbtxt", 12, 15,
                              "participant[0] \"plant\" bogie_plant.parameters.mass_kg",
                              "expected a value > 0, got -64.4"};
  EXPECT_EQ(format_diagnostic(diagnostic),
            "scenarios/bad.pbtxt:12:15: participant[0] \"plant\" bogie_plant.parameters.mass_kg: "
            "expected a value > 0, got -64.4");
  EXPECT_EQ(format_diagnostic({"f.pbtxt", 0, 0, "", "cannot read"}), "f.pbtxt: cannot read");
  const ScenarioError error({diagnostic, diagnostic});
  EXPECT_EQ(std::string(error.what()),
            format_diagnostic(diagnostic) + "\n" + format_diagnostic(diagnostic));
}

TEST(Validation, TopLevelRequiredFieldsReportTheFileStart) {
  const auto diagnostics = diagnostics_of(R"txt(participant { name: "p" bogie_plant {} })txt");
  ASSERT_EQ(diagnostics.size(), 3u);
  const std::vector<std::string> fields = {"name", "base_step_s", "duration_s"};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(diagnostics[i].field, fields[i]);
    EXPECT_EQ(diagnostics[i].line, 1);
    EXPECT_EQ(diagnostics[i].column, 1);
    EXPECT_EQ(diagnostics[i].message, "required field is missing");
  }
}

TEST(Validation, DurationMustBeWholeSteps) {
  const auto diagnostics = diagnostics_of(R"txt(name: "t"
base_step_s: 1e-3
duration_s: 1.0005
participant { name: "p" bogie_plant {} })txt");
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 3);
  EXPECT_EQ(diagnostics[0].field, "duration_s");
  EXPECT_EQ(diagnostics[0].message,
            "expected a whole number of base steps (0.001 s), got 1.0005 s");
}

TEST(Validation, TopLevelRanges) {
  const auto diagnostics = diagnostics_of(R"txt(name: ""
base_step_s: -1e-4
duration_s: 0
domain_id: 233
lockstep { window_steps: 129 ready_timeout_s: 0 stall_timeout_s: -1 }
)txt");
  std::vector<std::string> fields;
  for (const auto& diagnostic : diagnostics) fields.push_back(diagnostic.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"name", "base_step_s", "duration_s", "domain_id",
                                              "lockstep.window_steps", "lockstep.ready_timeout_s",
                                              "lockstep.stall_timeout_s", "participant"}));
  ASSERT_EQ(diagnostics.size(), 8u);
  EXPECT_EQ(diagnostics[1].message, "expected a value > 0, got -0.0001");
  EXPECT_EQ(diagnostics[3].message, "expected a value in [0, 232], got 233");
  EXPECT_EQ(diagnostics[4].line, 5);
  EXPECT_EQ(diagnostics[4].column, 12);
  EXPECT_EQ(diagnostics[7].message, "the scenario has no participant: expected at least one");
}

TEST(Validation, ParticipantNameRules) {
  EXPECT_THAT(error_of(R"txt(participant { bogie_plant {} })txt"),
              HasSubstr("t.pbtxt:4:1: participant[0] name: required field is missing"));
  EXPECT_THAT(error_of(R"txt(participant { name: "my plant" bogie_plant {} })txt"),
              HasSubstr("t.pbtxt:4:15: participant[0] \"my plant\" name: participant name 'my "
                        "plant' may contain only letters, digits, '_' and '-'"));
  EXPECT_THAT(error_of(R"txt(participant { name: "p" })txt"),
              HasSubstr("t.pbtxt:4:1: participant[0] \"p\": participant 'p' has no component: "
                        "expected one of bogie_plant, gap_sensors, coil_amplifier, "
                        "bogie_controller"));
}

// One load lists every problem: a participant without a component does not hide the checks
// of the participants after it.
TEST(Validation, AParticipantWithoutAComponentHidesNoLaterError) {
  const std::string error = error_of(R"txt(participant { name: "p" }
participant { name: "q" period_steps: 0 bogie_plant {} }
participant { name: "r" })txt");
  EXPECT_THAT(error, HasSubstr("t.pbtxt:4:1: participant[0] \"p\": participant 'p' has no "
                               "component"));
  EXPECT_THAT(error, HasSubstr("t.pbtxt:5:25: participant[1] \"q\" period_steps: expected a "
                               "value >= 1, got 0"));
  EXPECT_THAT(error, HasSubstr("t.pbtxt:6:1: participant[2] \"r\": participant 'r' has no "
                               "component"));
}

TEST(Validation, TwoComponentsAreAParseError) {
  EXPECT_THAT(error_of(R"txt(participant { name: "p"
  bogie_plant {}
  gap_sensors {} })txt"),
              HasSubstr("t.pbtxt:6:3: participant[0] \"p\" gap_sensors: Field \"gap_sensors\" is "
                        "specified along with field \"bogie_plant\""));
}

TEST(Validation, PeriodSteps) {
  EXPECT_THAT(error_of(R"txt(participant { name: "p" period_steps: 0 bogie_plant {} })txt"),
              HasSubstr("participant[0] \"p\" period_steps: expected a value >= 1, got 0"));
  // 1 s at 0.1 ms is 10 000 steps.
  EXPECT_THAT(error_of(R"txt(participant { name: "p" period_steps: 10001 bogie_plant {} })txt"),
              HasSubstr("period of 10001 steps is longer than the run (10000 steps)"));
}

TEST(Validation, BogiePlantParameters) {
  const std::string text = error_of(R"txt(participant {
  name: "p"
  bogie_plant {
    substeps: 0
    paper_reference_gap_m: 0
    parameters {
      inertia_alpha_kg_m2: 0
      damping_z_n_s_m: -1
      gravity_m_s2: inf
      pole { blocks_per_wavelength: 0 remanence_t: -1.35 k2: nan }
    }
    coils { enabled: true force_per_amp_n_per_a: 0 }
  }
})txt");
  const char* expected[] = {
      "t.pbtxt:10:7: participant[0] \"p\" bogie_plant.parameters.inertia_alpha_kg_m2: expected a "
      "value > 0, got 0",
      "t.pbtxt:11:7: participant[0] \"p\" bogie_plant.parameters.damping_z_n_s_m: expected a value "
      ">= 0, got -1",
      "t.pbtxt:12:7: participant[0] \"p\" bogie_plant.parameters.gravity_m_s2: expected a finite "
      "value > 0, got inf",
      "t.pbtxt:13:14: participant[0] \"p\" bogie_plant.parameters.pole.blocks_per_wavelength: "
      "expected a value in [1, 1000], got 0",
      "bogie_plant.parameters.pole.remanence_t: expected a value > 0, got -1.35",
      "bogie_plant.parameters.pole.k2: expected a finite value > 0, got nan",
      "t.pbtxt:15:27: participant[0] \"p\" bogie_plant.coils.force_per_amp_n_per_a: expected a "
      "value > 0, got 0",
      "t.pbtxt:7:5: participant[0] \"p\" bogie_plant.substeps: expected a value in [1, 1000000], "
      "got 0",
      "t.pbtxt:8:5: participant[0] \"p\" bogie_plant.paper_reference_gap_m: expected a value > 0, "
      "got 0",
  };
  for (const char* line : expected) EXPECT_THAT(text, HasSubstr(line));
}

TEST(Validation, CoilsOffIgnoreTheirForceConstant) {
  EXPECT_EQ(
      error_of(
          R"txt(participant { name: "p" bogie_plant { coils { force_per_amp_n_per_a: 0 } } })txt"),
      "(no error)");
}

TEST(Validation, Disturbances) {
  const std::string text = error_of(R"txt(participant {
  name: "p"
  bogie_plant {
    disturbance { pulse { start_s: 1 duration_s: 1 amplitude: 1 } }
    disturbance { dof: FORCE_Z }
    disturbance {
      dof: TORQUE_ALPHA
      pulse { amplitude: 1 duration_s: 0 }
    }
    disturbance { dof: FORCE_Z ramp { start_s: -1 amplitude: inf duration_s: 1 } }
    disturbance { pole: 0 sine { start_s: 0 amplitude: 1 duration_s: -1 } }
    disturbance { dof: FORCE_Z step { start_s: 2 amplitude: 3 } }
  }
})txt");
  const char* expected[] = {
      "t.pbtxt:7:5: participant[0] \"p\" bogie_plant.disturbance[0]: disturbance has no target: "
      "expected dof or pole",
      "t.pbtxt:8:5: participant[0] \"p\" bogie_plant.disturbance[1]: disturbance has no shape: "
      "expected one of step, pulse, ramp, sine",
      // A missing field is reported where its enclosing message opens.
      "t.pbtxt:11:7: participant[0] \"p\" bogie_plant.disturbance[2].pulse.start_s: required "
      "field is missing",
      "t.pbtxt:11:28: participant[0] \"p\" bogie_plant.disturbance[2].pulse.duration_s: expected "
      "a value > 0, got 0",
      "bogie_plant.disturbance[3].ramp.start_s: expected a value >= 0, got -1",
      "bogie_plant.disturbance[3].ramp.amplitude: expected a finite value, got inf",
      "t.pbtxt:14:19: participant[0] \"p\" bogie_plant.disturbance[4].pole: expected a pole in "
      "1..4, got 0",
      "bogie_plant.disturbance[4].sine.duration_s: expected a value >= 0, got -1",
      "t.pbtxt:14:27: participant[0] \"p\" bogie_plant.disturbance[4].sine.frequency_hz: "
      "required field is missing",
  };
  for (const char* line : expected) EXPECT_THAT(text, HasSubstr(line));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("disturbance[5]")));
}

TEST(Validation, GapSensors) {
  const std::string text = error_of(R"txt(participant { name: "plant" bogie_plant {} }
participant {
  name: "s"
  gap_sensors {
    all { noise_std_m: -1e-6 bias_m: nan quantization_bits: 33 range_min_m: 0.05 range_max_m: 0.01 }
    pole { pole: 2 sensor { drift_std_m_per_sqrt_s: -1 } }
    pole { pole: 2 sensor { dropout_probability: -0.1 } }
    pole { pole: 5 }
    pole { sensor { range_max_m: 0.04 } }
  }
})txt");
  const char* expected[] = {
      "t.pbtxt:8:11: participant[1] \"s\" gap_sensors.all.noise_std_m: expected a value >= 0, got "
      "-1e-06",
      "gap_sensors.all.bias_m: expected a finite value, got nan",
      "gap_sensors.all.quantization_bits: expected a value in [0, 32], got 33",
      "gap_sensors.all.range_max_m: expected range_max_m > range_min_m, got range_max_m 0.01 <= "
      "range_min_m 0.05",
      "gap_sensors.pole[0].sensor.drift_std_m_per_sqrt_s: expected a value >= 0, got -1",
      "t.pbtxt:10:12: participant[1] \"s\" gap_sensors.pole[1].pole: pole 2 is overridden twice "
      "(first at line 9)",
      "gap_sensors.pole[1].sensor.dropout_probability: expected a value in [0, 1], got -0.1",
      "gap_sensors.pole[2].pole: expected a pole in 1..4, got 5",
      "t.pbtxt:12:5: participant[1] \"s\" gap_sensors.pole[3].pole: required field is missing",
      // The override's range_max_m is checked against the merged range_min_m (0.05).
      "gap_sensors.pole[3].sensor.range_max_m: expected range_max_m > range_min_m, got "
      "range_max_m 0.04 <= range_min_m 0.05",
  };
  for (const char* line : expected) EXPECT_THAT(text, HasSubstr(line));
}

TEST(Validation, AmplifierAndController) {
  const std::string text =
      error_of(R"txt(participant { name: "plant" bogie_plant { coils { enabled: true } } }
participant { name: "s" period_steps: 10 gap_sensors {} }
participant {
  name: "amp"
  coil_amplifier { coil { resistance_ohm: 0 inductance_h: -1 supply_v: 0 current_limit_a: inf } }
}
participant {
  name: "ctl"
  bogie_controller {
    lever_a_m: 0
    z { kp: nan kd: inf derivative_filter_s: -0.1 }
    setpoint_z_m: inf
    force_per_amp_n_per_a: -40
    coil_resistance_ohm: 0
    voltage_limit_v: 0
  }
})txt");
  const char* expected[] = {
      "participant[2] \"amp\" coil_amplifier.coil.resistance_ohm: expected a value > 0, got 0",
      "coil_amplifier.coil.inductance_h: expected a value > 0, got -1",
      "coil_amplifier.coil.supply_v: expected a value > 0, got 0",
      "coil_amplifier.coil.current_limit_a: expected a finite value > 0, got inf",
      "t.pbtxt:13:5: participant[3] \"ctl\" bogie_controller.lever_a_m: expected a value > 0, got "
      "0",
      "bogie_controller.z.kp: expected a finite value, got nan",
      "bogie_controller.z.kd: expected a finite value, got inf",
      "bogie_controller.z.derivative_filter_s: expected a value >= 0, got -0.1",
      "bogie_controller.setpoint_z_m: expected a finite value, got inf",
      "bogie_controller.force_per_amp_n_per_a: expected a value > 0, got -40",
      "bogie_controller.coil_resistance_ohm: expected a value > 0, got 0",
      "bogie_controller.voltage_limit_v: expected a value > 0, got 0",
  };
  for (const char* line : expected) EXPECT_THAT(text, HasSubstr(line));
}

TEST(Validation, RigBridge) {
  // The rig's 200 µs samples are the bridge's steps: base 1e-4 × period 2.
  const auto rig = [](std::string_view lockstep, std::string_view fields) {
    return std::string(lockstep) +
           "\nparticipant { name: \"bridge\" period_steps: 2 rig_bridge { " + std::string(fields) +
           " } }\nparticipant { name: \"c\" period_steps: 2 maggy_controller { design_file: " +
           "\"d.json\" } }";
  };
  const std::string real_time = "lockstep { mode: REAL_TIME }";
  // (The controller's design file does not exist here: the one error, and not the bridge's.)
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0")txt")),
              ::testing::AllOf(HasSubstr("cannot read controller design file"),
                               ::testing::Not(HasSubstr("bridge"))));
  EXPECT_THAT(error_of(rig(real_time, "")),
              HasSubstr("rig_bridge.device: required field is missing"));
  EXPECT_THAT(error_of(rig("", R"txt(device: "/dev/ttyACM0")txt")),
              HasSubstr("a rig cannot run in lockstep: set `lockstep { mode: REAL_TIME }`"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" sample_period_s: 0.001)txt")),
              HasSubstr("base_step_s × period_steps is 0.0002 s: they must be equal"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" command_timeout_s: 1.5)txt")),
              HasSubstr("expected < 1 s (the firmware's own watchdog"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" duty_limit: 5000)txt")),
              HasSubstr("rig_bridge.duty_limit"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" sensor_count: 4)txt")),
              HasSubstr("rig_bridge.sensor_count"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" baud: 12345)txt")),
              HasSubstr("expected a termios speed"));
  EXPECT_THAT(
      error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" saturation_timeout_s: -0.1)txt")),
      HasSubstr("rig_bridge.saturation_timeout_s"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" saturation_timeout_s: 100)txt")),
              HasSubstr("rig_bridge.saturation_timeout_s: expected 0 (off) .. 60 s"));
  // The loss-of-control detectors (0 turns the band and the tolerance off; counts from 1).
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" field_band_t: -0.001)txt")),
              HasSubstr("rig_bridge.field_band_t: expected a value >= 0"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" field_band_records: 0)txt")),
              HasSubstr("rig_bridge.field_band_records"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" latency_tolerance_s: 2)txt")),
              HasSubstr("rig_bridge.latency_tolerance_s: expected 0 (off) up to 1 s"));
  EXPECT_THAT(error_of(rig(real_time, R"txt(device: "/dev/ttyACM0" deadline_miss_cycles: 0)txt")),
              HasSubstr("rig_bridge.deadline_miss_cycles"));
}

TEST(Plan, ARemappedRigAndItsControllerArePlannedWithoutTheirModels) {
  // A second rig on its own topics: the bridge and the controller both remapped. The plan lists
  // their ports without building either model, so the missing design file is no error here
  // (maglev-run's check_components reports it before starting the controller).
  const LoadedScenario loaded = parse_scenario(std::string(kHeader) + R"txt(
lockstep { mode: REAL_TIME }
participant { name: "bridge" period_steps: 2 remap { from: "maggy/" to: "left/" }
              rig_bridge { device: "/dev/ttyACM0" } }
participant { name: "c" period_steps: 2 remap { from: "maggy/" to: "left/" }
              maggy_controller { design_file: "d.json" } }
)txt",
                                               "t.pbtxt");
  const ParticipantPlan& bridge = loaded.plan.participant("bridge");
  ASSERT_EQ(bridge.outputs.size(), 2U);
  EXPECT_EQ(bridge.outputs[0].topic, "left/field");
  EXPECT_EQ(bridge.outputs[1].topic, "left/pwm_applied");
  ASSERT_EQ(bridge.inputs.size(), 1U);
  EXPECT_EQ(bridge.inputs[0].topic, "left/pwm_command");
  EXPECT_EQ(loaded.plan.producer_of_topic.at("left/pwm_command"), "c");
  EXPECT_EQ(loaded.plan.consumers_of_topic.at("left/field"), std::vector<std::string>{"c"});
  const std::vector<std::string> controller{"c"};
  try {
    check_components(loaded, controller);
    FAIL() << "expected the missing design file";
  } catch (const ScenarioError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cannot read controller design file"));
  }
}

TEST(Validation, SyntaxErrorsCarryLineAndField) {
  EXPECT_THAT(error_of(R"txt(participant { name: "p" period_steps: -1 bogie_plant {} })txt"),
              HasSubstr("t.pbtxt:4:39: participant[0] \"p\" period_steps: Expected integer"));
  // An unterminated message: reported at the end of the text, inside the open messages.
  EXPECT_THAT(error_of("participant {\n  name: \"p\"\n  bogie_plant {\n"),
              HasSubstr("t.pbtxt:7:1: participant[0] \"p\" bogie_plant: "));
  const auto repeated = diagnostics_of("name: \"a\"\nname: \"b\"\n");
  ASSERT_EQ(repeated.size(), 1u);
  EXPECT_EQ(repeated[0].field, "name");
  EXPECT_EQ(repeated[0].line, 2);
  EXPECT_EQ(repeated[0].column, 1);
}

TEST(Validation, ListSyntaxGetsPositionsToo) {
  const std::string text = error_of(R"txt(participant: [ { name: "a" bogie_plant {} },
               { name: "b" bogie_plant { parameters { mass_kg: 0 } } } ])txt");
  EXPECT_THAT(text, HasSubstr("t.pbtxt:5:55: participant[1] \"b\" bogie_plant.parameters.mass_kg"));
}

TEST(Validation, WiringErrors) {
  EXPECT_THAT(error_of(R"txt(participant { name: "a" bogie_plant {} }
participant { name: "b" bogie_plant {} })txt"),
              HasSubstr("t.pbtxt:5:1: participant[1] \"b\": topic 'bogie/truth' has two producers: "
                        "participant 'a' (line 4) and participant 'b' (line 5)"));
  EXPECT_THAT(error_of(R"txt(participant { name: "ctl" bogie_controller {} })txt"),
              HasSubstr("t.pbtxt:4:1: participant[0] \"ctl\": participant 'ctl' input "
                        "'bogie/gaps' has no producer in the scenario (expected a gap_sensors)"));
}

}  // namespace
}  // namespace maglev::scenario
