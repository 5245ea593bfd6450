#include "maglev/scenario/component_factory.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <map>
#include <type_traits>

#include "internal.hpp"
#include "maglev/core/fault_layer.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/scenario/faults.hpp"

namespace maglev::scenario {
namespace detail {
namespace {

// The participant's `component` oneof field, or nullptr when none is set.
const google::protobuf::FieldDescriptor* component_field(const Participant& participant) {
  const auto* oneof = Participant::descriptor()->FindOneofByName("component");
  return participant.GetReflection()->GetOneofFieldDescriptor(participant, oneof);
}

struct KindOf {
  const registry::ParticipantKind& kind;
  const google::protobuf::Message& config;
  registry::KindContext context;
};

KindOf kind_of(const Participant& participant, const Scenario& scenario, std::size_t index) {
  const auto* field = component_field(participant);
  if (field == nullptr)
    throw std::invalid_argument("participant '" + participant.name() + "' has no component");
  const registry::ParticipantKind* kind = registry::registry().find_kind(field->name());
  if (kind == nullptr)
    throw std::invalid_argument("component kind '" + field->name() +
                                "' is in the scenario schema but no rig registers it");
  return {*kind,
          participant.GetReflection()->GetMessage(participant, field),
          {scenario, participant, join_path(participant_key(index), field->name())}};
}

// The scenario's bindings, applied one after another (validate() checked their names), to a
// component or to a kind's port list.
template <class Ported>
void apply_remaps(Ported& ported, const Scenario& scenario, const SourceMap& locations,
                  const std::string& file, std::size_t index) {
  const Participant& participant = scenario.participant(static_cast<int>(index));
  for (int r = 0; r < participant.remap_size(); ++r) {
    const TopicRemap& remap = participant.remap(r);
    if (ported.remap_topic(remap.from(), remap.to()) > 0) continue;
    std::string topics;
    for (const auto* ports : {&ported.inputs(), &ported.outputs()})
      for (const PortDecl& port : *ports) topics += (topics.empty() ? "" : ", ") + port.topic;
    DiagnosticSink sink(file, scenario, locations);
    sink.error(join_path(participant_key(index), "remap[" + std::to_string(r) + "].from"),
               "no port of this " + std::string(component_kind(participant)) + " is on topic '" +
                   remap.from() + "': its ports are on " + topics);
    throw ScenarioError(sink.diagnostics());
  }
}

// Runs `make` for participant `index`; a configuration the kind or its model rejects becomes a
// ScenarioError at the participant's location.
template <class Make>
auto at_participant(const Scenario& scenario, const SourceMap& locations, const std::string& file,
                    std::size_t index, Make make) {
  const auto rejected = [&](const std::exception& error) {
    DiagnosticSink sink(file, scenario, locations);
    sink.error(participant_key(index), std::string("invalid configuration: ") + error.what());
    return ScenarioError(sink.diagnostics());
  };
  try {
    const KindOf of = kind_of(scenario.participant(static_cast<int>(index)), scenario, index);
    auto made = make(of);
    if constexpr (std::is_same_v<decltype(made), PortList>)
      apply_remaps(made, scenario, locations, file, index);
    else
      apply_remaps(*made, scenario, locations, file, index);
    return made;
  } catch (const std::invalid_argument& error) {
    throw rejected(error);
  } catch (const std::domain_error& error) {
    throw rejected(error);
  } catch (const ModelError& error) {
    throw rejected(error);
  }
}

}  // namespace

std::string_view component_kind(const Participant& participant) {
  const auto* field = component_field(participant);
  return field != nullptr ? std::string_view(field->name()) : std::string_view();
}

std::string_view executable_for_kind(std::string_view kind) {
  const registry::ParticipantKind* found = registry::registry().find_kind(kind);
  return found != nullptr ? std::string_view(found->executable) : std::string_view();
}

bool observer_kind(std::string_view kind) {
  const registry::ParticipantKind* found = registry::registry().find_kind(kind);
  return found != nullptr && found->observer;
}

std::string producer_kind_hint(std::string_view topic) {
  // Learned from each kind's default-configured component, so the hint follows the models.
  static const std::map<std::string, std::string, std::less<>> kKindOfTopic = [] {
    std::map<std::string, std::string, std::less<>> kinds;
    const auto* oneof = Participant::descriptor()->FindOneofByName("component");
    for (int f = 0; f < oneof->field_count(); ++f) {
      Participant prototype;
      prototype.GetReflection()->MutableMessage(&prototype, oneof->field(f));
      try {
        const Scenario none;
        const KindOf of = kind_of(prototype, none, 0);
        const PortList ports = of.kind.ports(of.config, of.context);
        for (const PortDecl& port : ports.outputs())
          kinds.emplace(port.topic, std::string(component_kind(prototype)));
      } catch (const std::exception&) {
        // A kind whose defaults list no ports gives no hint; the error stands without it.
      }
    }
    return kinds;
  }();
  const auto found = kKindOfTopic.find(topic);
  return found != kKindOfTopic.end() ? found->second : std::string();
}

std::unique_ptr<Component> make_component_at(const Scenario& scenario, const SourceMap& locations,
                                             const std::string& file, std::size_t index) {
  return at_participant(scenario, locations, file, index,
                        [](const KindOf& of) { return of.kind.make(of.config, of.context); });
}

PortList ports_at(const Scenario& scenario, const SourceMap& locations, const std::string& file,
                  std::size_t index) {
  return at_participant(scenario, locations, file, index,
                        [](const KindOf& of) { return of.kind.ports(of.config, of.context); });
}

}  // namespace detail

namespace {

// The participant's component, in its FaultLayer when the scenario schedules faults for it.
std::unique_ptr<Component> make_with_faults(const LoadedScenario& loaded, std::size_t index,
                                            Hosting hosting) {
  auto component =
      detail::make_component_at(loaded.scenario, loaded.locations, loaded.file_label, index);
  auto faults = faults_of(loaded, loaded.plan.participants[index].name);
  if (faults.empty()) return component;
  FaultHooks hooks;
  hooks.readings = [](SignalTypeId type) {
    return registry::registry().find_reading_channels(type);
  };
  if (hosting == Hosting::kOwnProcess)
    hooks.kill = [](const ScheduledFault& fault) {
      spdlog::error("{}: killed by its fault at step {} (SIGKILL)", fault.participant,
                    fault.start_step);
      spdlog::default_logger()->flush();
      std::raise(SIGKILL);
    };
  else
    hooks.kill = [](const ScheduledFault& fault) {
      throw ModelError("killed by its fault (" + fault.describe() + ") at step " +
                       std::to_string(fault.start_step));
    };
  try {
    return std::make_unique<FaultLayer>(std::move(component), std::move(faults), std::move(hooks));
  } catch (const FaultRejected& rejected) {
    detail::DiagnosticSink sink(loaded.file_label, loaded.scenario, loaded.locations);
    sink.error("faults.fault[" + std::to_string(rejected.index()) + "]", rejected.what());
    throw ScenarioError(sink.diagnostics());
  }
}

}  // namespace

std::unique_ptr<maglev::Component> make_component(const LoadedScenario& loaded,
                                                  std::string_view participant_name,
                                                  Hosting hosting) {
  const std::size_t index = loaded.plan.index_of(participant_name);
  if (index == loaded.plan.participants.size()) {
    loaded.plan.participant(participant_name);  // throws the "unknown participant" error
  }
  return make_with_faults(loaded, index, hosting);
}

}  // namespace maglev::scenario

namespace maglev::scenario {

void check_components(const LoadedScenario& loaded, std::span<const std::string> participants) {
  std::vector<Diagnostic> diagnostics;
  for (std::size_t i = 0; i < loaded.plan.participants.size(); ++i) {
    const std::string& name = loaded.plan.participants[i].name;
    if (std::find(participants.begin(), participants.end(), name) == participants.end()) continue;
    try {
      make_with_faults(loaded, i, Hosting::kShared);
    } catch (const ScenarioError& error) {
      diagnostics.insert(diagnostics.end(), error.diagnostics().begin(), error.diagnostics().end());
    }
  }
  if (!diagnostics.empty()) throw ScenarioError(std::move(diagnostics));
}

}  // namespace maglev::scenario
