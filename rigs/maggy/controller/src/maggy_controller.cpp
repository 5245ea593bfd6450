#include "maglev/maggy_controller/maggy_controller.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::maggy_controller {
namespace {

// A reading the sensor itself marks as not fresh or clipped does not describe the field.
constexpr std::uint32_t kUnusableReading = field_status::kDropout | field_status::kSaturated;
// The first-reading fit solves for x, y, z only: the tilt is weakly observable from one
// sample (V2: 2° standard deviation at 0.1 mT noise, correlated 0.85 with x), and the magnet
// starts level; the filter then estimates the tilt from the dynamics.
constexpr int kFittedStates = 3;

void check_shapes(const ControllerDesign& d) {
  const Eigen::Index n = d.a.rows();
  const Eigen::Index nc = static_cast<Eigen::Index>(d.control_state_count);
  const Eigen::Index ny = 3 * static_cast<Eigen::Index>(d.sensor_count);
  const Eigen::Index chain = kCoilStates * static_cast<Eigen::Index>(d.compute_delay_samples);
  const bool ok = nc >= kFittedStates + 2 + kCoilStates && (n == nc || n == nc + ny) &&
                  d.a.cols() == n && d.b.rows() == n && d.b.cols() == kCoilStates &&
                  d.c.rows() == ny && d.c.cols() == n && d.d_previous_duty.rows() == ny &&
                  d.d_previous_duty.cols() == kCoilStates && d.kalman_gain.rows() == n &&
                  d.kalman_gain.cols() == ny && d.lqr_gain.rows() == kCoilStates &&
                  d.lqr_gain.cols() == nc + chain && d.x0.size() == n &&
                  d.u0.size() == kCoilStates && d.y0.size() == ny &&
                  static_cast<Eigen::Index>(d.mechanical_state_indices.size()) + kCoilStates == nc;
  if (!ok)
    throw std::invalid_argument(
        "maggy controller: the design's matrices do not fit together (control states, offset "
        "states, 3 outputs per sensor, 4 duties, the delay chain)");
  if (!(d.sample_period_s > 0.0) || !(d.duty_limit > 0.0) || !(d.current_limit_a > 0.0))
    throw std::invalid_argument(
        "maggy controller: sample period, duty and current limits must be > 0");
}

}  // namespace

MaggyControlLaw::MaggyControlLaw(const MaggyControllerConfig& config)
    : design_(config.design), start_(config.start) {
  check_shapes(design_);
  if (start_ == StartEstimate::kOffsetsFromFirstReading &&
      design_.state_count() == design_.control_state_count)
    throw std::invalid_argument(
        "maggy controller: starting with the offsets from the first reading needs a design "
        "with sensor offset states (DesignOptions::estimator.estimate_sensor_offsets)");
  n_ = design_.a.rows();
  nc_ = static_cast<Eigen::Index>(design_.control_state_count);
  ny_ = design_.c.rows();
  position_fit_ =
      design_.c.leftCols(kFittedStates).completeOrthogonalDecomposition().pseudoInverse();
  estimate_ = Eigen::VectorXd::Zero(n_);
  predicted_ = Eigen::VectorXd::Zero(n_);
  measurement_ = Eigen::VectorXd::Zero(ny_);
  innovation_ = Eigen::VectorXd::Zero(ny_);
  feedback_state_ = Eigen::VectorXd::Zero(design_.lqr_gain.cols());
  applied_ = Eigen::VectorXd::Zero(kCoilStates);
  PwmDuties rest;
  for (std::size_t j = 0; j < kSolenoids; ++j)
    rest.duty[j] = static_cast<std::int16_t>(std::lround(design_.u0(static_cast<Eigen::Index>(j))));
  publish_line_.assign(design_.compute_delay_samples, rest);
}

// ξ̂⁻ = A ξ̂ + B (p_{k−1} − u0); the coil currents cannot pass the driver's limit.
void MaggyControlLaw::predict() {
  predicted_.noalias() = design_.a * estimate_;
  predicted_.noalias() += design_.b * applied_;
  estimate_ = predicted_;
  const Eigen::Index first_coil = nc_ - kCoilStates;
  for (Eigen::Index j = 0; j < kCoilStates; ++j) {
    const double i0 = design_.x0(first_coil + j);
    estimate_(first_coil + j) = std::clamp(estimate_(first_coil + j), -design_.current_limit_a - i0,
                                           design_.current_limit_a - i0);
  }
}

// From the first usable reading r = y − y0 − C ξ̂ − D_prev (p − u0) (with the fitted part
// zeroed first): kFitPosition  δp = C_p⁺ r (x, y, z by least squares);
// kOffsetsFromFirstReading  ô = r (the magnet taken to be where the design put it).
void MaggyControlLaw::initialise_from(const Eigen::VectorXd& y_deviation) {
  if (start_ == StartEstimate::kEquilibrium) return;
  if (start_ == StartEstimate::kFitPosition)
    estimate_.head(kFittedStates).setZero();
  else
    estimate_.tail(n_ - nc_).setZero();
  const Eigen::VectorXd rest =
      y_deviation - design_.c * estimate_ - design_.d_previous_duty * applied_;
  if (start_ == StartEstimate::kFitPosition)
    estimate_.head(kFittedStates) = position_fit_ * rest;
  else
    estimate_.tail(n_ - nc_) = rest;
}

PwmDuties MaggyControlLaw::update(const FieldReadings& readings) {
  if (readings.sensor_count != design_.sensor_count)
    throw ModelError("maggy controller: designed for " + std::to_string(design_.sensor_count) +
                     " field sensors, the readings have " + std::to_string(readings.sensor_count));
  if (started_) predict();
  started_ = true;

  bool usable = true;
  for (std::size_t s = 0; s < design_.sensor_count; ++s) {
    usable = usable && (readings.status[s] & kUnusableReading) == 0;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double b = readings.field_t[s][axis];
      usable = usable && std::isfinite(b);
      measurement_(static_cast<Eigen::Index>(3 * s + axis)) = b;
    }
  }
  used_measurement_ = usable;
  if (!usable) {
    ++skipped_updates_;
    innovation_.setZero();
    return command();
  }
  measurement_ -= design_.y0;
  if (!initialised_) initialise_from(measurement_);
  initialised_ = true;
  innovation_ = measurement_;
  innovation_.noalias() -= design_.c * estimate_;
  innovation_.noalias() -= design_.d_previous_duty * applied_;
  estimate_.noalias() += design_.kalman_gain * innovation_;
  return command();
}

PwmDuties MaggyControlLaw::update_full_state(const MagnetTruth& truth) {
  if (started_) predict();  // the coil currents
  started_ = true;
  initialised_ = true;
  used_measurement_ = true;
  innovation_.setZero();
  for (std::size_t i = 0; i < design_.mechanical_state_indices.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    estimate_(row) = truth.state[static_cast<std::size_t>(design_.mechanical_state_indices[i])] -
                     design_.x0(row);
  }
  return command();
}

// c_k = u0 − K [ξ̂; c_{k−1} − u0; …; c_{k−D} − u0] (+ the excitation), rounded and clamped;
// published D later.
PwmDuties MaggyControlLaw::command() {
  const Eigen::Index delay = static_cast<Eigen::Index>(publish_line_.size());
  feedback_state_.head(nc_) = estimate_.head(nc_);
  for (Eigen::Index j = 0; j < delay; ++j) {
    // Chain block j holds c_{k−1−j}: the line is oldest first.
    const PwmDuties& past = publish_line_[static_cast<std::size_t>(delay - 1 - j)];
    for (Eigen::Index s = 0; s < kCoilStates; ++s)
      feedback_state_(nc_ + kCoilStates * j + s) =
          past.duty[static_cast<std::size_t>(s)] - design_.u0(s);
  }
  const Eigen::VectorXd raw = design_.u0 - design_.lqr_gain * feedback_state_;

  PwmDuties command;
  if (!raw.allFinite()) {
    // Zero duties, flagged; the estimate starts over from the next usable reading.
    command.status = pwm_status::kNotFinite;
    estimate_.setZero();
    initialised_ = false;
  } else {
    for (Eigen::Index s = 0; s < kCoilStates; ++s) {
      const double rounded = std::round(raw(s) + excitation_[static_cast<std::size_t>(s)]);
      const double clamped = std::clamp(rounded, -design_.duty_limit, design_.duty_limit);
      if (clamped != rounded) command.status |= pwm_status::kClamped;
      command.duty[static_cast<std::size_t>(s)] = static_cast<std::int16_t>(clamped);
    }
  }

  publish_line_.push_back(command);
  const PwmDuties published = publish_line_.front();
  publish_line_.pop_front();
  for (Eigen::Index s = 0; s < kCoilStates; ++s)
    applied_(s) = published.duty[static_cast<std::size_t>(s)] - design_.u0(s);
  return published;
}

MaggyController::Ports MaggyController::declare_ports(PortList& ports, EstimatorMode mode,
                                                      bool ahead) {
  const Feedthrough feedthrough = ahead ? Feedthrough::kNone : Feedthrough::kDirect;
  Ports declared{ports.input<FieldReadings>(topics::kMaggyField, feedthrough), std::nullopt,
                 ports.output<PwmDuties>(topics::kMaggyPwm)};
  if (mode == EstimatorMode::kFullState)
    declared.truth_in = ports.input<MagnetTruth>(topics::kMaggyTruth, feedthrough);
  return declared;
}

MaggyController::MaggyController(const MaggyControllerConfig& config)
    : law_(config),
      excitation_(config.excitation),
      open_loop_(config.open_loop),
      ahead_(commands_ahead(config.open_loop, config.declared_delay_samples.value_or(
                                                  config.design.compute_delay_samples))),
      port_(declare_ports(mutable_ports(), config.mode, ahead_)) {
  if (open_loop_ && excitation_.amplitude_duty == 0.0)
    throw std::invalid_argument(
        "maggy controller: open loop publishes the excitation alone, and there is none");
  if (!open_loop_ && config.declared_delay_samples &&
      config.design.compute_delay_samples != *config.declared_delay_samples)
    throw std::invalid_argument("maggy controller: the design was made for compute_delay_samples " +
                                std::to_string(config.design.compute_delay_samples) +
                                ", the scenario declares " +
                                std::to_string(*config.declared_delay_samples) +
                                ": write it again with maglev-design --scenario THIS_SCENARIO");
}

PwmDuties MaggyController::update(const StepContext& ctx, const InputFrame& in) {
  const double designed_s = law_.design().sample_period_s;
  if (std::abs(ctx.period_s() - designed_s) > 1e-6 * designed_s)
    throw ModelError("maggy controller: designed for a " + std::to_string(designed_s * 1e6) +
                     " µs period, run at " + std::to_string(ctx.period_s() * 1e6) +
                     " µs: redesign with maglev-design --sample-rate-hz");
  if (excitation_.amplitude_duty != 0.0)
    law_.set_excitation(excitation_.at(static_cast<std::uint64_t>(ctx.time_ns / ctx.period_ns)));
  // Full-state mode is the one that declared the truth input.
  return port_.truth_in ? law_.update_full_state(in.get(*port_.truth_in))
                        : law_.update(in.get(port_.field_in));
}

void MaggyController::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  if (open_loop_) {
    const auto added = excitation_.at(static_cast<std::uint64_t>(ctx.time_ns / ctx.period_ns));
    PwmDuties duties;
    const double limit = law_.design().duty_limit;
    for (std::size_t s = 0; s < kSolenoids; ++s)
      duties.duty[s] = static_cast<std::int16_t>(std::clamp(std::round(added[s]), -limit, limit));
    out.set(port_.duty_out, duties);
  } else if (ahead_) {
    out.set(port_.duty_out, law_.next_published());
  } else {
    out.set(port_.duty_out, update(ctx, in));
  }
}

void MaggyController::advance(const StepContext& ctx, const InputFrame& in) {
  if (ahead_ && !open_loop_) update(ctx, in);
}

}  // namespace maglev::maggy_controller
