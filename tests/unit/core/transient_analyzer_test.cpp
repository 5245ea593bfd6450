#include "maglev/core/transient_analyzer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "maglev/core/run_metrics.hpp"

namespace maglev {
namespace {

struct Series {
  std::vector<double> t, x;
};

TransientMetrics streamed(const Series& s, TransientAnalyzer& analyzer) {
  for (std::size_t i = 0; i < s.x.size(); ++i) analyzer.add(s.t[i], s.x[i]);
  return analyzer.result();
}

// Bit for bit: the summaries of the shipped scenarios must not change.
void expect_same(const TransientMetrics& a, const TransientMetrics& b) {
  EXPECT_EQ(a.reference, b.reference);
  EXPECT_EQ(a.final_value, b.final_value);
  EXPECT_EQ(a.peak_deviation, b.peak_deviation);
  EXPECT_EQ(a.peak_time_s, b.peak_time_s);
  EXPECT_EQ(a.overshoot_pct, b.overshoot_pct);
  EXPECT_EQ(a.rms_deviation, b.rms_deviation);
  EXPECT_EQ(a.settling_time_s, b.settling_time_s);
  EXPECT_EQ(a.settled_at_s, b.settled_at_s);
  EXPECT_EQ(a.excited, b.excited);
  EXPECT_EQ(a.settled, b.settled);
}

void expect_streaming_equals_batch(const Series& s) {
  TransientAnalyzer analyzer;
  const TransientMetrics stream = streamed(s, analyzer);
  EXPECT_TRUE(analyzer.exact());
  EXPECT_FALSE(analyzer.merged());
  expect_same(stream, analyze_transient(s.t, s.x));
}

// A damped oscillation at rest at x0, kicked at 0.1 s, settling towards x0 + offset, with noise.
Series damped(double zeta, double omega, double offset, double noise, double duration, double dt,
              std::uint32_t seed) {
  Series s;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double wd = omega * std::sqrt(1 - zeta * zeta);
  const std::size_t n = static_cast<std::size_t>(duration / dt);
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    double x = 0.027;
    if (t >= 0.1) {
      const double tau = t - 0.1;
      x += offset * (1 - std::exp(-zeta * omega * tau) * std::cos(wd * tau)) +
           1e-3 * std::exp(-zeta * omega * tau) * std::sin(wd * tau);
    }
    s.t.push_back(t);
    s.x.push_back(x + noise * gauss(rng));
  }
  return s;
}

TEST(TransientAnalyzer, EqualsTheBatchAnalysisOfAStepResponse) {
  expect_streaming_equals_batch(damped(0.2, 2 * std::numbers::pi * 5, 1e-3, 0.0, 5.0, 1e-4, 1));
}

TEST(TransientAnalyzer, EqualsTheBatchAnalysisOfADisturbanceWithNoise) {
  for (const double noise : {1e-7, 1e-6, 1e-5})
    for (const std::uint32_t seed : {1u, 2u, 3u})
      expect_streaming_equals_batch(
          damped(0.1, 2 * std::numbers::pi * 3, 0.0, noise, 3.0, 1e-4, seed));
}

TEST(TransientAnalyzer, EqualsTheBatchAnalysisOfAResponseThatNeverSettles) {
  Series s;
  for (int i = 0; i < 20000; ++i) {
    s.t.push_back(i * 1e-3);
    s.x.push_back(std::sin(i * 0.01) * (1 + i * 1e-4));
  }
  TransientAnalyzer analyzer;
  const auto m = streamed(s, analyzer);
  EXPECT_FALSE(m.settled);
  expect_same(m, analyze_transient(s.t, s.x));
}

TEST(TransientAnalyzer, EqualsTheBatchAnalysisOfSmallCraftedSeries) {
  // The batch tests' series, an overshoot below the final value, a coordinate that never moves,
  // one sample, a ramp down and a single spike.
  const std::vector<std::vector<double>> cases = {{0, 2, -0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                                                  {0, -3, 1, -0.2, 0.1, 0.5, 0.5, 0.5, 0.5, 0.5},
                                                  {0.027, 0.027, 0.027},
                                                  {5.0},
                                                  {3, 2, 1, 0, -1, -2, -3},
                                                  {0, 0, 0, 7, 0, 0, 0, 0},
                                                  {1, 1, 2, 2, 1, 1, 2, 2, 1.5, 1.5}};
  for (const auto& x : cases) {
    Series s;
    for (std::size_t i = 0; i < x.size(); ++i) s.t.push_back(0.5 * static_cast<double>(i));
    s.x = x;
    expect_streaming_equals_batch(s);
  }
}

TEST(TransientAnalyzer, RandomSeriesAgreeWithTheBatchAnalysis) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> length(2, 400);
  std::uniform_int_distribution<int> level(-3, 3);  // few levels: many ties
  for (int trial = 0; trial < 500; ++trial) {
    Series s;
    const int n = length(rng);
    for (int i = 0; i < n; ++i) {
      s.t.push_back(1e-3 * i);
      s.x.push_back(0.1 * level(rng));
    }
    SCOPED_TRACE(trial);
    expect_streaming_equals_batch(s);
  }
}

// A random walk: the suffix stacks hold its records from the right, O(log n) of them.
TEST(TransientAnalyzer, ANoisySignalKeepsFewPointsOverAMillionSamples) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1e-6);
  Series s;
  TransientAnalyzer analyzer;
  std::size_t most = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const double t = i * 1e-4;
    const double x = 0.01 + 1e-3 * std::exp(-t) * std::sin(30 * t) + gauss(rng);
    analyzer.add(t, x);
    s.t.push_back(t);
    s.x.push_back(x);
    most = std::max(most, analyzer.retained_points());
  }
  EXPECT_EQ(most, analyzer.peak_retained_points());
  EXPECT_LT(most, 4 * TransientAnalyzer::kExactPoints);
  EXPECT_FALSE(analyzer.merged());
  expect_same(analyzer.result(), analyze_transient(s.t, s.x));
}

// A slow monotone drift puts every sample on an envelope: beyond kExactPoints the envelopes
// merge, memory stays bounded and the settling figures are those of a band between 1.9 % and
// 2 % of the final deviation.
TEST(TransientAnalyzer, AMonotoneDriftStaysBoundedAndBracketed) {
  Series s;
  TransientAnalyzer analyzer;
  std::size_t most = 0;
  const int n = 1'000'000;
  for (int i = 0; i < n; ++i) {
    const double t = i * 1e-4;
    // Decays towards 0 from above for the whole run, never reaching it: every sample is a
    // suffix maximum, and (falling) a record from the left of −x.
    const double x = 1e-3 * std::exp(-t / 30.0);
    analyzer.add(t, x);
    s.t.push_back(t);
    s.x.push_back(x);
    most = std::max(most, analyzer.retained_points());
  }
  const double bound = 4.0 / (TransientAnalyzer::kMergeFraction * 0.02) + 2;
  EXPECT_LE(most, 4 * static_cast<std::size_t>(std::max(
                          2 * bound, static_cast<double>(TransientAnalyzer::kExactPoints) + 1)));
  EXPECT_TRUE(analyzer.merged());
  const TransientMetrics m = analyzer.result();
  const TransientMetrics exact = analyze_transient(s.t, s.x, 0.02);
  const TransientMetrics narrower =
      analyze_transient(s.t, s.x, 0.02 * (1 - TransientAnalyzer::kMergeFraction));
  // Everything but the settling figures is exact.
  EXPECT_EQ(m.peak_deviation, exact.peak_deviation);
  EXPECT_EQ(m.rms_deviation, exact.rms_deviation);
  EXPECT_EQ(m.overshoot_pct, exact.overshoot_pct);
  EXPECT_GE(m.settled_at_s, exact.settled_at_s);
  EXPECT_LE(m.settled_at_s, narrower.settled_at_s);
  std::printf("drift: %zu points at most; settled at %.4f s (exact %.4f, 1.9 %% band %.4f)\n", most,
              m.settled_at_s, exact.settled_at_s, narrower.settled_at_s);
}

TEST(TransientAnalyzer, RefusesABandThatCouldNotBoundIt) {
  EXPECT_THROW(TransientAnalyzer(0.0), std::invalid_argument);
  EXPECT_THROW(TransientAnalyzer(-0.02), std::invalid_argument);
}

}  // namespace
}  // namespace maglev
