#pragma once
// Who may publish and subscribe what, and which topics are encrypted: one pure function from
// the scenario plan, the single place where the run's security policy is decided. The
// governance and permissions documents are renderings of it (documents.hpp).
//
//   * A plan participant publishes exactly its outputs, its own status topic
//     (maglev/control/status/NAME) and recorder batches; it subscribes exactly its inputs and
//     the grants. So access control itself guarantees that a status is accepted only from the
//     participant it names, and that a command topic (written only by its controller) is
//     accepted only from that controller's identity.
//   * clock: publishes grants; subscribes every status (maglev/control/status/*) and grants.
//   * recorder: subscribes every data topic, the batch topic and grants; publishes its status.
//   * observer (live viewers, remote launchers): subscribes everything, publishes nothing.
//   * Every rule covers the run partitions only (maglev-run-*, which includes the per-launch
//     maglev-run-<id>-<session>); the default partition is never allowed. Default: DENY.
//   * Governance topic rules, first match wins: the command topics (outputs of controller
//     kinds) and maglev/control/* with data and metadata ENCRYPT; every other topic ("*")
//     access-controlled but not encrypted.

#include <string>
#include <string_view>
#include <vector>

#include "maglev/core/topics.hpp"
#include "maglev/scenario/plan.hpp"

namespace maglev::security {

inline constexpr const char* kClockIdentity = "clock";
inline constexpr const char* kObserverIdentity = "observer";
using topics::kGrantTopic;
using topics::kStatusTopicPrefix;
inline constexpr const char* kStatusTopicPattern = "maglev/control/status/*";
inline constexpr const char* kControlTopicPattern = "maglev/control/*";
inline constexpr const char* kAnyTopicPattern = "*";
inline constexpr const char* kRunPartitionPattern = "maglev-run-*";

using topics::status_topic;  // maglev/control/status/NAME

// Whether a participant kind commands actuators (its outputs are command topics).
bool is_controller_kind(std::string_view kind);

struct IdentityRules {
  std::string name;
  std::vector<std::string> publish;    // topic names or fnmatch patterns; sorted, unique
  std::vector<std::string> subscribe;  // idem
};

enum class DataProtection { kNone, kEncrypt };

struct TopicRule {
  std::string topic_expression;  // a topic name or fnmatch pattern
  DataProtection protection = DataProtection::kNone;
};

struct AccessPolicy {
  // The plan's participants in scenario order, then clock, recorder and observer.
  std::vector<IdentityRules> identities;
  // Governance rules in the order they apply (the first match wins); the last is "*".
  std::vector<TopicRule> topic_rules;
  // The topics whose data are encrypted (the command topics and the control pattern).
  std::vector<std::string> encrypted_topics() const;
  // Throws std::out_of_range naming the identities there are.
  const IdentityRules& identity(std::string_view name) const;
};

// Throws SecurityError (naming the scenario file) for a participant name that is not
// [A-Za-z0-9_.-] or takes a reserved identity (clock, observer), and for a topic name holding
// a pattern character (* ? [ ] \).
AccessPolicy access_policy(const scenario::ScenarioPlan& plan);

}  // namespace maglev::security
