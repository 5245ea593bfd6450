// BogieControlLaw (decoupling, PID, force split, anti-windup, dropout hold) and the
// BogieController component (ports, compute delay).
#include "maglev/controller/bogie_controller.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"

namespace maglev::controller {
namespace {

// OutputFrame's "written" flags: bool or byte, whichever the framework currently takes.
using WrittenFlag =
    std::conditional_t<std::is_constructible_v<OutputFrame, std::span<Signal>, std::span<bool>>,
                       bool, std::uint8_t>;

constexpr double kA = 0.300;      // m, lever arm of α
constexpr double kB = 0.185;      // m, lever arm of β
constexpr double kZ0 = 0.027;     // m, setpoint gap
constexpr double kPeriod = 1e-3;  // s

// Eq. (10): pole gaps from (z, α, β).
PoleArray gaps_from(double z, double alpha, double beta) {
  return {z - kA * alpha + kB * beta, z + kA * alpha + kB * beta, z + kA * alpha - kB * beta,
          z - kA * alpha - kB * beta};
}

// Eq. (9): generalised forces from pole forces.
std::array<double, 3> apply_n(const PoleArray& f) {
  return {f[0] + f[1] + f[2] + f[3], kA * (-f[0] + f[1] + f[2] - f[3]),
          kB * (f[0] + f[1] - f[2] - f[3])};
}

GapReadings valid(const PoleArray& gaps) {
  return {gaps, {}};
}

// R = k_f = 1, so voltages equal pole forces in newtons; limits far away.
BogieControllerParameters unit_params() {
  BogieControllerParameters p;
  p.lever_a_m = kA;
  p.lever_b_m = kB;
  p.setpoint_z_m = kZ0;
  p.force_per_amp_n_per_a = 1.0;
  p.coil_resistance_ohm = 1.0;
  p.voltage_limit_v = 1.0e9;
  return p;
}

BogieControllerParameters proportional_only(double kp_z, double kp_alpha, double kp_beta) {
  BogieControllerParameters p = unit_params();
  p.z.kp = kp_z;
  p.alpha.kp = kp_alpha;
  p.beta.kp = kp_beta;
  return p;
}

TEST(Decouple, InvertsEq10) {
  const BogieControlLaw law(unit_params());
  for (const auto& [z, alpha, beta] : std::vector<std::array<double, 3>>{
           {0.027, 0.0, 0.0}, {0.027, 1.0e-3, -2.0e-3}, {0.010, -5.0e-3, 4.0e-3}, {0, 0, 0}}) {
    const std::array<double, 3> q = law.decouple(gaps_from(z, alpha, beta));
    EXPECT_NEAR(q[0], z, 1e-15);
    EXPECT_NEAR(q[1], alpha, 1e-15);
    EXPECT_NEAR(q[2], beta, 1e-15);
  }
}

TEST(Decouple, N2TimesN1IsIdentity) {
  const BogieControlLaw law(unit_params());
  // Columns of N2: decouple() of the unit gap vectors; rows of N1: Eq. (13).
  std::array<std::array<double, 3>, kPoles> n2_columns{};
  for (std::size_t pole = 0; pole < kPoles; ++pole) {
    PoleArray unit{};
    unit[pole] = 1.0;
    n2_columns[pole] = law.decouple(unit);
  }
  const std::array<std::array<double, 3>, kPoles> n1{
      {{1, -kA, kB}, {1, kA, kB}, {1, kA, -kB}, {1, -kA, -kB}}};
  for (std::size_t row = 0; row < 3; ++row) {
    for (std::size_t col = 0; col < 3; ++col) {
      double entry = 0.0;
      for (std::size_t pole = 0; pole < kPoles; ++pole)
        entry += n2_columns[pole][row] * n1[pole][col];
      EXPECT_NEAR(entry, row == col ? 1.0 : 0.0, 1e-15) << row << "," << col;
    }
  }
  // Spot check an N2 entry against Eq. (13): N2[1][0] = −1/(4a).
  EXPECT_DOUBLE_EQ(n2_columns[0][1], -0.25 / kA);
  EXPECT_DOUBLE_EQ(n2_columns[2][2], -0.25 / kB);
}

TEST(PoleForces, ReproduceTheGeneralisedForcesWithMinimumNorm) {
  const BogieControlLaw law(unit_params());
  const std::array<double, 3> generalized{120.0, 7.5, -3.25};
  const PoleArray f = law.pole_forces(generalized);
  const std::array<double, 3> back = apply_n(f);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(back[i], generalized[i], 1e-12);
  // Minimum norm: no component along N's null space [1, −1, 1, −1].
  EXPECT_NEAR(f[0] - f[1] + f[2] - f[3], 0.0, 1e-12);
}

TEST(BogieControlLaw, VoltagesProduceThePidForcesThroughN) {
  // v = R·f/k_f with R = k_f = 1: N·v must equal G = [kp_z·e_z, kp_α·e_α, kp_β·e_β].
  constexpr double kpz = 2.0e4;
  constexpr double kpa = 3.0e3;
  constexpr double kpb = 1.5e3;
  BogieControlLaw law(proportional_only(kpz, kpa, kpb));
  const double z = 0.0265;
  const double alpha = 0.8e-3;
  const double beta = -1.1e-3;
  const CoilVoltages v = law.update(valid(gaps_from(z, alpha, beta)), kPeriod);
  const std::array<double, 3> generalized = apply_n(v.voltage_v);
  EXPECT_NEAR(generalized[0], kpz * (kZ0 - z), 1e-9);
  EXPECT_NEAR(generalized[1], kpa * (0.0 - alpha), 1e-9);
  EXPECT_NEAR(generalized[2], kpb * (0.0 - beta), 1e-9);
}

TEST(BogieControlLaw, VoltageScalesWithResistanceOverForceConstant) {
  BogieControllerParameters p = proportional_only(1.0e4, 0.0, 0.0);
  p.coil_resistance_ohm = 1.5;
  p.force_per_amp_n_per_a = 40.0;
  BogieControlLaw law(p);
  const CoilVoltages v = law.update(valid(gaps_from(kZ0 - 1e-3, 0, 0)), kPeriod);
  // F_z = 10 N, 2.5 N per pole, i = 2.5/40 A, v = 1.5·i.
  for (const double volts : v.voltage_v) EXPECT_NEAR(volts, 1.5 * 2.5 / 40.0, 1e-12);
}

TEST(BogieControlLaw, PureZErrorGivesEqualVoltagesPushingUpWhenGapIsSmall) {
  BogieControlLaw law(proportional_only(1.0e4, 1.0e4, 1.0e4));
  const CoilVoltages low = law.update(valid(gaps_from(kZ0 - 1e-3, 0, 0)), kPeriod);
  for (const double v : low.voltage_v) {
    EXPECT_GT(v, 0.0);
    EXPECT_NEAR(v, low.voltage_v[0], 1e-12);
  }
  EXPECT_NEAR(low.voltage_v[0], 1.0e4 * 1e-3 / 4.0, 1e-9);
  const CoilVoltages high = law.update(valid(gaps_from(kZ0 + 1e-3, 0, 0)), kPeriod);
  for (const double v : high.voltage_v) EXPECT_LT(v, 0.0);
}

template <class Check>
void expect_pattern(const CoilVoltages& v, const std::array<double, kPoles>& sign, Check check) {
  for (std::size_t i = 0; i < kPoles; ++i) {
    EXPECT_GT(sign[i] * v.voltage_v[i], 0.0) << "coil " << i + 1;
    EXPECT_NEAR(std::abs(v.voltage_v[i]), std::abs(v.voltage_v[0]), 1e-12) << "coil " << i + 1;
  }
  check(v);
}

TEST(BogieControlLaw, PureAlphaErrorGivesMinusPlusPlusMinus) {
  BogieControllerParameters p = proportional_only(1.0e4, 2.0e3, 1.0e3);
  p.setpoint_alpha_rad = 1.0e-3;  // measured α = 0 < setpoint: e_α > 0
  BogieControlLaw law(p);
  expect_pattern(
      law.update(valid(gaps_from(kZ0, 0, 0)), kPeriod), {-1, 1, 1, -1},
      [](const CoilVoltages& v) { EXPECT_NEAR(v.voltage_v[1], 2.0e3 * 1e-3 / (4 * kA), 1e-12); });
}

TEST(BogieControlLaw, PureBetaErrorGivesPlusPlusMinusMinus) {
  BogieControllerParameters p = proportional_only(1.0e4, 2.0e3, 1.0e3);
  BogieControlLaw law(p);
  // Measured β < 0 with setpoint 0: e_β > 0.
  expect_pattern(
      law.update(valid(gaps_from(kZ0, 0, -2.0e-3)), kPeriod), {1, 1, -1, -1},
      [](const CoilVoltages& v) { EXPECT_NEAR(v.voltage_v[0], 1.0e3 * 2e-3 / (4 * kB), 1e-12); });
}

TEST(BogieControlLaw, NanSetpointLatchesTheFirstZ) {
  BogieControllerParameters p = proportional_only(1.0e4, 0.0, 0.0);
  p.setpoint_z_m = std::numeric_limits<double>::quiet_NaN();
  BogieControlLaw law(p);
  const CoilVoltages first = law.update(valid(gaps_from(0.0250, 0, 0)), kPeriod);
  for (const double v : first.voltage_v) EXPECT_EQ(v, 0.0);
  const CoilVoltages lower = law.update(valid(gaps_from(0.0245, 0, 0)), kPeriod);
  for (const double v : lower.voltage_v) EXPECT_NEAR(v, 1.0e4 * 0.5e-3 / 4.0, 1e-9);
}

TEST(BogieControlLaw, DerivativeOpposesMotionAndDoesNotKick) {
  BogieControllerParameters p = unit_params();
  p.z.kd = 500.0;
  p.z.derivative_filter_s = 0.0;
  BogieControlLaw law(p);
  // First call primes the derivative: zero output although the error is 2 mm.
  for (const double v : law.update(valid(gaps_from(kZ0 - 2e-3, 0, 0)), kPeriod).voltage_v)
    EXPECT_EQ(v, 0.0);
  // Held measurement with a standing error: still nothing (derivative of the measurement).
  for (const double v : law.update(valid(gaps_from(kZ0 - 2e-3, 0, 0)), kPeriod).voltage_v)
    EXPECT_EQ(v, 0.0);
  // Falling gap: push up; rising gap: pull down.
  for (const double v : law.update(valid(gaps_from(kZ0 - 3e-3, 0, 0)), kPeriod).voltage_v)
    EXPECT_NEAR(v, 500.0 * (1e-3 / kPeriod) / 4.0, 1e-9);
  for (const double v : law.update(valid(gaps_from(kZ0 - 2e-3, 0, 0)), kPeriod).voltage_v)
    EXPECT_LT(v, 0.0);
}

TEST(BogieControlLaw, FilteredDerivativeOfARampApproachesKdTimesRate) {
  // Ramp q_k = z0 − r·k·T: backward Euler gives D_k = kd·r·(1 − c^k), c = Tf/(Tf + T).
  constexpr double kKd = 500.0;
  constexpr double kTf = 2.0e-3;
  constexpr double kRate = 0.01;  // m/s, falling
  BogieControllerParameters p = unit_params();
  p.z.kd = kKd;
  p.z.derivative_filter_s = kTf;
  BogieControlLaw law(p);
  const double c = kTf / (kTf + kPeriod);
  for (int k = 0; k <= 40; ++k) {
    const double z = kZ0 - kRate * k * kPeriod;
    const CoilVoltages v = law.update(valid(gaps_from(z, 0, 0)), kPeriod);
    const double expected_force = kKd * kRate * (1.0 - std::pow(c, k));
    for (const double volts : v.voltage_v)
      ASSERT_NEAR(4.0 * volts, expected_force, 1e-9 * kKd * kRate) << "k = " << k;
  }
}

TEST(BogieControlLaw, IntegralAccumulatesBackwardEuler) {
  BogieControllerParameters p = unit_params();
  p.z.ki = 1000.0;
  BogieControlLaw law(p);
  constexpr double kError = 1e-4;
  for (int k = 1; k <= 50; ++k) {
    const CoilVoltages v = law.update(valid(gaps_from(kZ0 - kError, 0, 0)), kPeriod);
    // I_k = Σ ki·e·T, including the current period.
    ASSERT_NEAR(4.0 * v.voltage_v[0], 1000.0 * kError * kPeriod * k, 1e-12) << "k = " << k;
  }
}

TEST(BogieControlLaw, AntiWindupStopsIntegratingWhileClamped) {
  BogieControllerParameters p = unit_params();
  p.z.kp = 1.0e5;
  p.z.ki = 1000.0;
  p.voltage_limit_v = 24.0;
  BogieControlLaw law(p);
  // Phase 1, unclamped: 10 periods at e = 0.1 mm → I = 10·ki·e·T = 1e-3 N.
  for (int k = 0; k < 10; ++k) {
    const CoilVoltages v = law.update(valid(gaps_from(kZ0 - 1e-4, 0, 0)), kPeriod);
    ASSERT_LT(v.voltage_v[0], 24.0);
  }
  // Phase 2, clamped: e = 10 mm asks for 1000 N; every coil sits at the limit.
  for (int k = 0; k < 50; ++k) {
    const CoilVoltages v = law.update(valid(gaps_from(kZ0 - 1e-2, 0, 0)), kPeriod);
    for (const double volts : v.voltage_v) ASSERT_EQ(volts, 24.0);
  }
  // Phase 3, at the setpoint: only the integral acts, and it holds phase 1's value alone
  // (without anti-windup it would hold 0.5 N more).
  const CoilVoltages v = law.update(valid(gaps_from(kZ0, 0, 0)), kPeriod);
  for (const double volts : v.voltage_v) EXPECT_NEAR(4.0 * volts, 1e-3, 1e-12);
}

TEST(BogieControlLaw, ClampsToTheVoltageLimitBothWays) {
  BogieControllerParameters p = proportional_only(1.0e6, 0.0, 0.0);
  p.voltage_limit_v = 12.0;
  BogieControlLaw law(p);
  for (const double v : law.update(valid(gaps_from(kZ0 - 5e-3, 0, 0)), kPeriod).voltage_v)
    EXPECT_EQ(v, 12.0);
  for (const double v : law.update(valid(gaps_from(kZ0 + 5e-3, 0, 0)), kPeriod).voltage_v)
    EXPECT_EQ(v, -12.0);
}

TEST(BogieControlLaw, HoldsTheLastValidGapOnDropoutOrSaturation) {
  BogieControllerParameters p = proportional_only(1.0e4, 3.0e3, 2.0e3);
  p.z.kd = 100.0;
  p.z.ki = 500.0;
  const PoleArray first = gaps_from(0.0268, 0.4e-3, -0.2e-3);
  const PoleArray second = gaps_from(0.0262, -0.1e-3, 0.3e-3);
  for (const std::uint32_t flag :
       {gap_status::kDropout, gap_status::kSaturatedLow, gap_status::kSaturatedHigh}) {
    BogieControlLaw flagged(p);
    BogieControlLaw reference(p);
    flagged.update(valid(first), kPeriod);
    reference.update(valid(first), kPeriod);
    GapReadings bad = valid(second);
    bad.gap_m[2] = 0.0;  // garbage under the flag
    bad.status[2] = flag;
    PoleArray held = second;
    held[2] = first[2];
    const CoilVoltages got = flagged.update(bad, kPeriod);
    const CoilVoltages want = reference.update(valid(held), kPeriod);
    for (std::size_t i = 0; i < kPoles; ++i) EXPECT_EQ(got.voltage_v[i], want.voltage_v[i]);
  }
}

TEST(BogieControlLaw, UsesTheReadingWhenNothingValidYet) {
  BogieControllerParameters p = proportional_only(1.0e4, 3.0e3, 2.0e3);
  BogieControlLaw flagged(p);
  BogieControlLaw reference(p);
  const PoleArray gaps = gaps_from(0.0262, 0.1e-3, 0.3e-3);
  GapReadings readings = valid(gaps);
  readings.status[1] = gap_status::kDropout;
  const CoilVoltages got = flagged.update(readings, kPeriod);
  const CoilVoltages want = reference.update(valid(gaps), kPeriod);
  for (std::size_t i = 0; i < kPoles; ++i) EXPECT_EQ(got.voltage_v[i], want.voltage_v[i]);
  // A NaN with no valid reading to fall back on cannot be controlled.
  BogieControlLaw blind(p);
  GapReadings nan_readings = valid(gaps);
  nan_readings.gap_m[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(blind.update(nan_readings, kPeriod), ModelError);
}

// Hosts a BogieController with hand-built frames.
CoilVoltages step_component(BogieController& controller, const GapReadings& gaps, std::uint64_t k) {
  const Signal input = gaps;
  const std::array<const Signal*, 1> inputs{&input};
  std::array<Signal, 1> outputs{};
  std::array<WrittenFlag, 1> written{};
  const InputFrame in(inputs);
  OutputFrame out(outputs, written);
  StepContext ctx;
  ctx.step = k;
  ctx.period_ns = 1'000'000;
  ctx.time_ns = static_cast<std::int64_t>(k) * ctx.period_ns;
  controller.output(ctx, in, out);
  controller.advance(ctx, in);
  EXPECT_TRUE(written[0]);
  return outputs[0].get<CoilVoltages>();
}

TEST(BogieController, DeclaresGapsInputAndCommandOutput) {
  const BogieController controller(unit_params());
  ASSERT_EQ(controller.inputs().size(), 1u);
  EXPECT_EQ(controller.inputs()[0].topic, topics::kBogieGaps);
  EXPECT_EQ(controller.inputs()[0].signal_type, signal_type<GapReadings>());
  EXPECT_EQ(controller.inputs()[0].feedthrough, Feedthrough::kDirect);
  ASSERT_EQ(controller.outputs().size(), 1u);
  EXPECT_EQ(controller.outputs()[0].topic, topics::kBogieCoilCommand);
  EXPECT_EQ(controller.outputs()[0].signal_type, signal_type<CoilVoltages>());
}

TEST(BogieController, AComputeDelayMakesTheGapsNoFeedthroughInput) {
  BogieControllerParameters p = unit_params();
  p.compute_delay_samples = 1;
  const BogieController delayed(p);
  ASSERT_EQ(delayed.inputs().size(), 1u);
  EXPECT_EQ(delayed.inputs()[0].feedthrough, Feedthrough::kNone);
}

TEST(BogieController, ComputeDelayShiftsTheOutputByExactlyDSamples) {
  for (const std::uint32_t delay : {0u, 1u, 3u}) {
    BogieControllerParameters p = proportional_only(1.0e4, 3.0e3, 2.0e3);
    p.z.kd = 50.0;
    p.z.ki = 200.0;
    p.compute_delay_samples = delay;
    BogieController controller(p);
    BogieControlLaw law(p);  // the same law, undelayed
    StepContext period_source;
    period_source.period_ns = 1'000'000;
    const double period_s = period_source.period_s();  // bit-identical to the component's
    std::vector<CoilVoltages> undelayed;
    for (std::uint64_t k = 0; k < 30; ++k) {
      const double t = static_cast<double>(k) * period_s;
      const GapReadings gaps =
          valid(gaps_from(kZ0 - 1e-3 * std::sin(200.0 * t), 1e-3 * std::cos(150.0 * t), 0.0));
      undelayed.push_back(law.update(gaps, period_s));
      const CoilVoltages published = step_component(controller, gaps, k);
      for (std::size_t i = 0; i < kPoles; ++i) {
        const double expected = k >= delay ? undelayed[k - delay].voltage_v[i] : 0.0;
        ASSERT_EQ(published.voltage_v[i], expected) << "delay " << delay << ", k " << k;
      }
    }
  }
}

}  // namespace
}  // namespace maglev::controller
