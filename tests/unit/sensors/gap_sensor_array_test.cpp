// GapSensorArray through the Component interface, with hand-built frames.
#include "maglev/sensors/gap_sensor_array.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"
#include "maglev/core/rng.hpp"

namespace maglev::sensors {
namespace {

// OutputFrame's "written" flags: bool or byte, whichever the framework currently takes.
using WrittenFlag =
    std::conditional_t<std::is_constructible_v<OutputFrame, std::span<Signal>, std::span<bool>>,
                       bool, std::uint8_t>;

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 ms

// Hosts one component for a test: holds the signals its frames point to.
class ArrayHarness {
 public:
  explicit ArrayHarness(const GapSensorArrayConfig& config) : array_(config) {}

  GapReadings step(const BogieTruth& truth) {
    input_ = truth;
    const std::array<const Signal*, 1> inputs{&input_};
    std::array<Signal, 1> outputs{};
    std::array<WrittenFlag, 1> written{};
    const InputFrame in(inputs);
    OutputFrame out(outputs, written);
    StepContext ctx;
    ctx.step = step_;
    ctx.time_ns = static_cast<std::int64_t>(step_) * kPeriodNs;
    ctx.period_ns = kPeriodNs;
    array_.output(ctx, in, out);
    array_.advance(ctx, in);
    ++step_;
    EXPECT_TRUE(written[0]);
    return outputs[0].get<GapReadings>();
  }
  GapSensorArray& component() { return array_; }

 private:
  GapSensorArray array_;
  Signal input_;
  std::uint64_t step_ = 0;
};

BogieTruth truth_with_gaps(const PoleArray& gaps) {
  BogieTruth truth;
  truth.pole_gap_m = gaps;
  return truth;
}

GapSensorArrayConfig noisy_config(std::uint64_t seed) {
  GapSensorArrayConfig config;
  for (auto& sensor : config.sensors) sensor.noise_std_m = 100.0e-6;
  config.seed = seed;
  return config;
}

TEST(GapSensorArray, DeclaresTruthInputAndGapsOutput) {
  ArrayHarness harness(noisy_config(1));
  const Component& component = harness.component();
  ASSERT_EQ(component.inputs().size(), 1u);
  EXPECT_EQ(component.inputs()[0].topic, topics::kBogieTruth);
  EXPECT_EQ(component.inputs()[0].signal_type, signal_type<BogieTruth>());
  EXPECT_EQ(component.inputs()[0].feedthrough, Feedthrough::kDirect);
  ASSERT_EQ(component.outputs().size(), 1u);
  EXPECT_EQ(component.outputs()[0].topic, topics::kBogieGaps);
  EXPECT_EQ(component.outputs()[0].signal_type, signal_type<GapReadings>());
}

TEST(GapSensorArray, ReadsEachPoleWithItsOwnParameters) {
  GapSensorArrayConfig config;
  config.sensors[1].bias_m = 1.0e-3;
  config.sensors[2].range_max_m = 0.020;
  config.sensors[3].latency_samples = 1;
  ArrayHarness harness(config);
  const PoleArray first{0.026, 0.027, 0.028, 0.029};
  const GapReadings r0 = harness.step(truth_with_gaps(first));
  EXPECT_EQ(r0.gap_m[0], 0.026);
  EXPECT_DOUBLE_EQ(r0.gap_m[1], 0.028);
  EXPECT_EQ(r0.gap_m[2], 0.020);
  EXPECT_EQ(r0.status[2], gap_status::kSaturatedHigh);
  EXPECT_EQ(r0.gap_m[3], 0.029);
  const GapReadings r1 = harness.step(truth_with_gaps({0.016, 0.017, 0.018, 0.019}));
  EXPECT_EQ(r1.gap_m[0], 0.016);
  EXPECT_EQ(r1.gap_m[2], 0.018);
  EXPECT_EQ(r1.status[2], 0u);
  EXPECT_EQ(r1.gap_m[3], 0.029);  // one sample late
}

TEST(GapSensorArray, SensorIUsesDerivedSeedI) {
  const GapSensorArrayConfig config = noisy_config(42);
  ArrayHarness harness(config);
  std::vector<GapSensor> standalone;
  for (std::uint64_t i = 0; i < kPoles; ++i)
    standalone.emplace_back(config.sensors[i], derive_seed(config.seed, "gap", i));
  const PoleArray gaps{0.025, 0.026, 0.027, 0.028};
  for (int k = 0; k < 100; ++k) {
    const GapReadings readings = harness.step(truth_with_gaps(gaps));
    for (std::size_t i = 0; i < kPoles; ++i)
      ASSERT_EQ(readings.gap_m[i], standalone[i].sample(gaps[i], 1e-3).gap_m);
  }
}

TEST(GapSensorArray, SensorsAreIndependent) {
  ArrayHarness harness(noisy_config(7));
  constexpr int kSteps = 20'000;
  const PoleArray gaps{0.027, 0.027, 0.027, 0.027};
  std::array<std::vector<double>, kPoles> errors;
  for (int k = 0; k < kSteps; ++k) {
    const GapReadings readings = harness.step(truth_with_gaps(gaps));
    for (std::size_t i = 0; i < kPoles; ++i) errors[i].push_back(readings.gap_m[i] - gaps[i]);
  }
  const auto correlation = [](const std::vector<double>& x, const std::vector<double>& y) {
    double sxy = 0.0;
    double sxx = 0.0;
    double syy = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      sxy += x[k] * y[k];
      sxx += x[k] * x[k];
      syy += y[k] * y[k];
    }
    return sxy / std::sqrt(sxx * syy);
  };
  // Independent streams: |r| within 5 standard errors (1/√n) of zero, and never identical.
  for (std::size_t i = 0; i < kPoles; ++i) {
    for (std::size_t j = i + 1; j < kPoles; ++j) {
      EXPECT_LT(std::abs(correlation(errors[i], errors[j])), 5.0 / std::sqrt(kSteps))
          << "sensors " << i << ", " << j;
      EXPECT_NE(errors[i], errors[j]);
    }
  }
}

}  // namespace
}  // namespace maglev::sensors
