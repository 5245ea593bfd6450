// H-bridge: duty → voltage, exact R-L step response, current limit, power, component ports.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>

#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::hbridge {
namespace {

constexpr double kH = 200e-6;

TEST(HBridge, DutyMapsLinearlyOntoTheSupplyAndClampsAtFullScale) {
  EXPECT_DOUBLE_EQ(duty_to_voltage(4096, 12.0), 12.0);
  EXPECT_DOUBLE_EQ(duty_to_voltage(-2048, 12.0), -6.0);
  EXPECT_DOUBLE_EQ(duty_to_voltage(1, 9.0), 9.0 / 4096.0);
  EXPECT_DOUBLE_EQ(duty_to_voltage(5000, 12.0), 12.0);
  EXPECT_DOUBLE_EQ(duty_to_voltage(-32768, 12.0), -12.0);
}

TEST(HBridge, StepResponseIsTheExactRlSolutionAtEveryStep) {
  const HBridgeChannelParameters p;  // 12 V, 4 Ω, 6.5 mH, 1.1 A
  HBridgeChannel channel(p);
  const int duty = 1024;  // 3 V → 0.75 A final, below the limit
  const double v = 3.0, r = 4.0, tau = 6.5e-3 / 4.0, i_inf = v / r;
  for (int k = 1; k <= 100; ++k) {
    const HBridgeStep s = channel.step(duty, kH);
    const double t0 = (k - 1) * kH, t1 = k * kH;
    const double end = i_inf * (1.0 - std::exp(-t1 / tau));
    // (1/h)∫_{t0}^{t1} i_inf(1 − e^{−t/τ}) dt
    const double mean = i_inf * (1.0 - tau / kH * (std::exp(-t0 / tau) - std::exp(-t1 / tau)));
    EXPECT_NEAR(s.end_current_a, end, 1e-14);
    EXPECT_NEAR(s.mean_current_a, mean, 1e-14);
    EXPECT_DOUBLE_EQ(s.voltage_v, v);
    EXPECT_NEAR(s.power_w, v * mean, 1e-14);
    EXPECT_EQ(s.status, 0u);
  }
  // After 100 steps (20 ms ≈ 12 τ) the current has settled at v/R.
  EXPECT_NEAR(channel.current_a(), i_inf, 1e-5);
}

TEST(HBridge, CurrentIsLimitedAndFlagged) {
  HBridgeChannel channel(HBridgeChannelParameters{});
  HBridgeStep s;
  bool limited = false;
  for (int k = 0; k < 200; ++k) {
    s = channel.step(4096, kH);  // 12 V → 3 A unlimited
    EXPECT_LE(s.mean_current_a, 1.1);
    EXPECT_LE(s.end_current_a, 1.1);
    limited = limited || (s.status & coil_status::kCurrentLimited) != 0;
  }
  EXPECT_TRUE(limited);
  EXPECT_DOUBLE_EQ(s.end_current_a, 1.1);
  EXPECT_DOUBLE_EQ(s.mean_current_a, 1.1);
  EXPECT_NE(s.status & coil_status::kCurrentLimited, 0u);
  // Reversing: the current leaves the limit along the exact solution from 1.1 A.
  const HBridgeStep back = channel.step(-4096, kH);
  const double tau = 6.5e-3 / 4.0;
  EXPECT_NEAR(back.end_current_a, -3.0 + (1.1 + 3.0) * std::exp(-kH / tau), 1e-14);
}

TEST(HBridge, OutOfRangeDutyIsClampedAndFlagged) {
  HBridgeChannel channel(HBridgeChannelParameters{});
  const HBridgeStep s = channel.step(6000, kH);
  EXPECT_DOUBLE_EQ(s.voltage_v, 12.0);
  EXPECT_NE(s.status & coil_status::kSupplySaturated, 0u);
}

TEST(HBridge, WeakChargerSupplyScalesTheVoltage) {
  HBridgeChannelParameters p;
  p.supply_v = 9.0;
  HBridgeChannel channel(p);
  EXPECT_DOUBLE_EQ(channel.step(2048, kH).voltage_v, 4.5);
}

TEST(HBridge, RejectsBadParameters) {
  HBridgeChannelParameters p;
  p.resistance_ohm = 0.0;
  EXPECT_THROW(HBridgeChannel{p}, std::invalid_argument);
  p = {};
  p.supply_v = -1.0;
  EXPECT_THROW(HBridgeChannel{p}, std::invalid_argument);
}

TEST(HBridgeAmplifier, PortsAndOneStepPerChannelWithTotalPower) {
  HBridgeAmplifier amp(HBridgeAmplifierConfig{});
  ASSERT_EQ(amp.inputs().size(), 1u);
  EXPECT_EQ(amp.inputs()[0].topic, topics::kMaggyPwm);
  EXPECT_EQ(amp.inputs()[0].signal_type, signal_type<PwmDuties>());
  EXPECT_EQ(amp.inputs()[0].feedthrough, Feedthrough::kDirect);
  ASSERT_EQ(amp.outputs().size(), 1u);
  EXPECT_EQ(amp.outputs()[0].topic, topics::kMaggyCurrent);
  EXPECT_EQ(amp.outputs()[0].signal_type, signal_type<SolenoidCurrents>());

  PwmDuties duties;
  duties.duty = {1000, -1000, 4096, 0};
  const Signal input = duties;
  const std::array<const Signal*, 1> inputs{&input};
  std::array<Signal, 1> outputs{};
  std::array<std::uint8_t, 1> written{};
  const InputFrame in(inputs);
  OutputFrame out(outputs, written);
  StepContext ctx;
  ctx.period_ns = 200'000;
  amp.output(ctx, in, out);
  ASSERT_TRUE(written[0]);
  const auto& c = outputs[0].get<SolenoidCurrents>();
  HBridgeChannel reference(HBridgeChannelParameters{});
  const HBridgeStep first = reference.step(1000, kH);
  EXPECT_DOUBLE_EQ(c.current_a[0], first.mean_current_a);
  EXPECT_DOUBLE_EQ(c.current_a[1], -first.mean_current_a);
  EXPECT_DOUBLE_EQ(c.voltage_v[2], 12.0);
  EXPECT_DOUBLE_EQ(c.current_a[3], 0.0);
  double power = 0.0;
  for (std::size_t j = 0; j < 4; ++j) power += c.voltage_v[j] * c.current_a[j];
  EXPECT_DOUBLE_EQ(c.power_w, power);
  EXPECT_GT(c.power_w, 0.0);
}

}  // namespace
}  // namespace maglev::hbridge
