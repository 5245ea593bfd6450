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
#include "maglev/maggy/field_sources.hpp"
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
  std::array<Vec3, 3> other_offsets_t{};  // added to offset1_z's
  std::array<double, 3> gains{1.0, 1.0, 1.0};
};

// A sensor's reading of the true field b: gain, offset, noise.
double read(const Truth& truth, std::size_t sensor, std::size_t axis, double b, Random& noise) {
  return truth.gains[sensor] * b + truth.other_offsets_t[sensor][axis] +
         (sensor == 0 && axis == 2 ? truth.offset1_z_t : 0.0) + kNoiseT * noise.normal();
}

// Duties that step every 2 ms, each coil its own pattern.
PwmDuties stepping_duties(int k, int amplitude) {
  PwmDuties duties;
  for (std::size_t i = 0; i < 4; ++i)
    duties.duty[i] =
        static_cast<std::int16_t>(((k / 10 + static_cast<int>(i)) % 3 - 1) * amplitude);
  return duties;
}

hbridge::HBridgeAmplifier amplifier_of(const Truth& truth) {
  hbridge::HBridgeAmplifierConfig amplifier_config;
  for (auto& c : amplifier_config.channels) {
    c.resistance_ohm = truth.resistance_ohm;
    c.inductance_h = truth.inductance_h;
  }
  return hbridge::HBridgeAmplifier(amplifier_config);
}

// The coils' currents over sample k from their duties.
Signal currents_over(hbridge::HBridgeAmplifier& amplifier, const StepContext& ctx,
                     const PwmDuties& duties) {
  const Signal duty_signal = duties;
  const std::array<const Signal*, 1> duty_in{&duty_signal};
  std::array<Signal, 1> currents{};
  std::array<std::uint8_t, 1> written{};
  OutputFrame current_out(currents, written);
  amplifier.output(ctx, InputFrame(duty_in), current_out);
  return currents[0];
}

// 0.1 s of the rig under duties that step every 2 ms (each coil its own pattern), read by
// noisy sensors with the offset.
MaggyMeasuredRun rig_run(const Truth& truth) {
  maggy::MaggyPlantConfig plant_config;
  plant_config.params.magnet.polarisation_t = truth.polarisation_t;
  plant_config.initial_offset[0] = 0.5e-3;
  for (auto& solenoid : plant_config.params.solenoids) solenoid.radius_m *= truth.radius_factor;
  maggy::MaggyPlant plant(plant_config);
  hbridge::HBridgeAmplifier amplifier = amplifier_of(truth);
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
        readings.field_t[s][axis] = read(truth, s, axis, magnet.field_t[s][axis], noise);
    const PwmDuties duties = stepping_duties(k, 900);
    run.fields.push_back(readings);
    run.duties.push_back(duties);
    const Signal currents = currents_over(amplifier, ctx, duties);
    const std::array<const Signal*, 1> currents_in{&currents};
    plant.advance(ctx, InputFrame(currents_in));
  }
  return run;
}

// The same rig with its magnet taken off, 0.4 s under an open-loop excitation of ±400 counts
// (the most a shipped one may add is 409): the sensors read the base and the coils alone.
MaggyMeasuredRun rig_run_without_magnet(const Truth& truth) {
  maggy::MaggyParameters params = maggy::maggy_v2_parameters();
  for (auto& solenoid : params.solenoids) solenoid.radius_m *= truth.radius_factor;
  const maggy::FieldSources sources(params, {});
  hbridge::HBridgeAmplifier amplifier = amplifier_of(truth);
  Random noise(derive_seed(8, "calibration test", 0));
  MaggyMeasuredRun run;
  maggy::SolenoidCurrents held{};
  for (int k = 0; k < 2000; ++k) {
    const StepContext ctx{static_cast<std::uint64_t>(k), k * kPeriodNs, kPeriodNs};
    FieldReadings readings;
    readings.sensor_count = 3;
    for (std::size_t s = 0; s < 3; ++s) {
      const Eigen::Vector3d b = sources.field_at(params.field_sensor_positions_m[s], held);
      for (std::size_t axis = 0; axis < 3; ++axis)
        readings.field_t[s][axis] = read(truth, s, axis, b(static_cast<Eigen::Index>(axis)), noise);
    }
    const PwmDuties duties = stepping_duties(k, 400);
    run.fields.push_back(readings);
    run.duties.push_back(duties);
    held = currents_over(amplifier, ctx, duties).get<maglev::SolenoidCurrents>().current_a;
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

// The rig as scenarios/maggy_rig_perturbed_sensors.json: every sensor offset off by up to
// 0.3 mT, the coils' R, L and radius factor off. With the magnet on the rig, J and the offsets
// trade off (the poses are free); from a run without it the offsets and coils come out alone,
// and a hover run with them in the model then gives J.
Truth perturbed_rig() {
  Truth truth;
  truth.inductance_h = 7.5e-3;
  truth.radius_factor = 1.05;
  truth.other_offsets_t = {Vec3{0.1e-3, -0.2e-3, 0.0}, Vec3{0.3e-3, 0.0, -0.15e-3},
                           Vec3{0.0, 0.25e-3, 0.1e-3}};
  return truth;
}

double offset_of(const Truth& truth, std::size_t sensor, std::size_t axis) {
  return truth.other_offsets_t[sensor][axis] + (sensor == 0 && axis == 2 ? truth.offset1_z_t : 0.0);
}

TEST(MaggyCalibration, ARunWithoutTheMagnetGivesTheOffsetsAndThenAHoverRunGivesThePolarisation) {
  const Truth truth = perturbed_rig();
  const MaggyFit sensors =
      fit_maggy({}, rig_run_without_magnet(truth), {"offsets", "radius_factor", "coil_r", "coil_l"},
                {.samples = 1000, .magnet_on_rig = false});
  EXPECT_TRUE(sensors.converged);
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const auto& o = named(sensors, "offset" + std::to_string(s + 1) + "_" + "xyz"[axis]);
      EXPECT_NEAR(o.value, offset_of(truth, s, axis), 4 * o.standard_error) << o.name;
      EXPECT_LT(o.standard_error, 0.04e-3) << o.name;  // small against 0.1–0.3 mT
    }
  }
  const auto& a = named(sensors, "radius_factor");
  const auto& r = named(sensors, "coil_r");
  const auto& l = named(sensors, "coil_l");
  EXPECT_NEAR(a.value, truth.radius_factor, 4 * a.standard_error) << a.standard_error;
  EXPECT_NEAR(r.value, truth.resistance_ohm, 4 * r.standard_error) << r.standard_error;
  EXPECT_NEAR(l.value, truth.inductance_h, 4 * l.standard_error) << l.standard_error;
  // Measured: each offset within 2.2 standard errors of 3.2 µT, the radius factor 1.0443 ±
  // 0.0054, R 4.360 ± 0.065 Ω, L 7.41 ± 0.10 mH. Nothing but the sensors' noise is left: no
  // pose takes a share of it.
  EXPECT_LT(sensors.rms_after_t, 1.05 * kNoiseT);
  EXPECT_GT(sensors.rms_after_t, 0.95 * kNoiseT);
  EXPECT_THROW(fit_maggy({}, rig_run_without_magnet(truth), {"polarisation"},
                         {.samples = 200, .magnet_on_rig = false}),
               std::invalid_argument);

  // J from the hover run, every other parameter as the run without the magnet fitted them.
  const MaggyMeasuredRun hover = rig_run(truth);
  const MaggyFit j_fit = fit_maggy(sensors.fitted, hover, {"polarisation"});
  const auto& j = named(j_fit, "polarisation");
  // Measured 0.9786 ± 0.0028, 3.1 standard errors; the exact model gives 2.4 on this run.
  EXPECT_NEAR(j.value, truth.polarisation_t, 4 * j.standard_error) << j.standard_error;
  EXPECT_LT(j.standard_error, 0.006);
  // From the hover run alone, with every offset free, J is lost in them (1.68 ± 1.73 at 200
  // samples, not converged).
  const MaggyFit alone = fit_maggy({}, hover, {"polarisation", "offsets"}, {.samples = 100});
  EXPECT_GT(named(alone, "polarisation").standard_error, 5 * j.standard_error);
}

TEST(MaggyCalibration, TooFewSamplesAreRefused) {
  EXPECT_THROW(fit_maggy({}, rig_run(Truth{}), {"coil_r"}, {.samples = 5}), std::invalid_argument);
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
