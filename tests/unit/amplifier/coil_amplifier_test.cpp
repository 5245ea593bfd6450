// RlCoil against the analytic R-L response, and CoilAmplifier through the Component interface.
#include "maglev/amplifier/coil_amplifier.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"

namespace maglev::amplifier {
namespace {

// OutputFrame's "written" flags: bool or byte, whichever the framework currently takes.
using WrittenFlag =
    std::conditional_t<std::is_constructible_v<OutputFrame, std::span<Signal>, std::span<bool>>,
                       bool, std::uint8_t>;

// τ = L/R = 5 ms, limits far away unless a test sets them.
CoilParameters free_coil() {
  CoilParameters params;
  params.resistance_ohm = 2.0;
  params.inductance_h = 10.0e-3;
  params.supply_v = 100.0;
  params.current_limit_a = 1000.0;
  return params;
}

// i(t) = V/R·(1 − e^{−t/τ}) from i(0) = 0.
double analytic_current(const CoilParameters& p, double volts, double t) {
  const double tau = p.inductance_h / p.resistance_ohm;
  return volts / p.resistance_ohm * (1.0 - std::exp(-t / tau));
}

// ∫_{t0}^{t0+h} i dt = V/R·[h + τ(e^{−(t0+h)/τ} − e^{−t0/τ})].
double analytic_charge(const CoilParameters& p, double volts, double t0, double h) {
  const double tau = p.inductance_h / p.resistance_ohm;
  return volts / p.resistance_ohm * (h + tau * (std::exp(-(t0 + h) / tau) - std::exp(-t0 / tau)));
}

void expect_relative(double actual, double expected, double tolerance) {
  EXPECT_NEAR(actual, expected, tolerance * std::abs(expected)) << "expected " << expected;
}

TEST(RlCoil, StepResponseMatchesAnalyticForAnyStepSize) {
  const CoilParameters params = free_coil();
  constexpr double kVolts = 10.0;
  for (const double h : {1.0e-5, 1.0e-4, 1.0e-3, 7.0e-3}) {
    RlCoil coil(params);
    const int steps = static_cast<int>(std::lround(0.03 / h));  // six time constants
    for (int k = 1; k <= steps; ++k) {
      const CoilStep s = coil.step(kVolts, h);
      const double t = k * h;
      if (k % (steps / 6 > 0 ? steps / 6 : 1) == 0 || k == 1)
        expect_relative(s.end_current_a, analytic_current(params, kVolts, t), 1e-12);
      ASSERT_EQ(s.end_current_a, coil.current_a());
      ASSERT_EQ(s.status, 0u);
    }
  }
}

TEST(RlCoil, OneStepEqualsTenSubsteps) {
  const CoilParameters params = free_coil();
  RlCoil coarse(params);
  RlCoil fine(params);
  constexpr double kH = 2.0e-3;
  for (int k = 0; k < 20; ++k) {
    const double volts = 12.0 * std::sin(0.7 * k) - 3.0;  // held over each coarse step
    double fine_charge = 0.0;
    for (int sub = 0; sub < 10; ++sub) fine_charge += fine.step(volts, kH / 10.0).mean_current_a;
    const CoilStep s = coarse.step(volts, kH);
    // Relative to the current scale (≈ 6 A): the current crosses zero on some steps.
    EXPECT_NEAR(s.end_current_a, fine.current_a(), 1e-12 * 6.0);
    EXPECT_NEAR(s.mean_current_a, fine_charge / 10.0, 1e-12 * 6.0);
  }
}

TEST(RlCoil, MeanCurrentIsTheIntegralOverTheStep) {
  const CoilParameters params = free_coil();
  constexpr double kVolts = -8.0;
  for (const double h : {1.0e-4, 1.0e-3, 4.0e-3}) {
    RlCoil coil(params);
    for (int k = 0; k < 10; ++k) {
      const CoilStep s = coil.step(kVolts, h);
      const double t0 = k * h;
      expect_relative(s.mean_current_a, analytic_charge(params, kVolts, t0, h) / h, 1e-12);
      // The mean lies between the currents at the ends of the step.
      EXPECT_LT(s.mean_current_a, analytic_current(params, kVolts, t0) + 1e-15);
      EXPECT_GT(s.mean_current_a, s.end_current_a);
    }
  }
}

TEST(RlCoil, DecaysFromInitialCurrentWithZeroVolts) {
  const CoilParameters params = free_coil();
  RlCoil coil(params);
  for (int k = 0; k < 100; ++k) coil.step(6.0, 1e-3);  // ≈ 3 A after 20 τ
  const double i0 = coil.current_a();
  const double tau = params.inductance_h / params.resistance_ohm;
  const CoilStep s = coil.step(0.0, 2e-3);
  expect_relative(s.end_current_a, i0 * std::exp(-2e-3 / tau), 1e-12);
}

TEST(RlCoil, SupplySaturationClampsAndFlags) {
  CoilParameters params = free_coil();
  params.supply_v = 24.0;
  RlCoil coil(params);
  const CoilStep high = coil.step(30.0, 1e-3);
  EXPECT_EQ(high.applied_voltage_v, 24.0);
  EXPECT_EQ(high.status, coil_status::kSupplySaturated);
  expect_relative(high.end_current_a, analytic_current(params, 24.0, 1e-3), 1e-12);

  RlCoil negative(params);
  const CoilStep low = negative.step(-30.0, 1e-3);
  EXPECT_EQ(low.applied_voltage_v, -24.0);
  EXPECT_EQ(low.status, coil_status::kSupplySaturated);

  RlCoil inside(params);
  const CoilStep ok = inside.step(24.0, 1e-3);  // at the supply: not saturated
  EXPECT_EQ(ok.applied_voltage_v, 24.0);
  EXPECT_EQ(ok.status, 0u);

  RlCoil infinite(params);
  const CoilStep inf = infinite.step(std::numeric_limits<double>::infinity(), 1e-3);
  EXPECT_EQ(inf.applied_voltage_v, 24.0);
  EXPECT_EQ(inf.status, coil_status::kSupplySaturated);
}

TEST(RlCoil, CurrentLimitClampsStateAndMeanAndFlags) {
  CoilParameters params = free_coil();
  params.resistance_ohm = 1.0;
  params.inductance_h = 5.0e-3;
  params.supply_v = 24.0;
  params.current_limit_a = 5.0;
  RlCoil coil(params);
  // 24 V / 1 Ω would settle at 24 A; the current rises through 5 A in ≈ 1.2 ms.
  bool limited = false;
  for (int k = 0; k < 20; ++k) {
    const CoilStep s = coil.step(24.0, 1e-3);
    EXPECT_LE(std::abs(s.end_current_a), 5.0);
    EXPECT_LE(std::abs(s.mean_current_a), 5.0);
    if (s.status & coil_status::kCurrentLimited) {
      limited = true;
      EXPECT_EQ(s.end_current_a, 5.0);
      EXPECT_EQ(coil.current_a(), 5.0);
    } else {
      EXPECT_FALSE(limited) << "once over the limit, a held command stays limited";
    }
  }
  EXPECT_TRUE(limited);
  const CoilStep held = coil.step(24.0, 1e-3);
  EXPECT_EQ(held.mean_current_a, 5.0);  // from 5 A towards 24 A: the mean is clipped too
  EXPECT_EQ(held.status, coil_status::kCurrentLimited);

  RlCoil reverse(params);
  const CoilStep s = reverse.step(-24.0, 0.1);
  EXPECT_EQ(s.end_current_a, -5.0);
  EXPECT_EQ(s.mean_current_a, -5.0);
  EXPECT_EQ(s.status, coil_status::kCurrentLimited);
}

TEST(RlCoil, NanCommandAppliesZeroVoltsAndFlags) {
  const CoilParameters params = free_coil();
  RlCoil coil(params);
  coil.step(10.0, 5e-3);
  const double i0 = coil.current_a();
  const CoilStep s = coil.step(std::numeric_limits<double>::quiet_NaN(), 1e-3);
  EXPECT_EQ(s.applied_voltage_v, 0.0);
  EXPECT_EQ(s.status, coil_status::kSupplySaturated);
  EXPECT_TRUE(std::isfinite(s.end_current_a));
  expect_relative(s.end_current_a, i0 * std::exp(-1e-3 / 5e-3), 1e-12);
}

TEST(RlCoil, ResistiveCoilFollowsVoltageAtOnce) {
  CoilParameters params = free_coil();
  params.inductance_h = 0.0;
  RlCoil coil(params);
  const CoilStep s = coil.step(10.0, 1e-3);
  EXPECT_DOUBLE_EQ(s.end_current_a, 5.0);
  EXPECT_DOUBLE_EQ(s.mean_current_a, 5.0);
}

TEST(RlCoil, RejectsInvalidParameters) {
  CoilParameters params = free_coil();
  params.resistance_ohm = 0.0;
  EXPECT_THROW(RlCoil{params}, std::invalid_argument);
  RlCoil coil(free_coil());
  EXPECT_THROW(coil.step(1.0, -1e-3), std::invalid_argument);
}

TEST(CoilAmplifier, StepsEachCoilThroughTheComponentInterface) {
  CoilAmplifierConfig config;
  for (auto& coil : config.coils) coil = free_coil();
  config.coils[2].supply_v = 5.0;
  CoilAmplifier amplifier(config);

  ASSERT_EQ(amplifier.inputs().size(), 1u);
  EXPECT_EQ(amplifier.inputs()[0].topic, topics::kBogieCoilCommand);
  EXPECT_EQ(amplifier.inputs()[0].signal_type, signal_type<CoilVoltages>());
  EXPECT_EQ(amplifier.inputs()[0].feedthrough, Feedthrough::kDirect);
  ASSERT_EQ(amplifier.outputs().size(), 1u);
  EXPECT_EQ(amplifier.outputs()[0].topic, topics::kBogieCoilCurrent);
  EXPECT_EQ(amplifier.outputs()[0].signal_type, signal_type<CoilCurrents>());

  std::array<RlCoil, kPoles> reference{RlCoil(config.coils[0]), RlCoil(config.coils[1]),
                                       RlCoil(config.coils[2]), RlCoil(config.coils[3])};
  constexpr std::int64_t kPeriodNs = 500'000;
  for (std::uint64_t k = 0; k < 10; ++k) {
    const Signal command = CoilVoltages{{1.0, -2.0, 8.0, 0.5 * static_cast<double>(k)}};
    const std::array<const Signal*, 1> inputs{&command};
    std::array<Signal, 1> outputs{};
    std::array<WrittenFlag, 1> written{};
    const InputFrame in(inputs);
    OutputFrame out(outputs, written);
    StepContext ctx;
    ctx.step = k;
    ctx.time_ns = static_cast<std::int64_t>(k) * kPeriodNs;
    ctx.period_ns = kPeriodNs;
    amplifier.output(ctx, in, out);
    amplifier.advance(ctx, in);
    ASSERT_TRUE(written[0]);
    const auto& currents = outputs[0].get<CoilCurrents>();
    const auto& volts = command.get<CoilVoltages>().voltage_v;
    for (std::size_t i = 0; i < kPoles; ++i) {
      const CoilStep expected = reference[i].step(volts[i], ctx.period_s());
      EXPECT_EQ(currents.current_a[i], expected.mean_current_a);
      EXPECT_EQ(currents.voltage_v[i], expected.applied_voltage_v);
      EXPECT_EQ(currents.status[i], expected.status);
    }
    EXPECT_EQ(currents.voltage_v[2], 5.0);
    EXPECT_EQ(currents.status[2], coil_status::kSupplySaturated);
  }
}

// Coil faults (core/coil_condition.hpp) on one R-L coil, R = 1 Ω, L = 5 mH (τ = 5 ms).
TEST(RlCoilFaults, AnOpenCircuitCarriesNoCurrentAndTheCoilRecoversFromZero) {
  RlCoil coil(CoilParameters{});
  for (int k = 0; k < 100; ++k) coil.step(2.0, 1e-4);
  ASSERT_GT(coil.current_a(), 1.5);
  coil.set_condition({.open = true});
  const CoilStep open = coil.step(2.0, 1e-4);
  EXPECT_EQ(open.mean_current_a, 0.0);
  EXPECT_EQ(open.end_current_a, 0.0);
  EXPECT_EQ(open.status, coil_status::kOpenCircuit);
  coil.set_condition({});
  const CoilStep closed = coil.step(2.0, 1e-4);
  // From i = 0: i(h) = (v/R)(1 − e^{−h/τ}).
  EXPECT_NEAR(closed.end_current_a, 2.0 * (1.0 - std::exp(-1e-4 / 5e-3)), 1e-12);
}

TEST(RlCoilFaults, ShortedTerminalsLetTheCurrentDecayWithTau) {
  RlCoil coil(CoilParameters{});
  for (int k = 0; k < 1000; ++k) coil.step(2.0, 1e-4);
  const double before = coil.current_a();
  coil.set_condition({.shorted = true});
  const CoilStep shorted = coil.step(10.0, 5e-3);  // one τ, whatever the command
  EXPECT_EQ(shorted.applied_voltage_v, 0.0);
  EXPECT_NE(shorted.status & coil_status::kShorted, 0U);
  EXPECT_NEAR(shorted.end_current_a, before * std::exp(-1.0), 1e-12);
}

TEST(RlCoilFaults, ASaggingSupplyAndALowerLimitClipTheCoil) {
  RlCoil coil(CoilParameters{});  // 24 V supply, 5 A limit
  coil.set_condition({.supply_scale = 0.25});
  const CoilStep sagged = coil.step(20.0, 1e-4);
  EXPECT_EQ(sagged.applied_voltage_v, 6.0);
  EXPECT_NE(sagged.status & coil_status::kSupplySaturated, 0U);
  coil.set_condition({.current_limit_a = 0.5});
  for (int k = 0; k < 1000; ++k) coil.step(20.0, 1e-4);
  EXPECT_EQ(coil.current_a(), 0.5);
}

TEST(RlCoilFaults, TheDefaultConditionChangesNoNumber) {
  RlCoil plain(CoilParameters{});
  RlCoil conditioned(CoilParameters{});
  conditioned.set_condition(CoilCondition{});
  for (int k = 0; k < 50; ++k) {
    const double v = 30.0 * std::sin(0.3 * k);
    const CoilStep a = plain.step(v, 1e-4);
    const CoilStep b = conditioned.step(v, 1e-4);
    EXPECT_EQ(a.mean_current_a, b.mean_current_a);
    EXPECT_EQ(a.end_current_a, b.end_current_a);
    EXPECT_EQ(a.status, b.status);
  }
}

}  // namespace
}  // namespace maglev::amplifier
