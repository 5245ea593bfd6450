#pragma once
// The solenoid rig behind its serial line, for rehearsals and tests: the V2.x PC interface
// firmware's byte protocol (services/rig/protocol.hpp) in front of the simulated rig — the
// magnet plant (MaggyPlant: MaggyModel, RK4 one step per sample), the three field sensors
// (FieldSensorArray, noise on by default) and the four H-bridges (HBridgeAmplifier).
// Pure: no clock and no I/O; maglev-rig-emulator (app/main.cpp) paces it at 5 kHz on a
// pseudo-terminal.
//
// Per 200 µs sample k, as the firmware does:
//   1. the duties are the latest valid packet's (dropped packets change nothing), or zeros
//      once no valid packet came for the watchdog's 1 s;
//   2. record k: timestamp, the sensors' reading of the field (the solenoids' part from the
//      currents held over sample k − 1, as the simulated plant publishes it), the duties;
//   3. the H-bridges apply the duties over [t_k, t_k + 200 µs) and the magnet moves.
// Every 5 samples the last 5 records form one burst.
//
// The magnet starts HELD at its offset from the equilibrium (a hand, or the lifting jig) and
// is released by the first valid non-zero command; it DROPS when it touches the base or
// leaves the rig (it then lies where it fell, and the stream goes on).

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "maglev/core/rng.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/rig/protocol.hpp"

namespace maglev::maggy {
class MaggyPlant;
}  // namespace maglev::maggy
namespace maglev::field_sensors {
class FieldSensorArray;
}
namespace maglev::hbridge {
class HBridgeAmplifier;
}

namespace maglev::rig_emulator {

// Where the emulated rig differs from the model (maglev-rig-emulator --physics FILE): a "rig"
// whose truth is not the controller's model, for the shadow plant and calibration (issue 15).
// Unset: the parameter set's value.
struct EmulatorPhysics {
  std::optional<double> polarisation_t;  // the levitating magnet's J
  std::optional<double> magnet_mass_kg;
  std::array<Vec3, kFieldSensors> sensor_offset_t{};  // added to each sensor's reading
  std::array<double, kFieldSensors> sensor_gain{1.0, 1.0, 1.0};
  std::optional<double> coil_resistance_ohm;  // every solenoid's R
  std::optional<double> coil_inductance_h;    // every solenoid's L
  // Every solenoid's radius × this in the field model (the rig's own code fits one such factor
  // for the thin-loop model's effective radius): the coils' field at the sensors and on the magnet.
  std::optional<double> solenoid_radius_factor;
};

// Reads a JSON file {"polarisation_t": 0.97, "magnet_mass_kg": 0.077, "sensor_offset_t":
// [[0, 0, 2e-4], …], "sensor_gain": [1, 1, 1.02], "coil_resistance_ohm": 4.4,
// "coil_inductance_h": 0.0075, "solenoid_radius_factor": 1.05} (every key optional); throws
// std::invalid_argument naming the file and the field.
EmulatorPhysics load_physics(const std::string& path);
nlohmann::json to_json(const EmulatorPhysics& physics);

struct EmulatorOptions {
  std::string parameter_set = "V2";  // V2 | V4 (both boards carry 3 sensors)
  bool accurate_model = false;       // current sheets instead of thin loops
  std::uint32_t sensor_count = 3;    // records carry the first 1 or all 3 sensors
  double noise_std_t = 1e-4;         // per axis (0.1 mT, the sensors' estimate); 0: off
  std::uint64_t seed = 1;
  std::array<double, 12> initial_offset{};    // held here, from the equilibrium, until released
  std::uint32_t timestamp_start_us = 0;       // the firmware's micros() at the first sample
  std::int64_t watchdog_ns = 1'000'000'000;   // the firmware's: zeros after 1 s without a command
  std::optional<std::int64_t> release_at_ns;  // release at this time instead of on a command
  EmulatorPhysics physics;
  // False: the magnet is off the rig (a calibration run of the sensors: README "Model against
  // rig"). The sensors read the base's and the coils' field alone; nothing is released.
  bool magnet_on_rig = true;
};

struct EmulatorTruth {
  double t_s = 0.0;
  std::array<double, 12> state{};
  rig::Duties model_duties{};
  bool released = false;
  bool dropped = false;
};

class RigEmulator {
 public:
  explicit RigEmulator(const EmulatorOptions& options);
  ~RigEmulator();
  RigEmulator(const RigEmulator&) = delete;
  RigEmulator& operator=(const RigEmulator&) = delete;

  // Bytes from the PC; `wall_ns` (any monotonic clock) stamps the packets found in them.
  void receive(std::span<const std::uint8_t> bytes, std::int64_t wall_ns);
  // One sample. Returns the burst when this sample completed one (every 5th), else empty.
  std::vector<std::uint8_t> step();

  std::uint64_t samples() const { return sample_; }
  std::int64_t time_ns() const { return static_cast<std::int64_t>(sample_) * kSampleNs; }
  const EmulatorTruth& truth() const { return truth_; }
  // The record of the last sample (what the next burst will carry).
  const rig::RigRecord& last_record() const { return last_record_; }
  double equilibrium_z_m() const { return equilibrium_z_m_; }
  bool released() const { return released_; }
  bool dropped() const { return dropped_at_ns_.has_value(); }
  std::uint64_t valid_packets() const { return parser_.valid_packets(); }
  std::uint64_t malformed_packets() const { return parser_.malformed_packets(); }
  // The end-of-run account (docs: README "Attaching the rig"): packets, watchdog, release,
  // drop, and the magnet while it was under control.
  nlohmann::json report() const;

  static constexpr std::int64_t kSampleNs = 200'000;

 private:
  void on_packet(const rig::Duties& firmware, std::int64_t wall_ns);
  void account_control(const std::array<double, 12>& state);

  EmulatorOptions options_;
  std::unique_ptr<maggy::MaggyPlant> plant_;
  std::unique_ptr<field_sensors::FieldSensorArray> sensors_;
  std::unique_ptr<hbridge::HBridgeAmplifier> amplifier_;
  std::array<double, kSolenoids> held_currents_a_{};  // the coils' mean over the last sample
  double equilibrium_z_m_ = 0.0;
  rig::CommandParser parser_;
  rig::Duties firmware_duties_{};  // what the H-bridges apply
  std::uint64_t sample_ = 0;
  std::int64_t last_valid_packet_ns_ = 0;  // emulator time (samples), for the watchdog
  bool have_packet_ = false;
  bool watchdog_tripped_ = false;
  std::uint64_t watchdog_trips_ = 0;
  bool released_ = false;
  std::optional<std::int64_t> released_at_ns_;
  std::optional<std::int64_t> dropped_at_ns_;
  std::string drop_reason_;
  std::vector<std::uint8_t> pending_;
  EmulatorTruth truth_;
  rig::RigRecord last_record_;
  std::uint64_t records_ = 0;

  // Packet timing (wall clock of receive()): the first zero command after non-zero ones.
  std::optional<std::int64_t> last_nonzero_packet_wall_ns_;
  std::optional<std::int64_t> first_zero_after_nonzero_wall_ns_;
  std::optional<double> first_zero_after_nonzero_gap_ms_;
  std::uint64_t zero_packets_ = 0;

  // The magnet under control: from release until the duties first become all zero.
  struct Control {
    bool active = false;
    bool ended = false;
    std::int64_t end_ns = 0;
    std::string end_reason;
    std::uint64_t samples = 0;
    double peak_lateral_m = 0.0;
    double peak_height_error_m = 0.0;
    double peak_tilt_rad = 0.0;
    double final_lateral_m = 0.0;
    std::deque<double> recent_lateral_sq;  // the last 0.5 s
  } control_;
};

// What real USB serial hardware does to the rig → PC stream, applied to each burst: lost
// bytes, extra (garbage) bytes, and stalls (no output for a while; the records of the stall
// are lost, as when the host does not poll and the device's buffer overflows).
struct ImpairmentOptions {
  double drop_probability = 0.0;     // per byte
  double garbage_probability = 0.0;  // per burst: 1..garbage_max_bytes random bytes inserted
  std::uint32_t garbage_max_bytes = 8;
  std::int64_t stall_ns = 0;        // stall length
  std::int64_t stall_every_ns = 0;  // one stall this often (0: never)
  std::uint64_t seed = 7;
};

class Impairments {
 public:
  explicit Impairments(const ImpairmentOptions& options);
  // The bytes to send for a burst produced at emulator time `now_ns`.
  std::vector<std::uint8_t> apply(std::vector<std::uint8_t> burst, std::int64_t now_ns);
  nlohmann::json report() const;

 private:
  ImpairmentOptions options_;
  Random random_;
  std::uint64_t bytes_dropped_ = 0;
  std::uint64_t garbage_bytes_ = 0;
  std::uint64_t garbage_bursts_ = 0;
  std::uint64_t stalls_ = 0;
  std::uint64_t bursts_lost_to_stalls_ = 0;
  std::int64_t last_stall_window_ = -1;
};

}  // namespace maglev::rig_emulator
