#pragma once
// The Maggy rig's serial protocol (V2.x PC interface firmware, Teensy 4.x, USB serial), as in
// ../shared/reference/maggy_rig.md. Pure: bytes in, bytes out, no I/O.
//
// PC → rig, one packet per command: '<', four little-endian int16 duties in the FIRMWARE's
// solenoid order (x+, x−, y+, y−), '>'. The firmware drops a packet of any other length.
// Rig → PC, every 5 samples (200 µs each) a burst of 5 records, unframed, no checksum:
//   uint32 timestamp (µs, wraps), 3 × float32 per sensor (x, y, z field, mT), 4 × int16 duties
//   as applied (firmware order): 24 bytes with one sensor, 48 with three.
// The model's solenoid order (core/signals.hpp) is 1 +x, 2 +y, 3 −x, 4 −y: map with
// to_firmware_order / to_model_order, never by hand.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace maglev::rig {

inline constexpr std::uint8_t kCommandStart = '<';
inline constexpr std::uint8_t kCommandEnd = '>';
inline constexpr std::size_t kCommandPayloadSize = 8;
inline constexpr std::size_t kCommandPacketSize = kCommandPayloadSize + 2;
inline constexpr std::size_t kRecordsPerBurst = 5;
inline constexpr std::uint32_t kSamplePeriodUs = 200;  // 5 kHz
inline constexpr std::int16_t kDutyFullScale = 4096;   // signed 12-bit PWM: −4096 … 4096
inline constexpr std::size_t kMaxSensors = 3;
inline constexpr double kTeslaPerMillitesla = 1e-3;  // the firmware speaks mT, the model T

// Four duties; which order they are in is in the name of the variable holding them.
using Duties = std::array<std::int16_t, 4>;

// Model order [+x, +y, −x, −y] → firmware order [x+, x−, y+, y−], and back.
constexpr Duties to_firmware_order(const Duties& model) {
  return {model[0], model[2], model[1], model[3]};
}
constexpr Duties to_model_order(const Duties& firmware) {
  return {firmware[0], firmware[2], firmware[1], firmware[3]};
}

constexpr std::size_t record_size(std::size_t sensor_count) {
  return 4 + 12 * sensor_count + 8;
}

struct RigRecord {
  std::uint32_t timestamp_us = 0;
  std::array<std::array<float, 3>, kMaxSensors> field_mt{};  // per sensor x, y, z
  Duties duties{};                                           // applied, firmware order
  std::uint32_t sensor_count = 0;
  bool operator==(const RigRecord&) const = default;
};

// Appends the record's wire bytes (record_size(record.sensor_count) of them).
void append_record(const RigRecord& record, std::vector<std::uint8_t>& out);
// Reads one record from exactly record_size(sensor_count) bytes; no plausibility checks.
RigRecord parse_record(std::span<const std::uint8_t> bytes, std::size_t sensor_count);

std::uint32_t read_u32_le(const std::uint8_t* bytes);
float read_f32_le(const std::uint8_t* bytes);
std::int16_t read_i16_le(const std::uint8_t* bytes);

using CommandPacket = std::array<std::uint8_t, kCommandPacketSize>;

// '<' + the four duties (firmware order) little-endian + '>'.
CommandPacket encode_command(const Duties& firmware_duties);

// The duties with every payload byte that equals a marker ('<' 0x3C, '>' 0x3E) moved one
// count towards zero (1/4096 of full scale). The reference leaves open whether the firmware
// frames a packet by its length or by scanning for '>'; a scanning parser would cut a packet
// whose payload holds a 0x3E and drop it (≈ 1.6 % of arbitrary commands). With no marker in
// the payload both parsers accept every packet. Within ±4096 only low bytes can collide.
Duties marker_safe(const Duties& duties);

// The firmware's side of the command link, for the emulator and the tests: scans for '<',
// takes the bytes up to the next '>', and accepts exactly 8 of them (anything else between
// the markers is dropped, as the reference says the firmware does; a second '<' restarts).
class CommandParser {
 public:
  using Handler = std::function<void(const Duties& firmware_duties)>;
  void feed(std::span<const std::uint8_t> bytes, const Handler& on_packet);
  std::uint64_t valid_packets() const { return valid_; }
  std::uint64_t malformed_packets() const { return malformed_; }

 private:
  bool in_packet_ = false;
  std::array<std::uint8_t, kCommandPayloadSize + 1> payload_{};
  std::size_t length_ = 0;
  std::uint64_t valid_ = 0;
  std::uint64_t malformed_ = 0;
};

}  // namespace maglev::rig
