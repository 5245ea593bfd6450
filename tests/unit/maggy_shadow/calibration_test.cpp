// Maggy's static calibration: a "rig" whose truth is not the model (polarisation −3 %, sensor
// 1's Bz offset +0.2 mT, coil R +10 %) is simulated with noisy sensors, and the fit recovers
// each parameter within a few standard errors, which the noise sets.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "maglev/core/rng.hpp"
#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/maggy_plant.hpp"
#include "maglev/maggy_shadow/maggy_calibration.hpp"

namespace maglev::maggy_shadow {
namespace {

constexpr std::int64_t kPeriodNs = 200'000;
constexpr double kNoiseT = 1e-4;  // the rig's 0.1 mT per axis

struct Truth {
  double polarisation_t = 1.0 * 0.97;
  double resistance_ohm = 4.4;
  double offset1_z_t = 2e-4;
  double inductance_h = 6.5e-3;  // the model's
  double radius_factor = 1.0;
};

// 0.1 s of the rig under duties that step every 2 ms (each coil its own pattern), read by
// noisy sensors with the offset.
MaggyMeasuredRun rig_run(const Truth& truth) {
  maggy::MaggyPlantConfig plant_config;
  plant_config.params.magnet.polarisation_t = truth.polarisation_t;
  plant_config.initial_offset[0] = 0.5e-3;
  for (auto& solenoid : plant_config.params.solenoids) solenoid.radius_m *= truth.radius_factor;
  maggy::MaggyPlant plant(plant_config);
  hbridge::HBridgeAmplifierConfig amplifier_config;
  for (auto& c : amplifier_config.channels) {
    c.resistance_ohm = truth.resistance_ohm;
    c.inductance_h = truth.inductance_h;
  }
  hbridge::HBridgeAmplifier amplifier(amplifier_config);
  Random noise(derive_seed(7, "calibration test", 0));
  MaggyMeasuredRun run;
  for (int k = 0; k < 500; ++k) {
    const StepContext ctx{static_cast<std::uint64_t>(k), k * kPeriodNs, kPeriodNs};
    std::array<Signal, 1> values{};
    std::array<std::uint8_t, 1> written{};
    OutputFrame out(values, written);
    plant.output(ctx, InputFrame({}), out);
    const auto& magnet = values[0].get<MagnetTruth>();
    FieldReadings readings;
    readings.sensor_count = 3;
    for (std::size_t s = 0; s < 3; ++s)
      for (std::size_t axis = 0; axis < 3; ++axis)
        readings.field_t[s][axis] = magnet.field_t[s][axis] + kNoiseT * noise.normal() +
                                    (s == 0 && axis == 2 ? truth.offset1_z_t : 0.0);
    PwmDuties duties;
    for (std::size_t i = 0; i < 4; ++i)
      duties.duty[i] = static_cast<std::int16_t>(((k / 10 + static_cast<int>(i)) % 3 - 1) * 900);
    run.fields.push_back(readings);
    run.duties.push_back(duties);
    const Signal duty_signal = duties;
    const std::array<const Signal*, 1> duty_in{&duty_signal};
    std::array<Signal, 1> currents{};
    OutputFrame current_out(currents, written);
    amplifier.output(ctx, InputFrame(duty_in), current_out);
    const std::array<const Signal*, 1> currents_in{&currents[0]};
    plant.advance(ctx, InputFrame(currents_in));
  }
  return run;
}

const FittedParameter& named(const MaggyFit& fit, const std::string& name) {
  for (const auto& p : fit.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no " + name);
}

TEST(MaggyCalibration, RecoversPolarisationCoilResistanceAndASensorOffset) {
  const Truth truth;
  const MaggyFit fit = fit_maggy({}, rig_run(truth), {"polarisation", "coil_r", "offset1_z"});
  EXPECT_TRUE(fit.converged);
  EXPECT_EQ(fit.samples, 200u);
  const auto& j = named(fit, "polarisation");
  const auto& r = named(fit, "coil_r");
  const auto& b = named(fit, "offset1_z");
  EXPECT_EQ(j.initial, 1.0);
  EXPECT_EQ(r.initial, 4.0);
  // Within 4 standard errors (measured: 1.7, 1.0 and 0.2), and each error small against the
  // perturbation it measures (0.0037 of 0.03, 0.032 of 0.4 Ω, 0.028 of 0.2 mT).
  EXPECT_NEAR(j.value, truth.polarisation_t, 4 * j.standard_error) << j.standard_error;
  EXPECT_NEAR(r.value, truth.resistance_ohm, 4 * r.standard_error) << r.standard_error;
  EXPECT_NEAR(b.value, truth.offset1_z_t, 4 * b.standard_error) << b.standard_error;
  EXPECT_LT(j.standard_error, 0.006);
  EXPECT_LT(r.standard_error, 0.06);
  EXPECT_LT(b.standard_error, 0.05e-3);
  // What is left is the sensors' noise, less the share each sample's fitted pose takes (5 of 9
  // readings: 0.1 mT · √(4/9) = 0.067 mT); the nominal model leaves more.
  EXPECT_LT(fit.rms_after_t, 0.75 * kNoiseT);
  EXPECT_GT(fit.rms_before_t, 1.2 * fit.rms_after_t);
  EXPECT_EQ(fit.fitted.params.magnet.polarisation_t, j.value);
  EXPECT_EQ(fit.fitted.channel.resistance_ohm, r.value);
  EXPECT_EQ(fit.fitted.sensors[0].offset_t[2], b.value);
}

// The coils differ too: L +15 % (its time constant shows in each 2 ms duty step's current
// rise, re-run through the H-bridge model) and every solenoid's thin-loop radius × 1.05 (their
// field at the sensors per amp).
TEST(MaggyCalibration, RecoversTheCoilsInductanceAndRadiusFactor) {
  Truth truth;
  truth.inductance_h = 7.5e-3;
  truth.radius_factor = 1.05;
  const MaggyFit fit = fit_maggy(
      {}, rig_run(truth), {"polarisation", "coil_r", "coil_l", "radius_factor", "offset1_z"});
  EXPECT_TRUE(fit.converged);
  const auto& l = named(fit, "coil_l");
  const auto& a = named(fit, "radius_factor");
  EXPECT_EQ(l.initial, 6.5e-3);
  EXPECT_EQ(a.initial, 1.0);
  EXPECT_NEAR(l.value, truth.inductance_h, 4 * l.standard_error) << l.standard_error;
  EXPECT_NEAR(a.value, truth.radius_factor, 4 * a.standard_error) << a.standard_error;
  EXPECT_LT(l.standard_error, 0.25e-3);  // each small against its perturbation (1 mH, 0.05)
  EXPECT_LT(a.standard_error, 0.0125);
  for (const char* name : {"polarisation", "coil_r", "offset1_z"}) {
    const auto& p = named(fit, name);
    const double truth_value = std::string(name) == "polarisation" ? truth.polarisation_t
                               : std::string(name) == "coil_r"     ? truth.resistance_ohm
                                                                   : truth.offset1_z_t;
    EXPECT_NEAR(p.value, truth_value, 4 * p.standard_error) << name << " " << p.standard_error;
  }
  EXPECT_LT(fit.rms_after_t, 0.75 * kNoiseT);
  EXPECT_EQ(fit.fitted.channel.inductance_h, l.value);
  EXPECT_EQ(fit.fitted.solenoid_radius_factor, a.value);
}

TEST(MaggyCalibration, TooFewSamplesAreRefused) {
  EXPECT_THROW(fit_maggy({}, rig_run(Truth{}), {"coil_r"}, 5), std::invalid_argument);
}

TEST(MaggyCalibration, UnknownNamesAreRefusedAndGroupsExpand) {
  EXPECT_THROW(expand_maggy_fit_names({"stiffness"}), std::invalid_argument);
  const auto names = expand_maggy_fit_names({"offsets", "gain2", "gains"});
  EXPECT_EQ(names.size(), 12u);
  EXPECT_EQ(names.front(), "offset1_x");
  EXPECT_EQ(names[9], "gain2");
}

}  // namespace
}  // namespace maglev::maggy_shadow
