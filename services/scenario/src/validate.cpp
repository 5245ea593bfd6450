// Field checks of a parsed scenario. Every check reports into the sink and carries on, so one
// load lists every problem of the file.

#include <cctype>
#include <cmath>
#include <map>

#include "internal.hpp"
#include "maglev/deployment/dds_settings.hpp"
#include "maglev/registry/registry.hpp"

namespace maglev::scenario::detail {
namespace {

constexpr std::uint32_t kMaxDomainId = 232;  // DDS: domain ids above 232 have no valid ports
constexpr std::uint32_t kMaxWindowSteps = 128;

using registry::kMissing;

// The registry's field checks, reported through the scenario's sink.
class Checker : public registry::ConfigCheck {
 public:
  explicit Checker(DiagnosticSink& sink)
      : ConfigCheck([&sink](std::string_view key,
                            std::string message) { sink.error(key, std::move(message)); },
                    [&sink](std::string_view key) { return sink.location(key).line; }) {}
};

// ---------------------------------------------------------------- deployment

// What can be checked without the host: addresses parse, the profile has what it needs.
// Interfaces are checked on each host when its processes start (runtime::check_dds_settings).
void check_deployment(Checker& check, const Deployment& deployment) {
  const auto endpoint = [&](const std::string& key, const std::string& text, bool with_port) {
    try {
      const auto parsed = deployment::parse_udp_endpoint(text, 0);
      if (!with_port && parsed.port != 0)
        check.error(key, "expected an IPv4 address without a port, got '" + text + "'");
    } catch (const std::invalid_argument& error) {
      check.error(key, error.what());
    }
  };
  const bool local = deployment.transport() == Deployment::LOCAL;
  if (local && deployment.interface_size() > 0)
    check.error("deployment.interface",
                "transport LOCAL uses loopback and shared memory only: expected no interface "
                "(or transport LAN, DISCOVERY_SERVER or PEERS)");
  for (int i = 0; i < deployment.interface_size(); ++i)
    if (deployment.interface(i).empty())
      check.error("deployment.interface[" + std::to_string(i) + "]",
                  "expected an interface name or an IPv4 address");
  if (deployment.transport() == Deployment::DISCOVERY_SERVER &&
      deployment.discovery_server_size() == 0)
    check.error("deployment.transport",
                "DISCOVERY_SERVER needs at least one discovery_server { address: ... }");
  if (deployment.transport() == Deployment::PEERS && deployment.peer_size() == 0)
    check.error("deployment.transport", "PEERS needs at least one peer address");
  for (int i = 0; i < deployment.discovery_server_size(); ++i) {
    const auto& server = deployment.discovery_server(i);
    const std::string key = "deployment.discovery_server[" + std::to_string(i) + "]";
    if (check.required(server.has_address(), key, "address"))
      endpoint(key + ".address", server.address(), false);
    check.int_in_range(key, "port", server.port(), 1, 65535);
    check.int_in_range(key, "id", server.id(), 0, 255);
  }
  for (int i = 0; i < deployment.peer_size(); ++i)
    endpoint("deployment.peer[" + std::to_string(i) + "]", deployment.peer(i), true);
  if (deployment.has_security_dir() && deployment.security_dir().empty())
    check.error("deployment.security_dir", "expected a directory (maglev-security init DIR)");
}

// ---------------------------------------------------------------- rig bridge

// ---------------------------------------------------------------- participants

// A topic, or a prefix of topics when it ends in '/' (remap).
bool valid_topic_name(const std::string& name) {
  if (name.empty() || name.front() == '/') return false;
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '/'))
      return false;
  return true;
}

// What the participants before this one used: a duplicate is reported at its own line,
// naming the line of the first.
struct SeenParticipants {
  std::map<std::string, std::string> name_keys;          // name -> key of its first name field
  std::map<std::string, std::string> one_per_run_kinds;  // kind -> key of its first participant
};

void check_participant_name(Checker& check, const Participant& participant, const std::string& key,
                            SeenParticipants& seen, const DiagnosticSink& sink) {
  const std::string name_key = join_path(key, "name");
  if (!participant.has_name() || participant.name().empty()) {
    check.error(name_key, participant.has_name() ? "expected a non-empty participant name"
                                                 : std::string(kMissing));
  } else if (!valid_participant_name(participant.name())) {
    check.error(name_key, "participant name '" + participant.name() +
                              "' may contain only letters, digits, '_' and '-'");
  } else if (participant.name() == kRecorderName || participant.name() == "clock") {
    check.error(name_key, "participant name '" + participant.name() +
                              "' is reserved (the run's own " + participant.name() + " uses it)");
  } else {
    const auto [previous, inserted] = seen.name_keys.emplace(participant.name(), name_key);
    if (!inserted) {
      check.error(name_key, "duplicate participant name '" + participant.name() +
                                "' (first defined at line " +
                                std::to_string(sink.location(previous->second).line) + ")");
    }
  }
}

void check_period(Checker& check, const Participant& participant, const std::string& key,
                  std::int64_t total_steps) {
  if (participant.period_steps() < 1) {
    check.error(join_path(key, "period_steps"),
                "expected a value >= 1, got " + std::to_string(participant.period_steps()));
  } else if (total_steps > 0 && participant.period_steps() > total_steps) {
    check.error(join_path(key, "period_steps"),
                "period of " + std::to_string(participant.period_steps()) +
                    " steps is longer than the run (" + std::to_string(total_steps) + " steps)");
  }
}

// Each remap's from and to are topics, or both prefixes (ending in '/').
void check_remaps(Checker& check, const Participant& participant, const std::string& key) {
  for (int r = 0; r < participant.remap_size(); ++r) {
    const TopicRemap& remap = participant.remap(r);
    const std::string remap_key = join_path(key, "remap[" + std::to_string(r) + "]");
    for (const auto& [name, topic] :
         {std::pair<const char*, const std::string&>{"from", remap.from()}, {"to", remap.to()}})
      if (!valid_topic_name(topic) ||
          (name == std::string_view("to") && remap.from().ends_with('/') != topic.ends_with('/')))
        check.error(join_path(remap_key, name),
                    topic.empty() ? std::string("expected a topic name")
                                  : "topic name '" + topic +
                                        "' may contain only letters, digits, '_', '-' and '/' "
                                        "(not first; last only for a prefix, in both from and to)");
  }
}

// A kind's own checks, registered with it by its rig (services/registry), and its limit of
// one per run.
void check_kind(Checker& check, const Scenario& scenario, const Participant& participant,
                const std::string& key, SeenParticipants& seen, const DiagnosticSink& sink) {
  const auto* kind = registry::registry().find_kind(component_kind(participant));
  if (kind == nullptr) return;
  if (kind->check) {
    const registry::KindContext context{scenario, participant, join_path(key, kind->name)};
    kind->check(participant.GetReflection()->GetMessage(
                    participant, participant.GetDescriptor()->FindFieldByName(kind->name)),
                context, check);
  }
  if (kind->one_per_run) {
    const auto [first, inserted] = seen.one_per_run_kinds.emplace(kind->name, key);
    if (!inserted)
      check.error(key, "a second " + kind->name +
                           ": a run holds at most one (the first is at line " +
                           std::to_string(sink.location(first->second).line) + ")");
  }
}

// A participant names its component: if not, every kind it could name is listed.
void check_has_component(Checker& check, const Participant& participant, const std::string& key) {
  if (participant.component_case() != Participant::COMPONENT_NOT_SET) return;
  std::string kinds;
  const auto* oneof = Participant::descriptor()->FindOneofByName("component");
  for (int f = 0; f < oneof->field_count(); ++f)
    kinds += (f > 0 ? ", " : "") + oneof->field(f)->name();
  check.error(
      key, "participant '" + participant.name() + "' has no component: expected one of " + kinds);
}

void check_participants(Checker& check, const Scenario& scenario, std::int64_t total_steps,
                        const DiagnosticSink& sink) {
  if (scenario.participant_size() == 0) {
    check.error("participant", "the scenario has no participant: expected at least one");
    return;
  }
  SeenParticipants seen;
  for (int i = 0; i < scenario.participant_size(); ++i) {
    const Participant& participant = scenario.participant(i);
    const std::string key = participant_key(static_cast<std::size_t>(i));
    check_participant_name(check, participant, key, seen, sink);
    check_period(check, participant, key, total_steps);
    check_remaps(check, participant, key);
    check_kind(check, scenario, participant, key, seen, sink);
    check_has_component(check, participant, key);
  }
}

}  // namespace

void validate(const Scenario& scenario, DiagnosticSink& sink) {
  Checker check(sink);

  if (!scenario.has_name()) {
    check.error("name", std::string(kMissing));
  } else if (scenario.name().empty()) {
    check.error("name", "expected a non-empty scenario name");
  }

  // The base step must be a whole number of ns: every process keeps time as integer ns.
  std::int64_t base_step_ns = 0;  // 0: unknown (invalid), later checks that need it skip
  if (check.required(scenario.has_base_step_s(), "", "base_step_s") &&
      check.positive("", "base_step_s", scenario.base_step_s()) &&
      check.time("", "base_step_s", scenario.base_step_s())) {
    base_step_ns = nearest_whole(scenario.base_step_s() * 1e9).value_or(0);
    if (base_step_ns < 1) {
      check.error("base_step_s", "expected a whole number of nanoseconds, got " +
                                     format_number(scenario.base_step_s()) + " s");
      base_step_ns = 0;
    }
  }

  std::int64_t total_steps = 0;  // 0: unknown
  if (check.required(scenario.has_duration_s(), "", "duration_s") &&
      check.positive("", "duration_s", scenario.duration_s()) &&
      check.time("", "duration_s", scenario.duration_s()) && base_step_ns > 0) {
    // Whole ns first (absorbs the binary rounding of decimal seconds), then exact steps.
    const std::int64_t duration_ns = nearest_whole(scenario.duration_s() * 1e9).value_or(0);
    total_steps = duration_ns % base_step_ns == 0 ? duration_ns / base_step_ns : 0;
    if (total_steps < 1) {
      check.error("duration_s", "expected a whole number of base steps (" +
                                    format_number(scenario.base_step_s()) + " s), got " +
                                    format_number(scenario.duration_s()) + " s");
      total_steps = 0;
    }
  }

  check.int_in_range("", "domain_id", scenario.domain_id(), 0, kMaxDomainId);

  const Lockstep& lockstep = scenario.lockstep();
  check.int_in_range("lockstep", "window_steps", lockstep.window_steps(), 1, kMaxWindowSteps);
  if (check.positive("lockstep", "ready_timeout_s", lockstep.ready_timeout_s())) {
    check.time("lockstep", "ready_timeout_s", lockstep.ready_timeout_s());
  }
  if (check.positive("lockstep", "stall_timeout_s", lockstep.stall_timeout_s())) {
    check.time("lockstep", "stall_timeout_s", lockstep.stall_timeout_s());
  }
  // At least 10 ms (heartbeats every fifth of it must stay cheap), at most the stall timeout.
  if (lockstep.stall_timeout_s() >= 0.01 && std::isfinite(lockstep.stall_timeout_s()))
    check.in_range("lockstep", "liveliness_timeout_s", lockstep.liveliness_timeout_s(), 0.01,
                   lockstep.stall_timeout_s());
  else
    check.positive("lockstep", "liveliness_timeout_s", lockstep.liveliness_timeout_s());

  if (scenario.has_record()) {
    const Record& record = scenario.record();
    if (!record.has_path() || record.path().empty())
      check.error("record.path",
                  record.has_path() ? "expected a file name" : std::string(kMissing));
    check.int_in_range("record", "chunk_size_bytes", record.chunk_size_bytes(), 1024,
                       256u * 1024u * 1024u);
    if (check.positive("record", "flush_interval_s", record.flush_interval_s()))
      check.time("record", "flush_interval_s", record.flush_interval_s());
  }

  if (scenario.has_deployment()) check_deployment(check, scenario.deployment());

  check_participants(check, scenario, total_steps, sink);
}

}  // namespace maglev::scenario::detail
