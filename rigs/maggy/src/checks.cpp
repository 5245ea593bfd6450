// Maggy's kinds' own field checks (registered with each kind in kinds.cpp).
#include <cmath>
#include <map>

#include "maglev/maggy/signals.hpp"
#include "maglev/maggy_controller/excitation.hpp"
#include "maglev/registry/kind.hpp"
#include "maglev/registry/wave_message.hpp"
#include "maglev/rig/rig_bridge_config.hpp"
#include "maglev/scenario/plan.hpp"
#include "scenario.pb.h"

namespace maglev::rigs::maggy_rig {
namespace {

using registry::ConfigCheck;
using registry::format_number;
using registry::join_path;
using registry::kMissing;
using namespace maglev::scenario;

std::string got(double value) {
  return ", got " + format_number(value);
}

using registry::nearest_whole;

void check_field_sensor(registry::ConfigCheck& check, const FieldSensor& sensor,
                        const std::string& key) {
  check.positive(key, "range_t", sensor.range_t());
  check.int_in_range(key, "quantization_bits", sensor.quantization_bits(), 0, 32);
  check.non_negative(key, "lsb_t", sensor.lsb_t());
  check.non_negative(key, "noise_std_t", sensor.noise_std_t());
  check.finite(key, "bias_x_t", sensor.bias_x_t());
  check.finite(key, "bias_y_t", sensor.bias_y_t());
  check.finite(key, "bias_z_t", sensor.bias_z_t());
  check.non_negative(key, "drift_std_t_per_sqrt_s", sensor.drift_std_t_per_sqrt_s());
  check.in_range(key, "dropout_probability", sensor.dropout_probability(), 0.0, 1.0);
}

void check_maggy_plant(registry::ConfigCheck& check, const MaggyPlant& plant,
                       const std::string& key) {
  check.int_in_range(key, "points", plant.points(), 3, 100000);
  check.int_in_range(key, "substeps", plant.substeps(), 1, 1000000);
  check.finite(key, "bias_current_a", plant.bias_current_a());
  if (plant.has_equilibrium_z_m()) check.positive(key, "equilibrium_z_m", plant.equilibrium_z_m());
  const auto& o = plant.initial();
  const std::string initial = join_path(key, "initial");
  for (const auto& [name, value] : std::initializer_list<std::pair<const char*, double>>{
           {"x_m", o.x_m()},
           {"y_m", o.y_m()},
           {"z_m", o.z_m()},
           {"roll_rad", o.roll_rad()},
           {"pitch_rad", o.pitch_rad()},
           {"yaw_rad", o.yaw_rad()},
           {"vx_m_s", o.vx_m_s()},
           {"vy_m_s", o.vy_m_s()},
           {"vz_m_s", o.vz_m_s()},
           {"roll_rate_rad_s", o.roll_rate_rad_s()},
           {"pitch_rate_rad_s", o.pitch_rate_rad_s()},
           {"yaw_rate_rad_s", o.yaw_rate_rad_s()}})
    check.finite(initial, name, value);
  for (int i = 0; i < plant.disturbance_size(); ++i) {
    const std::string d_key = join_path(key, "disturbance[" + std::to_string(i) + "]");
    const MaggyDisturbance& d = plant.disturbance(i);
    if (!d.has_axis())
      check.error(join_path(d_key, "axis"),
                  "required field is missing: expected FORCE_X … TORQUE_Z");
    registry::check_wave(check, d, d_key);
  }
}

void check_rig_bridge(ConfigCheck& check, const Scenario& scenario, const Participant& participant,
                      const RigBridge& bridge, const std::string& key) {
  if (!bridge.has_device() || bridge.device().empty())
    check.error(join_path(key, "device"),
                bridge.has_device() ? "expected the rig's serial device (e.g. /dev/ttyACM0)"
                                    : std::string(kMissing) +
                                          " (the rig's serial device, e.g. /dev/ttyACM0, or "
                                          "maglev-rig-emulator's --link path)");
  if (!rig::supported_baud(bridge.baud()))
    check.error(join_path(key, "baud"),
                "expected a termios speed (9600 … 4000000, e.g. 115200), got " +
                    std::to_string(bridge.baud()));
  check.int_in_range(key, "sensor_count", bridge.sensor_count(), 1, kFieldSensors);
  bool period_known = false;
  if (check.positive(key, "sample_period_s", bridge.sample_period_s()) &&
      check.time(key, "sample_period_s", bridge.sample_period_s())) {
    const auto period_us = nearest_whole(bridge.sample_period_s() * 1e6);
    if (!period_us || *period_us < 1)
      check.error(join_path(key, "sample_period_s"),
                  "expected a whole number of µs" + got(bridge.sample_period_s()));
    else
      period_known = true;
  }
  // The rig's sample clock makes the steps: one rig sample is the participant's period.
  if (period_known && scenario.has_base_step_s() && std::isfinite(scenario.base_step_s()) &&
      scenario.base_step_s() > 0) {
    const auto base_ns = nearest_whole(scenario.base_step_s() * 1e9);
    const auto sample_ns = nearest_whole(bridge.sample_period_s() * 1e9);
    if (base_ns && sample_ns && *base_ns * participant.period_steps() != *sample_ns)
      check.error(join_path(key, "sample_period_s"),
                  "the rig samples every " + format_number(bridge.sample_period_s()) +
                      " s, but base_step_s × period_steps is " +
                      format_number(scenario.base_step_s() * participant.period_steps()) +
                      " s: they must be equal (the rig's sample clock drives the steps)");
  }
  if (check.positive(key, "command_timeout_s", bridge.command_timeout_s()) &&
      bridge.command_timeout_s() >= 1.0)
    check.error(join_path(key, "command_timeout_s"),
                "expected < 1 s (the firmware's own watchdog is 1 s and must stay the last line)" +
                    got(bridge.command_timeout_s()));
  check.int_in_range(key, "duty_limit", bridge.duty_limit(), 1, 4096);
  if (check.positive(key, "timestamp_tolerance_s", bridge.timestamp_tolerance_s()) &&
      period_known &&
      !(bridge.timestamp_tolerance_s() >= 1e-6 &&
        2 * bridge.timestamp_tolerance_s() < bridge.sample_period_s()))
    check.error(join_path(key, "timestamp_tolerance_s"),
                "expected 1 µs up to half the sample period" + got(bridge.timestamp_tolerance_s()));
  check.positive(key, "field_limit_t", bridge.field_limit_t());
  check.positive(key, "sensor_range_t", bridge.sensor_range_t());
  if (check.non_negative(key, "saturation_timeout_s", bridge.saturation_timeout_s()) &&
      bridge.saturation_timeout_s() > 60.0)
    check.error(join_path(key, "saturation_timeout_s"),
                "expected 0 (off) .. 60 s" + got(bridge.saturation_timeout_s()));
  check.non_negative(key, "field_band_t", bridge.field_band_t());
  check.int_in_range(key, "field_band_records", bridge.field_band_records(), 1, 1'000'000);
  if (check.non_negative(key, "latency_tolerance_s", bridge.latency_tolerance_s()) &&
      bridge.latency_tolerance_s() >= 1.0)
    check.error(join_path(key, "latency_tolerance_s"),
                "expected 0 (off) up to 1 s" + got(bridge.latency_tolerance_s()));
  check.int_in_range(key, "deadline_miss_cycles", bridge.deadline_miss_cycles(), 1, 1'000'000);
  if (scenario.lockstep().mode() != Lockstep::REAL_TIME)
    check.error(
        key,
        "a rig cannot run in lockstep: set `lockstep { mode: REAL_TIME }` (the rig's sample clock "
        "drives the steps)");
}

}  // namespace

void check_maggy_plant_kind(const MaggyPlant& plant, const registry::KindContext& context,
                            ConfigCheck& check) {
  check_maggy_plant(check, plant, context.key);
}

void check_field_sensors_kind(const FieldSensors& sensors, const registry::KindContext& context,
                              ConfigCheck& check) {
  check_field_sensor(check, sensors.all(), join_path(context.key, "all"));
  for (int s = 0; s < sensors.sensor_size(); ++s) {
    const auto& entry = sensors.sensor(s);
    const std::string entry_key = join_path(context.key, "sensor[" + std::to_string(s) + "]");
    check.int_in_range(entry_key, "index", entry.index(), 1, kFieldSensors);
    check_field_sensor(check, entry.sensor(), join_path(entry_key, "sensor"));
  }
}

void check_hbridge_channel(ConfigCheck& check, const HBridgeChannel& c,
                           const std::string& channel_key) {
  check.positive(channel_key, "supply_v", c.supply_v());
  check.positive(channel_key, "resistance_ohm", c.resistance_ohm());
  check.positive(channel_key, "inductance_h", c.inductance_h());
  check.positive(channel_key, "current_limit_a", c.current_limit_a());
}

void check_hbridge_kind(const HBridgeAmplifier& amplifier, const registry::KindContext& context,
                        ConfigCheck& check) {
  check_hbridge_channel(check, amplifier.channel(), join_path(context.key, "channel"));
}

void check_maggy_shadow_kind(const MaggyShadow& shadow, const registry::KindContext& context,
                             ConfigCheck& check) {
  const std::string model_key = join_path(context.key, "model");
  check_maggy_plant(check, shadow.model(), model_key);
  // Where the magnet starts and what pushes it are the rig's: the shadow takes both from the
  // readings.
  if (shadow.model().has_initial())
    check.error(join_path(model_key, "initial"),
                "a shadow starts from the pose fitted to the first readings: remove `initial`");
  if (shadow.model().disturbance_size() > 0)
    check.error(join_path(model_key, "disturbance"),
                "a shadow is not pushed: a disturbance on the rig shows in its residuals");
  check_hbridge_channel(check, shadow.channel(), join_path(context.key, "channel"));
  const auto& p = shadow.pull_back();
  const std::string key = join_path(context.key, "pull_back");
  check.int_in_range(key, "every_steps", p.every_steps(), 0, 1'000'000);
  if (!(p.position_gain() > 0.0 && p.position_gain() <= 1.0))
    check.error(join_path(key, "position_gain"), "expected (0, 1]" + got(p.position_gain()));
  if (!(p.velocity_gain() >= 0.0 && p.velocity_gain() < 2.0))
    check.error(join_path(key, "velocity_gain"), "expected [0, 2)" + got(p.velocity_gain()));
  check.int_in_range(key, "iterations", p.iterations(), 1, 100);
  if (shadow.has_magnet_polarisation_t())
    check.positive(context.key, "magnet_polarisation_t", shadow.magnet_polarisation_t());
  check.positive(context.key, "solenoid_radius_factor", shadow.solenoid_radius_factor());
  for (int i = 0; i < shadow.sensor_size(); ++i) {
    const auto& sensor = shadow.sensor(i);
    const std::string sensor_key = join_path(context.key, "sensor[" + std::to_string(i) + "]");
    check.int_in_range(sensor_key, "index", sensor.index(), 1, kFieldSensors);
    check.finite(sensor_key, "offset_x_t", sensor.offset_x_t());
    check.finite(sensor_key, "offset_y_t", sensor.offset_y_t());
    check.finite(sensor_key, "offset_z_t", sensor.offset_z_t());
    check.positive(sensor_key, "gain", sensor.gain());
  }
}

void check_maggy_controller_kind(const MaggyController& c, const registry::KindContext& context,
                                 ConfigCheck& check) {
  if (!c.has_design_file() || c.design_file().empty())
    check.error(join_path(context.key, "design_file"),
                std::string(kMissing) + " (write one with: maglev-design --scenario THIS_FILE)");
  if (c.has_duty_weight()) check.positive(context.key, "duty_weight", c.duty_weight());
  if (c.has_estimator_acceleration_m_s2_per_sqrt_hz())
    check.positive(context.key, "estimator_acceleration_m_s2_per_sqrt_hz",
                   c.estimator_acceleration_m_s2_per_sqrt_hz());
  if (c.has_excitation()) {
    // Small and safe: an identification run must not be what drops the magnet.
    const auto& e = c.excitation();
    const std::string key = join_path(context.key, "excitation");
    if (!e.has_amplitude_duty())
      check.error(join_path(key, "amplitude_duty"), std::string(kMissing));
    else
      check.in_range(key, "amplitude_duty", e.amplitude_duty(), 1.0,
                     maggy_controller::kMaxExcitationDuty);
    if (e.hold_samples() < 1) check.error(join_path(key, "hold_samples"), "expected at least 1");
    check.non_negative(key, "start_s", e.start_s());
    if (e.has_duration_s()) check.positive(key, "duration_s", e.duration_s());
  }
  if (c.open_loop() && !c.has_excitation())
    check.error(join_path(context.key, "open_loop"),
                "an open-loop controller publishes its excitation alone: expected an excitation");
}

void check_rig_bridge_kind(const RigBridge& bridge, const registry::KindContext& context,
                           ConfigCheck& check) {
  check_rig_bridge(check, context.scenario, context.participant, bridge, context.key);
}

}  // namespace maglev::rigs::maggy_rig
