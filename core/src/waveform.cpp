#include "maglev/core/waveform.hpp"

#include <cmath>
#include <numbers>

namespace maglev {

double waveform_value(const Waveform& e, std::int64_t t_ns) {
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
                                        static_cast<double>(since_start_ns) * 1e-9 +
                                    e.phase_rad);
  }
  return 0.0;
}

}  // namespace maglev
