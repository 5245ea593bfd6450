#include "maglev/security/access_policy.hpp"

#include <set>
#include <stdexcept>

#include "maglev/core/topics.hpp"
#include "maglev/security/security_error.hpp"
#include "maglev/security/subject.hpp"

namespace maglev::security {
namespace {

std::vector<std::string> sorted(std::set<std::string> topics) {
  return {topics.begin(), topics.end()};
}

void check_name(const scenario::ScenarioPlan& plan, const std::string& name) {
  if (!is_valid_name(name))
    throw SecurityError(plan.file, "participant '" + name +
                                       "': an identity name must be 1 to 64 characters of "
                                       "[A-Za-z0-9_.-] (it becomes a certificate subject)");
  if (name == kClockIdentity || name == kObserverIdentity)
    throw SecurityError(
        plan.file, "participant '" + name + "': the name is reserved for the lab's own identity");
}

void check_topic(const scenario::ScenarioPlan& plan, const std::string& topic) {
  if (topic.empty() || topic.find_first_of("*?[]\\") != std::string::npos)
    throw SecurityError(plan.file, "topic '" + topic +
                                       "': a pattern character (* ? [ ] \\) in a topic name "
                                       "would widen every permission naming it");
}

}  // namespace

bool is_controller_kind(std::string_view kind) {
  return kind == "bogie_controller" || kind == "maggy_controller";
}

std::vector<std::string> AccessPolicy::encrypted_topics() const {
  std::vector<std::string> topics;
  for (const auto& rule : topic_rules)
    if (rule.protection == DataProtection::kEncrypt) topics.push_back(rule.topic_expression);
  return topics;
}

const IdentityRules& AccessPolicy::identity(std::string_view name) const {
  std::string names;
  for (const auto& rules : identities) {
    if (rules.name == name) return rules;
    names += (names.empty() ? "" : ", ") + rules.name;
  }
  throw std::out_of_range("no identity '" + std::string(name) + "' (the policy has: " + names +
                          ")");
}

AccessPolicy access_policy(const scenario::ScenarioPlan& input) {
  // The recorder may record any run: its ports are those with_recorder gives it.
  const scenario::ScenarioPlan plan = scenario::with_recorder(input);
  std::set<std::string> data_topics;
  std::set<std::string> command_topics;
  for (const auto& participant : plan.participants) {
    check_name(plan, participant.name);
    for (const auto& port : participant.outputs) {
      check_topic(plan, port.topic);
      data_topics.insert(port.topic);
      if (is_controller_kind(participant.kind)) command_topics.insert(port.topic);
    }
    for (const auto& port : participant.inputs) check_topic(plan, port.topic);
  }

  AccessPolicy policy;
  IdentityRules recorder;
  for (const auto& participant : plan.participants) {
    std::set<std::string> publish{status_topic(participant.name)};
    std::set<std::string> subscribe{kGrantTopic};
    for (const auto& port : participant.inputs) {
      subscribe.insert(port.topic);
      if (scenario::may_travel_in_blocks(plan, port.topic))
        subscribe.insert(topics::block_topic(port.topic));
    }
    // Beside a real-time run an observer reads its inputs from the sample batches.
    if (participant.observer) subscribe.insert(topics::kRecordBatch);
    if (participant.name == scenario::kRecorderName) {
      subscribe.insert(topics::kRecordBatch);
      recorder = {participant.name, sorted(publish), sorted(subscribe)};
      continue;
    }
    for (const auto& port : participant.outputs) {
      publish.insert(port.topic);
      if (scenario::may_travel_in_blocks(plan, port.topic))
        publish.insert(topics::block_topic(port.topic));
    }
    publish.insert(topics::kRecordBatch);
    policy.identities.push_back({participant.name, sorted(publish), sorted(subscribe)});
  }
  policy.identities.push_back(
      {kClockIdentity, {kGrantTopic}, sorted({kStatusTopicPattern, kGrantTopic})});
  policy.identities.push_back(std::move(recorder));
  std::set<std::string> everything = data_topics;
  for (const auto& topic : data_topics)
    if (scenario::may_travel_in_blocks(plan, topic)) everything.insert(topics::block_topic(topic));
  everything.insert({topics::kRecordBatch, kGrantTopic, kStatusTopicPattern});
  policy.identities.push_back({kObserverIdentity, {}, sorted(everything)});

  for (const auto& topic : command_topics) {
    policy.topic_rules.push_back({topic, DataProtection::kEncrypt});
    if (scenario::may_travel_in_blocks(plan, topic))
      policy.topic_rules.push_back({topics::block_topic(topic), DataProtection::kEncrypt});
  }
  policy.topic_rules.push_back({kControlTopicPattern, DataProtection::kEncrypt});
  policy.topic_rules.push_back({kAnyTopicPattern, DataProtection::kNone});
  return policy;
}

}  // namespace maglev::security
