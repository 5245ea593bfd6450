// FieldSensor: noise, quantisation, saturation, latency, dropout and stream determinism; and
// FieldSensorArray through the Component interface.
#include "maglev/field_sensors/field_sensor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "maglev/core/rng.hpp"
#include "maglev/field_sensors/field_sensor_array.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::field_sensors {
namespace {

constexpr double kPeriodS = 200e-6;  // 5 kHz

FieldSensorParameters ideal() {
  FieldSensorParameters p;
  p.noise_std_t = 0.0;
  p.quantization_bits = 0;
  return p;
}

TEST(FieldSensor, DefaultsAreTheDocumentedTle493dFigures) {
  const FieldSensorParameters p;
  EXPECT_DOUBLE_EQ(p.range_t, 0.160);
  EXPECT_EQ(p.quantization_bits, 12);
  EXPECT_DOUBLE_EQ(quantisation_step_t(p), 0.320 / 4096.0);  // 78.125 µT
  EXPECT_DOUBLE_EQ(p.noise_std_t, 1.0e-4);
  EXPECT_EQ(p.latency_samples, 0u);
  EXPECT_EQ(p.dropout_probability, 0.0);
}

TEST(FieldSensor, NoiseHasTheConfiguredMeanAndStandardDeviationPerAxis) {
  FieldSensorParameters p = ideal();
  p.noise_std_t = 1.0e-4;
  p.bias_t = {2.0e-4, 0.0, -1.0e-4};
  FieldSensor sensor(p, 42);
  const Vec3 truth{0.010, -0.020, 0.030};
  constexpr int kSamples = 40000;
  std::array<double, 3> sum{}, sum_sq{};
  double cross_xy = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const FieldSample s = sensor.sample(truth, kPeriodS);
    std::array<double, 3> e{};
    for (std::size_t a = 0; a < 3; ++a) {
      e[a] = s.field_t[a] - truth[a] - p.bias_t[a];
      sum[a] += e[a];
      sum_sq[a] += e[a] * e[a];
    }
    cross_xy += e[0] * e[1];
    EXPECT_EQ(s.status, 0u);
  }
  for (std::size_t a = 0; a < 3; ++a) {
    const double mean = sum[a] / kSamples;
    const double std = std::sqrt(sum_sq[a] / kSamples - mean * mean);
    EXPECT_LT(std::abs(mean), 4.0 * 1.0e-4 / std::sqrt(kSamples)) << "axis " << a;
    EXPECT_NEAR(std, 1.0e-4, 0.02e-4) << "axis " << a;  // ±2 % (the std's own 1σ is 0.35 %)
  }
  // Axes draw independent numbers: correlation ≈ 0.
  EXPECT_LT(std::abs(cross_xy / kSamples) / 1.0e-8, 0.03);
}

TEST(FieldSensor, QuantisesToSignedCodesOfTheLsbWithinHalfAnLsb) {
  FieldSensorParameters p = ideal();
  p.quantization_bits = 12;
  FieldSensor sensor(p, 1);
  const double lsb = 0.320 / 4096.0;
  for (int k = 0; k < 2000; ++k) {
    const double b = -0.15 + 0.3 * k / 2000.0 + 1.234e-6;
    const FieldSample s = sensor.sample({b, -b, 0.5 * b}, kPeriodS);
    for (std::size_t a = 0; a < 3; ++a) {
      const double code = s.field_t[a] / lsb;
      EXPECT_NEAR(code, std::round(code), 1e-9);
    }
    EXPECT_LE(std::abs(s.field_t[0] - b), 0.5 * lsb + 1e-15);
    EXPECT_LE(std::abs(s.field_t[2] - 0.5 * b), 0.5 * lsb + 1e-15);
  }
  // The quantisation error of a noisy reading is uniform: its RMS is LSB/√12.
  FieldSensorParameters noisy = p;
  noisy.noise_std_t = 3.0 * lsb;  // dithers the input over many codes
  FieldSensor dithered(noisy, 9);
  FieldSensor unquantised(
      [&] {
        FieldSensorParameters q = noisy;
        q.quantization_bits = 0;
        return q;
      }(),
      9);  // same seed: the same noise draws
  double sum_sq = 0.0;
  constexpr int kSamples = 20000;
  for (int k = 0; k < kSamples; ++k) {
    const Vec3 truth{0.0123, 0.0, 0.0};
    const double e = dithered.sample(truth, kPeriodS).field_t[0] -
                     unquantised.sample(truth, kPeriodS).field_t[0];
    sum_sq += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / kSamples), lsb / std::sqrt(12.0), 0.03 * lsb / std::sqrt(12.0));
}

TEST(FieldSensor, SaturatesAtTheRangeAndFlagsIt) {
  FieldSensorParameters p = ideal();
  p.quantization_bits = 12;
  FieldSensor sensor(p, 3);
  const double lsb = 0.320 / 4096.0;
  const FieldSample high = sensor.sample({0.2, 0.0, 0.0}, kPeriodS);
  EXPECT_NE(high.status & field_status::kSaturated, 0u);
  EXPECT_DOUBLE_EQ(high.field_t[0], 2047.0 * lsb);  // the top code, one LSB below +160 mT
  const FieldSample low = sensor.sample({0.0, 0.0, -0.5}, kPeriodS);
  EXPECT_NE(low.status & field_status::kSaturated, 0u);
  EXPECT_DOUBLE_EQ(low.field_t[2], -0.160);  // code −2048
  const FieldSample inside = sensor.sample({0.159, -0.159, 0.0}, kPeriodS);
  EXPECT_EQ(inside.status, 0u);
}

TEST(FieldSensor, LatencyDelaysTheReadingByWholeSamples) {
  FieldSensorParameters p = ideal();
  p.latency_samples = 3;
  FieldSensor sensor(p, 5);
  std::vector<double> out;
  for (int k = 0; k < 10; ++k)
    out.push_back(sensor.sample({1e-3 * k, 0.0, 0.0}, kPeriodS).field_t[0]);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(out[static_cast<std::size_t>(k)], 0.0);  // start-up
  for (int k = 3; k < 10; ++k) EXPECT_DOUBLE_EQ(out[static_cast<std::size_t>(k)], 1e-3 * (k - 3));
}

TEST(FieldSensor, DropoutsHoldTheLastValueAtTheConfiguredRate) {
  FieldSensorParameters p = ideal();
  p.dropout_probability = 0.2;
  FieldSensor sensor(p, 11);
  constexpr int kSamples = 20000;
  int dropouts = 0;
  double previous = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double b = 1e-6 * k;
    const FieldSample s = sensor.sample({b, 0.0, 0.0}, kPeriodS);
    if (s.status & field_status::kDropout) {
      ++dropouts;
      if (k > 0) {
        EXPECT_DOUBLE_EQ(s.field_t[0], previous);
      }
    } else {
      EXPECT_DOUBLE_EQ(s.field_t[0], b);
    }
    previous = s.field_t[0];
  }
  // Binomial: σ = √(N p (1−p)) = 57; allow 4σ.
  EXPECT_NEAR(dropouts, 0.2 * kSamples, 4.0 * std::sqrt(kSamples * 0.2 * 0.8));
}

TEST(FieldSensor, DriftIsARandomWalkWithTheConfiguredGrowth) {
  FieldSensorParameters p = ideal();
  p.drift_std_t_per_sqrt_s = 1e-5;
  constexpr int kRuns = 400;
  constexpr int kSteps = 1250;  // 0.25 s
  double sum_sq = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    FieldSensor sensor(p, derive_seed(77, "drift", static_cast<std::uint64_t>(run)));
    FieldSample s;
    for (int k = 0; k < kSteps; ++k) s = sensor.sample({0.0, 0.0, 0.0}, kPeriodS);
    sum_sq += s.field_t[1] * s.field_t[1];
  }
  const double expected_var = 1e-10 * kSteps * kPeriodS;  // σ_d²·t
  EXPECT_NEAR(sum_sq / kRuns / expected_var, 1.0, 0.2);   // 400 runs: χ² σ ≈ 7 %
}

TEST(FieldSensor, StreamDependsOnlyOnSeedAndCallCount) {
  FieldSensorParameters a = ideal();
  a.noise_std_t = 1e-4;
  FieldSensorParameters b = a;
  b.dropout_probability = 0.5;  // different outcomes, same draws
  FieldSensor first(a, 123), second(a, 123), with_dropouts(b, 123), other_seed(a, 124);
  int compared = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 truth{0.01, 0.02, 0.03};
    const FieldSample s1 = first.sample(truth, kPeriodS);
    const FieldSample s2 = second.sample(truth, kPeriodS);
    const FieldSample s3 = with_dropouts.sample(truth, kPeriodS);
    const FieldSample s4 = other_seed.sample(truth, kPeriodS);
    EXPECT_EQ(s1.field_t, s2.field_t);
    EXPECT_NE(s1.field_t[0], s4.field_t[0]);
    if ((s3.status & field_status::kDropout) == 0) {
      EXPECT_EQ(s1.field_t, s3.field_t);
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
}

TEST(FieldSensor, RejectsBadParametersAndNonFiniteTruth) {
  FieldSensorParameters p;
  p.range_t = 0.0;
  EXPECT_THROW(FieldSensor(p, 1), std::invalid_argument);
  p = {};
  p.dropout_probability = 1.5;
  EXPECT_THROW(FieldSensor(p, 1), std::invalid_argument);
  p = {};
  p.quantization_bits = 60;
  EXPECT_THROW(FieldSensor(p, 1), std::invalid_argument);
  FieldSensor ok(FieldSensorParameters{}, 1);
  EXPECT_THROW(ok.sample({std::nan(""), 0.0, 0.0}, kPeriodS), ModelError);
}

// ---------------------------------------------------------------- the component

class ArrayHarness {
 public:
  explicit ArrayHarness(const FieldSensorArrayConfig& config) : array_(config) {}
  FieldReadings step(const MagnetTruth& truth) {
    input_ = truth;
    const std::array<const Signal*, 1> inputs{&input_};
    std::array<Signal, 1> outputs{};
    std::array<std::uint8_t, 1> written{};
    const InputFrame in(inputs);
    OutputFrame out(outputs, written);
    StepContext ctx;
    ctx.step = step_;
    ctx.period_ns = 200'000;
    ctx.time_ns = static_cast<std::int64_t>(step_) * ctx.period_ns;
    array_.output(ctx, in, out);
    array_.advance(ctx, in);
    ++step_;
    EXPECT_TRUE(written[0]);
    return outputs[0].get<FieldReadings>();
  }
  FieldSensorArray& component() { return array_; }

 private:
  FieldSensorArray array_;
  Signal input_;
  std::uint64_t step_ = 0;
};

TEST(FieldSensorArray, DeclaresTruthInputAndFieldOutput) {
  ArrayHarness harness(FieldSensorArrayConfig{});
  const Component& c = harness.component();
  ASSERT_EQ(c.inputs().size(), 1u);
  EXPECT_EQ(c.inputs()[0].topic, topics::kMaggyTruth);
  EXPECT_EQ(c.inputs()[0].signal_type, signal_type<MagnetTruth>());
  EXPECT_EQ(c.inputs()[0].feedthrough, Feedthrough::kDirect);
  ASSERT_EQ(c.outputs().size(), 1u);
  EXPECT_EQ(c.outputs()[0].topic, topics::kMaggyField);
  EXPECT_EQ(c.outputs()[0].signal_type, signal_type<FieldReadings>());
}

TEST(FieldSensorArray, ReadsEachSensorOfTheTruthWithItsOwnStream) {
  FieldSensorArrayConfig config;
  config.seed = 2024;
  for (auto& s : config.sensors) s.quantization_bits = 0;
  ArrayHarness harness(config);
  MagnetTruth truth;
  truth.field_sensor_count = 2;
  truth.field_t[0] = {0.001, 0.002, 0.003};
  truth.field_t[1] = {-0.01, 0.0, 0.2};   // z beyond the range
  truth.field_t[2] = {0.05, 0.05, 0.05};  // not a sensor of this rig
  const FieldReadings r = harness.step(truth);
  EXPECT_EQ(r.sensor_count, 2u);
  EXPECT_NEAR(r.field_t[0][0], 0.001, 6e-4);
  EXPECT_EQ(r.status[0], 0u);
  EXPECT_DOUBLE_EQ(r.field_t[1][2], 0.160);
  EXPECT_EQ(r.status[1], field_status::kSaturated);
  EXPECT_EQ(r.field_t[2], (Vec3{0.0, 0.0, 0.0}));
  // Sensor 0's stream is the stand-alone sensor with derive_seed(seed, "field", 0).
  FieldSensor alone(config.sensors[0], derive_seed(2024, "field", 0));
  EXPECT_EQ(alone.sample(truth.field_t[0], 200e-6).field_t, r.field_t[0]);
  truth.field_sensor_count = 4;
  EXPECT_THROW(harness.step(truth), ModelError);
}

}  // namespace
}  // namespace maglev::field_sensors
