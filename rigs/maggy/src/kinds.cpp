// Maggy's participant kinds (seed 001): plant, field sensors, H-bridge amplifier, controller,
// the bridge to the physical rig, and the shadow plant beside a run.
#include "maglev/maggy/model_configs.hpp"
#include "maglev/registry/kind.hpp"

namespace maglev::rigs::maggy_rig {

// checks.cpp
void check_maggy_plant_kind(const scenario::MaggyPlant&, const registry::KindContext&,
                            registry::ConfigCheck&);
void check_field_sensors_kind(const scenario::FieldSensors&, const registry::KindContext&,
                              registry::ConfigCheck&);
void check_hbridge_kind(const scenario::HBridgeAmplifier&, const registry::KindContext&,
                        registry::ConfigCheck&);
void check_maggy_controller_kind(const scenario::MaggyController&, const registry::KindContext&,
                                 registry::ConfigCheck&);
void check_rig_bridge_kind(const scenario::RigBridge&, const registry::KindContext&,
                           registry::ConfigCheck&);
void check_maggy_shadow_kind(const scenario::MaggyShadow&, const registry::KindContext&,
                             registry::ConfigCheck&);

void register_kinds(registry::Registry& registry) {
  using registry::KindContext;
  using registry::make_kind;
  namespace sc = maglev::scenario;
  registry.add_kind(make_kind<sc::MaggyPlant>(
      "maggy_plant", "maglev-plant", registry::fixed_ports(&maggy::MaggyPlant::declare_ports),
      [](const sc::MaggyPlant& config, const KindContext&) {
        return std::make_unique<maggy::MaggyPlant>(to_maggy_plant_config(config));
      },
      check_maggy_plant_kind));
  registry.add_kind(make_kind<sc::FieldSensors>(
      "field_sensors", "maglev-sensors",
      registry::fixed_ports(&field_sensors::FieldSensorArray::declare_ports),
      [](const sc::FieldSensors& config, const KindContext& context) {
        return std::make_unique<field_sensors::FieldSensorArray>(to_field_sensor_array_config(
            config, context.scenario.seed(), context.participant.name()));
      },
      check_field_sensors_kind));
  registry.add_kind(make_kind<sc::HBridgeAmplifier>(
      "hbridge_amplifier", "maglev-amplifier",
      registry::fixed_ports(&hbridge::HBridgeAmplifier::declare_ports),
      [](const sc::HBridgeAmplifier& config, const KindContext&) {
        return std::make_unique<hbridge::HBridgeAmplifier>(to_hbridge_config(config));
      },
      check_hbridge_kind));
  registry.add_kind(make_kind<sc::MaggyController>(
      "maggy_controller", "maglev-controller",
      // Without the design file: the ports depend on the estimator mode and on whether the
      // command is known before the step's readings.
      [](const sc::MaggyController& config, const KindContext&) {
        return list_ports(
            &maggy_controller::MaggyController::declare_ports, estimator_mode(config),
            maggy_controller::commands_ahead(config.open_loop(), config.compute_delay_samples()));
      },
      [](const sc::MaggyController& config, const KindContext& context) {
        return std::make_unique<maggy_controller::MaggyController>(to_maggy_controller_config(
            config, context.scenario.seed(), context.participant.name()));
      },
      check_maggy_controller_kind));
  // Beside the run, not in it: its digest is left out of the run's.
  auto shadow = make_kind<sc::MaggyShadow>(
      "maggy_shadow", "maglev-plant",
      registry::fixed_ports(&maggy_shadow::MaggyShadow::declare_ports),
      [](const sc::MaggyShadow& config, const KindContext&) {
        return std::make_unique<maggy_shadow::MaggyShadow>(to_maggy_shadow_config(config));
      },
      check_maggy_shadow_kind);
  shadow.observer = true;
  registry.add_kind(std::move(shadow));
  // Ports only: the bridge is the maglev-rig-bridge process (it throws if stepped).
  auto bridge = make_kind<sc::RigBridge>(
      "rig_bridge", "maglev-rig-bridge", registry::fixed_ports(&rig::RigBridgePorts::declare_ports),
      [](const sc::RigBridge& config, const KindContext&) {
        return std::make_unique<rig::RigBridgePorts>(to_rig_bridge_config(config));
      },
      check_rig_bridge_kind);
  bridge.one_per_run = true;
  registry.add_kind(std::move(bridge));
}

}  // namespace maglev::rigs::maggy_rig
