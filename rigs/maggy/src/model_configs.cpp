// Maggy's scenario messages -> its models' configurations.
#include "maglev/maggy/model_configs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "maglev/core/rng.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/registry/wave_message.hpp"

namespace maglev::rigs::maggy_rig {

using namespace maglev::scenario;  // the messages
using registry::to_waveform;

maggy::MaggyPlantConfig to_maggy_plant_config(const MaggyPlant& plant) {
  maggy::MaggyPlantConfig config;
  config.params = plant.parameters() == MaggyPlant::V4 ? maggy::maggy_v4_parameters()
                                                       : maggy::maggy_v2_parameters();
  if (plant.inertia() == MaggyPlant::SEED_FORMULA)
    config.params.magnet.inertia_kg_m2 =
        maggy::seed_formula_inertia(config.params.magnet.mass_kg, config.params.magnet.radius_m);
  config.options.fidelity =
      plant.fidelity() == MaggyPlant::SEED ? maggy::Fidelity::kSeed : maggy::Fidelity::kFull;
  config.options.source_model = plant.model() == MaggyPlant::ACCURATE
                                    ? maggy::SourceModel::kAccurate
                                    : maggy::SourceModel::kFast;
  config.options.points = static_cast<int>(plant.points());
  config.options.bias_current_a = plant.bias_current_a();
  config.substeps = static_cast<int>(plant.substeps());
  if (plant.has_equilibrium_z_m()) config.equilibrium_z_m = plant.equilibrium_z_m();
  const auto& o = plant.initial();
  config.initial_offset = {o.x_m(),
                           o.y_m(),
                           o.z_m(),
                           o.roll_rad(),
                           o.pitch_rad(),
                           o.yaw_rad(),
                           o.vx_m_s(),
                           o.vy_m_s(),
                           o.vz_m_s(),
                           o.roll_rate_rad_s(),
                           o.pitch_rate_rad_s(),
                           o.yaw_rate_rad_s()};
  for (const MaggyDisturbance& d : plant.disturbance())
    config.disturbances.push_back({static_cast<std::size_t>(d.axis()), to_waveform(d)});
  return config;
}

field_sensors::FieldSensorArrayConfig to_field_sensor_array_config(
    const FieldSensors& sensors, std::uint64_t scenario_seed, std::string_view participant_name) {
  field_sensors::FieldSensorArrayConfig config;
  config.seed = derive_seed(scenario_seed, participant_name, 0);
  for (std::size_t i = 0; i < kFieldSensors; ++i) {
    FieldSensor merged = sensors.all();
    for (const IndexedFieldSensor& entry : sensors.sensor())
      if (entry.index() == i + 1) merged.MergeFrom(entry.sensor());
    auto& p = config.sensors[i];
    p.range_t = merged.range_t();
    p.quantization_bits = static_cast<int>(merged.quantization_bits());
    p.lsb_t = merged.lsb_t();
    p.noise_std_t = merged.noise_std_t();
    p.bias_t = {merged.bias_x_t(), merged.bias_y_t(), merged.bias_z_t()};
    p.drift_std_t_per_sqrt_s = merged.drift_std_t_per_sqrt_s();
    p.latency_samples = merged.latency_samples();
    p.dropout_probability = merged.dropout_probability();
  }
  return config;
}

namespace {
hbridge::HBridgeChannelParameters to_hbridge_channel(const HBridgeChannel& c) {
  return {c.supply_v(), c.resistance_ohm(), c.inductance_h(), c.current_limit_a()};
}
}  // namespace

hbridge::HBridgeAmplifierConfig to_hbridge_config(const HBridgeAmplifier& amplifier) {
  hbridge::HBridgeAmplifierConfig config;
  for (auto& channel : config.channels) channel = to_hbridge_channel(amplifier.channel());
  return config;
}

maggy_shadow::MaggyShadowConfig to_maggy_shadow_config(const MaggyShadow& shadow) {
  const maggy::MaggyPlantConfig plant = to_maggy_plant_config(shadow.model());
  maggy_shadow::MaggyShadowConfig config;
  config.params = plant.params;
  config.options = plant.options;
  config.substeps = plant.substeps;
  config.equilibrium_z_m = plant.equilibrium_z_m;
  config.channel = to_hbridge_channel(shadow.channel());
  if (shadow.has_magnet_polarisation_t())
    config.params.magnet.polarisation_t = shadow.magnet_polarisation_t();
  config.solenoid_radius_factor = shadow.solenoid_radius_factor();
  for (const MaggySensorCalibration& sensor : shadow.sensor()) {
    if (sensor.index() < 1 || sensor.index() > kFieldSensors) continue;  // refused by its checks
    auto& c = config.sensors[sensor.index() - 1];
    c.offset_t = {sensor.offset_x_t(), sensor.offset_y_t(), sensor.offset_z_t()};
    c.gain = sensor.gain();
  }
  const MaggyPullBack& p = shadow.pull_back();
  config.pull_back = {p.every_steps(), p.position_gain(), p.velocity_gain(),
                      static_cast<int>(p.iterations())};
  return config;
}

maggy_controller::EstimatorMode estimator_mode(const MaggyController& controller) {
  return controller.estimator() == MaggyController::FULL_STATE
             ? maggy_controller::EstimatorMode::kFullState
             : maggy_controller::EstimatorMode::kFieldSensors;
}

maggy_controller::MaggyControllerConfig to_maggy_controller_config(
    const MaggyController& controller, std::uint64_t scenario_seed,
    std::string_view participant_name) {
  maggy_controller::MaggyControllerConfig config;
  try {
    config.design = maggy_controller::load_design(controller.design_file());
  } catch (const std::exception& error) {
    throw std::invalid_argument(std::string(error.what()) +
                                " (write it with: maglev-design --scenario THIS_SCENARIO)");
  }
  config.mode = estimator_mode(controller);
  config.start = controller.initialise_from_first_reading()
                     ? maggy_controller::StartEstimate::kFitPosition
                     : maggy_controller::StartEstimate::kEquilibrium;
  if (controller.has_excitation()) {
    const auto& e = controller.excitation();
    const double period_s = config.design.sample_period_s;
    auto& out = config.excitation;
    out.amplitude_duty = e.amplitude_duty();
    out.hold_samples = e.hold_samples();
    out.start_sample = static_cast<std::uint64_t>(std::llround(e.start_s() / period_s));
    if (e.has_duration_s())
      out.end_sample =
          out.start_sample + static_cast<std::uint64_t>(std::llround(e.duration_s() / period_s));
    out.seed = derive_seed(scenario_seed, participant_name, 1);  // 0 is the sensors' stream
  }
  config.open_loop = controller.open_loop();
  config.declared_delay_samples = controller.compute_delay_samples();
  return config;
}

rig::RigBridgeConfig to_rig_bridge_config(const RigBridge& bridge) {
  rig::RigBridgeConfig config;
  config.device = bridge.device();
  config.baud = bridge.baud();
  config.sensor_count = bridge.sensor_count();
  config.sample_period_ns = std::llround(bridge.sample_period_s() * 1e9);
  config.command_timeout_ns = std::llround(bridge.command_timeout_s() * 1e9);
  config.duty_limit =
      static_cast<std::int16_t>(std::min<std::uint32_t>(bridge.duty_limit(), 32767));
  config.latch_safe_state = bridge.latch_safe_state();
  config.timestamp_tolerance_us =
      static_cast<std::uint32_t>(std::llround(bridge.timestamp_tolerance_s() * 1e6));
  config.field_limit_t = bridge.field_limit_t();
  config.sensor_range_t = bridge.sensor_range_t();
  config.saturation_timeout_ns = std::llround(bridge.saturation_timeout_s() * 1e9);
  config.field_band_t = bridge.field_band_t();
  config.field_band_records = bridge.field_band_records();
  config.latency_tolerance_ns = std::llround(bridge.latency_tolerance_s() * 1e9);
  config.deadline_miss_cycles = bridge.deadline_miss_cycles();
  return config;
}

}  // namespace maglev::rigs::maggy_rig
