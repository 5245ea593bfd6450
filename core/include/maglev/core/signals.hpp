#pragma once
// The signals components exchange, in model terms (SI units, no DDS types). The runtime maps
// each one to its IDL type in idl/*.idl; adding a signal means adding it here, to the IDL and
// to the runtime's codec table.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

namespace maglev {

inline constexpr std::size_t kPoles = 4;  // bogie poles, and coils (one per pole)
using PoleArray = std::array<double, kPoles>;
using PoleFlags = std::array<std::uint32_t, kPoles>;

// Disturbances on the bogie: the f_dz, f_dα, f_dβ inputs of seed 000 Eq. (5), plus downward
// loads on single poles (mapped onto the three DOF by N, Eq. (9)).
struct BogieDisturbance {
  double force_z_n = 0.0;  // positive up
  double torque_alpha_nm = 0.0;
  double torque_beta_nm = 0.0;
  PoleArray pole_load_n{};  // positive down
};

// True state of the bogie and what the plant computes from it.
struct BogieTruth {
  double z_m = 0.0;        // centre gap
  double alpha_rad = 0.0;  // pitch
  double beta_rad = 0.0;   // roll
  double z_rate_m_s = 0.0;
  double alpha_rate_rad_s = 0.0;
  double beta_rate_rad_s = 0.0;
  PoleArray pole_gap_m{};    // seed 000 Eq. (10)
  PoleArray pole_force_n{};  // permanent-magnet force per pole
  PoleArray coil_force_n{};  // damping-coil force per pole
  BogieDisturbance disturbance;
};

namespace gap_status {
inline constexpr std::uint32_t kSaturatedLow = 1;   // true gap below the sensor's range
inline constexpr std::uint32_t kSaturatedHigh = 2;  // true gap above the sensor's range
inline constexpr std::uint32_t kDropout = 4;        // no fresh reading: last value held
}  // namespace gap_status

struct GapReadings {
  PoleArray gap_m{};
  PoleFlags status{};
};

struct CoilVoltages {
  PoleArray voltage_v{};
};

namespace coil_status {
inline constexpr std::uint32_t kSupplySaturated = 1;  // command exceeded the supply voltage
inline constexpr std::uint32_t kCurrentLimited = 2;   // current clipped at the driver's limit
}  // namespace coil_status

// Mean coil current over the step (what the plant holds while integrating) and the voltage
// actually applied after supply saturation.
struct CoilCurrents {
  PoleArray current_a{};
  PoleArray voltage_v{};
  PoleFlags status{};
};

// ---------------------------------------------------------------- the solenoid rig (seed 001)

inline constexpr std::size_t kSolenoids = 4;     // model order: 1 (+x), 2 (+y), 3 (−x), 4 (−y)
inline constexpr std::size_t kFieldSensors = 3;  // at most; the V2/V4 boards carry 3
using Vec3 = std::array<double, 3>;

// The levitating magnet's true state and what the plant computes from it.
struct MagnetTruth {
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
}  // namespace field_status

// 3-axis magnetic field readings, tesla (the rig bridge converts the firmware's mT).
struct FieldReadings {
  std::array<Vec3, kFieldSensors> field_t{};
  std::array<std::uint32_t, kFieldSensors> status{};
  std::uint32_t sensor_count = 0;
};

inline constexpr std::int16_t kPwmFullScale = 4096;  // signed 12-bit duty: −4096 … 4096

namespace pwm_status {
inline constexpr std::uint32_t kClamped = 1;    // a duty was outside ±4096 and was clamped
inline constexpr std::uint32_t kNotFinite = 2;  // NaN/inf command replaced by 0
inline constexpr std::uint32_t kSafeState = 4;  // zero duties: the safe state (stop, timeout)
}  // namespace pwm_status

// H-bridge PWM duties, in the model's solenoid order.
struct PwmDuties {
  std::array<std::int16_t, kSolenoids> duty{};
  std::uint32_t status = 0;
};

// Solenoid currents (mean over the step: what the plant holds), applied voltages, power drawn.
struct SolenoidCurrents {
  std::array<double, kSolenoids> current_a{};
  std::array<double, kSolenoids> voltage_v{};
  double power_w = 0.0;
  std::array<std::uint32_t, kSolenoids> status{};  // maglev::coil_status flags
};

using Signal = std::variant<BogieTruth, GapReadings, CoilVoltages, CoilCurrents, MagnetTruth,
                            FieldReadings, PwmDuties, SolenoidCurrents>;

namespace detail {
template <class T, class V>
struct VariantIndex;
template <class T, class... Ts>
struct VariantIndex<T, std::variant<Ts...>> {
  static constexpr std::size_t value = [] {
    constexpr bool matches[] = {std::is_same_v<T, Ts>...};
    for (std::size_t i = 0; i < sizeof...(Ts); ++i)
      if (matches[i]) return i;
    return sizeof...(Ts);
  }();
  static_assert(value < sizeof...(Ts), "type is not a maglev::Signal alternative");
};
}  // namespace detail

template <class T>
inline constexpr std::size_t kSignalIndex = detail::VariantIndex<T, Signal>::value;

// Human-readable name of a signal alternative (for error messages).
std::string_view signal_name(std::size_t signal_index);

}  // namespace maglev
