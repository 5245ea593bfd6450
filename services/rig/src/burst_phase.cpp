#include "maglev/rig/burst_phase.hpp"

#include <algorithm>

namespace maglev::rig {

void BurstPhase::observe_read_end(std::uint64_t sample) {
  ++counts_[sample % kRecordsPerBurst];
  ++total_;
}

std::optional<std::uint32_t> BurstPhase::phase() const {
  const auto best = std::max_element(counts_.begin(), counts_.end());
  if (*best < 10 || 10 * *best < 6 * total_) return std::nullopt;
  return static_cast<std::uint32_t>(best - counts_.begin());
}

}  // namespace maglev::rig
