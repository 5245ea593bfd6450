// The bogie's participant kinds (seed 000): plant, gap sensors, coil amplifier, controller.
#include "maglev/bogie/model_configs.hpp"
#include "maglev/registry/kind.hpp"

namespace maglev::rigs::bogie_rig {

// checks.cpp
void check_bogie_plant_kind(const scenario::BogiePlant&, const registry::KindContext&,
                            registry::ConfigCheck&);
void check_gap_sensors_kind(const scenario::GapSensors&, const registry::KindContext&,
                            registry::ConfigCheck&);
void check_coil_amplifier_kind(const scenario::CoilAmplifier&, const registry::KindContext&,
                               registry::ConfigCheck&);
void check_bogie_controller_kind(const scenario::BogieController&, const registry::KindContext&,
                                 registry::ConfigCheck&);

void register_kinds(registry::Registry& registry) {
  using registry::KindContext;
  using registry::make_kind;
  namespace sc = maglev::scenario;
  registry.add_kind(make_kind<sc::BogiePlant>(
      "bogie_plant", "maglev-plant",
      [](const sc::BogiePlant& config, const KindContext&) {
        return list_ports(&plant::BogiePlant::declare_ports,
                          to_bogie_plant_config(config).coils.enabled);
      },
      [](const sc::BogiePlant& config, const KindContext&) {
        return std::make_unique<plant::BogiePlant>(to_bogie_plant_config(config));
      },
      check_bogie_plant_kind));
  registry.add_kind(make_kind<sc::GapSensors>(
      "gap_sensors", "maglev-sensors",
      registry::fixed_ports(&sensors::GapSensorArray::declare_ports),
      [](const sc::GapSensors& config, const KindContext& context) {
        return std::make_unique<sensors::GapSensorArray>(to_gap_sensor_array_config(
            config, context.scenario.seed(), context.participant.name()));
      },
      check_gap_sensors_kind));
  registry.add_kind(make_kind<sc::CoilAmplifier>(
      "coil_amplifier", "maglev-amplifier",
      registry::fixed_ports(&amplifier::CoilAmplifier::declare_ports),
      [](const sc::CoilAmplifier& config, const KindContext&) {
        return std::make_unique<amplifier::CoilAmplifier>(to_coil_amplifier_config(config));
      },
      check_coil_amplifier_kind));
  registry.add_kind(make_kind<sc::BogieController>(
      "bogie_controller", "maglev-controller",
      [](const sc::BogieController& config, const KindContext&) {
        return list_ports(&controller::BogieController::declare_ports,
                          config.compute_delay_samples());
      },
      [](const sc::BogieController& config, const KindContext&) {
        return std::make_unique<controller::BogieController>(to_controller_parameters(config));
      },
      check_bogie_controller_kind));
}

}  // namespace maglev::rigs::bogie_rig
