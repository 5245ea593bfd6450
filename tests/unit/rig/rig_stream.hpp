#pragma once
// Test streams of rig records: what the firmware would send (timestamps every 200 µs from a
// chosen start, 12-bit field readings, duties within ±4096), in bursts of 5.

#include <cstdint>
#include <vector>

#include "maglev/core/rng.hpp"
#include "maglev/rig/protocol.hpp"

namespace maglev::rig::testing {

inline std::vector<RigRecord> make_records(std::size_t count, std::size_t sensors,
                                           std::uint32_t start_us, std::uint64_t seed = 1) {
  Random random(seed);
  std::vector<RigRecord> records(count);
  for (std::size_t i = 0; i < count; ++i) {
    RigRecord& r = records[i];
    r.sensor_count = static_cast<std::uint32_t>(sensors);
    r.timestamp_us = start_us + static_cast<std::uint32_t>(i * kSamplePeriodUs);
    for (std::size_t s = 0; s < sensors; ++s)
      for (float& v : r.field_mt[s]) {
        // Codes of 0.078125 mT (12 bits over ±160 mT), never exactly 0 (see the flips below).
        const auto code = 1 + static_cast<int>(random.uniform() * 800.0);
        v = static_cast<float>((random.uniform() < 0.5 ? -code : code) * 0.078125);
      }
    for (std::int16_t& d : r.duties)
      d = static_cast<std::int16_t>(static_cast<int>(random.uniform() * 8193.0) - 4096);
  }
  return records;
}

inline std::vector<std::uint8_t> bytes_of(const std::vector<RigRecord>& records, std::size_t from,
                                          std::size_t to) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = from; i < to; ++i) append_record(records[i], out);
  return out;
}

}  // namespace maglev::rig::testing
