#pragma once
// The solenoid rig's plant as a component: publishes the magnet's true state, the wrench on
// it and the true field at the sensor positions (no feedthrough), then integrates seed 001's
// dynamics over the step with RK4, holding the solenoid currents.

#include <array>
#include <optional>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/disturbance_schedule.hpp"
#include "maglev/maggy/equilibrium.hpp"
#include "maglev/maggy/maggy_model.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::maggy {

// Disturbances on the magnet: a wrench in the world frame, about its centre. Channels (the
// scenario's MaggyDisturbance.Axis): force along x, y, z (0..2, N), torque about x, y, z
// (3..5, N·m).
inline constexpr std::size_t kMaggyDisturbanceChannels = 6;
using MaggyDisturbanceSchedule = DisturbanceSchedule<kMaggyDisturbanceChannels>;

struct MaggyPlantConfig {
  MaggyParameters params = maggy_v2_parameters();
  MaggyModelOptions options;
  int substeps = 1;  // RK4 steps per plant period
  // The equilibrium the run starts from: the lowest stable-in-z height with zero currents,
  // or the one nearest this height.
  std::optional<double> equilibrium_z_m;
  std::array<double, 12> initial_offset{};    // added to the equilibrium state
  std::vector<ChannelWaveform> disturbances;  // channels: kMaggyDisturbanceChannels
};

class MaggyPlant final : public Component {
 public:
  struct Ports {
    OutputPort<MagnetTruth> truth_out;
    InputPort<maglev::SolenoidCurrents> currents_in;
  };
  static Ports declare_ports(PortList& ports);
  explicit MaggyPlant(MaggyPlantConfig config);

  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;

  const MaggyModel& model() const { return model_; }
  const MagnetStateVector& state() const { return state_; }
  const VerticalEquilibrium& equilibrium() const { return equilibrium_; }

 private:
  Wrench disturbance_at(std::int64_t t_ns) const;
  void check_state(double t_s) const;

  MaggyPlantConfig config_;
  MaggyModel model_;
  MaggyDisturbanceSchedule schedule_;
  VerticalEquilibrium equilibrium_;
  MagnetStateVector state_;
  SolenoidCurrents held_currents_{};
  Ports port_;
};

}  // namespace maglev::maggy
