#include "maglev/plant/pole_force.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace maglev::plant {
namespace {

TEST(PoleForce, FourPolesCarryTheWeightAtTheEquilibriumGap) {
  const BogieParameters params;
  const double z0 = equilibrium_gap_m(params);
  const double weight_n = params.mass_kg * params.gravity_m_s2;
  EXPECT_NEAR(4.0 * pole_force_n(params.pole, z0) / weight_n, 1.0, 1e-12);
  // Table 2 gives 27.23 mm; Eq. (2) with g = 9.81 gives 27.21 mm.
  EXPECT_NEAR(z0 * 1e3, 27.21, 0.02);
}

TEST(PoleForce, StiffnessAtEquilibrium) {
  const BogieParameters params;
  const double z0 = equilibrium_gap_m(params);
  EXPECT_NEAR(pole_stiffness_n_per_m(params.pole, z0) * 1e-3, -18.25, 0.1);
}

TEST(PoleForce, StiffnessIsTheDerivativeOfTheForce) {
  const HalbachPoleParameters pole;
  const double gap_m = 0.025;
  const double step_m = 1e-6;
  const double central_difference =
      (pole_force_n(pole, gap_m + step_m) - pole_force_n(pole, gap_m - step_m)) / (2.0 * step_m);
  EXPECT_NEAR(pole_stiffness_n_per_m(pole, gap_m) / central_difference, 1.0, 1e-8);
}

TEST(PoleForce, CalibrationScalesTheStrictSiForce) {
  // Strict SI (calibration 1) gives about 1/1000 of the weight per pole (bogie_paper.md).
  HalbachPoleParameters strict_si;
  strict_si.force_calibration = 1.0;
  const HalbachPoleParameters calibrated;
  const double gap_m = 0.0272;
  EXPECT_NEAR(pole_force_n(calibrated, gap_m) / pole_force_n(strict_si, gap_m), 1000.0, 1e-9);
  EXPECT_NEAR(pole_force_n(strict_si, gap_m), 0.158, 0.002);
}

TEST(PoleForce, ForceDecaysExponentiallyWithTheGap) {
  const HalbachPoleParameters pole;
  const double k = halbach_wavenumber_per_m(pole);
  EXPECT_NEAR(k, 2.0 * std::numbers::pi / 0.048, 1e-9);
  const double ratio = pole_force_n(pole, 0.030) / pole_force_n(pole, 0.020);
  EXPECT_NEAR(ratio, std::exp(-2.0 * k * pole.k2 * 0.010), 1e-12);
}

TEST(PoleForce, EquilibriumRejectsATooHeavyBogie) {
  BogieParameters params;
  params.mass_kg = 2000.0;  // more than the 4 poles lift at zero gap
  EXPECT_THROW(equilibrium_gap_m(params), std::invalid_argument);
}

}  // namespace
}  // namespace maglev::plant
