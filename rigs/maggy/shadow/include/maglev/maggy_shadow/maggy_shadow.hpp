#pragma once
// A shadow plant beside a run (issue 15): the model of the magnet, its H-bridges and its
// noise-free field sensors, driven by the duties the rig applied, predicting the field
// readings the rig should give and publishing the residuals (measured − predicted).
//
// The magnet is unstable laterally, so a model left to itself drifts away from any rig in a
// fraction of a second however good it is. Every `every_steps` the shadow is pulled back
// toward the rig's pose as the rig's own readings give it: a pose fitted to that step's field
// readings (pose_fit.hpp), then an α–β correction of the shadow's pose and velocity by the
// error (nudging, as data assimilation does it). It uses the rig's readings and nothing else:
// not the controller's estimate, which belongs to a controller binary the shadow must neither
// need nor trust (the estimate is built on the same model the shadow is testing). A residual
// is the prediction before that step's pull-back: the model's error over at most every_steps
// samples, not a re-fit of the readings.
//
// The shadow never stops a run: a state that leaves the model's range (non-finite, the magnet
// through the base or off the rig) restarts the shadow at the fitted pose, flagged kReset.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/maggy_model.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::maggy_shadow {

struct PullBack {
  std::uint32_t every_steps = 5;  // 0: never (open loop: the residuals show the drift)
  double position_gain = 0.5;     // α: the share of the pose error removed
  double velocity_gain = 0.1;     // β: velocity += β·error / (every_steps·h)
  int iterations = 3;             // Levenberg–Marquardt iterations per fit
};

// A field sensor as the shadow models it: reading = gain · B + offset_t (per axis), the
// emulator's --physics convention; what maglev-calibrate fits.
struct SensorCalibration {
  Vec3 offset_t{};
  double gain = 1.0;
};

struct MaggyShadowConfig {
  maggy::MaggyParameters params = maggy::maggy_v2_parameters();
  maggy::MaggyModelOptions options;
  int substeps = 1;                       // RK4 steps per sample
  std::optional<double> equilibrium_z_m;  // where it starts, before the first fit
  hbridge::HBridgeChannelParameters channel;
  std::array<SensorCalibration, kFieldSensors> sensors{};
  PullBack pull_back;
  double solenoid_radius_factor = 1.0;  // every solenoid's radius in `params` × this
};

// The parameters the shadow's model is built from: `params` with the radius factor applied.
maggy::MaggyParameters model_parameters(const MaggyShadowConfig& config);

// Inputs: PwmDuties on maggy/pwm_applied (what the rig applied; a simulated run remaps it to
// maggy/pwm_command), no feedthrough; FieldReadings on maggy/field, direct. Output:
// FieldPrediction on maggy/shadow. The pull-back of step k is done in advance(k), from step
// k's readings, before the step is integrated: the sample of step k is the prediction and
// pose before it.
class MaggyShadow final : public Component {
 public:
  struct Ports {
    InputPort<PwmDuties> duty_in;
    InputPort<FieldReadings> field_in;
    OutputPort<FieldPrediction> prediction_out;
  };
  static Ports declare_ports(PortList& ports);
  explicit MaggyShadow(MaggyShadowConfig config);

  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;

  const maggy::MagnetStateVector& state() const { return state_; }
  std::uint64_t resets() const { return resets_; }

 private:
  // The fitted pose of this step's readings, or nothing when too few sensors are fresh.
  std::optional<Eigen::Matrix<double, 5, 1>> fitted_pose(const FieldReadings& measured) const;
  bool pulls_back() const;  // at this step
  void pull_back(const FieldReadings& measured, double period_s);
  bool in_range() const;

  MaggyShadowConfig config_;
  maggy::MaggyModel model_;
  std::array<hbridge::HBridgeChannel, kSolenoids> channels_;
  maggy::MagnetStateVector state_;
  maggy::MagnetStateVector rest_;            // at the equilibrium: where a reset starts from
  maggy::SolenoidCurrents held_currents_{};  // the mean over the previous step
  std::uint64_t samples_ = 0;
  bool fit_whole_ = true;  // the first sample, and the first after a restart or a gap
  std::optional<std::int64_t> next_time_ns_;  // the step after the last one advanced
  bool restarted_ = false;                    // at the end of the previous step
  std::uint64_t resets_ = 0;
  Ports port_;
};

}  // namespace maglev::maggy_shadow
