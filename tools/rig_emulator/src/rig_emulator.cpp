#include "maglev/rig_emulator/rig_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "maglev/core/component.hpp"
#include "maglev/field_sensors/field_sensor_array.hpp"
#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/maggy_parameters.hpp"
#include "maglev/maggy/maggy_plant.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::rig_emulator {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::size_t kRecentSamples = 2500;  // 0.5 s at 5 kHz

// Runs one component's output phase on `inputs`; returns its output 0.
Signal output_of(Component& component, std::span<const Signal* const> inputs,
                 const StepContext& ctx) {
  std::array<Signal, 1> outputs{};
  std::array<std::uint8_t, 1> written{};
  OutputFrame out(outputs, written);
  component.output(ctx, InputFrame(inputs), out);
  if (written[0] == 0) throw std::logic_error("emulator: a model did not set its output");
  return outputs[0];
}

bool all_zero(const rig::Duties& duties) {
  return std::all_of(duties.begin(), duties.end(), [](std::int16_t d) { return d == 0; });
}

maggy::MaggyPlantConfig plant_config(const EmulatorOptions& options) {
  maggy::MaggyPlantConfig config;
  if (options.parameter_set == "V2") {
    config.params = maggy::maggy_v2_parameters();
  } else if (options.parameter_set == "V4") {
    config.params = maggy::maggy_v4_parameters();
  } else {
    throw std::invalid_argument("emulator: parameter set must be V2 or V4, got " +
                                options.parameter_set);
  }
  config.options.source_model =
      options.accurate_model ? maggy::SourceModel::kAccurate : maggy::SourceModel::kFast;
  if (options.physics.polarisation_t)
    config.params.magnet.polarisation_t = *options.physics.polarisation_t;
  if (options.physics.magnet_mass_kg)
    config.params.magnet.mass_kg = *options.physics.magnet_mass_kg;
  if (options.physics.solenoid_radius_factor)
    for (auto& solenoid : config.params.solenoids)
      solenoid.radius_m *= *options.physics.solenoid_radius_factor;
  config.initial_offset = options.initial_offset;
  return config;
}

field_sensors::FieldSensorArrayConfig sensor_config(const EmulatorOptions& options) {
  field_sensors::FieldSensorArrayConfig config;
  config.seed = derive_seed(options.seed, "rig-emulator", 0);
  for (std::size_t i = 0; i < config.sensors.size(); ++i) {
    auto& sensor = config.sensors[i];
    sensor.noise_std_t = options.noise_std_t;
    sensor.bias_t = options.physics.sensor_offset_t.at(i);
    sensor.gain = options.physics.sensor_gain.at(i);
  }
  return config;
}

hbridge::HBridgeAmplifierConfig amplifier_config(const EmulatorOptions& options) {
  hbridge::HBridgeAmplifierConfig config;
  for (auto& channel : config.channels) {
    if (options.physics.coil_resistance_ohm)
      channel.resistance_ohm = *options.physics.coil_resistance_ohm;
    if (options.physics.coil_inductance_h)
      channel.inductance_h = *options.physics.coil_inductance_h;
  }
  return config;
}

}  // namespace

RigEmulator::RigEmulator(const EmulatorOptions& options)
    : options_(options),
      plant_(std::make_unique<maggy::MaggyPlant>(plant_config(options))),
      sensors_(std::make_unique<field_sensors::FieldSensorArray>(sensor_config(options))),
      amplifier_(std::make_unique<hbridge::HBridgeAmplifier>(amplifier_config(options))) {
  if (options_.sensor_count < 1 || options_.sensor_count > rig::kMaxSensors)
    throw std::invalid_argument("emulator: sensor count must be 1..3");
  if (options_.noise_std_t < 0.0) throw std::invalid_argument("emulator: noise must be >= 0");
  equilibrium_z_m_ = plant_->equilibrium().z_m;
  truth_.state = {};
  for (int i = 0; i < 12; ++i) truth_.state[static_cast<std::size_t>(i)] = plant_->state().x(i);
}

RigEmulator::~RigEmulator() = default;

void RigEmulator::receive(std::span<const std::uint8_t> bytes, std::int64_t wall_ns) {
  parser_.feed(bytes, [&](const rig::Duties& duties) { on_packet(duties, wall_ns); });
}

void RigEmulator::on_packet(const rig::Duties& firmware, std::int64_t wall_ns) {
  // The firmware applies what the H-bridges can: ±4096.
  for (std::size_t i = 0; i < firmware.size(); ++i)
    firmware_duties_[i] = std::clamp(firmware[i], static_cast<std::int16_t>(-rig::kDutyFullScale),
                                     rig::kDutyFullScale);
  have_packet_ = true;
  last_valid_packet_ns_ = time_ns();
  if (watchdog_tripped_) watchdog_tripped_ = false;
  if (all_zero(firmware)) {
    ++zero_packets_;
    if (last_nonzero_packet_wall_ns_ && !first_zero_after_nonzero_wall_ns_) {
      first_zero_after_nonzero_wall_ns_ = wall_ns;
      first_zero_after_nonzero_gap_ms_ =
          static_cast<double>(wall_ns - *last_nonzero_packet_wall_ns_) * 1e-6;
    }
    return;
  }
  if (!first_zero_after_nonzero_wall_ns_) last_nonzero_packet_wall_ns_ = wall_ns;
  if (!released_ && !options_.release_at_ns && options_.magnet_on_rig) {
    released_ = true;
    released_at_ns_ = time_ns();
  }
}

std::vector<std::uint8_t> RigEmulator::step() {
  const std::int64_t now_ns = time_ns();
  if (have_packet_ && !watchdog_tripped_ &&
      now_ns - last_valid_packet_ns_ >= options_.watchdog_ns) {
    watchdog_tripped_ = true;  // the firmware's last line: zero duties
    // A trip counts when it had duties to cut: a link that went quiet after the zeros (a run
    // that ended, its bridge gone) leaves nothing for the watchdog to do.
    if (!all_zero(firmware_duties_)) ++watchdog_trips_;
    firmware_duties_ = {};
  }
  if (!released_ && options_.release_at_ns && now_ns >= *options_.release_at_ns &&
      options_.magnet_on_rig) {
    released_ = true;
    released_at_ns_ = now_ns;
  }
  const StepContext ctx{sample_, now_ns, kSampleNs};

  // Record k: the plant's truth (field with the currents held over k − 1), the sensors.
  Signal truth = output_of(*plant_, {}, ctx);
  if (!options_.magnet_on_rig) {
    // No magnet: the base's and the coils' field, the currents held over k − 1 (as the plant's).
    MagnetTruth without = truth.get<MagnetTruth>();
    const maggy::MaggyModel& model = plant_->model();
    const auto& sensors = model.params().field_sensor_positions_m;
    for (std::size_t s = 0; s < sensors.size() && s < kFieldSensors; ++s) {
      const Eigen::Vector3d b = model.sources().field_at(sensors[s], held_currents_a_);
      for (std::size_t axis = 0; axis < 3; ++axis)
        without.field_t[s][axis] = b(static_cast<Eigen::Index>(axis));
    }
    without.solenoid_current_a = held_currents_a_;
    truth = without;
  }
  const Signal* truth_in[] = {&truth};
  const Signal field = output_of(*sensors_, truth_in, ctx);
  const auto& readings = field.get<FieldReadings>();
  rig::RigRecord record;
  record.timestamp_us =
      options_.timestamp_start_us + static_cast<std::uint32_t>(sample_ * rig::kSamplePeriodUs);
  record.sensor_count = options_.sensor_count;
  for (std::size_t s = 0; s < options_.sensor_count; ++s)
    for (std::size_t axis = 0; axis < 3; ++axis)
      record.field_mt[s][axis] =
          static_cast<float>(readings.field_t[s][axis] / rig::kTeslaPerMillitesla);
  record.duties = firmware_duties_;
  rig::append_record(record, pending_);
  last_record_ = record;
  ++records_;

  // The H-bridges over [t_k, t_k + h), then the magnet (unless held or lying on the base).
  PwmDuties command;
  command.duty = rig::to_model_order(firmware_duties_);
  const Signal duty_signal = command;
  const Signal* duty_in[] = {&duty_signal};
  const Signal currents = output_of(*amplifier_, duty_in, ctx);
  held_currents_a_ = currents.get<maglev::SolenoidCurrents>().current_a;
  if (released_ && !dropped_at_ns_) {
    const Signal* currents_in[] = {&currents};
    try {
      plant_->advance(ctx, InputFrame(currents_in));
    } catch (const ModelError& error) {
      dropped_at_ns_ = now_ns + kSampleNs;
      drop_reason_ = error.what();
    }
  }
  for (int i = 0; i < 12; ++i) truth_.state[static_cast<std::size_t>(i)] = plant_->state().x(i);
  truth_.t_s = static_cast<double>(now_ns + kSampleNs) * 1e-9;
  truth_.model_duties = command.duty;
  truth_.released = released_;
  truth_.dropped = dropped_at_ns_.has_value();
  account_control(truth_.state);

  ++sample_;
  if (sample_ % rig::kRecordsPerBurst != 0) return {};
  std::vector<std::uint8_t> burst;
  burst.swap(pending_);
  return burst;
}

void RigEmulator::account_control(const std::array<double, 12>& state) {
  if (!released_ || control_.ended) return;
  const bool zero = all_zero(firmware_duties_);
  if (control_.active && (zero || dropped_at_ns_)) {
    control_.ended = true;
    control_.end_ns = time_ns();
    control_.end_reason = dropped_at_ns_      ? "dropped"
                          : watchdog_tripped_ ? "firmware watchdog"
                                              : "zero command";
    return;
  }
  if (zero) return;  // released, not yet under a non-zero command (release_at)
  control_.active = true;
  ++control_.samples;
  const double lateral = std::hypot(state[0], state[1]);
  control_.peak_lateral_m = std::max(control_.peak_lateral_m, lateral);
  control_.peak_height_error_m =
      std::max(control_.peak_height_error_m, std::abs(state[2] - equilibrium_z_m_));
  control_.peak_tilt_rad =
      std::max({control_.peak_tilt_rad, std::abs(state[3]), std::abs(state[4])});
  control_.final_lateral_m = lateral;
  control_.recent_lateral_sq.push_back(lateral * lateral);
  if (control_.recent_lateral_sq.size() > kRecentSamples) control_.recent_lateral_sq.pop_front();
}

nlohmann::json RigEmulator::report() const {
  const auto seconds = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-9; };
  nlohmann::json out;
  out["parameter_set"] = options_.parameter_set;
  out["sensor_count"] = options_.sensor_count;
  out["equilibrium_z_m"] = equilibrium_z_m_;
  out["physics"] = to_json(options_.physics);
  out["magnet_on_rig"] = options_.magnet_on_rig;
  out["samples"] = sample_;
  out["records"] = records_;
  out["emulated_time_s"] = seconds(time_ns());
  out["packets"] = {{"valid", parser_.valid_packets()},
                    {"malformed", parser_.malformed_packets()},
                    {"zero", zero_packets_}};
  out["watchdog_trips"] = watchdog_trips_;
  out["released_at_s"] =
      released_at_ns_ ? nlohmann::json(seconds(*released_at_ns_)) : nlohmann::json();
  out["dropped"] = dropped_at_ns_.has_value();
  out["dropped_at_s"] =
      dropped_at_ns_ ? nlohmann::json(seconds(*dropped_at_ns_)) : nlohmann::json();
  if (dropped_at_ns_) out["drop_reason"] = drop_reason_;
  // The bridge's safety path: how long after the last non-zero command the zeros came.
  out["zero_after_commands_ms"] = first_zero_after_nonzero_gap_ms_
                                      ? nlohmann::json(*first_zero_after_nonzero_gap_ms_)
                                      : nlohmann::json();
  double recent_sum = 0.0;
  for (const double v : control_.recent_lateral_sq) recent_sum += v;
  const double recent_rms =
      control_.recent_lateral_sq.empty()
          ? 0.0
          : std::sqrt(recent_sum / static_cast<double>(control_.recent_lateral_sq.size()));
  out["control"] = {
      {"samples", control_.samples},
      {"duration_s", static_cast<double>(control_.samples) * seconds(kSampleNs)},
      {"ended", control_.ended},
      {"end_reason", control_.end_reason},
      {"end_s", control_.ended ? nlohmann::json(seconds(control_.end_ns)) : nlohmann::json()},
      {"dropped_while_controlled", dropped_at_ns_.has_value() && control_.end_reason == "dropped"},
      {"peak_lateral_mm", control_.peak_lateral_m * 1e3},
      {"peak_height_error_mm", control_.peak_height_error_m * 1e3},
      {"peak_tilt_deg", control_.peak_tilt_rad * kRadToDeg},
      {"final_lateral_mm", control_.final_lateral_m * 1e3},
      {"rms_lateral_last_0_5_s_mm", recent_rms * 1e3}};
  return out;
}

Impairments::Impairments(const ImpairmentOptions& options)
    : options_(options), random_(options.seed) {
  if (options_.drop_probability < 0 || options_.drop_probability > 1 ||
      options_.garbage_probability < 0 || options_.garbage_probability > 1)
    throw std::invalid_argument("emulator: probabilities must be in [0, 1]");
  if (options_.stall_ns < 0 || options_.stall_every_ns < 0 ||
      (options_.stall_every_ns > 0 && options_.stall_ns >= options_.stall_every_ns))
    throw std::invalid_argument("emulator: a stall must be shorter than its period");
}

std::vector<std::uint8_t> Impairments::apply(std::vector<std::uint8_t> burst, std::int64_t now_ns) {
  if (options_.stall_every_ns > 0 && options_.stall_ns > 0) {
    // The last stall_ns of every period: nothing goes out, those records are lost.
    const std::int64_t phase = now_ns % options_.stall_every_ns;
    if (phase >= options_.stall_every_ns - options_.stall_ns) {
      const std::int64_t window = now_ns / options_.stall_every_ns;
      if (window != last_stall_window_) {
        last_stall_window_ = window;
        ++stalls_;
      }
      ++bursts_lost_to_stalls_;
      return {};
    }
  }
  if (options_.drop_probability > 0) {
    std::vector<std::uint8_t> kept;
    kept.reserve(burst.size());
    for (const std::uint8_t byte : burst) {
      if (random_.uniform() < options_.drop_probability) {
        ++bytes_dropped_;
        continue;
      }
      kept.push_back(byte);
    }
    burst.swap(kept);
  }
  if (options_.garbage_probability > 0 && random_.uniform() < options_.garbage_probability) {
    const auto count = 1 + static_cast<std::size_t>(random_.uniform() * options_.garbage_max_bytes);
    const auto at =
        static_cast<std::size_t>(random_.uniform() * static_cast<double>(burst.size() + 1));
    std::vector<std::uint8_t> garbage(count);
    for (auto& byte : garbage) byte = static_cast<std::uint8_t>(random_.next_u64() & 0xFFu);
    burst.insert(burst.begin() + static_cast<std::ptrdiff_t>(std::min(at, burst.size())),
                 garbage.begin(), garbage.end());
    garbage_bytes_ += count;
    ++garbage_bursts_;
  }
  return burst;
}

nlohmann::json Impairments::report() const {
  return {{"bytes_dropped", bytes_dropped_},
          {"garbage_bytes", garbage_bytes_},
          {"garbage_bursts", garbage_bursts_},
          {"stalls", stalls_},
          {"bursts_lost_to_stalls", bursts_lost_to_stalls_}};
}

// ---------------------------------------------------------------- physics file

namespace {

double finite_number(const nlohmann::json& value, const std::string& where, bool positive) {
  if (!value.is_number() || !std::isfinite(value.get<double>()) ||
      (positive && !(value.get<double>() > 0.0)))
    throw std::invalid_argument(where + ": expected a " +
                                std::string(positive ? "number > 0" : "finite number") + ", got " +
                                value.dump());
  return value.get<double>();
}

}  // namespace

EmulatorPhysics load_physics(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot read the physics file");
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& error) {
    throw std::invalid_argument(path + ": not JSON: " + error.what());
  }
  if (!file.is_object()) throw std::invalid_argument(path + ": expected a JSON object");
  EmulatorPhysics physics;
  for (const auto& [key, value] : file.items()) {
    const std::string where = path + ": " + key;
    if (key == "polarisation_t") {
      physics.polarisation_t = finite_number(value, where, false);
    } else if (key == "magnet_mass_kg") {
      physics.magnet_mass_kg = finite_number(value, where, true);
    } else if (key == "coil_resistance_ohm") {
      physics.coil_resistance_ohm = finite_number(value, where, true);
    } else if (key == "coil_inductance_h") {
      physics.coil_inductance_h = finite_number(value, where, true);
    } else if (key == "solenoid_radius_factor") {
      physics.solenoid_radius_factor = finite_number(value, where, true);
    } else if (key == "sensor_gain") {
      if (!value.is_array() || value.size() != kFieldSensors)
        throw std::invalid_argument(where + ": expected " + std::to_string(kFieldSensors) +
                                    " gains, one per sensor");
      for (std::size_t i = 0; i < kFieldSensors; ++i)
        physics.sensor_gain[i] =
            finite_number(value[i], where + "[" + std::to_string(i) + "]", true);
    } else if (key == "sensor_offset_t") {
      if (!value.is_array() || value.size() != kFieldSensors)
        throw std::invalid_argument(where + ": expected " + std::to_string(kFieldSensors) +
                                    " offsets [x, y, z] in tesla, one per sensor");
      for (std::size_t i = 0; i < kFieldSensors; ++i) {
        const std::string at = where + "[" + std::to_string(i) + "]";
        if (!value[i].is_array() || value[i].size() != 3)
          throw std::invalid_argument(at + ": expected [x, y, z] in tesla");
        for (std::size_t axis = 0; axis < 3; ++axis)
          physics.sensor_offset_t[i][axis] =
              finite_number(value[i][axis], at + "[" + std::to_string(axis) + "]", false);
      }
    } else {
      throw std::invalid_argument(where +
                                  ": unknown field (expected polarisation_t, "
                                  "magnet_mass_kg, sensor_offset_t, sensor_gain, "
                                  "coil_resistance_ohm, coil_inductance_h, "
                                  "solenoid_radius_factor)");
    }
  }
  return physics;
}

nlohmann::json to_json(const EmulatorPhysics& physics) {
  nlohmann::json out = {{"sensor_offset_t", physics.sensor_offset_t},
                        {"sensor_gain", physics.sensor_gain}};
  if (physics.polarisation_t) out["polarisation_t"] = *physics.polarisation_t;
  if (physics.magnet_mass_kg) out["magnet_mass_kg"] = *physics.magnet_mass_kg;
  if (physics.coil_resistance_ohm) out["coil_resistance_ohm"] = *physics.coil_resistance_ohm;
  if (physics.coil_inductance_h) out["coil_inductance_h"] = *physics.coil_inductance_h;
  if (physics.solenoid_radius_factor)
    out["solenoid_radius_factor"] = *physics.solenoid_radius_factor;
  return out;
}

}  // namespace maglev::rig_emulator
