#pragma once
// Status flags every rig's models share: a driven coil's (the bogie's coil amplifier, Maggy's
// H-bridge, the ball's coil driver) and a gap sensor's (the bogie's, the ball's optical one).

#include <cstdint>

namespace maglev {

namespace gap_status {
inline constexpr std::uint32_t kSaturatedLow = 1;   // true gap below the sensor's range
inline constexpr std::uint32_t kSaturatedHigh = 2;  // true gap above the sensor's range
inline constexpr std::uint32_t kDropout = 4;        // no fresh reading: last value held

// A gap reading held to its sensor's range [low, high], flagging the end it hit in `status`.
inline double clamp_gap_to_range(double gap_m, double low_m, double high_m, std::uint32_t& status) {
  if (gap_m < low_m) {
    status |= kSaturatedLow;
    return low_m;
  }
  if (gap_m > high_m) {
    status |= kSaturatedHigh;
    return high_m;
  }
  return gap_m;
}

}  // namespace gap_status

namespace coil_status {
inline constexpr std::uint32_t kSupplySaturated = 1;  // command exceeded the supply voltage
inline constexpr std::uint32_t kCurrentLimited = 2;   // current clipped at the driver's limit
inline constexpr std::uint32_t kOpenCircuit = 4;      // coil fault: the circuit is open
inline constexpr std::uint32_t kShorted = 8;          // coil fault: the terminals are shorted
}  // namespace coil_status

}  // namespace maglev
