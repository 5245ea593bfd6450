#include "maglev/maggy_controller/excitation.hpp"

#include "maglev/core/rng.hpp"

namespace maglev::maggy_controller {

std::array<double, kSolenoids> PrbsExcitation::at(std::uint64_t sample) const {
  std::array<double, kSolenoids> added{};
  if (!active_at(sample)) return added;
  const std::uint64_t block = (sample - start_sample) / (hold_samples == 0 ? 1 : hold_samples);
  for (std::size_t s = 0; s < kSolenoids; ++s) {
    // One bit per (solenoid, block), from the seed's hash: no state to replay.
    const std::uint64_t bits = derive_seed(seed, "prbs", block * kSolenoids + s);
    added[s] = (bits >> 63) != 0 ? amplitude_duty : -amplitude_duty;
  }
  return added;
}

}  // namespace maglev::maggy_controller
