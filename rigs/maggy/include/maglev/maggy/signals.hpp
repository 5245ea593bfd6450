#pragma once
// The signals of the solenoid-stabilised levitating magnet, Maggy (seed 001), in model terms
// (SI units, no DDS types). Their IDL types and codecs are registered by rigs/maggy.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "maglev/core/status_flags.hpp"

namespace maglev {

inline constexpr std::size_t kSolenoids = 4;     // model order: 1 (+x), 2 (+y), 3 (−x), 4 (−y)
inline constexpr std::size_t kFieldSensors = 3;  // at most; the V2/V4 boards carry 3
using Vec3 = std::array<double, 3>;

// The levitating magnet's true state and what the plant computes from it.
struct MagnetTruth {
  static constexpr std::string_view kSignalName = "MagnetTruth";
  std::array<double, 12> state{};  // [x, y, z, ψ, θ, φ, ẋ, ẏ, ż, ψ̇, θ̇, φ̇] (seed 001 Eq. 5), SI
  Vec3 force_n{};                  // magnetic force on the magnet (Eq. 11)
  Vec3 torque_nm{};                // magnetic torque (Eq. 13)
  std::array<double, kSolenoids> solenoid_current_a{};  // held over the step just integrated
  std::array<Vec3, kFieldSensors> field_t{};  // true field at the sensor positions, all sources
  std::uint32_t field_sensor_count = 0;
};

namespace field_status {
inline constexpr std::uint32_t kSaturated = 1;  // some axis beyond the sensor's range
inline constexpr std::uint32_t kDropout = 4;    // no fresh reading: last value held

// A reading that says something about this sample: neither held over nor clipped.
constexpr bool fresh(std::uint32_t status) {
  return (status & (kDropout | kSaturated)) == 0;
}
}  // namespace field_status

// 3-axis magnetic field readings, tesla (the rig bridge converts the firmware's mT).
struct FieldReadings {
  static constexpr std::string_view kSignalName = "FieldReadings";
  std::array<Vec3, kFieldSensors> field_t{};
  std::array<std::uint32_t, kFieldSensors> status{};
  std::uint32_t sensor_count = 0;
};

namespace shadow_status {
inline constexpr std::uint32_t kPulledBack = 1;  // the shadow's pose was pulled toward the rig's
inline constexpr std::uint32_t kReset = 2;       // it had left the model's range: restarted
// No prediction yet (the first sample, the first after a reset or after steps it missed): the
// pose is taken whole from this sample's readings, and the residuals are 0.
inline constexpr std::uint32_t kStarting = 4;
}  // namespace shadow_status

// A shadow plant's prediction of the field readings beside a run, and the residuals.
struct FieldPrediction {
  static constexpr std::string_view kSignalName = "FieldPrediction";
  std::array<Vec3, kFieldSensors> predicted_t{};  // before this step's pull-back
  // Measured − predicted (T); 0 where the reading has no fresh value (status below).
  std::array<Vec3, kFieldSensors> residual_t{};
  std::array<std::uint32_t, kFieldSensors> status{};  // the measured readings' field_status
  std::uint32_t sensor_count = 0;
  std::uint32_t flags = 0;  // shadow_status
  Vec3 position_m{};        // the shadow magnet's pose after this step's pull-back
  Vec3 euler_rad{};
};

inline constexpr std::int16_t kPwmFullScale = 4096;  // signed 12-bit duty: −4096 … 4096

namespace pwm_status {
inline constexpr std::uint32_t kClamped = 1;    // a duty was outside ±4096 and was clamped
inline constexpr std::uint32_t kNotFinite = 2;  // NaN/inf command replaced by 0
inline constexpr std::uint32_t kSafeState = 4;  // zero duties: the safe state (stop, timeout)
}  // namespace pwm_status

// H-bridge PWM duties, in the model's solenoid order.
struct PwmDuties {
  static constexpr std::string_view kSignalName = "PwmDuties";
  std::array<std::int16_t, kSolenoids> duty{};
  std::uint32_t status = 0;
};

// Solenoid currents (mean over the step: what the plant holds), applied voltages, power drawn.
struct SolenoidCurrents {
  static constexpr std::string_view kSignalName = "SolenoidCurrents";
  std::array<double, kSolenoids> current_a{};
  std::array<double, kSolenoids> voltage_v{};
  double power_w = 0.0;
  std::array<std::uint32_t, kSolenoids> status{};  // maglev::coil_status flags
};

}  // namespace maglev
