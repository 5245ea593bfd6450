// The Maggy shadow plant: its pose fit, and the shadow beside a simulated plant (the same
// model: residuals at rounding level; a different one: the pull-back keeps the residuals near
// the model's own error where an open-loop shadow drifts off).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "maglev/hbridge/hbridge_amplifier.hpp"
#include "maglev/maggy/equilibrium.hpp"
#include "maglev/maggy/maggy_plant.hpp"
#include "maglev/maggy_shadow/maggy_shadow.hpp"
#include "maglev/maggy_shadow/pose_fit.hpp"

namespace maglev::maggy_shadow {
namespace {

constexpr std::int64_t kPeriodNs = 200'000;  // the rig's 5 kHz

Signal output_of(Component& component, std::span<const Signal* const> inputs,
                 const StepContext& ctx) {
  std::array<Signal, 1> values{};
  std::array<std::uint8_t, 1> written{};
  OutputFrame out(values, written);
  component.output(ctx, InputFrame(inputs), out);
  EXPECT_EQ(written[0], 1);
  return values[0];
}

TEST(PoseFit, RecoversThePoseFromNoiseFreeReadings) {
  const maggy::MaggyModel model(maggy::maggy_v2_parameters(), {});
  const auto& sensors = model.params().field_sensor_positions_m;
  const double z0 = maggy::floating_equilibrium(model, std::nullopt, "test").z_m;
  maggy::MagnetStateVector truth = maggy::rest_state_on_axis(z0);
  truth.px() += 1.5e-3;
  truth.py() -= 0.7e-3;
  truth.pz() += 0.4e-3;
  truth.roll() = 0.02;
  truth.pitch() = -0.015;
  const maggy::SolenoidCurrents currents{0.3, -0.2, 0.1, 0.05};
  const Eigen::VectorXd measured = maggy::sensor_field(model, sensors, truth, currents);
  const PoseFit fit = fit_pose(model, sensors, measured, std::vector<bool>(sensors.size(), true),
                               currents, maggy::rest_state_on_axis(z0), 20);
  EXPECT_GT(fit.rms_before_t, 1e-4);
  EXPECT_LT(fit.rms_after_t, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fit.pose(i), truth.x(i), 1e-7) << "position " << i;
  for (int i = 3; i < 5; ++i) EXPECT_NEAR(fit.pose(i), truth.x(i), 1e-5) << "angle " << i;
}

TEST(PoseFit, FewerThanTwoFreshSensorsAreRefused) {
  const maggy::MaggyModel model(maggy::maggy_v2_parameters(), {});
  const auto& sensors = model.params().field_sensor_positions_m;
  const Eigen::VectorXd measured = Eigen::VectorXd::Zero(3 * sensors.size());
  EXPECT_THROW(fit_pose(model, sensors, measured, {true, false, false}, {},
                        maggy::rest_state_on_axis(0.03), 3),
               std::invalid_argument);
}

struct Residuals {
  double rms_t = 0.0;
  double peak_t = 0.0;
  std::uint64_t pulled_back = 0;
  std::uint64_t resets = 0;
  std::vector<int> starting_at;  // samples without a prediction
};

// The plant, its H-bridges and the shadow side by side for `steps` samples under constant
// duties; the shadow reads the plant's true field (noise-free sensors), except over the
// `missed` steps [first, first + count), which it skips as beside a real-time run.
struct Missed {
  int first = -1;
  int count = 0;
};
Residuals beside(const maggy::MaggyPlantConfig& plant_config,
                 const MaggyShadowConfig& shadow_config, int steps, Missed missed = {}) {
  maggy::MaggyPlant plant(plant_config);
  hbridge::HBridgeAmplifier amplifier({});
  MaggyShadow shadow(shadow_config);
  PwmDuties duties;
  duties.duty = {300, -200, 100, 0};
  const Signal duty_signal = duties;
  Residuals r;
  double sum_sq = 0.0;
  std::uint64_t n = 0;
  for (int k = 0; k < steps; ++k) {
    const StepContext ctx{static_cast<std::uint64_t>(k), k * kPeriodNs, kPeriodNs};
    const Signal truth = output_of(plant, {}, ctx);
    FieldReadings readings;
    readings.sensor_count = truth.get<MagnetTruth>().field_sensor_count;
    readings.field_t = truth.get<MagnetTruth>().field_t;
    const Signal field = readings;
    const std::array<const Signal*, 2> shadow_in{&duty_signal, &field};
    const bool skipped = k >= missed.first && k < missed.first + missed.count;
    const Signal prediction =
        skipped ? Signal(FieldPrediction{}) : output_of(shadow, shadow_in, ctx);
    const auto& p = prediction.get<FieldPrediction>();
    if (p.flags & shadow_status::kStarting) r.starting_at.push_back(k);
    for (std::size_t s = 0; s < p.sensor_count && !(p.flags & shadow_status::kStarting); ++s)
      for (double e : p.residual_t[s]) {
        sum_sq += e * e;
        ++n;
        r.peak_t = std::max(r.peak_t, std::abs(e));
      }
    r.pulled_back += (p.flags & shadow_status::kPulledBack) ? 1 : 0;
    const std::array<const Signal*, 1> duty_in{&duty_signal};
    const Signal currents = output_of(amplifier, duty_in, ctx);
    const std::array<const Signal*, 1> currents_in{&currents};
    plant.advance(ctx, InputFrame(currents_in));
    if (!skipped) shadow.advance(ctx, InputFrame(shadow_in));
  }
  r.rms_t = std::sqrt(sum_sq / static_cast<double>(n));
  r.resets = shadow.resets();
  return r;
}

maggy::MaggyPlantConfig offset_plant() {
  maggy::MaggyPlantConfig config;
  config.initial_offset[0] = 1e-3;  // x
  config.initial_offset[4] = 0.01;  // pitch
  return config;
}

TEST(MaggyShadow, TheSameModelPredictsTheReadingsToRounding) {
  MaggyShadowConfig config;
  const Residuals r = beside(offset_plant(), config, 250);
  EXPECT_LT(r.peak_t, 1e-7) << "rms " << r.rms_t;
  EXPECT_EQ(r.pulled_back, 50u);  // the first sample, then every 5th (0, 5, ..., 245)
  EXPECT_EQ(r.resets, 0u);
  EXPECT_EQ(r.starting_at, std::vector<int>{0});
}

// Steps it missed (20 ms: the magnet moved meanwhile) leave its state stale: the first sample
// after them is taken whole, as at the start.
TEST(MaggyShadow, AfterStepsItMissedItStartsAgainFromTheReadings) {
  MaggyShadowConfig config;
  const Residuals r = beside(offset_plant(), config, 250, {100, 100});
  EXPECT_EQ(r.starting_at, (std::vector<int>{0, 200}));
  // Measured: peak 0.017 mT (the velocity is 20 ms old until the next pull-backs), against
  // 0.32 mT when the stale state is kept.
  EXPECT_LT(r.peak_t, 0.05e-3) << "rms " << r.rms_t;
  EXPECT_EQ(r.resets, 0u);
}

TEST(MaggyShadow, APullBackKeepsADifferentModelNearWhereAnOpenLoopShadowDriftsOff) {
  maggy::MaggyPlantConfig rig = offset_plant();
  rig.params.magnet.polarisation_t *= 0.97;  // the "rig": polarisation −3 %
  MaggyShadowConfig pulled;
  MaggyShadowConfig open = pulled;
  open.pull_back.every_steps = 0;
  const Residuals with = beside(rig, pulled, 500);
  const Residuals without = beside(rig, open, 500);
  // The model's own error is there either way (the residual is what the issue asks to see)...
  EXPECT_GT(with.rms_t, 1e-5);
  // ...but left alone the shadow drifts away from the rig's magnet, which the readings show.
  // Measured: RMS 0.025 mT pulled back every 5 samples, 0.19 mT open loop, over 0.1 s.
  EXPECT_GT(without.rms_t, 3.0 * with.rms_t) << with.rms_t << " vs " << without.rms_t;
  EXPECT_EQ(without.pulled_back, 1u);  // only the first sample's whole fit
}

// Readings with too few fresh sensors give no pose: the shadow waits for the next ones, says
// it did not pull back, and keeps every residual at 0 until it has started.
TEST(MaggyShadow, WithoutTwoFreshSensorsItWaitsToStart) {
  maggy::MaggyPlant plant(offset_plant());
  MaggyShadow shadow({});
  const Signal duties = PwmDuties{};
  const StepContext first{0, 0, kPeriodNs};
  const auto& truth = output_of(plant, {}, first).get<MagnetTruth>();
  FieldReadings readings;
  readings.sensor_count = 3;
  readings.field_t = truth.field_t;
  readings.status = {0, field_status::kDropout, field_status::kSaturated};
  const Signal stale = readings;
  const std::array<const Signal*, 2> stale_in{&duties, &stale};
  const auto p0 = output_of(shadow, stale_in, first).get<FieldPrediction>();
  EXPECT_EQ(p0.flags, shadow_status::kStarting);
  for (const auto& sensor : p0.residual_t)
    for (double e : sensor) EXPECT_EQ(e, 0.0);
  shadow.advance(first, InputFrame(stale_in));
  readings.status = {0, 0, field_status::kDropout};
  const Signal fresh = readings;
  const std::array<const Signal*, 2> fresh_in{&duties, &fresh};
  const StepContext second{1, kPeriodNs, kPeriodNs};
  const auto p1 = output_of(shadow, fresh_in, second).get<FieldPrediction>();
  EXPECT_EQ(p1.flags, shadow_status::kStarting | shadow_status::kPulledBack);
}

}  // namespace
}  // namespace maglev::maggy_shadow
