#pragma once
// Which records end the rig's bursts. The firmware sends 5 records at a time, so the last
// record of a burst is the freshest the host will have for the next millisecond. The bridge
// makes those records the steps that are multiples of 5, so a controller running every 5
// steps (1 kHz) always works on the freshest sample and commands once per burst.
//
// Observed from the stream: the sample index (mod 5) of the last record of each read from the
// port (USB delivers a burst in one transfer). The phase is the most frequent one, once it has
// been seen often enough to be clear.

#include <array>
#include <cstdint>
#include <optional>

#include "maglev/rig/protocol.hpp"

namespace maglev::rig {

class BurstPhase {
 public:
  // `sample` counts the rig's samples (any origin, unwrapped).
  void observe_read_end(std::uint64_t sample);
  // sample mod 5 of the bursts' last records: seen at least 10 times and in >= 60 % of reads.
  std::optional<std::uint32_t> phase() const;
  std::uint64_t observations() const { return total_; }

 private:
  std::array<std::uint64_t, kRecordsPerBurst> counts_{};
  std::uint64_t total_ = 0;
};

}  // namespace maglev::rig
