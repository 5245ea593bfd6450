#include "maglev/scenario/component_factory.hpp"

#include <array>
#include <map>

#include "internal.hpp"
#include "maglev/recording/replay_source.hpp"
#include "maglev/scenario/model_configs.hpp"

namespace maglev::scenario {
namespace detail {
namespace {

std::unique_ptr<Component> instantiate(const Participant& participant, const Scenario& scenario) {
  const std::uint64_t scenario_seed = scenario.seed();
  switch (participant.component_case()) {
    case Participant::kBogiePlant:
      return std::make_unique<plant::BogiePlant>(to_bogie_plant_config(participant.bogie_plant()));
    case Participant::kGapSensors:
      return std::make_unique<sensors::GapSensorArray>(
          to_gap_sensor_array_config(participant.gap_sensors(), scenario_seed, participant.name()));
    case Participant::kCoilAmplifier:
      return std::make_unique<amplifier::CoilAmplifier>(
          to_coil_amplifier_config(participant.coil_amplifier()));
    case Participant::kBogieController:
      return std::make_unique<controller::BogieController>(
          to_controller_parameters(participant.bogie_controller()));
    case Participant::kMaggyPlant:
      return std::make_unique<maggy::MaggyPlant>(to_maggy_plant_config(participant.maggy_plant()));
    case Participant::kFieldSensors:
      return std::make_unique<field_sensors::FieldSensorArray>(to_field_sensor_array_config(
          participant.field_sensors(), scenario_seed, participant.name()));
    case Participant::kHbridgeAmplifier:
      return std::make_unique<hbridge::HBridgeAmplifier>(
          to_hbridge_config(participant.hbridge_amplifier()));
    case Participant::kMaggyController:
      return std::make_unique<maggy_controller::MaggyController>(
          to_maggy_controller_config(participant.maggy_controller()));
    case Participant::kRigBridge:
      // Ports only: the bridge is the maglev-rig-bridge process (it throws if stepped).
      return std::make_unique<rig::RigBridgePorts>(to_rig_bridge_config(participant.rig_bridge()));
    case Participant::kReplay: {
      recording::ReplayConfig config;
      config.file = participant.replay().file();
      config.topics.assign(participant.replay().topic().begin(),
                           participant.replay().topic().end());
      config.period_steps = participant.period_steps();
      config.base_step_ns = to_ns(scenario.base_step_s());
      config.run_id = scenario.run_id();
      return std::make_unique<recording::ReplaySource>(config);
    }
    case Participant::COMPONENT_NOT_SET:
      break;
  }
  throw std::invalid_argument("participant '" + participant.name() + "' has no component");
}

}  // namespace

std::string_view component_kind(const Participant& participant) {
  switch (participant.component_case()) {
    case Participant::kBogiePlant:
      return "bogie_plant";
    case Participant::kGapSensors:
      return "gap_sensors";
    case Participant::kCoilAmplifier:
      return "coil_amplifier";
    case Participant::kBogieController:
      return "bogie_controller";
    case Participant::kReplay:
      return "replay";
    case Participant::kMaggyPlant:
      return "maggy_plant";
    case Participant::kFieldSensors:
      return "field_sensors";
    case Participant::kHbridgeAmplifier:
      return "hbridge_amplifier";
    case Participant::kMaggyController:
      return "maggy_controller";
    case Participant::kRigBridge:
      return "rig_bridge";
    case Participant::COMPONENT_NOT_SET:
      break;
  }
  return "";
}

std::string_view executable_for_kind(std::string_view kind) {
  if (kind == "bogie_plant" || kind == "maggy_plant") return "maglev-plant";
  if (kind == "gap_sensors" || kind == "field_sensors") return "maglev-sensors";
  if (kind == "coil_amplifier" || kind == "hbridge_amplifier") return "maglev-amplifier";
  if (kind == "bogie_controller" || kind == "maggy_controller") return "maglev-controller";
  if (kind == "replay") return "maglev-replay";
  if (kind == "rig_bridge") return "maglev-rig-bridge";
  return "";
}

std::string producer_kind_hint(std::string_view topic) {
  // Learned from each kind's default-configured component, so the hint follows the models.
  static const std::map<std::string, std::string, std::less<>> kKindOfTopic = [] {
    std::map<std::string, std::string, std::less<>> kinds;
    std::array<Participant, 4> prototypes;
    prototypes[0].mutable_bogie_plant();
    prototypes[1].mutable_gap_sensors();
    prototypes[2].mutable_coil_amplifier();
    prototypes[3].mutable_bogie_controller();
    for (const Participant& prototype : prototypes) {
      try {
        const auto component = instantiate(prototype, Scenario());
        for (const PortDecl& port : component->outputs()) {
          kinds.emplace(port.topic, std::string(component_kind(prototype)));
        }
      } catch (const std::exception&) {
        // A kind whose defaults do not construct gives no hint; the error stands without it.
      }
    }
    return kinds;
  }();
  const auto found = kKindOfTopic.find(topic);
  return found != kKindOfTopic.end() ? found->second : std::string();
}

std::unique_ptr<Component> make_component_at(const Scenario& scenario, const SourceMap& locations,
                                             const std::string& file, std::size_t index) {
  const Participant& participant = scenario.participant(static_cast<int>(index));
  const auto rejected = [&](const std::exception& error) {
    DiagnosticSink sink(file, scenario, locations);
    sink.error(participant_key(index), std::string("invalid configuration: ") + error.what());
    return ScenarioError(sink.diagnostics());
  };
  try {
    return instantiate(participant, scenario);
  } catch (const std::invalid_argument& error) {
    throw rejected(error);
  } catch (const std::domain_error& error) {
    throw rejected(error);
  } catch (const ModelError& error) {
    throw rejected(error);
  }
}

}  // namespace detail

std::unique_ptr<maglev::Component> make_component(const LoadedScenario& loaded,
                                                  std::string_view participant_name) {
  const std::size_t index = loaded.plan.index_of(participant_name);
  if (index == loaded.plan.participants.size()) {
    loaded.plan.participant(participant_name);  // throws the "unknown participant" error
  }
  return detail::make_component_at(loaded.scenario, loaded.locations, loaded.file_label, index);
}

}  // namespace maglev::scenario
