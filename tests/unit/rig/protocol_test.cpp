// The byte protocol: command packets, records, the solenoid order, the firmware's parser.
#include "maglev/rig/protocol.hpp"

#include <gtest/gtest.h>

#include "rig_stream.hpp"

namespace maglev::rig {
namespace {

TEST(Protocol, CommandPacketIsMarkersAroundFourLittleEndianInt16) {
  const CommandPacket packet = encode_command({0x0102, -2, 4096, -4096});
  const CommandPacket expected = {'<', 0x02, 0x01, 0xFE, 0xFF, 0x00, 0x10, 0x00, 0xF0, '>'};
  EXPECT_EQ(packet, expected);
  EXPECT_EQ(packet.size(), 10U);
}

TEST(Protocol, ModelOrderMapsToTheFirmwaresXPlusXMinusYPlusYMinus) {
  // Model: 1 +x, 2 +y, 3 −x, 4 −y. Firmware: x+, x−, y+, y−.
  const Duties model = {11, 22, 33, 44};
  const Duties firmware = to_firmware_order(model);
  EXPECT_EQ(firmware, (Duties{11, 33, 22, 44}));
  EXPECT_EQ(to_model_order(firmware), model);
}

TEST(Protocol, RecordSizesAndLayout) {
  EXPECT_EQ(record_size(1), 24U);
  EXPECT_EQ(record_size(3), 48U);
  RigRecord r;
  r.sensor_count = 1;
  r.timestamp_us = 0x11223344;
  r.field_mt[0] = {1.0F, -2.5F, 0.078125F};
  r.duties = {1, -1, 4096, -4096};
  std::vector<std::uint8_t> bytes;
  append_record(r, bytes);
  ASSERT_EQ(bytes.size(), 24U);
  EXPECT_EQ(bytes[0], 0x44);
  EXPECT_EQ(bytes[3], 0x11);
  EXPECT_EQ(read_f32_le(&bytes[4]), 1.0F);
  EXPECT_EQ(read_i16_le(&bytes[18]), -1);
  EXPECT_EQ(parse_record(bytes, 1), r);
  for (const std::size_t sensors : {1U, 3U}) {
    const auto records = testing::make_records(4, sensors, 123);
    const auto stream = testing::bytes_of(records, 0, 4);
    ASSERT_EQ(stream.size(), 4 * record_size(sensors));
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_EQ(parse_record({&stream[i * record_size(sensors)], record_size(sensors)}, sensors),
                records[i]);
  }
}

TEST(Protocol, MarkerSafeDutiesNeverCarryAMarkerByteAndMoveAtMostOneCount) {
  for (int d = -4096; d <= 4096; ++d) {
    const Duties safe = marker_safe({static_cast<std::int16_t>(d), 0, 0, 0});
    const CommandPacket packet = encode_command(safe);
    for (std::size_t i = 1; i + 1 < packet.size(); ++i) {
      ASSERT_NE(packet[i], kCommandStart) << d;
      ASSERT_NE(packet[i], kCommandEnd) << d;
    }
    ASSERT_LE(std::abs(safe[0] - d), 1) << d;
    ASSERT_LE(std::abs(safe[0]), std::abs(d)) << d;  // towards zero
  }
  EXPECT_EQ(marker_safe({62, 60, -194, -196}), (Duties{61, 59, -193, -195}));
}

TEST(Protocol, FirmwareParserAcceptsEightBytesBetweenMarkersAndDropsTheRest) {
  CommandParser parser;
  std::vector<Duties> got;
  const auto on = [&](const Duties& d) { got.push_back(d); };
  const CommandPacket good = encode_command({100, -200, 300, -400});
  parser.feed(good, on);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], (Duties{100, -200, 300, -400}));
  // Too short, too long, and garbage around: dropped; the next good one is found.
  const std::vector<std::uint8_t> noisy = {'x', '<', 1, 2, 3, '>', 0x55, '<', 1,
                                           2,   3,   4, 5, 6, 7,   8,    9,   '>'};
  parser.feed(noisy, on);
  parser.feed(good, on);
  EXPECT_EQ(got.size(), 2U);
  EXPECT_EQ(parser.valid_packets(), 2U);
  EXPECT_EQ(parser.malformed_packets(), 2U);
  // A packet cut short by a new '<' is dropped, the new one counts; split feeds work.
  const std::vector<std::uint8_t> cut = {'<', 1, 2, 3};
  parser.feed(cut, on);
  parser.feed(std::span(good).first(4), on);
  parser.feed(std::span(good).subspan(4), on);
  EXPECT_EQ(got.size(), 3U);
  EXPECT_EQ(parser.malformed_packets(), 3U);
  // A payload holding '>' is cut by this (scanning) parser: why the bridge sends marker-safe
  // duties.
  parser.feed(encode_command({0x3E, 0, 0, 0}), on);
  EXPECT_EQ(got.size(), 3U);
  parser.feed(encode_command(marker_safe({0x3E, 0, 0, 0})), on);
  EXPECT_EQ(got.size(), 4U);
}

}  // namespace
}  // namespace maglev::rig
