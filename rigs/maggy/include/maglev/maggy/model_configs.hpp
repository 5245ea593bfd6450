#pragma once
// Maggy's scenario messages -> its models' configuration structs. Pure mappings (no
// validation beyond what the conversion needs: its kinds' checks run when the scenario loads).

#include <cstdint>
#include <string_view>

#include "maglev/field_sensors/field_sensor_array.hpp"
#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/maggy_plant.hpp"
#include "maglev/maggy_controller/maggy_controller.hpp"
#include "maglev/maggy_shadow/maggy_shadow.hpp"
#include "maglev/rig/rig_bridge_config.hpp"
#include "scenario.pb.h"

namespace maglev::rigs::maggy_rig {

// The magnet plant: a shipped parameter set (V2, V4) with the scenario's numerical options.
maggy::MaggyPlantConfig to_maggy_plant_config(const scenario::MaggyPlant& plant);

// Per-sensor fields merged over `all`; seed = derive_seed(scenario_seed, participant_name, 0).
field_sensors::FieldSensorArrayConfig to_field_sensor_array_config(
    const scenario::FieldSensors& sensors, std::uint64_t scenario_seed,
    std::string_view participant_name);
hbridge::HBridgeAmplifierConfig to_hbridge_config(const scenario::HBridgeAmplifier& amplifier);
// The shadow plant: its model as a plant's (initial offset and disturbances are refused by its
// checks), its drivers as an amplifier channel.
maggy_shadow::MaggyShadowConfig to_maggy_shadow_config(const scenario::MaggyShadow& shadow);
// The controller's estimator, which decides its ports (no design file read).
maggy_controller::EstimatorMode estimator_mode(const scenario::MaggyController& controller);
// Reads the design file (throws std::invalid_argument when it is missing or malformed). An
// excitation draws its sequence from derive_seed(scenario_seed, participant_name, 1).
maggy_controller::MaggyControllerConfig to_maggy_controller_config(
    const scenario::MaggyController& controller, std::uint64_t scenario_seed = 0,
    std::string_view participant_name = "");

// The rig bridge: seconds become integer ns and µs (rounded); no I/O (the device is opened by
// maglev-rig-bridge).
rig::RigBridgeConfig to_rig_bridge_config(const scenario::RigBridge& bridge);

}  // namespace maglev::rigs::maggy_rig
