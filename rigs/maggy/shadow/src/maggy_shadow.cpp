#include "maglev/maggy_shadow/maggy_shadow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "maglev/maggy/equilibrium.hpp"
#include "maglev/maggy/topics.hpp"
#include "maglev/maggy_shadow/pose_fit.hpp"

namespace maglev::maggy_shadow {

namespace {

using maggy::MagnetStateVector;

std::array<hbridge::HBridgeChannel, kSolenoids> make_channels(
    const hbridge::HBridgeChannelParameters& p) {
  return {hbridge::HBridgeChannel(p), hbridge::HBridgeChannel(p), hbridge::HBridgeChannel(p),
          hbridge::HBridgeChannel(p)};
}

std::size_t sensors_of(const FieldReadings& readings, std::size_t model_sensors) {
  return std::min<std::size_t>({readings.sensor_count, model_sensors, kFieldSensors});
}

// A pose needs fresh readings of two sensors at least (6 readings for 5 unknowns).
bool fittable(const FieldReadings& readings, std::size_t model_sensors) {
  int fresh_sensors = 0;
  for (std::size_t s = 0; s < sensors_of(readings, model_sensors); ++s)
    fresh_sensors += field_status::fresh(readings.status[s]) ? 1 : 0;
  return fresh_sensors >= 2;
}

}  // namespace

maggy::MaggyParameters model_parameters(const MaggyShadowConfig& config) {
  if (!(config.solenoid_radius_factor > 0.0) || !std::isfinite(config.solenoid_radius_factor))
    throw std::invalid_argument("maggy shadow: solenoid_radius_factor must be finite and > 0");
  maggy::MaggyParameters params = config.params;
  for (auto& solenoid : params.solenoids) solenoid.radius_m *= config.solenoid_radius_factor;
  return params;
}

MaggyShadow::Ports MaggyShadow::declare_ports(PortList& ports) {
  return {ports.input<PwmDuties>(topics::kMaggyPwmApplied, Feedthrough::kNone),
          ports.input<FieldReadings>(topics::kMaggyField, Feedthrough::kDirect),
          ports.output<FieldPrediction>(topics::kMaggyShadow)};
}

MaggyShadow::MaggyShadow(MaggyShadowConfig config)
    : config_(std::move(config)),
      model_(model_parameters(config_), config_.options),
      channels_(make_channels(config_.channel)),
      state_(maggy::rest_state_on_axis(
          maggy::floating_equilibrium(model_, config_.equilibrium_z_m, "maggy shadow").z_m)),
      rest_(state_),
      port_(declare_ports(mutable_ports())) {
  if (config_.substeps < 1) throw std::invalid_argument("maggy shadow: substeps must be >= 1");
  const PullBack& p = config_.pull_back;
  if (!(p.position_gain > 0.0 && p.position_gain <= 1.0))
    throw std::invalid_argument("maggy shadow: pull_back.position_gain must be in (0, 1]");
  if (!(p.velocity_gain >= 0.0 && p.velocity_gain < 2.0))
    throw std::invalid_argument("maggy shadow: pull_back.velocity_gain must be in [0, 2)");
  if (p.iterations < 1)
    throw std::invalid_argument("maggy shadow: pull_back.iterations must be >= 1");
  for (const SensorCalibration& c : config_.sensors)
    if (!(c.gain > 0.0) || !std::isfinite(c.gain))
      throw std::invalid_argument("maggy shadow: a sensor's gain must be finite and > 0");
  if (config_.params.field_sensor_positions_m.size() > kFieldSensors)
    throw std::invalid_argument("maggy shadow: at most " + std::to_string(kFieldSensors) +
                                " field sensors");
}

void MaggyShadow::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  // After steps it missed (beside a real-time run it skips what it falls behind on) its state
  // is stale by them: this sample's readings are taken whole, as at the start.
  if (next_time_ns_ && ctx.time_ns != *next_time_ns_) fit_whole_ = true;
  const FieldReadings& measured = in.get(port_.field_in);
  const auto& sensors = config_.params.field_sensor_positions_m;
  // The prediction of this step's readings: the shadow's state with the currents held over the
  // previous step, as the simulated plant (and the emulator) publish the field.
  const Eigen::VectorXd predicted = maggy::sensor_field(model_, sensors, state_, held_currents_);
  FieldPrediction p;
  p.sensor_count = static_cast<std::uint32_t>(sensors_of(measured, sensors.size()));
  for (std::size_t s = 0; s < p.sensor_count; ++s) {
    p.status[s] = measured.status[s];
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const SensorCalibration& c = config_.sensors[s];
      p.predicted_t[s][axis] =
          c.gain * predicted(static_cast<Eigen::Index>(3 * s + axis)) + c.offset_t[axis];
      if (field_status::fresh(measured.status[s]) && !fit_whole_)
        p.residual_t[s][axis] = measured.field_t[s][axis] - p.predicted_t[s][axis];
    }
  }
  const bool pulled_back = pulls_back() && fittable(measured, sensors.size());
  p.flags = (pulled_back ? shadow_status::kPulledBack : 0u) |
            (restarted_ ? shadow_status::kReset : 0u) |
            (fit_whole_ ? shadow_status::kStarting : 0u);
  // The pose the prediction is of (before this step's pull-back).
  for (std::size_t i = 0; i < 3; ++i) {
    p.position_m[i] = state_.x(static_cast<Eigen::Index>(i));
    p.euler_rad[i] = state_.x(static_cast<Eigen::Index>(3 + i));
  }
  out.set(port_.prediction_out, p);
}

std::optional<Pose> MaggyShadow::fitted_pose(const FieldReadings& measured) const {
  const auto& sensors = config_.params.field_sensor_positions_m;
  if (!fittable(measured, sensors.size())) return std::nullopt;
  // All the model's sensors go to the fit; those the rig did not report weigh nothing.
  const std::size_t count = sensors_of(measured, sensors.size());
  Eigen::VectorXd readings = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(sensors.size()));
  std::vector<bool> used(sensors.size(), false);
  for (std::size_t s = 0; s < count; ++s) {
    used[s] = field_status::fresh(measured.status[s]);
    // The pose is of the field itself: the sensors' calibration undone first.
    const SensorCalibration& c = config_.sensors[s];
    for (std::size_t axis = 0; axis < 3; ++axis)
      readings(static_cast<Eigen::Index>(3 * s + axis)) =
          (measured.field_t[s][axis] - c.offset_t[axis]) / c.gain;
  }
  return fit_pose(model_, sensors, readings, used, held_currents_, state_,
                  config_.pull_back.iterations)
      .pose;
}

bool MaggyShadow::pulls_back() const {
  const std::uint32_t every = config_.pull_back.every_steps;
  return fit_whole_ || (every > 0 && samples_ % every == 0);
}

// α–β nudging toward the fitted pose; the first sample (and the first after a restart) takes
// the fit whole, at rest.
void MaggyShadow::pull_back(const FieldReadings& measured, double period_s) {
  const auto fit = fitted_pose(measured);
  if (!fit) return;
  if (fit_whole_) {
    state_.x.head<kPoseDof>() = *fit;
    fit_whole_ = false;
    return;
  }
  const Pose error = *fit - state_.x.head<kPoseDof>();
  const double interval_s = static_cast<double>(config_.pull_back.every_steps) * period_s;
  state_.x.head<kPoseDof>() += config_.pull_back.position_gain * error;
  state_.x.segment<kPoseDof>(MagnetStateVector::kVx) +=
      config_.pull_back.velocity_gain * error / interval_s;
}

bool MaggyShadow::in_range() const {
  if (!state_.x.allFinite()) return false;
  if (model_.lowest_point_m(state_) < model_.sources().top_of_base_m()) return false;
  return std::hypot(state_.px(), state_.py()) < 0.05 && state_.pz() < 0.5;
}

void MaggyShadow::advance(const StepContext& ctx, const InputFrame& in) {
  if (pulls_back()) pull_back(in.get(port_.field_in), ctx.period_s());
  const PwmDuties& duties = in.get(port_.duty_in);
  // The H-bridges over the step, then the magnet under their mean currents (MaggyPlant's rule).
  for (std::size_t i = 0; i < kSolenoids; ++i)
    held_currents_[i] = channels_[i].step(duties.duty[i], ctx.period_s()).mean_current_a;
  state_.x = model_.advance(state_.x, held_currents_, ctx.period_s(), config_.substeps);
  ++samples_;
  next_time_ns_ = ctx.time_ns + ctx.period_ns;
  restarted_ = !in_range();
  if (!restarted_) return;
  // Out of the model's range: start again from the rest state; the next sample's readings
  // then pull it back whole (as the first sample's do).
  state_ = rest_;
  fit_whole_ = true;
  ++resets_;
}

}  // namespace maglev::maggy_shadow
