// The rig emulator speaks the firmware's protocol: bursts of 5 records every 5 samples, the
// duties of the latest valid packet, malformed packets dropped, the 1 s watchdog; the magnet
// is held until the first non-zero command and falls without control. And the bridge's
// decoder reads what it sends, impairments included.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "maglev/maggy/field_sources.hpp"
#include "maglev/maggy/maggy_parameters.hpp"
#include "maglev/rig/record_decoder.hpp"
#include "maglev/rig_emulator/rig_emulator.hpp"

namespace maglev::rig_emulator {
namespace {

using rig::Duties;

std::vector<rig::RigRecord> parse_burst(const std::vector<std::uint8_t>& burst,
                                        std::size_t sensors) {
  const std::size_t size = rig::record_size(sensors);
  std::vector<rig::RigRecord> out;
  for (std::size_t at = 0; at + size <= burst.size(); at += size)
    out.push_back(rig::parse_record({&burst[at], size}, sensors));
  return out;
}

TEST(RigEmulator, BurstsOfFiveRecordsEveryFiveSamples) {
  for (const std::uint32_t sensors : {1U, 3U}) {
    EmulatorOptions options;
    options.sensor_count = sensors;
    options.timestamp_start_us = 0xFFFFFFFFu - 500;
    RigEmulator emulator(options);
    std::vector<rig::RigRecord> records;
    for (int k = 0; k < 20; ++k) {
      const auto burst = emulator.step();
      if ((k + 1) % 5 != 0) {
        EXPECT_TRUE(burst.empty());
        continue;
      }
      ASSERT_EQ(burst.size(), 5 * rig::record_size(sensors));
      for (const auto& r : parse_burst(burst, sensors)) records.push_back(r);
    }
    ASSERT_EQ(records.size(), 20U);
    for (std::size_t i = 1; i < records.size(); ++i)
      EXPECT_EQ(records[i].timestamp_us - records[i - 1].timestamp_us,
                200U);  // across the wrap too
    // The magnet at rest above the base: the centre sensor reads a few mT, in mT.
    EXPECT_GT(std::abs(records[0].field_mt[0][2]), 0.5F);
    EXPECT_LT(std::abs(records[0].field_mt[0][2]), 50.0F);
  }
}

TEST(RigEmulator, AppliesTheLatestValidPacketAtTheNextSampleAndDropsMalformedOnes) {
  EmulatorOptions options;
  options.noise_std_t = 0.0;
  RigEmulator emulator(options);
  const Duties firmware = {100, -100, 50, -50};
  emulator.receive(rig::encode_command(firmware), 0);
  const std::vector<std::uint8_t> malformed = {'<', 1, 2, 3, '>'};
  emulator.receive(malformed, 0);
  std::vector<std::uint8_t> burst;
  for (int k = 0; k < 5; ++k) burst = emulator.step();
  const auto records = parse_burst(burst, 3);
  EXPECT_EQ(records[0].duties, firmware);
  EXPECT_EQ(emulator.valid_packets(), 1U);
  EXPECT_EQ(emulator.malformed_packets(), 1U);
  EXPECT_TRUE(emulator.released());
  EXPECT_EQ(emulator.truth().model_duties, rig::to_model_order(firmware));
}

TEST(RigEmulator, FirmwareWatchdogZeroesTheDutiesAfterOneSecond) {
  EmulatorOptions options;
  options.watchdog_ns = 10'000'000;  // 10 ms here, to keep the test short
  RigEmulator emulator(options);
  emulator.receive(rig::encode_command({200, 200, 200, 200}), 0);
  std::vector<rig::RigRecord> records;
  for (int k = 0; k < 100; ++k)
    for (const auto& r : parse_burst(emulator.step(), 3)) records.push_back(r);
  EXPECT_EQ(records[49].duties, (Duties{200, 200, 200, 200}));  // 9.8 ms after the packet
  EXPECT_EQ(records[50].duties, Duties{});                      // 10 ms
  EXPECT_EQ(emulator.report()["watchdog_trips"], 1);
  EXPECT_EQ(emulator.report()["control"]["end_reason"], "firmware watchdog");
}

TEST(RigEmulator, AQuietLinkAfterZeroDutiesIsNotAWatchdogTrip) {
  EmulatorOptions options;
  options.watchdog_ns = 10'000'000;
  RigEmulator emulator(options);
  emulator.receive(rig::encode_command({200, 200, 200, 200}), 0);
  for (int k = 0; k < 10; ++k) emulator.step();
  emulator.receive(rig::encode_command({0, 0, 0, 0}), 0);  // the bridge zeroed, then went
  for (int k = 0; k < 100; ++k) emulator.step();
  EXPECT_EQ(emulator.report()["watchdog_trips"], 0);
  EXPECT_EQ(emulator.report()["control"]["end_reason"], "zero command");
}

TEST(RigEmulator, HeldUntilTheFirstNonZeroCommandThenFallsWithoutControl) {
  EmulatorOptions options;
  options.initial_offset[0] = 1e-3;
  RigEmulator emulator(options);
  for (int k = 0; k < 500; ++k) emulator.step();
  emulator.receive(rig::encode_command({}), 1);  // zeros do not release it
  for (int k = 0; k < 500; ++k) emulator.step();
  EXPECT_FALSE(emulator.released());
  EXPECT_DOUBLE_EQ(emulator.truth().state[0], 1e-3);
  // One short push, then zeros: released, and (Earnshaw) it leaves the axis and drops.
  emulator.receive(rig::encode_command({1, 0, 0, 0}), 2);
  emulator.step();
  emulator.receive(rig::encode_command({}), 3);
  for (int k = 0; k < 5 * 5000 && !emulator.dropped(); ++k) emulator.step();
  EXPECT_TRUE(emulator.released());
  EXPECT_TRUE(emulator.dropped());
  const auto report = emulator.report();
  EXPECT_TRUE(report["dropped"].get<bool>());
  EXPECT_EQ(report["zero_after_commands_ms"], 1e-6);  // 3 − 2 ns of the wall clock given
  EXPECT_EQ(report["control"]["end_reason"], "zero command");
}

TEST(RigEmulator, TheBridgesDecoderReadsItThroughImpairments) {
  EmulatorOptions options;
  RigEmulator emulator(options);
  ImpairmentOptions impaired;
  impaired.drop_probability = 2e-4;  // ≈ 1 byte in 20 bursts
  impaired.garbage_probability = 0.05;
  impaired.stall_ns = 20'000'000;
  impaired.stall_every_ns = 500'000'000;
  Impairments impairments(impaired);
  rig::RecordDecoder decoder(rig::DecoderOptions{});
  std::uint64_t emitted = 0;
  std::uint32_t last = 0;
  for (int k = 0; k < 5 * 2000; ++k) {  // 2 s
    const auto burst = emulator.step();
    if (burst.empty()) continue;
    decoder.feed(impairments.apply(burst, emulator.time_ns()), k, [&](const rig::DecodedRecord& r) {
      if (emitted > 0) {
        EXPECT_EQ((r.record.timestamp_us - last) % 200, 0U);
      }
      EXPECT_FALSE(r.discontinuity);
      last = r.record.timestamp_us;
      ++emitted;
    });
  }
  const auto report = impairments.report();
  EXPECT_EQ(report["stalls"], 4);
  EXPECT_GT(report["bytes_dropped"].get<int>(), 0);
  EXPECT_GT(report["garbage_bursts"].get<int>(), 50);
  // Lost: the stalls' records (4 × 20 ms), and about two per corruption.
  const auto lost = 10'000 - emitted;
  EXPECT_GE(lost, 400U);
  EXPECT_LE(lost, 400U + 3 * (report["garbage_bursts"].get<std::uint64_t>() +
                              report["bytes_dropped"].get<std::uint64_t>()));
  EXPECT_GE(decoder.stats().resyncs, 4U);
}

// A "rig" whose truth is not the model's (--physics): the magnet's polarisation and mass, the
// sensors' offsets and gains and the coils' R come from the file.
TEST(RigEmulator, APhysicsFileMakesARigThatDiffersFromTheModel) {
  const auto first_record = [](const EmulatorOptions& options) {
    RigEmulator emulator(options);
    std::vector<std::uint8_t> burst;
    for (int k = 0; k < 5; ++k) burst = emulator.step();
    return std::pair{parse_burst(burst, 3).front(), emulator.report()};
  };
  EmulatorOptions nominal;
  nominal.noise_std_t = 0.0;
  EmulatorOptions weaker = nominal;
  weaker.physics.polarisation_t = 0.97;  // −3 %
  weaker.physics.coil_resistance_ohm = 4.4;
  EmulatorOptions offset = nominal;
  offset.physics.sensor_offset_t[1] = {0.0, 0.0, 2e-3};
  offset.physics.sensor_gain[2] = 1.05;
  const auto [a, report_a] = first_record(nominal);
  const auto [b, report_b] = first_record(weaker);
  const auto [c, report_c] = first_record(offset);
  // A weaker magnet floats lower (the equilibrium is where its weight is carried).
  EXPECT_LT(report_b["equilibrium_z_m"].get<double>(), report_a["equilibrium_z_m"].get<double>());
  EXPECT_DOUBLE_EQ(report_b["physics"]["polarisation_t"].get<double>(), 0.97);
  EXPECT_DOUBLE_EQ(report_b["physics"]["coil_resistance_ohm"].get<double>(), 4.4);
  // The readings (mT, quantised to 0.078 mT): sensor 1's z by the 2 mT offset, sensor 2 by
  // its 5 % gain; sensor 0 as the model's.
  EXPECT_NEAR(c.field_mt[1][2] - a.field_mt[1][2], 2.0, 0.1);
  EXPECT_NEAR(c.field_mt[2][2], 1.05 * a.field_mt[2][2], 0.1);
  EXPECT_EQ(c.field_mt[0][2], a.field_mt[0][2]);
}

// The magnet taken off the rig (a calibration run of the sensors): the readings are the base's
// field and, under a command, the coils' on top; no command releases anything.
TEST(RigEmulator, WithoutTheMagnetTheSensorsReadTheBaseAndTheCoilsAlone) {
  EmulatorOptions options;
  options.noise_std_t = 0.0;
  options.magnet_on_rig = false;
  RigEmulator emulator(options);
  const maggy::MaggyParameters params = maggy::maggy_v2_parameters();
  const maggy::FieldSources sources(params, {});
  std::vector<std::uint8_t> burst;
  for (int k = 0; k < 5; ++k) burst = emulator.step();
  const rig::RigRecord at_rest = parse_burst(burst, 3).front();
  for (std::size_t s = 0; s < 3; ++s) {
    const Eigen::Vector3d base = sources.field_at(params.field_sensor_positions_m[s], {}) * 1e3;
    for (std::size_t axis = 0; axis < 3; ++axis)  // quantised to 0.078 mT
      EXPECT_NEAR(at_rest.field_mt[s][axis], base(static_cast<Eigen::Index>(axis)), 0.08)
          << s << axis;
  }
  emulator.receive(rig::encode_command({400, -400, 400, -400}), 0);
  for (int k = 0; k < 100; ++k) emulator.step();
  EXPECT_FALSE(emulator.released());
  EXPECT_FALSE(emulator.dropped());
  double moved_mt = 0.0;
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t axis = 0; axis < 3; ++axis)
      moved_mt = std::max(moved_mt, std::abs(double{emulator.last_record().field_mt[s][axis]} -
                                             double{at_rest.field_mt[s][axis]}));
  EXPECT_GT(moved_mt, 0.3);  // the coils' field at ±400 counts
  EXPECT_FALSE(emulator.report()["magnet_on_rig"].get<bool>());
}

TEST(RigEmulator, APhysicsFileWithAMistakeNamesTheFileAndTheField) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("physics-" + std::to_string(::getpid()) + ".json");
  const auto error_of = [&](const std::string& text) {
    std::ofstream(file) << text;
    try {
      load_physics(file.string());
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of(R"({"polarisation_t": 0.97, "sensor_gain": [1, 1, 1.02]})"), "(no error)");
  EXPECT_EQ(error_of(R"({"coil_inductance_h": 0.0075, "solenoid_radius_factor": 1.05})"),
            "(no error)");
  EXPECT_DOUBLE_EQ(*load_physics(file.string()).solenoid_radius_factor, 1.05);
  EXPECT_DOUBLE_EQ(to_json(load_physics(file.string()))["coil_inductance_h"].get<double>(), 0.0075);
  EXPECT_NE(error_of(R"({"solenoid_radius_factor": 0})")
                .find(": solenoid_radius_factor: expected a number > 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"magnet_mass_kg": -1})").find(": magnet_mass_kg: expected a number > 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"sensor_offset_t": [[0, 0], [0, 0, 0], [0, 0, 0]]})")
                .find("sensor_offset_t[0]: expected [x, y, z] in tesla"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"polarization": 1})").find("polarization: unknown field"),
            std::string::npos);
  EXPECT_NE(error_of("{").find("not JSON"), std::string::npos);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace maglev::rig_emulator
