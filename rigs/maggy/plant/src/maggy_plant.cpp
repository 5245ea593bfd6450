#include "maglev/maggy/maggy_plant.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::maggy {

namespace {
MaggyDisturbanceSchedule disturbance_schedule(const std::vector<ChannelWaveform>& disturbances) {
  for (const auto& d : disturbances)
    if (d.channel >= kMaggyDisturbanceChannels)
      throw std::invalid_argument("maggy plant: disturbance axis must be 0..5, got " +
                                  std::to_string(d.channel));
  return MaggyDisturbanceSchedule(disturbances);
}

}  // namespace

MaggyPlant::Ports MaggyPlant::declare_ports(PortList& ports) {
  return {ports.output<MagnetTruth>(topics::kMaggyTruth),
          ports.input<maglev::SolenoidCurrents>(topics::kMaggyCurrent, Feedthrough::kNone)};
}

MaggyPlant::MaggyPlant(MaggyPlantConfig config)
    : config_(std::move(config)),
      model_(config_.params, config_.options),
      schedule_(disturbance_schedule(config_.disturbances)),
      equilibrium_(floating_equilibrium(model_, config_.equilibrium_z_m, "maggy plant")),
      state_(rest_state_on_axis(equilibrium_.z_m)),
      port_(declare_ports(mutable_ports())) {
  if (config_.substeps < 1) throw std::invalid_argument("maggy plant: substeps must be >= 1");
  if (config_.params.field_sensor_positions_m.size() > kFieldSensors)
    throw std::invalid_argument("maggy plant: at most " + std::to_string(kFieldSensors) +
                                " field sensors");
  for (std::size_t i = 0; i < 12; ++i) state_.x(static_cast<int>(i)) += config_.initial_offset[i];
}

Wrench MaggyPlant::disturbance_at(std::int64_t t_ns) const {
  const MaggyDisturbanceSchedule::Sums sums = schedule_.at(t_ns);
  Wrench w;
  w.force_n = Eigen::Vector3d(sums[0], sums[1], sums[2]);
  w.torque_nm = Eigen::Vector3d(sums[3], sums[4], sums[5]);
  return w;
}

void MaggyPlant::output(const StepContext&, const InputFrame&, OutputFrame& out) {
  MagnetTruth truth;
  for (std::size_t i = 0; i < 12; ++i) truth.state[i] = state_.x(static_cast<int>(i));
  const Wrench w = model_.wrench(state_, held_currents_);
  for (int axis = 0; axis < 3; ++axis) {
    truth.force_n[static_cast<std::size_t>(axis)] = w.force_n(axis);
    truth.torque_nm[static_cast<std::size_t>(axis)] = w.torque_nm(axis);
  }
  truth.solenoid_current_a = held_currents_;
  const auto& sensors = config_.params.field_sensor_positions_m;
  truth.field_sensor_count = static_cast<std::uint32_t>(sensors.size());
  // Every source: base magnets and solenoids (currents held) and the levitating magnet.
  const Eigen::VectorXd b = sensor_field(model_, sensors, state_, held_currents_);
  for (std::size_t s = 0; s < sensors.size(); ++s)
    for (std::size_t axis = 0; axis < 3; ++axis)
      truth.field_t[s][axis] = b(static_cast<Eigen::Index>(3 * s + axis));
  out.set(port_.truth_out, truth);
}

void MaggyPlant::advance(const StepContext& ctx, const InputFrame& in) {
  const auto& currents = in.get(port_.currents_in).current_a;
  for (std::size_t i = 0; i < kSolenoids; ++i) {
    if (!std::isfinite(currents[i]))
      throw ModelError("maggy plant: solenoid " + std::to_string(i + 1) +
                       " current is not finite at t = " + std::to_string(ctx.time_s()) + " s");
    held_currents_[i] = currents[i];
  }
  // Disturbances are sampled at the start of each substep and held over it.
  const double h = ctx.period_s() / config_.substeps;
  const std::int64_t h_ns = ctx.period_ns / config_.substeps;
  for (int k = 0; k < config_.substeps; ++k) {
    const Wrench external = disturbance_at(ctx.time_ns + k * h_ns);
    state_.x = model_.advance(state_.x, held_currents_, h, 1, &external);
  }
  check_state(ctx.time_s() + ctx.period_s());
}

void MaggyPlant::check_state(double t_s) const {
  for (int i = 0; i < 12; ++i)
    if (!std::isfinite(state_.x(i)))
      throw ModelError("maggy plant: state is not finite at t = " + std::to_string(t_s) + " s");
  if (model_.lowest_point_m(state_) < model_.sources().top_of_base_m())
    throw ModelError("maggy plant: the magnet fell onto the base at t = " + std::to_string(t_s) +
                     " s (centre at x = " + std::to_string(state_.px() * 1e3) +
                     " mm, y = " + std::to_string(state_.py() * 1e3) +
                     " mm, z = " + std::to_string(state_.pz() * 1e3) + " mm)");
  // Beyond this the magnet has left the rig (thrown off sideways or upwards).
  if (std::hypot(state_.px(), state_.py()) > 0.2 || state_.pz() > 0.5)
    throw ModelError("maggy plant: the magnet left the rig at t = " + std::to_string(t_s) +
                     " s (x = " + std::to_string(state_.px() * 1e3) +
                     " mm, y = " + std::to_string(state_.py() * 1e3) +
                     " mm, z = " + std::to_string(state_.pz() * 1e3) + " mm)");
}

}  // namespace maglev::maggy
