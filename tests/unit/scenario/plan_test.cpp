// The derived plan: feedthrough order, topic maps, ports from the component factory, the
// cycle detection and the time helpers.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "maglev/bogie/model_configs.hpp"
#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"
#include "maglev/core/rng.hpp"
#include "maglev/participant/process_layout.hpp"
#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {
namespace {

using namespace maglev::rigs::bogie_rig;  // the bogie's configuration mappings

const std::filesystem::path kScenarioDir = std::filesystem::path(MAGLEV_SOURCE_DIR) / "scenarios";

LoadedScenario load_shipped(const char* name) {
  return load_scenario(kScenarioDir / name);
}

std::vector<std::string> names_in_order(const ScenarioPlan& plan) {
  std::vector<std::string> names;
  for (const std::size_t index : plan.feedthrough_order) {
    names.push_back(plan.participants[index].name);
  }
  return names;
}

TEST(ScenarioPlan, FeedthroughOrderIsPlantSensorsControllerAmplifier) {
  const LoadedScenario loaded = load_shipped("bogie_damped.pbtxt");
  EXPECT_EQ(names_in_order(loaded.plan),
            (std::vector<std::string>{"plant", "sensors", "controller", "amplifier"}));
}

TEST(ScenarioPlan, FeedthroughOrderDoesNotFollowScenarioOrder) {
  // The same loop written backwards still orders by data flow.
  const LoadedScenario loaded = parse_scenario(R"pb(
                                                 name: "reversed"
                                                 base_step_s: 1e-4
                                                 duration_s: 0.1
                                                 participant {
                                                   name: "amp"
                                                   coil_amplifier {}
                                                 }
                                                 participant {
                                                   name: "ctl"
                                                   period_steps: 10
                                                   bogie_controller {}
                                                 }
                                                 participant {
                                                   name: "gaps"
                                                   period_steps: 10
                                                   gap_sensors {}
                                                 }
                                                 participant {
                                                   name: "bogie"
                                                   bogie_plant { coils { enabled: true } }
                                                 }
                                               )pb",
                                               "reversed.pbtxt");
  EXPECT_EQ(names_in_order(loaded.plan), (std::vector<std::string>{"bogie", "gaps", "ctl", "amp"}));
}

TEST(ScenarioPlan, TopicProducersAndConsumers) {
  const ScenarioPlan plan = load_shipped("bogie_damped.pbtxt").plan;
  const std::map<std::string, std::string> producers = {
      {topics::kBogieTruth, "plant"},
      {topics::kBogieGaps, "sensors"},
      {topics::kBogieCoilCommand, "controller"},
      {topics::kBogieCoilCurrent, "amplifier"},
  };
  EXPECT_EQ(plan.producer_of_topic, producers);
  const std::map<std::string, std::vector<std::string>> consumers = {
      {topics::kBogieTruth, {"sensors"}},
      {topics::kBogieGaps, {"controller"}},
      {topics::kBogieCoilCommand, {"amplifier"}},
      {topics::kBogieCoilCurrent, {"plant"}},
  };
  EXPECT_EQ(plan.consumers_of_topic, consumers);
}

// Beside a real-time run the shadow reads the bridge's sample batches: it is nobody's reader
// of the loop's topics (so the bridge's writers neither wait for it nor deliver to it), and
// the bridge, whose outputs it reads, publishes batches.
TEST(ScenarioPlan, BesideARealTimeRunTheObserverReadsBatchesNotTheLoopsTopics) {
  const LoadedScenario loaded = load_shipped("maggy_rig_emulated_shadow.pbtxt");
  const std::string field = loaded.plan.participant("bridge").outputs.at(0).topic;
  EXPECT_EQ(loaded.plan.consumers_of_topic.at(field),
            (std::vector<std::string>{"controller", "shadow"}));
  EXPECT_FALSE(feeds_batch_fed_observer(loaded.plan, "bridge"));

  const ScenarioPlan plan = with_batch_fed_observers(loaded.plan);
  EXPECT_TRUE(plan.batch_fed_observers);
  EXPECT_EQ(plan.consumers_of_topic.at(field), (std::vector<std::string>{"controller"}));
  EXPECT_TRUE(feeds_batch_fed_observer(plan, "bridge"));
  EXPECT_FALSE(feeds_batch_fed_observer(plan, "controller"));
  EXPECT_FALSE(feeds_batch_fed_observer(plan, "shadow"));
  EXPECT_EQ(with_batch_fed_observers(plan).consumers_of_topic, plan.consumers_of_topic);
}

// DDS carries a topic's samples of the steps its readers in other processes read, and no
// others: bogie_damped's 0.1 ms plant is read by its 1 ms sensors, so one truth sample in ten
// goes on DDS (the digest and the batches still take all ten).
TEST(ProcessLayout, ATopicGoesOnDdsAtTheStepsItsOutsideReadersRead) {
  const LoadedScenario loaded = load_shipped("bogie_damped.pbtxt");
  const participant::ProcessLayout apart(loaded.plan, {});
  EXPECT_EQ(apart.delivery_stride(topics::kBogieTruth, "plant", 1), 10u);
  EXPECT_EQ(apart.delivery_stride(topics::kBogieGaps, "sensors", 10), 10u);
  EXPECT_EQ(apart.delivery_stride(topics::kBogieCoilCurrent, "amplifier", 1), 1u);
  // A writer whose period does not divide its readers' sends every sample.
  EXPECT_EQ(apart.delivery_stride(topics::kBogieTruth, "plant", 3), 1u);
  // Read by nobody outside (grouped with its reader), or by a per-topic recorder: all.
  const participant::ProcessLayout grouped(loaded.plan, {{"g", {"plant", "sensors"}}});
  EXPECT_EQ(grouped.delivery_stride(topics::kBogieTruth, "g", 1), 1u);
  const participant::ProcessLayout recorded(with_recorder(loaded.plan, false), {});
  EXPECT_EQ(recorded.delivery_stride(topics::kBogieTruth, "plant", 1), 1u);
  const participant::ProcessLayout batched(with_recorder(loaded.plan, true), {});
  EXPECT_EQ(batched.delivery_stride(topics::kBogieTruth, "plant", 1), 10u);
}

// bogie_damped's 0.1 ms amplifier knows ten currents per 1 ms command: they travel to the plant
// in blocks, ten steps per message. Nothing else in that loop knows more than one sample ahead.
TEST(ProcessLayout, WhatAWriterKnowsAheadTravelsInBlocks) {
  const LoadedScenario loaded = load_shipped("bogie_damped.pbtxt");
  const ScenarioPlan& plan = loaded.plan;
  EXPECT_EQ(lookahead_steps(plan, plan.participant("amplifier")), 10u);
  EXPECT_EQ(lookahead_steps(plan, plan.participant("plant")), 1u);
  EXPECT_TRUE(may_travel_in_blocks(plan, topics::kBogieCoilCurrent));
  EXPECT_FALSE(may_travel_in_blocks(plan, topics::kBogieTruth));
  EXPECT_FALSE(may_travel_in_blocks(plan, topics::kBogieGaps));
  EXPECT_FALSE(may_travel_in_blocks(plan, topics::kBogieCoilCommand));
  const participant::ProcessLayout apart(plan, {});
  EXPECT_TRUE(apart.delivered_in_blocks(topics::kBogieCoilCurrent));
  EXPECT_FALSE(apart.delivered_in_blocks(topics::kBogieTruth));
  // Its reader in its own process, or a per-topic recorder reading it: typed samples.
  const participant::ProcessLayout grouped(plan, {{"g", {"plant", "amplifier"}}});
  EXPECT_FALSE(grouped.delivered_in_blocks(topics::kBogieCoilCurrent));
  const ScenarioPlan per_topic = with_recorder(plan, false);
  EXPECT_FALSE(may_travel_in_blocks(per_topic, topics::kBogieCoilCurrent));
  EXPECT_FALSE(
      participant::ProcessLayout(per_topic, {}).delivered_in_blocks(topics::kBogieCoilCurrent));
}

TEST(ScenarioPlan, ParticipantsCarryKindExecutablePeriodAndPorts) {
  const ScenarioPlan plan = load_shipped("bogie_damped.pbtxt").plan;
  EXPECT_EQ(plan.base_step_ns, 100'000);
  EXPECT_EQ(plan.total_steps, 30'000);

  const ParticipantPlan& plant = plan.participant("plant");
  EXPECT_EQ(plant.kind, "bogie_plant");
  EXPECT_EQ(plant.executable, "maglev-plant");
  EXPECT_EQ(plant.period_steps, 1u);
  ASSERT_EQ(plant.inputs.size(), 1u);
  EXPECT_EQ(plant.inputs[0].topic, topics::kBogieCoilCurrent);
  EXPECT_EQ(plant.inputs[0].feedthrough, Feedthrough::kNone);

  const ParticipantPlan& sensors = plan.participant("sensors");
  EXPECT_EQ(sensors.kind, "gap_sensors");
  EXPECT_EQ(sensors.executable, "maglev-sensors");
  EXPECT_EQ(sensors.period_steps, 10u);

  EXPECT_EQ(plan.participant("controller").executable, "maglev-controller");
  EXPECT_EQ(plan.participant("controller").kind, "bogie_controller");
  EXPECT_EQ(plan.participant("amplifier").executable, "maglev-amplifier");
  EXPECT_EQ(plan.participant("amplifier").kind, "coil_amplifier");
}

TEST(ScenarioPlan, UnknownParticipantListsTheKnownOnes) {
  const ScenarioPlan plan = load_shipped("bogie_damped.pbtxt").plan;
  try {
    plan.participant("rig");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("bogie_damped.pbtxt"), std::string::npos) << text;
    EXPECT_NE(
        text.find(
            "unknown participant 'rig' (scenario has: plant, sensors, controller, amplifier)"),
        std::string::npos)
        << text;
  }
}

// ---------------------------------------------------------------- component factory

TEST(MakeComponent, ComponentsDeclareTheExpectedPorts) {
  const LoadedScenario loaded = load_shipped("bogie_damped.pbtxt");
  struct Expected {
    const char* participant;
    std::vector<std::pair<std::string, SignalTypeId>> inputs;
    std::vector<std::pair<std::string, SignalTypeId>> outputs;
  };
  const std::vector<Expected> expected = {
      {"plant",
       {{topics::kBogieCoilCurrent, signal_type<CoilCurrents>()}},
       {{topics::kBogieTruth, signal_type<BogieTruth>()}}},
      {"sensors",
       {{topics::kBogieTruth, signal_type<BogieTruth>()}},
       {{topics::kBogieGaps, signal_type<GapReadings>()}}},
      {"controller",
       {{topics::kBogieGaps, signal_type<GapReadings>()}},
       {{topics::kBogieCoilCommand, signal_type<CoilVoltages>()}}},
      {"amplifier",
       {{topics::kBogieCoilCommand, signal_type<CoilVoltages>()}},
       {{topics::kBogieCoilCurrent, signal_type<CoilCurrents>()}}},
  };
  const auto summary = [](const std::vector<PortDecl>& ports) {
    std::vector<std::pair<std::string, SignalTypeId>> out;
    for (const PortDecl& port : ports) out.emplace_back(port.topic, port.signal_type);
    return out;
  };
  for (const auto& want : expected) {
    SCOPED_TRACE(want.participant);
    const auto component = make_component(loaded, want.participant);
    ASSERT_NE(component, nullptr);
    EXPECT_EQ(summary(component->inputs()), want.inputs);
    EXPECT_EQ(summary(component->outputs()), want.outputs);
  }
}

TEST(MakeComponent, PassivePlantHasNoInputs) {
  const LoadedScenario loaded = load_shipped("bogie_passive.pbtxt");
  const auto plant = make_component(loaded, "plant");
  EXPECT_TRUE(plant->inputs().empty());
  ASSERT_EQ(plant->outputs().size(), 1u);
  EXPECT_EQ(plant->outputs()[0].topic, topics::kBogieTruth);
}

TEST(MakeComponent, UnknownParticipantThrows) {
  const LoadedScenario loaded = load_shipped("bogie_passive.pbtxt");
  EXPECT_THROW(make_component(loaded, "controller"), ScenarioError);
}

TEST(MakeComponent, ModelRejectionBecomesScenarioErrorAtTheParticipant) {
  // Valid field by field, but the initial offset puts the poles below the rail: the plant's
  // constructor rejects it.
  // Loading builds no model: the plan lists the kind's declared ports.
  const LoadedScenario loaded = parse_scenario(R"txt(name: "sunk"
base_step_s: 1e-4
duration_s: 1
participant {
  name: "plant"
  bogie_plant { initial { z_m: -1.0 } }
}
participant {
  name: "sensors"
  gap_sensors {}
}
)txt",
                                               "sunk.pbtxt");
  const std::vector<std::string> sensors_only{"sensors"};
  EXPECT_NO_THROW(check_components(loaded, sensors_only));
  try {
    const std::vector<std::string> both{"plant", "sensors"};
    check_components(loaded, both);
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("sunk.pbtxt:4:1: participant[0] \"plant\": invalid configuration: "),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("non-positive gap"), std::string::npos) << text;
  }
}

// ---------------------------------------------------------------- model configs

TEST(ModelConfigs, Step1DisturbancesInIntegerNanoseconds) {
  const LoadedScenario loaded = load_shipped("bogie_step1.pbtxt");
  const auto config = to_bogie_plant_config(loaded.scenario.participant(0).bogie_plant());
  ASSERT_EQ(config.disturbances.size(), 3u);
  const plant::DisturbanceTarget targets[] = {plant::DisturbanceTarget::kForceZ,
                                              plant::DisturbanceTarget::kTorqueAlpha,
                                              plant::DisturbanceTarget::kTorqueBeta};
  const std::int64_t starts[] = {1'000'000'000, 3'000'000'000, 5'000'000'000};
  const double amplitudes[] = {160.0, 0.03, 0.03};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(config.disturbances[i].target, targets[i]);
    EXPECT_EQ(config.disturbances[i].shape, plant::WaveShape::kPulse);
    EXPECT_EQ(config.disturbances[i].start_ns, starts[i]);
    EXPECT_EQ(config.disturbances[i].duration_ns, 500'000'000);
    EXPECT_DOUBLE_EQ(config.disturbances[i].amplitude, amplitudes[i]);
  }
  EXPECT_FALSE(config.coils.enabled);
  EXPECT_EQ(config.convention, plant::BogieConvention::kPhysical);
  EXPECT_DOUBLE_EQ(config.params.mass_kg, 64.379);
}

TEST(ModelConfigs, Step2PolesBecomeIndices) {
  const LoadedScenario loaded = load_shipped("bogie_step2.pbtxt");
  const auto config = to_bogie_plant_config(loaded.scenario.participant(0).bogie_plant());
  ASSERT_EQ(config.disturbances.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(config.disturbances[i].target, plant::DisturbanceTarget::kPoleLoad);
    EXPECT_EQ(config.disturbances[i].pole, static_cast<int>(i));
    EXPECT_EQ(config.disturbances[i].start_ns,
              static_cast<std::int64_t>(1 + 2 * i) * 1'000'000'000);
    EXPECT_DOUBLE_EQ(config.disturbances[i].amplitude, 16.0);
  }
}

TEST(ModelConfigs, GapSensorOverridesMergeOverAllAndSeedDerivesFromName) {
  const LoadedScenario loaded =
      parse_scenario(R"pb(
                       name: "overrides"
                       base_step_s: 1e-4
                       duration_s: 0.1
                       seed: 42
                       participant {
                         name: "plant"
                         bogie_plant {}
                       }
                       participant {
                         name: "gaps"
                         gap_sensors {
                           all { noise_std_m: 5e-6 quantization_bits: 12 range_max_m: 0.05 }
                           pole {
                             pole: 3
                             sensor { noise_std_m: 2e-5 bias_m: 1e-4 }
                           }
                         }
                       }
                     )pb",
                     "overrides.pbtxt");
  const auto config =
      to_gap_sensor_array_config(loaded.scenario.participant(1).gap_sensors(), 42, "gaps");
  EXPECT_EQ(config.seed, derive_seed(42, "gaps", 0));
  for (std::size_t pole = 0; pole < kPoles; ++pole) {
    SCOPED_TRACE(pole);
    const auto& sensor = config.sensors[pole];
    EXPECT_EQ(sensor.quantization_bits, 12);
    EXPECT_DOUBLE_EQ(sensor.range_max_m, 0.05);
    EXPECT_DOUBLE_EQ(sensor.noise_std_m, pole == 2 ? 2e-5 : 5e-6);
    EXPECT_DOUBLE_EQ(sensor.bias_m, pole == 2 ? 1e-4 : 0.0);
  }
}

TEST(ModelConfigs, ControllerSetpointNanWhenUnset) {
  const LoadedScenario loaded = load_shipped("bogie_damped.pbtxt");
  const auto params = to_controller_parameters(loaded.scenario.participant(2).bogie_controller());
  EXPECT_TRUE(std::isnan(params.setpoint_z_m));
  EXPECT_DOUBLE_EQ(params.z.kd, 2000.0);
  EXPECT_DOUBLE_EQ(params.z.kp, 0.0);
  EXPECT_DOUBLE_EQ(params.alpha.kd, 0.0);
  EXPECT_DOUBLE_EQ(params.z.derivative_filter_s, 0.002);
  EXPECT_DOUBLE_EQ(params.beta.kd, 0.0);

  BogieController with_setpoint;
  with_setpoint.set_setpoint_z_m(0.027);
  EXPECT_DOUBLE_EQ(to_controller_parameters(with_setpoint).setpoint_z_m, 0.027);
}

TEST(ModelConfigs, AmplifierCoilAppliesToEveryPole) {
  const LoadedScenario loaded = load_shipped("bogie_damped.pbtxt");
  const auto config = to_coil_amplifier_config(loaded.scenario.participant(3).coil_amplifier());
  for (const auto& coil : config.coils) {
    EXPECT_DOUBLE_EQ(coil.resistance_ohm, 1.0);
    EXPECT_DOUBLE_EQ(coil.inductance_h, 0.005);
    EXPECT_DOUBLE_EQ(coil.supply_v, 24.0);
    EXPECT_DOUBLE_EQ(coil.current_limit_a, 5.0);
  }
}

// ---------------------------------------------------------------- feedthrough cycles

ParticipantPlan node(std::string name, std::vector<PortDecl> inputs,
                     std::vector<PortDecl> outputs) {
  ParticipantPlan plan;
  plan.name = std::move(name);
  plan.inputs = std::move(inputs);
  plan.outputs = std::move(outputs);
  return plan;
}

PortDecl port(std::string topic, Feedthrough feedthrough = Feedthrough::kDirect) {
  return {std::move(topic), 0, feedthrough};
}

// With today's components no scenario can close a direct-feedthrough loop (the plant is the
// only producer of the truth and does not feed its input through), so the detection is tested
// on plans built by hand.
TEST(FeedthroughCycle, TwoParticipantLoopIsFound) {
  const std::vector<ParticipantPlan> participants = {
      node("a", {port("x")}, {port("y")}),
      node("b", {port("y")}, {port("x")}),
  };
  EXPECT_EQ(find_feedthrough_cycle(participants), (std::vector<std::size_t>{0, 1}));
  EXPECT_THROW(topological_feedthrough_order(participants), std::invalid_argument);
}

TEST(FeedthroughCycle, LoopThroughThreeAfterAnAcyclicPrefix) {
  const std::vector<ParticipantPlan> participants = {
      node("source", {}, {port("s")}),
      node("a", {port("s"), port("c")}, {port("a")}),
      node("b", {port("a")}, {port("b")}),
      node("c", {port("b")}, {port("c")}),
  };
  EXPECT_EQ(find_feedthrough_cycle(participants), (std::vector<std::size_t>{1, 2, 3}));
}

TEST(FeedthroughCycle, SelfLoopIsFound) {
  const std::vector<ParticipantPlan> participants = {node("echo", {port("e")}, {port("e")})};
  EXPECT_EQ(find_feedthrough_cycle(participants), (std::vector<std::size_t>{0}));
}

TEST(FeedthroughCycle, NonFeedthroughInputBreaksTheLoop) {
  // The plant/controller loop: the plant's input does not feed through.
  const std::vector<ParticipantPlan> participants = {
      node("controller", {port("y")}, {port("u")}),
      node("plant", {port("u", Feedthrough::kNone)}, {port("y")}),
  };
  EXPECT_TRUE(find_feedthrough_cycle(participants).empty());
  EXPECT_EQ(topological_feedthrough_order(participants), (std::vector<std::size_t>{1, 0}));
}

// ---------------------------------------------------------------- time helpers

TEST(ToSteps, WholeNumbersOfSteps) {
  EXPECT_EQ(to_steps(0.0, 100'000), 0);
  EXPECT_EQ(to_steps(1e-4, 100'000), 1);
  EXPECT_EQ(to_steps(3.0, 100'000), 30'000);
  EXPECT_EQ(to_steps(0.1, 100'000), 1'000);  // 0.1 has no exact binary form
  EXPECT_EQ(to_steps(0.3, 100'000), 3'000);
  EXPECT_EQ(to_steps(7.0, 1), 7'000'000'000);
  EXPECT_EQ(to_steps(3.0 * (1.0 + 1e-12), 100'000), 30'000);  // within the tolerance
}

TEST(ToSteps, RejectsFractionsNegativesAndBadSteps) {
  EXPECT_THROW(to_steps(1.5e-4, 100'000), std::invalid_argument);
  EXPECT_THROW(to_steps(3.00005, 100'000), std::invalid_argument);
  EXPECT_THROW(to_steps(-1e-4, 100'000), std::invalid_argument);
  EXPECT_THROW(to_steps(std::numeric_limits<double>::infinity(), 100'000), std::invalid_argument);
  EXPECT_THROW(to_steps(std::numeric_limits<double>::quiet_NaN(), 100'000), std::invalid_argument);
  EXPECT_THROW(to_steps(1.0, 0), std::invalid_argument);
  EXPECT_THROW(to_steps(1.0, -100), std::invalid_argument);
}

TEST(ToNs, RoundsToNearestNanosecond) {
  EXPECT_EQ(to_ns(1e-4), 100'000);
  EXPECT_EQ(to_ns(0.5), 500'000'000);
  EXPECT_EQ(to_ns(-2.0), -2'000'000'000);
  EXPECT_EQ(to_ns(1.0000000004), 1'000'000'000);
  EXPECT_THROW(to_ns(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Lockstep, DefaultsWhenAbsent) {
  const LoadedScenario loaded = load_shipped("bogie_step1.pbtxt");  // no lockstep block
  const LockstepSettings lockstep = effective_lockstep(loaded.scenario);
  EXPECT_EQ(lockstep.window_steps, 64u);
  EXPECT_DOUBLE_EQ(lockstep.ready_timeout_s, 30.0);
  EXPECT_DOUBLE_EQ(lockstep.stall_timeout_s, 10.0);
  EXPECT_EQ(lockstep.stall_timeout_ns(), 10'000'000'000);

  Scenario custom;
  custom.mutable_lockstep()->set_window_steps(1);
  EXPECT_EQ(effective_lockstep(custom).window_steps, 1u);
  EXPECT_DOUBLE_EQ(effective_lockstep(custom).ready_timeout_s, 30.0);
}

}  // namespace
}  // namespace maglev::scenario
