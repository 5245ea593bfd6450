#pragma once
// The Maggy rig's controller: a steady-state Kalman filter on the field sensors (linearised
// measurement model, the solenoids' own field compensated) and an LQR state feedback, both
// from a ControllerDesign file (design.hpp). It knows nothing else about the plant.
//
// Per period k (the lockstep's output phase), ξ̂ = [design states; sensor offsets]:
//   predict   ξ̂⁻_k = A ξ̂_{k−1} + B (p_{k−1} − u0)       p = the duty actually applied
//             (coil currents clipped at the driver's limit, which the linear model lacks)
//   update    ξ̂_k = ξ̂⁻_k + M (y_k − y0 − C ξ̂⁻_k − D_prev (p_{k−1} − u0))
//             skipped (predict only) when any sensor reports a dropout or saturation
//   command   c_k = u0 − K [ξ̂_k (control states); c_{k−1} − u0; …; c_{k−D} − u0], rounded,
//             clamped to ±4096
//   publish   p_k = c_{k−D} (u0 for k < D)
// (ξ̂ in deviations from x0.) In full-state mode the mechanical states come from MagnetTruth
// instead (a test mode: the rig has no such signal) and the coil currents from the same
// prediction.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>

#include "maglev/core/component.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy_controller/design.hpp"
#include "maglev/maggy_controller/excitation.hpp"

namespace maglev::maggy_controller {

enum class EstimatorMode {
  kFieldSensors,  // the rig: field readings only
  kFullState,     // tests: the plant's true state (MagnetTruth) for x, y, z, ψ, θ and rates
};

// How the estimate starts, from the first usable reading.
enum class StartEstimate {
  kEquilibrium,  // ξ̂ = x0, offsets 0: the filter finds everything
  kFitPosition,  // x, y, z by least squares on the reading (level, at rest), offsets 0
  // The magnet is taken to be at the equilibrium and the whole residual y − y0 to be sensor
  // offset (a calibration start; needs the design's offset states). For a rig or a plant
  // model whose base field differs from the design's (fast vs accurate: 4.9 mT at the V2
  // off-axis sensors) when the magnet starts where it floats.
  kOffsetsFromFirstReading,
};

struct MaggyControllerConfig {
  ControllerDesign design;
  EstimatorMode mode = EstimatorMode::kFieldSensors;
  StartEstimate start = StartEstimate::kFitPosition;
  PrbsExcitation excitation;  // none by default
  // No feedback: the component publishes the excitation alone (a run without the magnet, whose
  // readings calibrate the sensors apart from it: maggy_shadow/maggy_calibration.hpp).
  bool open_loop = false;
  // The scenario's compute_delay_samples, which sets the ports before the design is read: the
  // design must have been made for it (maglev-design --scenario). Unset: the design's.
  std::optional<std::uint32_t> declared_delay_samples;
};

// Step k's command needs none of step k's inputs: it was computed D ≥ 1 periods earlier
// (p_k = c_{k−D}), or there is no feedback. The inputs are then read after the output
// (Feedthrough::kNone), and the command goes out as soon as the step is granted (lookahead).
inline bool commands_ahead(bool open_loop, std::uint32_t compute_delay_samples) {
  return open_loop || compute_delay_samples > 0;
}

// The control law without the component wrapper.
class MaggyControlLaw {
 public:
  explicit MaggyControlLaw(const MaggyControllerConfig& config);

  // One period from field readings: the duties to publish now (after the delay line).
  PwmDuties update(const FieldReadings& readings);
  // One period from the true state (full-state mode).
  PwmDuties update_full_state(const MagnetTruth& truth);
  // Duty counts added to the next command before it is rounded and clamped (an
  // identification run's excitation); the estimator then sees what was published.
  void set_excitation(const std::array<double, kSolenoids>& added) { excitation_ = added; }
  // With a delay D ≥ 1: what the next update will publish (c_{k−D}), known before y_k.
  const PwmDuties& next_published() const { return publish_line_.front(); }

  // Estimated design state ξ̂ (absolute: x0 + deviation), after the last update.
  Eigen::VectorXd estimate() const { return design_.x0 + estimate_; }
  // The last innovation y − ŷ (T); zero when the update was skipped.
  const Eigen::VectorXd& innovation() const { return innovation_; }
  bool last_update_used_measurement() const { return used_measurement_; }
  std::uint64_t skipped_updates() const { return skipped_updates_; }
  const ControllerDesign& design() const { return design_; }

 private:
  void predict();
  PwmDuties command();
  void initialise_from(const Eigen::VectorXd& y);

  ControllerDesign design_;
  StartEstimate start_ = StartEstimate::kFitPosition;
  Eigen::Index n_ = 0;   // estimator states
  Eigen::Index nc_ = 0;  // control states (the LQR's, before the delay chain)
  Eigen::Index ny_ = 0;
  Matrix position_fit_;          // C_p⁺ (3 × ny): least squares on the x, y, z columns
  Eigen::VectorXd estimate_;     // ξ̂ − x0
  Eigen::VectorXd predicted_;    // scratch
  Eigen::VectorXd measurement_;  // scratch
  Eigen::VectorXd innovation_;
  Eigen::VectorXd feedback_state_;  // [ξ̂; c − u0 history]
  Eigen::VectorXd applied_;         // p_{k−1} − u0
  // The last D commands c_{k−D} … c_{k−1} (oldest first), waiting out the delay; also the
  // LQR's delay-chain states.
  std::deque<PwmDuties> publish_line_;
  std::array<double, kSolenoids> excitation_{};
  bool started_ = false;
  bool initialised_ = false;
  bool used_measurement_ = false;
  std::uint64_t skipped_updates_ = 0;
};

// Inputs: FieldReadings on maggy/field (direct feedthrough) and, in full-state mode,
// MagnetTruth on maggy/truth (direct feedthrough). Output: PwmDuties on maggy/pwm_command.
// Open loop, the readings still pace it but the duties are the excitation's alone. With
// commands_ahead the inputs are not direct feedthrough: output(k) publishes c_{k−D} and
// advance(k) takes y_k into the estimate (the same samples as computing both in output).
class MaggyController final : public Component {
 public:
  struct Ports {
    InputPort<FieldReadings> field_in;
    std::optional<InputPort<MagnetTruth>> truth_in;  // full-state mode only
    OutputPort<PwmDuties> duty_out;
  };
  static Ports declare_ports(PortList& ports, EstimatorMode mode, bool ahead);
  explicit MaggyController(const MaggyControllerConfig& config);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;
  const MaggyControlLaw& law() const { return law_; }

 private:
  MaggyControlLaw law_;
  // The law's period k from the inputs of step k: the duties it publishes for step k + 0 (no
  // delay) or, ahead, the c_{k−D} output(k) already published.
  PwmDuties update(const StepContext& ctx, const InputFrame& in);

  PrbsExcitation excitation_;
  bool open_loop_ = false;
  bool ahead_ = false;
  Ports port_;
};

}  // namespace maglev::maggy_controller
