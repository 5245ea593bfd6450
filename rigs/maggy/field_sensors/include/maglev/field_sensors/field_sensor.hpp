#pragma once
// One 3-axis Hall field sensor (Infineon TLE493D class): the true field passes through
// drift, bias, white noise, range limits, quantisation, latency and dropouts, in that order,
// like the bogie's gap sensor (rigs/bogie/sensors/include/maglev/sensors/gap_sensor.hpp). Every
// random draw comes from the sensor's own seeded generator, so a reading depends only on the seed
// and the call count.
//
// Defaults (docs/maggy-control.md, "Sensor defaults"):
// * range ±160 mT per axis: DATASHEET (TLE493D-A2B6/W2B6/P2B6 "3D magnetic flux density
//   sensing of ±160 mT", the full range; ±100 mT short range is a configuration option).
// * 12 bits per axis: DATASHEET ("12-bit data resolution for each measurement direction").
//   Spreading the 4096 codes over exactly ±160 mT (LSB 78.1 µT) is an IDEALISATION: the
//   datasheet's finest resolution is 65 µT/LSB (doubled sensitivity); its full-range
//   sensitivity (about 7.7 LSB/mT, 0.13 mT/LSB, not checked here) is coarser. Set lsb_t to
//   model a particular configuration.
// * white noise 0.1 mT RMS per axis: ESTIMATE (a working figure for this sensor class; the
//   datasheet's noise table was not checked here).
// * bias, drift, latency, dropouts: 0 by default (ESTIMATES to be set per scenario), as for
//   the gap sensors.

#include <array>
#include <cstdint>
#include <deque>

#include "maglev/core/rng.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::field_sensors {

struct FieldSensorParameters {
  double range_t = 0.160;               // |reading| <= range per axis (saturates, flagged)
  int quantization_bits = 12;           // 0: none; else 2^bits signed codes over ±range
  double lsb_t = 0.0;                   // > 0: this step instead of 2·range/2^bits
  double noise_std_t = 1.0e-4;          // white Gaussian noise per axis, standard deviation
  Vec3 bias_t{};                        // constant offset per axis
  double gain = 1.0;                    // sensitivity: reading = gain · field + offset + …
  double drift_std_t_per_sqrt_s = 0.0;  // random walk per axis: std of the drift after 1 s
  std::uint32_t latency_samples = 0;    // reading delayed by this many sensor periods
  double dropout_probability = 0.0;     // per sample: no fresh reading, last value held
};

// The quantisation step of a configuration (tesla); 0 when not quantised.
double quantisation_step_t(const FieldSensorParameters& params);

// Throws std::invalid_argument naming the first parameter that is not usable.
void validate(const FieldSensorParameters& params);

struct FieldSample {
  Vec3 field_t{};
  std::uint32_t status = 0;  // maglev::field_status flags
};

class FieldSensor {
 public:
  FieldSensor(FieldSensorParameters params, std::uint64_t seed);
  // One reading of `true_field_t`; `period_s` is the time since the previous reading.
  FieldSample sample(const Vec3& true_field_t, double period_s);
  const FieldSensorParameters& parameters() const { return params_; }

 private:
  FieldSensorParameters params_;
  double lsb_t_ = 0.0;
  Random random_;
  Vec3 drift_t_{};
  std::deque<FieldSample> pipeline_;  // latency line
  FieldSample last_delivered_;
  bool has_delivered_ = false;
};

}  // namespace maglev::field_sensors
