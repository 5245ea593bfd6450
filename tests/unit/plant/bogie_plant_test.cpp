#include "maglev/plant/bogie_plant.hpp"

#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <stdexcept>
#include <string>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"

namespace maglev::plant {
namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 ms

// Drives a BogiePlant the way a host does: output() then advance() at each step k.
class PlantDriver {
 public:
  explicit PlantDriver(BogiePlantConfig config) : plant_(std::move(config)) {}

  BogiePlant& plant() { return plant_; }

  BogieTruth output() {
    const std::array<const Signal*, 1> no_inputs{nullptr};  // kNone inputs are absent here
    const InputFrame in(std::span<const Signal* const>(no_inputs.data(), plant_.inputs().size()));
    std::array<Signal, 1> values{};
    std::array<std::uint8_t, 1> written{};
    OutputFrame out(values, written);
    plant_.output(context(), in, out);
    EXPECT_EQ(written[0], 1);
    return values[0].get<BogieTruth>();
  }

  void advance(const PoleArray& currents_a = {}) {
    CoilCurrents currents;
    currents.current_a = currents_a;
    const Signal current_signal = currents;
    const std::array<const Signal*, 1> inputs{&current_signal};
    const InputFrame in(std::span<const Signal* const>(inputs.data(), plant_.inputs().size()));
    plant_.advance(context(), in);
    ++step_;
  }

  void run(std::int64_t steps, const PoleArray& currents_a = {}) {
    for (std::int64_t i = 0; i < steps; ++i) {
      output();
      advance(currents_a);
    }
  }

 private:
  StepContext context() const {
    StepContext ctx;
    ctx.step = step_;
    ctx.time_ns = static_cast<std::int64_t>(step_) * kPeriodNs;
    ctx.period_ns = kPeriodNs;
    return ctx;
  }

  BogiePlant plant_;
  std::uint64_t step_ = 0;
};

TEST(BogiePlant, DeclaresTruthOutputAndCurrentInputOnlyWithCoils) {
  const BogiePlant passive{BogiePlantConfig{}};
  ASSERT_EQ(passive.outputs().size(), 1u);
  EXPECT_EQ(passive.outputs()[0].topic, topics::kBogieTruth);
  EXPECT_TRUE(passive.inputs().empty());

  BogiePlantConfig config;
  config.coils.enabled = true;
  const BogiePlant active{config};
  ASSERT_EQ(active.inputs().size(), 1u);
  EXPECT_EQ(active.inputs()[0].topic, topics::kBogieCoilCurrent);
  EXPECT_EQ(active.inputs()[0].feedthrough, Feedthrough::kNone);
}

TEST(BogiePlant, FirstOutputIsTheEquilibrium) {
  PlantDriver driver{BogiePlantConfig{}};
  const BogieTruth truth = driver.output();
  const double z0 = driver.plant().model().equilibrium_gap_m();
  const BogieParameters p;
  EXPECT_NEAR(z0 * 1e3, 27.21, 0.02);
  EXPECT_EQ(truth.z_m, z0);
  EXPECT_EQ(truth.alpha_rad, 0.0);
  EXPECT_EQ(truth.beta_rad, 0.0);
  EXPECT_EQ(truth.z_rate_m_s, 0.0);
  for (std::size_t i = 0; i < kPoles; ++i) {
    EXPECT_EQ(truth.pole_gap_m[i], z0);
    EXPECT_NEAR(truth.pole_force_n[i], p.mass_kg * p.gravity_m_s2 / 4.0, 1e-9);
    EXPECT_EQ(truth.coil_force_n[i], 0.0);
    EXPECT_EQ(truth.disturbance.pole_load_n[i], 0.0);
  }
}

TEST(BogiePlant, InitialOffsetsAreApplied) {
  BogiePlantConfig config;
  config.initial.z_m = 1e-3;
  config.initial.beta_rad = 0.01;
  PlantDriver driver{config};
  const BogieTruth truth = driver.output();
  EXPECT_DOUBLE_EQ(truth.z_m, driver.plant().model().equilibrium_gap_m() + 1e-3);
  EXPECT_EQ(truth.beta_rad, 0.01);
  EXPECT_DOUBLE_EQ(truth.pole_gap_m[0], truth.z_m + 0.185 * 0.01);
}

TEST(BogiePlant, ConstantCoilCurrentRaisesTheGap) {
  BogiePlantConfig config;
  config.coils.enabled = true;
  config.substeps = 2;
  PlantDriver driver{config};
  const double z0 = driver.plant().model().equilibrium_gap_m();
  driver.run(1000, {1.0, 1.0, 1.0, 1.0});  // 4 × 40 N up for 1 s
  const BogieTruth truth = driver.output();
  // Static rise: 4 F(z0 + Δz) = m g − 160 N.
  EXPECT_GT(truth.z_m - z0, 2e-3);
  EXPECT_NEAR(truth.alpha_rad, 0.0, 1e-15);
  EXPECT_NEAR(truth.beta_rad, 0.0, 1e-15);
  for (const double f : truth.coil_force_n) EXPECT_EQ(f, 40.0);  // held over the last step
}

TEST(BogiePlant, PaperEq20PoleOneLoadStatics) {
  BogiePlantConfig config;
  config.convention = BogieConvention::kPaperEq20;
  config.substeps = 4;
  DisturbanceEvent load;
  load.target = DisturbanceTarget::kPoleLoad;
  load.pole = 0;
  load.shape = WaveShape::kStep;
  load.start_ns = 100 * kPeriodNs;
  load.amplitude = 16.0;
  config.disturbances = {load};
  PlantDriver driver{config};
  EXPECT_EQ(driver.output().z_m, 0.027);
  driver.run(3100);
  const BogieTruth truth = driver.output();
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  EXPECT_NEAR((truth.z_m - 0.027) * 1e3, -0.0548, 0.02 * 0.0548);
  EXPECT_NEAR(truth.alpha_rad * kDegPerRad, 0.114, 0.02 * 0.114);
  EXPECT_NEAR(truth.beta_rad * kDegPerRad, -0.51, 0.02 * 0.51);
  EXPECT_EQ(truth.disturbance.pole_load_n[0], 16.0);
}

TEST(BogiePlant, DisturbanceEdgeActsFromTheSubstepItFallsOn) {
  // A pulse that starts half-way through a 1 ms period acts over the second substep only.
  BogiePlantConfig config;
  config.substeps = 2;
  DisturbanceEvent push;
  push.target = DisturbanceTarget::kForceZ;
  push.shape = WaveShape::kStep;
  push.start_ns = kPeriodNs / 2;
  push.amplitude = 100.0;
  config.disturbances = {push};
  PlantDriver half{config};
  half.run(1);
  config.disturbances[0].start_ns = 0;
  PlantDriver full{config};
  full.run(1);
  const double z0 = half.plant().model().equilibrium_gap_m();
  const double rise_half = half.output().z_m - z0;
  const double rise_full = full.output().z_m - z0;
  // Starting from rest, Δz ≈ f/(2m)·t²: 1/4 of the full-period rise for the last half.
  EXPECT_GT(rise_half, 0.0);
  EXPECT_NEAR(rise_half / rise_full, 0.25, 0.01);
}

TEST(BogiePlant, TouchingDownThrowsModelError) {
  BogiePlantConfig config;
  DisturbanceEvent slam;
  slam.target = DisturbanceTarget::kForceZ;
  slam.shape = WaveShape::kStep;
  slam.amplitude = -30000.0;  // twice what the poles can lift at zero gap
  config.disturbances = {slam};
  PlantDriver driver{config};
  try {
    driver.run(200);
    FAIL() << "the bogie should have touched the rail";
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("pole"), std::string::npos) << message;
    EXPECT_NE(message.find(" mm"), std::string::npos) << message;
    EXPECT_NE(message.find(" s "), std::string::npos) << message;
  }
}

TEST(BogiePlant, NonFiniteCurrentThrowsModelError) {
  BogiePlantConfig config;
  config.coils.enabled = true;
  PlantDriver driver{config};
  driver.output();
  EXPECT_THROW(driver.advance({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}),
               ModelError);
}

TEST(BogiePlant, RejectsInvalidConfig) {
  BogiePlantConfig zero_substeps;
  zero_substeps.substeps = 0;
  EXPECT_THROW(BogiePlant{zero_substeps}, std::invalid_argument);

  BogiePlantConfig buried;
  buried.initial.z_m = -0.03;
  EXPECT_THROW(BogiePlant{buried}, std::invalid_argument);

  BogiePlantConfig bad_event;
  DisturbanceEvent e;
  e.target = DisturbanceTarget::kPoleLoad;
  e.pole = 7;
  bad_event.disturbances = {e};
  EXPECT_THROW(BogiePlant{bad_event}, std::invalid_argument);
}

}  // namespace
}  // namespace maglev::plant
