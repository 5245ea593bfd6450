#include "maglev/plant/disturbance_schedule.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace maglev::plant {
namespace {

constexpr double kSecondsPerNs = 1e-9;

// Value of one event's waveform at t (integer-ns edges, see disturbance_schedule.hpp).
double waveform_value(const DisturbanceEvent& e, std::int64_t t_ns) {
  if (t_ns < e.start_ns) return 0.0;
  const std::int64_t since_start_ns = t_ns - e.start_ns;
  switch (e.shape) {
    case WaveShape::kStep:
      return e.amplitude;
    case WaveShape::kPulse:
      return since_start_ns < e.duration_ns ? e.amplitude : 0.0;
    case WaveShape::kRamp:
      if (since_start_ns >= e.duration_ns) return e.amplitude;  // also a zero-length ramp
      return e.amplitude * static_cast<double>(since_start_ns) / static_cast<double>(e.duration_ns);
    case WaveShape::kSine:
      if (e.duration_ns > 0 && since_start_ns >= e.duration_ns) return 0.0;
      return e.amplitude * std::sin(2.0 * std::numbers::pi * e.frequency_hz *
                                        static_cast<double>(since_start_ns) * kSecondsPerNs +
                                    e.phase_rad);
  }
  return 0.0;
}

void validate(const DisturbanceEvent& e, std::size_t index) {
  const std::string where = "disturbance event " + std::to_string(index) + ": ";
  if (e.target == DisturbanceTarget::kPoleLoad &&
      (e.pole < 0 || e.pole >= static_cast<int>(kPoles)))
    throw std::invalid_argument(where + "pole must be 0..3, got " + std::to_string(e.pole));
  if (e.duration_ns < 0)
    throw std::invalid_argument(where + "duration_ns must be >= 0, got " +
                                std::to_string(e.duration_ns));
  if (!std::isfinite(e.amplitude) || !std::isfinite(e.frequency_hz) || !std::isfinite(e.phase_rad))
    throw std::invalid_argument(where + "amplitude, frequency and phase must be finite");
}

}  // namespace

DisturbanceSchedule::DisturbanceSchedule(std::vector<DisturbanceEvent> events)
    : events_(std::move(events)) {
  for (std::size_t i = 0; i < events_.size(); ++i) validate(events_[i], i);
}

BogieDisturbance DisturbanceSchedule::at(std::int64_t t_ns) const {
  BogieDisturbance sum;
  for (const DisturbanceEvent& e : events_) {
    const double value = waveform_value(e, t_ns);
    switch (e.target) {
      case DisturbanceTarget::kForceZ:
        sum.force_z_n += value;
        break;
      case DisturbanceTarget::kTorqueAlpha:
        sum.torque_alpha_nm += value;
        break;
      case DisturbanceTarget::kTorqueBeta:
        sum.torque_beta_nm += value;
        break;
      case DisturbanceTarget::kPoleLoad:
        sum.pole_load_n[static_cast<std::size_t>(e.pole)] += value;
        break;
    }
  }
  return sum;
}

}  // namespace maglev::plant
