#pragma once
// An identification run's excitation (issue 15): a pseudo-random binary sequence added to every
// solenoid's duty on top of the hover controller, ± amplitude, each solenoid its own sequence,
// each value held for hold_samples controller samples, within [start_sample, end_sample). A
// function of the sample index and the seed alone, so fused and distributed runs add the same
// values whatever the scheduling. The controller's estimator sees the duty it published, the
// excitation included.

#include <array>
#include <cstdint>
#include <limits>

#include "maglev/maggy/signals.hpp"

namespace maglev::maggy_controller {

// The most a shipped excitation may add: 10 % of the firmware's ±4096 full scale.
inline constexpr double kMaxExcitationDuty = 409.0;

struct PrbsExcitation {
  double amplitude_duty = 0.0;  // 0: none
  std::uint32_t hold_samples = 1;
  std::uint64_t start_sample = 0;
  std::uint64_t end_sample = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t seed = 0;

  bool active_at(std::uint64_t sample) const {
    return amplitude_duty != 0.0 && sample >= start_sample && sample < end_sample;
  }
  // The duty counts to add at controller sample `sample` (zeros outside the window).
  std::array<double, kSolenoids> at(std::uint64_t sample) const;
};

}  // namespace maglev::maggy_controller
