#include "maglev/rig/protocol.hpp"

#include <bit>
#include <stdexcept>
#include <string>

namespace maglev::rig {

namespace {

void append_u32_le(std::uint32_t value, std::vector<std::uint8_t>& out) {
  for (int shift = 0; shift < 32; shift += 8)
    out.push_back(static_cast<std::uint8_t>(value >> shift));
}

void append_i16_le(std::int16_t value, std::vector<std::uint8_t>& out) {
  const auto bits = static_cast<std::uint16_t>(value);
  out.push_back(static_cast<std::uint8_t>(bits & 0xFFu));
  out.push_back(static_cast<std::uint8_t>(bits >> 8));
}

bool is_marker(std::uint8_t byte) {
  return byte == kCommandStart || byte == kCommandEnd;
}

}  // namespace

std::uint32_t read_u32_le(const std::uint8_t* bytes) {
  return static_cast<std::uint32_t>(bytes[0]) | (static_cast<std::uint32_t>(bytes[1]) << 8) |
         (static_cast<std::uint32_t>(bytes[2]) << 16) |
         (static_cast<std::uint32_t>(bytes[3]) << 24);
}

float read_f32_le(const std::uint8_t* bytes) {
  return std::bit_cast<float>(read_u32_le(bytes));
}

std::int16_t read_i16_le(const std::uint8_t* bytes) {
  const auto bits = static_cast<std::uint16_t>(static_cast<unsigned>(bytes[0]) |
                                               (static_cast<unsigned>(bytes[1]) << 8));
  return static_cast<std::int16_t>(bits);
}

void append_record(const RigRecord& record, std::vector<std::uint8_t>& out) {
  if (record.sensor_count < 1 || record.sensor_count > kMaxSensors)
    throw std::invalid_argument("rig record: sensor count must be 1..3, got " +
                                std::to_string(record.sensor_count));
  append_u32_le(record.timestamp_us, out);
  for (std::size_t s = 0; s < record.sensor_count; ++s)
    for (const float value : record.field_mt[s])
      append_u32_le(std::bit_cast<std::uint32_t>(value), out);
  for (const std::int16_t duty : record.duties) append_i16_le(duty, out);
}

RigRecord parse_record(std::span<const std::uint8_t> bytes, std::size_t sensor_count) {
  if (sensor_count < 1 || sensor_count > kMaxSensors || bytes.size() != record_size(sensor_count))
    throw std::invalid_argument(
        "rig record: expected " + std::to_string(record_size(sensor_count)) + " bytes for " +
        std::to_string(sensor_count) + " sensors, got " + std::to_string(bytes.size()));
  RigRecord record;
  record.sensor_count = static_cast<std::uint32_t>(sensor_count);
  const std::uint8_t* p = bytes.data();
  record.timestamp_us = read_u32_le(p);
  p += 4;
  for (std::size_t s = 0; s < sensor_count; ++s)
    for (float& value : record.field_mt[s]) {
      value = read_f32_le(p);
      p += 4;
    }
  for (std::int16_t& duty : record.duties) {
    duty = read_i16_le(p);
    p += 2;
  }
  return record;
}

CommandPacket encode_command(const Duties& firmware_duties) {
  CommandPacket packet{};
  packet[0] = kCommandStart;
  for (std::size_t i = 0; i < firmware_duties.size(); ++i) {
    const auto bits = static_cast<std::uint16_t>(firmware_duties[i]);
    packet[1 + 2 * i] = static_cast<std::uint8_t>(bits & 0xFFu);
    packet[2 + 2 * i] = static_cast<std::uint8_t>(bits >> 8);
  }
  packet[kCommandPacketSize - 1] = kCommandEnd;
  return packet;
}

Duties marker_safe(const Duties& duties) {
  Duties safe = duties;
  for (std::int16_t& duty : safe) {
    const auto bits = static_cast<std::uint16_t>(duty);
    if (!is_marker(static_cast<std::uint8_t>(bits & 0xFFu))) continue;
    // 0x3C → 0x3B and 0x3E → 0x3D (positive), 0x..3C → 0x..3D, 0x..3E → 0x..3F (negative):
    // never another marker, never a carry into the high byte.
    duty = static_cast<std::int16_t>(duty > 0 ? duty - 1 : duty + 1);
  }
  return safe;
}

void CommandParser::feed(std::span<const std::uint8_t> bytes, const Handler& on_packet) {
  for (const std::uint8_t byte : bytes) {
    if (!in_packet_) {
      if (byte == kCommandStart) {
        in_packet_ = true;
        length_ = 0;
      }
      continue;  // bytes outside a packet are ignored
    }
    if (byte == kCommandEnd) {
      in_packet_ = false;
      if (length_ != kCommandPayloadSize) {
        ++malformed_;
        continue;
      }
      ++valid_;
      Duties duties{};
      for (std::size_t i = 0; i < duties.size(); ++i) duties[i] = read_i16_le(&payload_[2 * i]);
      on_packet(duties);
    } else if (byte == kCommandStart) {
      ++malformed_;  // a new packet began before this one ended
      length_ = 0;
    } else if (length_ == kCommandPayloadSize) {
      ++malformed_;  // too long: drop it and wait for the next '<'
      in_packet_ = false;
    } else {
      payload_[length_++] = byte;
    }
  }
}

}  // namespace maglev::rig
