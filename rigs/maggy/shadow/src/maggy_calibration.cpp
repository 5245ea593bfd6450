#include "maglev/maggy_shadow/maggy_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "maglev/core/least_squares.hpp"
#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/equilibrium.hpp"
#include "maglev/maggy/field_sources.hpp"
#include "maglev/maggy/maggy_model.hpp"
#include "maglev/maggy_shadow/pose_fit.hpp"

namespace maglev::maggy_shadow {

namespace {

using maggy::MagnetStateVector;

constexpr const char* kAxes[] = {"x", "y", "z"};

bool all_fresh(const FieldReadings& r) {
  if (r.sensor_count < kFieldSensors) return false;
  for (std::size_t s = 0; s < kFieldSensors; ++s)
    if (!field_status::fresh(r.status[s])) return false;
  return true;
}

// The parameters of one evaluation, from the fitted names' values over the model's.
struct Values {
  double polarisation_t = 0.0;
  double coil_resistance_ohm = 0.0;
  double coil_inductance_h = 0.0;
  double radius_factor = 1.0;
  std::array<SensorCalibration, kFieldSensors> sensors{};
};

double& value_of(Values& v, const std::string& name) {
  if (name == "polarisation") return v.polarisation_t;
  if (name == "coil_r") return v.coil_resistance_ohm;
  if (name == "coil_l") return v.coil_inductance_h;
  if (name == "radius_factor") return v.radius_factor;
  for (std::size_t s = 0; s < kFieldSensors; ++s) {
    if (name == "gain" + std::to_string(s + 1)) return v.sensors[s].gain;
    for (std::size_t axis = 0; axis < 3; ++axis)
      if (name == "offset" + std::to_string(s + 1) + "_" + kAxes[axis])
        return v.sensors[s].offset_t[axis];
  }
  throw std::invalid_argument("no Maggy parameter '" + name + "'");
}

// The current each sample's field includes: the H-bridges' mean over the previous sample (the
// plant's and the emulator's rule), re-run from the recorded duties.
std::vector<maggy::SolenoidCurrents> held_currents(const MaggyMeasuredRun& run,
                                                   hbridge::HBridgeChannelParameters channel) {
  std::array<hbridge::HBridgeChannel, kSolenoids> coils = {
      hbridge::HBridgeChannel(channel), hbridge::HBridgeChannel(channel),
      hbridge::HBridgeChannel(channel), hbridge::HBridgeChannel(channel)};
  std::vector<maggy::SolenoidCurrents> held(run.duties.size());
  for (std::size_t k = 0; k + 1 < run.duties.size(); ++k)
    for (std::size_t i = 0; i < kSolenoids; ++i)
      held[k + 1][i] = coils[i].step(run.duties[k].duty[i], run.sample_period_s).mean_current_a;
  return held;
}

// The base's field at the sensors is affine in the solenoid currents (Biot–Savart is linear in
// every loop's current): B(s) = B₀(s) + G(s)·i. Built once per radius factor, it spares the fit
// the loops' elliptic integrals at every sample.
struct SourceFieldMap {
  std::array<Eigen::Vector3d, kFieldSensors> at_zero_current;
  std::array<Eigen::Matrix<double, 3, kSolenoids>, kFieldSensors> per_amp;

  Eigen::Vector3d field(std::size_t sensor, const maggy::SolenoidCurrents& currents_a) const {
    return at_zero_current[sensor] +
           per_amp[sensor] * Eigen::Map<const Eigen::Vector4d>(currents_a.data());
  }
};

SourceFieldMap source_field_map(const MaggyShadowConfig& config) {
  const maggy::FieldSources sources(model_parameters(config), config.options);
  const auto& sensors = config.params.field_sensor_positions_m;
  SourceFieldMap map;
  for (std::size_t s = 0; s < kFieldSensors; ++s) {
    map.at_zero_current[s] = sources.field_at(sensors[s], {});
    for (std::size_t i = 0; i < kSolenoids; ++i) {
      maggy::SolenoidCurrents unit{};
      unit[i] = 1.0;
      map.per_amp[s].col(static_cast<Eigen::Index>(i)) =
          sources.field_at(sensors[s], unit) - map.at_zero_current[s];
    }
  }
  return map;
}

}  // namespace

const std::vector<std::string>& maggy_fit_parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"polarisation", "coil_r", "coil_l", "radius_factor"};
    for (int s = 1; s <= 3; ++s)
      for (const char* axis : kAxes) n.push_back("offset" + std::to_string(s) + "_" + axis);
    for (int s = 1; s <= 3; ++s) n.push_back("gain" + std::to_string(s));
    return n;
  }();
  return names;
}

std::vector<std::string> expand_maggy_fit_names(const std::vector<std::string>& names) {
  const auto& known = maggy_fit_parameter_names();
  std::vector<std::string> out;
  const auto add = [&](const std::string& name) {
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  };
  for (const auto& name : names) {
    if (name == "offsets") {
      for (const auto& k : known)
        if (k.rfind("offset", 0) == 0) add(k);
    } else if (name == "gains") {
      for (const auto& k : known)
        if (k.rfind("gain", 0) == 0) add(k);
    } else if (std::find(known.begin(), known.end(), name) != known.end()) {
      add(name);
    } else {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("no Maggy parameter '" + name + "' to fit (expected offsets, " +
                                  "gains or one of " + list + ")");
    }
  }
  return out;
}

MaggyFit fit_maggy(const MaggyShadowConfig& model, const MaggyMeasuredRun& run,
                   const std::vector<std::string>& parameters, const MaggyFitOptions& fit_options) {
  const std::vector<std::string> names = expand_maggy_fit_names(parameters);
  if (names.empty()) throw std::invalid_argument("no parameter to fit");
  const std::size_t samples = fit_options.samples;
  const bool magnet = fit_options.magnet_on_rig;
  if (!magnet && std::find(names.begin(), names.end(), "polarisation") != names.end())
    throw std::invalid_argument(
        "the run was recorded without the magnet: its polarisation is not in the readings "
        "(fit it from a hover run, with this run's offsets in the model)");
  if (samples < 10)
    throw std::invalid_argument("a fit needs 10 samples at least, was asked for " +
                                std::to_string(samples));
  if (run.fields.size() != run.duties.size())
    throw std::invalid_argument("the run has " + std::to_string(run.fields.size()) +
                                " field readings but " + std::to_string(run.duties.size()) +
                                " duties: one of each per sample is needed");
  std::vector<std::size_t> usable;
  for (std::size_t k = 1; k < run.fields.size(); ++k)
    if (all_fresh(run.fields[k])) usable.push_back(k);
  if (usable.size() < std::max<std::size_t>(samples, 10))
    throw std::invalid_argument("the run has " + std::to_string(usable.size()) +
                                " samples with three fresh readings; the fit needs " +
                                std::to_string(std::max<std::size_t>(samples, 10)));
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < samples; ++i)
    used.push_back(usable[(i * (usable.size() - 1)) / (samples - 1)]);

  const maggy::MaggyModel maggy_model(model_parameters(model), model.options);
  const auto& sensors = model.params.field_sensor_positions_m;
  const double j0 = model.params.magnet.polarisation_t;
  const MagnetStateVector rest = maggy::rest_state_on_axis(
      maggy::floating_equilibrium(maggy_model, model.equilibrium_z_m, "maggy calibration").z_m);
  Values initial{j0, model.channel.resistance_ohm, model.channel.inductance_h,
                 model.solenoid_radius_factor, model.sensors};
  const std::size_t p_count = names.size();

  // Each used sample's pose from the nominal model: the poses' starting values.
  const std::vector<maggy::SolenoidCurrents> nominal_currents = held_currents(run, model.channel);
  std::vector<double> x0;
  std::vector<double> scale;
  for (const auto& name : names) {
    const double v = value_of(initial, name);
    x0.push_back(v);
    scale.push_back(name.rfind("offset", 0) == 0 ? 1e-4 : std::abs(v));
    if (!(scale.back() > 0.0))
      throw std::invalid_argument("the model's " + name + " is 0: nothing to scale its fit by");
  }
  // Without the magnet there is no pose to fit: the parameters are the only unknowns.
  for (const std::size_t k : magnet ? used : std::vector<std::size_t>{}) {
    Eigen::VectorXd readings(9);
    for (std::size_t s = 0; s < kFieldSensors; ++s)
      for (std::size_t axis = 0; axis < 3; ++axis)
        readings(static_cast<Eigen::Index>(3 * s + axis)) =
            (run.fields[k].field_t[s][axis] - initial.sensors[s].offset_t[axis]) /
            initial.sensors[s].gain;
    const PoseFit pose =
        fit_pose(maggy_model, sensors, readings, {true, true, true}, nominal_currents[k], rest, 20);
    for (int i = 0; i < kPoseDof; ++i) {
      x0.push_back(pose.pose(i));
      scale.push_back(i < 3 ? 1e-3 : 1e-2);
    }
  }

  // Re-run only when the values they depend on move (the Jacobian moves one at a time).
  std::optional<std::pair<double, double>> cached_rl;
  std::vector<maggy::SolenoidCurrents> currents;
  std::optional<double> cached_factor;
  SourceFieldMap source_field;
  const auto values_at = [&](const std::vector<double>& x) {
    Values v = initial;
    for (std::size_t i = 0; i < p_count; ++i) value_of(v, names[i]) = x[i];
    return v;
  };
  const auto residual_rows = [&](const std::vector<double>& x) {
    const Values v = values_at(x);
    const std::pair<double, double> rl{v.coil_resistance_ohm, v.coil_inductance_h};
    if (!cached_rl || *cached_rl != rl) {
      hbridge::HBridgeChannelParameters channel = model.channel;
      channel.resistance_ohm = rl.first;
      channel.inductance_h = rl.second;
      currents = held_currents(run, channel);
      cached_rl = rl;
    }
    if (!cached_factor || *cached_factor != v.radius_factor) {
      MaggyShadowConfig sources = model;
      sources.solenoid_radius_factor = v.radius_factor;
      source_field = source_field_map(sources);
      cached_factor = v.radius_factor;
    }
    std::vector<std::array<double, 9>> rows(used.size());
    for (std::size_t m = 0; m < used.size(); ++m) {
      MagnetStateVector state = rest;
      if (magnet)
        for (int i = 0; i < kPoseDof; ++i)
          state.x(i) =
              x[p_count + static_cast<std::size_t>(kPoseDof) * m + static_cast<std::size_t>(i)];
      const std::size_t k = used[m];
      for (std::size_t s = 0; s < kFieldSensors; ++s) {
        Eigen::Vector3d b = source_field.field(s, currents[k]);
        if (magnet) b += (v.polarisation_t / j0) * maggy_model.magnet_field_at(state, sensors[s]);
        for (std::size_t axis = 0; axis < 3; ++axis)
          rows[m][3 * s + axis] = run.fields[k].field_t[s][axis] -
                                  (v.sensors[s].gain * b(static_cast<Eigen::Index>(axis)) +
                                   v.sensors[s].offset_t[axis]);
      }
    }
    return rows;
  };
  const auto residual = [&](const std::vector<double>& x) {
    std::vector<double> r;
    r.reserve(9 * used.size());
    for (const auto& row : residual_rows(x)) r.insert(r.end(), row.begin(), row.end());
    return r;
  };

  LeastSquaresOptions options;
  options.max_iterations = 30;
  const LeastSquaresResult result = levenberg_marquardt(residual, x0, scale, options);

  MaggyFit fit;
  fit.samples = used.size();
  fit.readings = result.residuals;
  fit.iterations = result.iterations;
  fit.converged = result.converged;
  fit.rms_before_t = std::sqrt(2.0 * result.initial_cost / static_cast<double>(result.residuals));
  fit.rms_after_t = std::sqrt(2.0 * result.cost / static_cast<double>(result.residuals));
  for (std::size_t i = 0; i < p_count; ++i)
    fit.parameters.push_back({names[i], x0[i], result.x[i], result.standard_error[i]});
  const Values fitted = values_at(result.x);
  fit.fitted = model;
  fit.fitted.params.magnet.polarisation_t = fitted.polarisation_t;
  fit.fitted.channel.resistance_ohm = fitted.coil_resistance_ohm;
  fit.fitted.channel.inductance_h = fitted.coil_inductance_h;
  fit.fitted.solenoid_radius_factor = fitted.radius_factor;
  fit.fitted.sensors = fitted.sensors;
  const auto before = residual_rows(x0);
  const auto after = residual_rows(result.x);
  for (std::size_t m = 0; m < used.size(); ++m) {
    const double t = static_cast<double>(used[m]) * run.sample_period_s;
    fit.residuals_before.emplace_back(t, before[m]);
    fit.residuals_after.emplace_back(t, after[m]);
  }
  return fit;
}

}  // namespace maglev::maggy_shadow
