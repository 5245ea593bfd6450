// The bridge's loss-of-control detectors (loss_detectors.hpp): their logic on made-up streams,
// then their defaults against the emulated V2 rig and the 1 kHz design without a clock or DDS
// (emulated time only, deterministic): silent while the magnet levitates, tripping when it
// falls — the figures docs/reliability.md ("Loss of control") cites.
#include "maglev/rig/loss_detectors.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <optional>

#include "maglev/maggy/maggy_parameters.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy_controller/maggy_controller.hpp"
#include "maglev/rig/command_gate.hpp"
#include "maglev/rig/rig_bridge_config.hpp"
#include "maglev/rig_emulator/rig_emulator.hpp"

namespace maglev::rig {
namespace {

FieldReadings readings(double offset_t, std::uint32_t sensors = 3) {
  FieldReadings r;
  r.sensor_count = sensors;
  for (std::size_t s = 0; s < kFieldSensors; ++s) r.field_t[s] = {0.02 + offset_t, -0.01, -0.03};
  return r;
}

TEST(FieldBandCheck, TheDeviationIsTheRmsOverTheSensorsOfEachOnesDistance) {
  FieldReadings a = readings(0.0);
  FieldReadings b = a;
  b.field_t[0] = {a.field_t[0][0] + 0.003, a.field_t[0][1] + 0.004, a.field_t[0][2]};  // 5 mT
  EXPECT_NEAR(FieldBandCheck::deviation_t(b, a), 0.005 / std::sqrt(3.0), 1e-12);
  b.sensor_count = 1;  // a one-sensor board: the band means the same
  EXPECT_NEAR(FieldBandCheck::deviation_t(b, a), 0.005, 1e-12);
  EXPECT_EQ(FieldBandCheck::deviation_t(a, a), 0.0);
}

TEST(FieldBandCheck, RecordsInARowBeyondTheBandAroundTheFirstAreALoss) {
  FieldBandCheck check({0.0075, 50});
  EXPECT_FALSE(check.on_record(readings(0.0)));  // the reference
  ASSERT_TRUE(check.has_reference());
  // Within the band never counts.
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(check.on_record(readings(0.0074)));
  EXPECT_EQ(check.run_records(), 0U);
  // 49 beyond, one back inside: the stretch starts over.
  for (int i = 0; i < 49; ++i) ASSERT_FALSE(check.on_record(readings(0.009)));
  EXPECT_EQ(check.run_records(), 49U);
  EXPECT_FALSE(check.on_record(readings(0.001)));
  EXPECT_EQ(check.run_records(), 0U);
  // Below the reference counts the same as above it.
  for (int i = 0; i < 49; ++i) ASSERT_FALSE(check.on_record(readings(-0.012)));
  EXPECT_TRUE(check.on_record(readings(-0.010)));  // the 50th in a row
  EXPECT_TRUE(check.tripped());
  EXPECT_NEAR(check.last_deviation_t(), 0.010, 1e-12);
  EXPECT_NEAR(check.run_peak_deviation_t(), 0.012, 1e-12);
  EXPECT_EQ(check.longest_run_records(), 50U);
  EXPECT_FALSE(check.on_record(readings(-0.010)));  // once
}

TEST(FieldBandCheck, ZeroIsOff) {
  FieldBandCheck off({0.0, 1});
  EXPECT_FALSE(off.enabled());
  for (int i = 0; i < 100; ++i) ASSERT_FALSE(off.on_record(readings(0.1 * i)));
  EXPECT_THROW(FieldBandCheck({-0.001, 1}), std::invalid_argument);
  EXPECT_THROW(FieldBandCheck({0.001, 0}), std::invalid_argument);
}

TEST(DeadlineCheck, LateCommandsInARowAreALossAndNearMissesWarnOnceASecond) {
  DeadlineOptions options;  // 1.2 ms, warn beyond 75 % (0.9 ms)
  options.cycles = 20;
  DeadlineCheck check(options);
  std::int64_t t = 0;
  const auto next = [&](std::int64_t latency_ns) {
    t += 1'000'000;
    return check.on_command(latency_ns, t);
  };
  // On time, under the warning: nothing.
  for (int i = 0; i < 100; ++i) {
    const auto v = next(800'000);
    ASSERT_FALSE(v.lost || v.warn);
  }
  // Near misses warn at once, then at most once per second, however many come.
  EXPECT_TRUE(next(1'000'000).warn);
  int warned = 0;
  for (int i = 0; i < 999; ++i) warned += next(1'100'000).warn ? 1 : 0;
  EXPECT_EQ(warned, 0);
  EXPECT_TRUE(next(1'100'000).warn);  // one second after the first
  EXPECT_EQ(check.near_misses(), 1001U);
  EXPECT_EQ(check.warnings(), 2U);
  // 19 late, one on time: no loss, the count starts over.
  for (int i = 0; i < 19; ++i) ASSERT_FALSE(next(5'000'000).lost);
  EXPECT_EQ(check.run_cycles(), 19U);
  EXPECT_FALSE(next(1'200'000).lost);  // at the tolerance is on time
  EXPECT_EQ(check.run_cycles(), 0U);
  for (int i = 0; i < 19; ++i) ASSERT_FALSE(next(1'300'000).lost);
  const auto v = next(2'000'000);
  EXPECT_TRUE(v.lost);  // the 20th in a row
  EXPECT_EQ(check.run_cycles(), 20U);
  EXPECT_EQ(check.run_worst_latency_ns(), 2'000'000);
  EXPECT_EQ(check.misses(), 39U);
  EXPECT_EQ(check.worst_latency_ns(), 5'000'000);
  EXPECT_FALSE(next(9'000'000).lost);  // once
}

TEST(DeadlineCheck, ZeroIsOff) {
  DeadlineOptions options;
  options.tolerance_ns = 0;
  DeadlineCheck off(options);
  for (int i = 0; i < 100; ++i) {
    const auto v = off.on_command(1'000'000'000, i);
    ASSERT_FALSE(v.lost || v.warn);
  }
  options.cycles = 0;
  EXPECT_THROW(DeadlineCheck{options}, std::invalid_argument);
}

TEST(CommandGate, ALossSeenElsewhereZeroesAndEndsTheGate) {
  CommandGate gate(GateOptions{});
  gate.start(0);
  PwmDuties command;
  command.duty = {100, 200, 300, 400};
  ASSERT_TRUE(gate.on_command(command, 1'000'000));
  const Outgoing zeros = gate.lose_control(2'000'000);
  EXPECT_EQ(zeros.packet, encode_command({}));
  EXPECT_TRUE(gate.ended());
  EXPECT_EQ(gate.lost_control_ns(), 2'000'000);
  EXPECT_FALSE(gate.on_command(command, 3'000'000));  // nothing after
  EXPECT_FALSE(gate.on_tick(100'000'000));
}

TEST(RigBridgeConfig, TheDetectorsAreValidatedAndMapped) {
  RigBridgeConfig config;
  EXPECT_NO_THROW(validate(config));
  EXPECT_EQ(field_band_options(config).band_t, 0.0075);
  EXPECT_EQ(deadline_options(config).tolerance_ns, 1'200'000);
  EXPECT_EQ(deadline_options(config).cycles, 50U);
  config.field_band_records = 0;
  EXPECT_THROW(validate(config), std::invalid_argument);
  config.field_band_records = 50;
  config.latency_tolerance_ns = 1'000'000'000;
  EXPECT_THROW(validate(config), std::invalid_argument);
}

// ---------------------------------------------------------------- against the emulated rig

struct Outcome {
  bool dropped = false;
  double dropped_at_s = -1;
  std::optional<double> field_lost_at_s;     // the field band tripped (on a record)
  std::optional<double> deadline_lost_at_s;  // the deadline check tripped (on a command)
  double peak_deviation_mt = 0.0;            // while levitating
  std::uint32_t deadline_warnings = 0;
};

struct Loop {
  double latency_us = 100.0;
  double seconds = 2.0;
  double initial_x_m = 1e-3;
  bool negate_gains = false;
  bool command = true;          // false: the magnet is released and nobody commands it
  double stall_ms = 0.0;        // from 0.5 s, commands of the stall reach the rig at its end …
  double stall_every_ms = 0.0;  // … every this often (0: one stall)
};

// The 1 kHz design on the emulated V2 rig (the shipped maggy_rig_emulated's pair), each burst's
// last record answered `latency_us` later, the bridge's default detectors watching. They only
// watch: the duties go on as the controller commands, so a fall is seen whatever tripped.
Outcome run(const Loop& loop) {
  rig_emulator::EmulatorOptions options;
  options.initial_offset[0] = loop.initial_x_m;
  if (!loop.command) options.release_at_ns = 0;
  rig_emulator::RigEmulator emulator(options);
  maggy_controller::DesignOptions khz;
  khz.sample_rate_hz = 1000.0;
  maggy_controller::MaggyControllerConfig config;
  config.design = maggy_controller::design_controller(maggy::maggy_v2_parameters(), {}, khz);
  if (loop.negate_gains) config.design.lqr_gain = -config.design.lqr_gain;
  maggy_controller::MaggyControlLaw law(config);
  const RigBridgeConfig bridge;  // the defaults
  FieldBandCheck field(field_band_options(bridge));
  DeadlineCheck deadline(deadline_options(bridge));
  const CommandGate gate(GateOptions{});  // sanitize() only: the duties as the bridge sends them
  std::multimap<std::int64_t, std::pair<CommandPacket, std::int64_t>> in_flight;  // → record
  Outcome out;
  const auto samples = static_cast<std::uint64_t>(loop.seconds / 200e-6);
  for (std::uint64_t k = 0; k < samples; ++k) {
    const std::int64_t now = emulator.time_ns();
    while (!in_flight.empty() && in_flight.begin()->first <= now) {
      const auto& [packet, record_ns] = in_flight.begin()->second;
      const auto verdict = deadline.on_command(now - record_ns, now);
      if (verdict.lost && !out.deadline_lost_at_s)
        out.deadline_lost_at_s = static_cast<double>(now) * 1e-9;
      out.deadline_warnings += verdict.warn ? 1 : 0;
      emulator.receive(packet, now);
      in_flight.erase(in_flight.begin());
    }
    const auto burst = emulator.step();
    const FieldReadings readings = to_field_readings(emulator.last_record(), 0.160);
    if (field.on_record(readings) && !out.field_lost_at_s)
      out.field_lost_at_s = static_cast<double>(emulator.time_ns()) * 1e-9;
    if (emulator.dropped() && !out.dropped) {
      out.dropped = true;
      out.dropped_at_s = static_cast<double>(emulator.time_ns()) * 1e-9;
    }
    if (!emulator.dropped())
      out.peak_deviation_mt = std::max(out.peak_deviation_mt, field.last_deviation_t() * 1e3);
    if (burst.empty() || !loop.command) continue;
    const std::int64_t record_ns = emulator.time_ns();
    const Outgoing sent = gate.sanitize(law.update(readings));
    std::int64_t at = record_ns + static_cast<std::int64_t>(loop.latency_us * 1e3);
    if (loop.stall_ms > 0 && record_ns >= 500'000'000) {
      const auto period = loop.stall_every_ms > 0
                              ? static_cast<std::int64_t>(loop.stall_every_ms * 1e6)
                              : std::numeric_limits<std::int64_t>::max();
      const std::int64_t phase = (record_ns - 500'000'000) % period;
      const auto stall = static_cast<std::int64_t>(loop.stall_ms * 1e6);
      if (phase < stall) at = std::max(at, record_ns - phase + stall);
    }
    in_flight.emplace(at, std::make_pair(sent.packet, record_ns));
  }
  return out;
}

// Levitating — the command latency from 0.1 ms to the design's 1.2 ms tolerance, a 2 mm start
// (maggy_hover's), single stalls to 30 ms, repeated stalls it survives — the field never
// leaves the band for long (peak 6.5 mT RMS against 7.5 mT) and no deadline loss: the latency
// is within the tolerance (the warning says when it comes close).
TEST(LossDetectors, TheDefaultsStaySilentWhileTheEmulatedMagnetLevitates) {
  for (const Loop& loop : {Loop{100.0}, Loop{800.0}, Loop{1200.0}, Loop{100.0, 2.0, 2e-3},
                           Loop{1200.0, 2.0, 2e-3}, Loop{300.0, 2.0, 1e-3, false, true, 15.0},
                           Loop{300.0, 2.0, 1e-3, false, true, 5.0, 12.0}}) {
    const Outcome o = run(loop);
    const std::string what = "latency " + std::to_string(loop.latency_us) + " µs, start " +
                             std::to_string(loop.initial_x_m * 1e3) + " mm, stall " +
                             std::to_string(loop.stall_ms) + "/" +
                             std::to_string(loop.stall_every_ms) + " ms";
    ASSERT_FALSE(o.dropped) << what;
    EXPECT_FALSE(o.field_lost_at_s) << what << ": " << *o.field_lost_at_s << " s";
    EXPECT_LT(o.peak_deviation_mt, 7.0) << what;
    EXPECT_FALSE(o.deadline_lost_at_s) << what;  // a 15 ms stall is 14 late commands
  }
  EXPECT_GT(run(Loop{1000.0}).deadline_warnings, 0U);  // beyond 75 % of 1.2 ms: warned
  EXPECT_EQ(run(Loop{800.0}).deadline_warnings, 0U);
}

// Falling — a controller with its gains negated, commands 1.6 ms late, repeated stalls of
// 10 ms in 12 or 25 ms, nobody commanding — the field band trips on every one, at the latest
// its 50 records (10 ms) after the magnet touched the base (mostly before: it is already far
// from its place).
// With 1.6 ms of latency the deadline check trips first, 50 ms after the first late command.
TEST(LossDetectors, TheFieldBandTripsWhenTheEmulatedMagnetFalls) {
  for (const Loop& loop :
       {Loop{100.0, 2.0, 1e-3, true}, Loop{1600.0}, Loop{300.0, 2.0, 1e-3, false, true, 10.0, 12.0},
        Loop{300.0, 2.0, 1e-3, false, true, 10.0, 25.0}, Loop{100.0, 2.0, 1e-3, false, false}}) {
    const Outcome o = run(loop);
    const std::string what =
        "latency " + std::to_string(loop.latency_us) + " µs, negated " +
        std::to_string(loop.negate_gains) + ", stall " + std::to_string(loop.stall_ms) + "/" +
        std::to_string(loop.stall_every_ms) + " ms, commanded " + std::to_string(loop.command);
    ASSERT_TRUE(o.dropped) << what;
    ASSERT_TRUE(o.field_lost_at_s) << what;
    std::cout << what << ": dropped at " << o.dropped_at_s << " s, field band tripped at "
              << *o.field_lost_at_s << " s\n";
    EXPECT_LE(*o.field_lost_at_s, o.dropped_at_s + 0.010) << what;
    EXPECT_GT(*o.field_lost_at_s, 0.01) << what;  // not at the start
  }
  const Outcome late = run(Loop{1600.0});
  ASSERT_TRUE(late.deadline_lost_at_s);
  EXPECT_NEAR(*late.deadline_lost_at_s, 0.0516, 0.0011);  // 50 cycles of 1 ms after the first
  EXPECT_LT(*late.deadline_lost_at_s, late.dropped_at_s);
}

}  // namespace
}  // namespace maglev::rig
