// The R-L coil behind the voltage amplifier (coil.hpp): exact first-order response, supply
// saturation, current limit, energy.
#include "maglev/ball/coil.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace maglev::ball {
namespace {

constexpr double kL = 0.4125;
constexpr double kStepS = 1e-4;

TEST(BallCoil, TheStepResponseIsTheAnalyticFirstOrderOne) {
  const CoilParameters params;  // R = 11 Ω, τ = L/R = 37.5 ms
  RlCoil coil(params);
  const double v = 5.0;
  const double i_inf = v / params.resistance_ohm;
  const double tau = kL / params.resistance_ohm;
  for (int k = 1; k <= 2000; ++k) {
    const CoilStep step = coil.step(v, kL, kStepS);
    const double t1 = k * kStepS;
    const double t0 = t1 - kStepS;
    EXPECT_NEAR(step.end_current_a, i_inf * (1.0 - std::exp(-t1 / tau)), 1e-13) << k;
    // Mean over [t0, t1] of i_inf·(1 − e^{−t/τ}).
    const double mean = i_inf * (1.0 - tau / kStepS * (std::exp(-t0 / tau) - std::exp(-t1 / tau)));
    EXPECT_NEAR(step.mean_current_a, mean, 1e-12) << k;
    EXPECT_EQ(step.status, 0u);
    EXPECT_DOUBLE_EQ(step.mean_voltage_v, v);
  }
  EXPECT_NEAR(coil.current_a(), i_inf * (1.0 - std::exp(-0.2 / tau)), 1e-13);
}

// Energy drawn = ∫ V·i dt = V·(i_inf·t − i_inf·τ·(1 − e^{−t/τ})) from rest, and at steady
// state the power is V·i = V²/R.
TEST(BallCoil, TheEnergyDrawnIsTheIntegralOfVoltageTimesCurrent) {
  const CoilParameters params;
  RlCoil coil(params);
  const double v = 12.0;
  const double r = params.resistance_ohm;
  const double tau = kL / r;
  double energy_j = 0.0;
  for (int k = 0; k < 1000; ++k) energy_j += coil.step(v, kL, kStepS).energy_j;
  const double t = 0.1;
  EXPECT_NEAR(energy_j, v * (v / r) * (t - tau * (1.0 - std::exp(-t / tau))), 1e-9);
  RlCoil steady(params, v / r);
  const CoilState state = coil_state(steady.step(v, kL, kStepS), kStepS);
  EXPECT_NEAR(state.power_w, v * v / r, 1e-9);
  EXPECT_NEAR(state.current_a, v / r, 1e-12);
}

TEST(BallCoil, TheSupplySaturatesTheCommand) {
  RlCoil coil(CoilParameters{});
  CoilStep step = coil.step(30.0, kL, kStepS);
  EXPECT_EQ(step.mean_voltage_v, 24.0);
  EXPECT_EQ(step.status, coil_status::kSupplySaturated);
  step = coil.step(-100.0, kL, kStepS);
  EXPECT_EQ(step.mean_voltage_v, -24.0);
  EXPECT_EQ(step.status, coil_status::kSupplySaturated);
  const double before_a = coil.current_a();
  step = coil.step(std::nan(""), kL, kStepS);  // not a voltage: 0 V, flagged
  EXPECT_EQ(step.mean_voltage_v, 0.0);
  EXPECT_EQ(step.status, coil_status::kSupplySaturated);
  EXPECT_LT(std::abs(coil.current_a()), std::abs(before_a));  // decays towards 0
}

// With the Quanser numbers the supply alone keeps the current under IC_MAX = 3 A
// (24 V / 11 Ω = 2.18 A), so the limit is exercised with a 48 V supply: i_inf = 4.36 A.
TEST(BallCoil, TheDriverHoldsTheCurrentAtItsLimit) {
  CoilParameters params;
  params.supply_v = 48.0;
  const double r = params.resistance_ohm;
  const double tau = kL / r;
  const double i_inf = 48.0 / r;
  const double t_star = tau * std::log(i_inf / (i_inf - 3.0));  // 43.5 ms
  RlCoil coil(params);
  const int step_of_limit = static_cast<int>(std::floor(t_star / kStepS));
  for (int k = 0; k < step_of_limit; ++k) {
    const CoilStep step = coil.step(48.0, kL, kStepS);
    ASSERT_EQ(step.status, 0u) << k;
    ASSERT_LT(step.end_current_a, 3.0);
  }
  const double t0 = step_of_limit * kStepS;
  const CoilStep limited = coil.step(48.0, kL, kStepS);
  EXPECT_EQ(limited.status, coil_status::kCurrentLimited);
  EXPECT_EQ(limited.end_current_a, 3.0);
  // Mean: the free rise over [t0, t*] and 3 A over [t*, t0 + h].
  const double free_integral =
      i_inf * (t_star - t0) - i_inf * tau * (std::exp(-t0 / tau) - std::exp(-t_star / tau));
  EXPECT_NEAR(limited.mean_current_a, (free_integral + 3.0 * (t0 + kStepS - t_star)) / kStepS,
              1e-9);
  EXPECT_LT(limited.mean_voltage_v, 48.0);
  const CoilStep held = coil.step(48.0, kL, kStepS);
  EXPECT_EQ(held.status, coil_status::kCurrentLimited);
  EXPECT_EQ(held.mean_current_a, 3.0);
  EXPECT_NEAR(held.mean_voltage_v, 3.0 * r, 1e-12);  // what holds 3 A in the coil
  EXPECT_NEAR(held.energy_j, 3.0 * 3.0 * r * kStepS, 1e-12);
  // A lower command releases it.
  EXPECT_EQ(coil.step(0.0, kL, kStepS).status, 0u);
  EXPECT_LT(coil.current_a(), 3.0);
}

TEST(BallCoil, BadInputsAreRejected) {
  CoilParameters params;
  params.resistance_ohm = 0.0;
  EXPECT_THROW(RlCoil{params}, std::invalid_argument);
  EXPECT_THROW(RlCoil(CoilParameters{}, 3.5), std::invalid_argument);
  RlCoil coil{CoilParameters{}};
  EXPECT_THROW(coil.step(1.0, 0.0, kStepS), std::invalid_argument);
  EXPECT_THROW(coil.step(1.0, kL, -1.0), std::invalid_argument);
  EXPECT_THROW(coil_state(CoilStep{}, 0.0), std::invalid_argument);
}

// Coil faults (core/coil_condition.hpp) on the ball's coil: L = 0.4125 H, R = 11 Ω.
TEST(BallCoil, CoilFaultsOpenShortSagAndLimit) {
  RlCoil coil(CoilParameters{}, 1.0);
  coil.set_condition({.open = true});
  const CoilStep open = coil.step(10.0, 0.4125, 1e-3);
  EXPECT_EQ(open.mean_current_a, 0.0);
  EXPECT_EQ(coil.current_a(), 0.0);
  EXPECT_EQ(open.status, coil_status::kOpenCircuit);

  RlCoil shorted(CoilParameters{}, 1.0);
  shorted.set_condition({.shorted = true});
  const double tau_s = 0.4125 / 11.0;
  const CoilStep decay = shorted.step(24.0, 0.4125, tau_s);
  EXPECT_NEAR(decay.end_current_a, std::exp(-1.0), 1e-12);
  EXPECT_EQ(decay.mean_voltage_v, 0.0);

  RlCoil sagged(CoilParameters{});
  sagged.set_condition({.supply_scale = 0.5});
  EXPECT_EQ(sagged.step(20.0, 0.4125, 1e-4).mean_voltage_v, 12.0);

  RlCoil limited(CoilParameters{}, 2.5);
  limited.set_condition({.current_limit_a = 1.0});
  limited.step(24.0, 0.4125, 1e-3);
  EXPECT_EQ(limited.current_a(), 1.0);
}

}  // namespace
}  // namespace maglev::ball
