// The access policy as a pure function of the plan: who may publish and subscribe what, and
// which topics are encrypted, for the shipped scenarios.
#include "maglev/security/access_policy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "maglev/deployment/dds_settings.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/security/security_error.hpp"
#include "security_test_support.hpp"

namespace maglev::security {
namespace {

using test::publishers_of;
using test::subscribers_of;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

std::vector<std::string> names(const AccessPolicy& policy) {
  std::vector<std::string> out;
  for (const auto& identity : policy.identities) out.push_back(identity.name);
  return out;
}

TEST(AccessPolicy, BogieDampedIdentitiesAndTopics) {
  const auto loaded = test::bogie_damped();
  const AccessPolicy policy = access_policy(loaded.plan);
  EXPECT_THAT(names(policy), ElementsAre("plant", "sensors", "controller", "amplifier", "clock",
                                         "recorder", "observer"));
  // Only the controller commands the coils; the amplifier (and the recorder and observer)
  // read them.
  EXPECT_THAT(publishers_of(policy, "bogie/coil_command"), ElementsAre("controller"));
  EXPECT_THAT(subscribers_of(policy, "bogie/coil_command"),
              UnorderedElementsAre("amplifier", "recorder", "observer"));
  // Every data topic has exactly its producer as publisher.
  for (const auto& [topic, producer] : loaded.plan.producer_of_topic)
    EXPECT_THAT(publishers_of(policy, topic), ElementsAre(producer)) << topic;
  // A participant publishes exactly its outputs, its own status and recorder batches, and
  // subscribes exactly its inputs and the grants.
  const auto& controller = policy.identity("controller");
  EXPECT_THAT(
      controller.publish,
      ElementsAre("bogie/coil_command", "maglev/control/status/controller", "maglev/record/batch"));
  EXPECT_THAT(controller.subscribe, ElementsAre("bogie/gaps", "maglev/control/grant"));
  // A status is accepted only from the participant it names.
  for (const auto& participant : loaded.plan.participants)
    EXPECT_THAT(publishers_of(policy, status_topic(participant.name)),
                ElementsAre(participant.name));
  EXPECT_THAT(publishers_of(policy, "maglev/control/status/recorder"), ElementsAre("recorder"));
  EXPECT_THAT(publishers_of(policy, "maglev/control/status/clock"), IsEmpty());
  EXPECT_THAT(subscribers_of(policy, "maglev/control/status/plant"),
              UnorderedElementsAre("clock", "observer"));
  // Grants: the clock alone publishes them, everyone reads them.
  EXPECT_THAT(publishers_of(policy, kGrantTopic), ElementsAre("clock"));
  EXPECT_EQ(subscribers_of(policy, kGrantTopic).size(), policy.identities.size());
  // Batches: every participant but the recorder hands them; the recorder reads them.
  EXPECT_THAT(publishers_of(policy, "maglev/record/batch"),
              ElementsAre("plant", "sensors", "controller", "amplifier"));
  EXPECT_THAT(subscribers_of(policy, "maglev/record/batch"),
              UnorderedElementsAre("recorder", "observer"));
  // The recorder reads every data topic and publishes only its status; the observer
  // publishes nothing.
  for (const auto& [topic, producer] : loaded.plan.producer_of_topic)
    EXPECT_THAT(subscribers_of(policy, topic), ::testing::Contains("recorder")) << topic;
  EXPECT_THAT(policy.identity("recorder").publish, ElementsAre("maglev/control/status/recorder"));
  EXPECT_THAT(policy.identity("observer").publish, IsEmpty());
  // Nobody but the producer may write the truth, whatever the name says.
  EXPECT_THAT(publishers_of(policy, "some/other_topic"), IsEmpty());
}

TEST(AccessPolicy, EncryptsCommandAndControlTopicsOnly) {
  const AccessPolicy bogie = access_policy(test::bogie_damped().plan);
  ASSERT_EQ(bogie.topic_rules.size(), 3u);
  EXPECT_EQ(bogie.topic_rules[0].topic_expression, "bogie/coil_command");
  EXPECT_EQ(bogie.topic_rules[0].protection, DataProtection::kEncrypt);
  EXPECT_EQ(bogie.topic_rules[1].topic_expression, "maglev/control/*");
  EXPECT_EQ(bogie.topic_rules[1].protection, DataProtection::kEncrypt);
  EXPECT_EQ(bogie.topic_rules[2].topic_expression, "*");  // access-controlled, clear
  EXPECT_EQ(bogie.topic_rules[2].protection, DataProtection::kNone);
  EXPECT_THAT(bogie.encrypted_topics(), ElementsAre("bogie/coil_command", "maglev/control/*"));

  const maglev::testing::TempDir temp;
  const AccessPolicy rig = access_policy(test::maggy_rig(temp).plan);
  EXPECT_THAT(rig.encrypted_topics(), ElementsAre("maggy/pwm_command", "maglev/control/*"));
}

TEST(AccessPolicy, RigBridgeTakesCommandsOnlyFromTheController) {
  const maglev::testing::TempDir temp;
  const AccessPolicy policy = access_policy(test::maggy_rig(temp).plan);
  EXPECT_THAT(names(policy), ElementsAre("bridge", "controller", "clock", "recorder", "observer"));
  EXPECT_THAT(publishers_of(policy, "maggy/pwm_command"), ElementsAre("controller"));
  EXPECT_THAT(policy.identity("bridge").subscribe,
              ElementsAre("maggy/pwm_command", "maglev/control/grant"));
  EXPECT_THAT(policy.identity("bridge").publish,
              ElementsAre("maggy/field", "maggy/pwm_applied", "maglev/control/status/bridge",
                          "maglev/record/batch"));
}

TEST(AccessPolicy, ReplayPublishesOnlyTheRecordedTopics) {
  // The participants of scenarios/rerun_bogie_controller.pbtxt (whose plan needs the
  // recording): a replay of the recorded gap readings and the controller under test.
  const auto damped = test::bogie_damped().plan;
  scenario::ScenarioPlan plan = damped;
  scenario::ParticipantPlan replay;
  replay.name = "replay";
  replay.kind = "replay";
  replay.outputs = damped.participant("sensors").outputs;
  plan.participants = {replay, damped.participant("controller")};
  const AccessPolicy policy = access_policy(plan);
  EXPECT_THAT(policy.identity("replay").publish,
              ElementsAre("bogie/gaps", "maglev/control/status/replay", "maglev/record/batch"));
  EXPECT_THAT(policy.identity("replay").subscribe, ElementsAre("maglev/control/grant"));
  EXPECT_THAT(publishers_of(policy, "bogie/gaps"), ElementsAre("replay"));
  EXPECT_THAT(publishers_of(policy, "bogie/coil_command"), ElementsAre("controller"));
  EXPECT_THAT(publishers_of(policy, "bogie/truth"), ::testing::IsEmpty());
}

TEST(AccessPolicy, RefusesNamesThatCannotBeSubjectsAndReservedNames) {
  auto plan = test::bogie_damped().plan;
  plan.participants[0].name = "plant,O=evil";
  EXPECT_THAT([&] { access_policy(plan); },
              ::testing::ThrowsMessage<SecurityError>(HasSubstr("[A-Za-z0-9_.-]")));
  plan.participants[0].name = "observer";
  EXPECT_THAT([&] { access_policy(plan); },
              ::testing::ThrowsMessage<SecurityError>(HasSubstr("reserved")));
  plan.participants[0].name = "plant";
  plan.participants[0].outputs[0].topic = "bogie/*";
  EXPECT_THAT([&] { access_policy(plan); },
              ::testing::ThrowsMessage<SecurityError>(HasSubstr("pattern character")));
}

TEST(AccessPolicy, NamesTheTopicsAndPartitionsTheRuntimeUses) {
  // The policy keeps its own copy of the runtime's control topic names (it does not link the
  // DDS runtime): they must not drift apart.
  EXPECT_EQ(status_topic("plant"), runtime::status_topic("plant"));
  EXPECT_STREQ(kGrantTopic, runtime::kGrantTopic);
  EXPECT_TRUE(test::matches({kRunPartitionPattern}, deployment::run_partition(7)));
  EXPECT_TRUE(test::matches({kRunPartitionPattern}, deployment::run_partition(7, "a1b2c3")));
  EXPECT_FALSE(test::matches({kRunPartitionPattern}, ""));
}

TEST(AccessPolicy, UnknownIdentityListsTheKnownOnes) {
  const AccessPolicy policy = access_policy(test::bogie_damped().plan);
  EXPECT_THAT([&] { policy.identity("intruder"); },
              ::testing::ThrowsMessage<std::out_of_range>(HasSubstr("plant, sensors")));
}

}  // namespace
}  // namespace maglev::security
