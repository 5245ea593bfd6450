#include "maglev/core/signals.hpp"

namespace maglev {

std::string_view signal_name(std::size_t signal_index) {
  static constexpr std::string_view kNames[] = {"BogieTruth",   "GapReadings",     "CoilVoltages",
                                                "CoilCurrents", "MagnetTruth",     "FieldReadings",
                                                "PwmDuties",    "SolenoidCurrents"};
  static_assert(std::size(kNames) == std::variant_size_v<Signal>);
  return signal_index < std::size(kNames) ? kNames[signal_index] : "unknown";
}

}  // namespace maglev
