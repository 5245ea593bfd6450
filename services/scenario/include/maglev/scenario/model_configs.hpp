#pragma once
// Scenario messages -> model configuration structs. Pure mappings (no validation beyond what
// the conversion needs); validation happens when the scenario is loaded.

#include <cstdint>
#include <string_view>

#include "maglev/amplifier/coil_amplifier.hpp"
#include "maglev/controller/bogie_controller.hpp"
#include "maglev/field_sensors/field_sensor_array.hpp"
#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/maggy_plant.hpp"
#include "maglev/maggy_controller/maggy_controller.hpp"
#include "maglev/plant/bogie_plant.hpp"
#include "maglev/rig/rig_bridge_config.hpp"
#include "maglev/sensors/gap_sensor_array.hpp"
#include "scenario.pb.h"

namespace maglev::scenario {

// Disturbance times become integer ns (llround(s·1e9)); poles 1..4 become indices 0..3.
plant::BogiePlantConfig to_bogie_plant_config(const BogiePlant& plant);
plant::DisturbanceEvent to_disturbance_event(const Disturbance& disturbance);

// Per-pole overrides are merged over `all` (proto MergeFrom: only the fields they set);
// seed = derive_seed(scenario_seed, participant_name, 0).
sensors::GapSensorArrayConfig to_gap_sensor_array_config(const GapSensors& sensors,
                                                         std::uint64_t scenario_seed,
                                                         std::string_view participant_name);
// The effective message of pole `pole_index` (0..3): `all` with that pole's overrides.
GapSensor effective_gap_sensor(const GapSensors& sensors, std::size_t pole_index);

amplifier::CoilAmplifierConfig to_coil_amplifier_config(const CoilAmplifier& amplifier);

// An unset setpoint_z_m becomes NaN (the controller takes its first valid measurement).
controller::BogieControllerParameters to_controller_parameters(const BogieController& controller);

// The magnet plant: a shipped parameter set (V2, V4) with the scenario's numerical options.
maggy::MaggyPlantConfig to_maggy_plant_config(const MaggyPlant& plant);

// Per-sensor fields merged over `all`; seed = derive_seed(scenario_seed, participant_name, 0).
field_sensors::FieldSensorArrayConfig to_field_sensor_array_config(
    const FieldSensors& sensors, std::uint64_t scenario_seed, std::string_view participant_name);
hbridge::HBridgeAmplifierConfig to_hbridge_config(const HBridgeAmplifier& amplifier);
// Reads the design file (throws std::invalid_argument when it is missing or malformed).
maggy_controller::MaggyControllerConfig to_maggy_controller_config(
    const MaggyController& controller);

// The rig bridge: seconds become integer ns and µs (rounded); no I/O (the device is opened by
// maglev-rig-bridge).
rig::RigBridgeConfig to_rig_bridge_config(const RigBridge& bridge);

}  // namespace maglev::scenario
