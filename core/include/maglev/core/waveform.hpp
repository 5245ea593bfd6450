#pragma once
// A disturbance waveform as scenario data: step, pulse, ramp or sine, with integer-ns edges so
// that they fall exactly on step boundaries. Plants sum the waveforms their schedules hold.

#include <cstdint>

namespace maglev {

enum class WaveShape {
  kStep,   // amplitude from start on
  kPulse,  // amplitude during [start, start + duration)
  kRamp,   // 0 before start, linear to amplitude over duration, amplitude after
  kSine,   // amplitude·sin(2π f (t − start) + phase) from start, for duration (0: no end)
};

struct Waveform {
  WaveShape shape = WaveShape::kStep;
  std::int64_t start_ns = 0;
  std::int64_t duration_ns = 0;
  double amplitude = 0.0;
  double frequency_hz = 0.0;  // kSine
  double phase_rad = 0.0;     // kSine
};

// The waveform's value at t.
double waveform_value(const Waveform& wave, std::int64_t t_ns);

}  // namespace maglev
