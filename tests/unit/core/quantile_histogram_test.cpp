#include "maglev/core/quantile_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "maglev/core/percentile.hpp"

namespace maglev {
namespace {

// Lateness-like values: mostly a few µs either side of 0, a long tail of late ones.
std::vector<double> lateness(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> jitter(3.0, 20.0);
  std::exponential_distribution<double> tail(1.0 / 2000.0);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i) values.push_back(coin(rng) < 0.02 ? tail(rng) : jitter(rng));
  return values;
}

TEST(QuantileHistogram, PercentilesAreWithinItsResolutionOfTheExactOnes) {
  const auto values = lateness(200'000, 3);
  QuantileHistogram histogram;
  for (const double v : values) histogram.add(v);
  EXPECT_EQ(histogram.count(), values.size());
  for (const double p : {0.0, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const double exact = percentile(values, p);
    EXPECT_NEAR(histogram.quantile(p), exact, std::max(0.1, 0.01 * std::abs(exact))) << p;
  }
  EXPECT_EQ(histogram.min(), *std::min_element(values.begin(), values.end()));
  EXPECT_EQ(histogram.max(), *std::max_element(values.begin(), values.end()));
  EXPECT_EQ(histogram.quantile(1.0), histogram.max());
}

TEST(QuantileHistogram, ItsMemoryStaysBoundedOverAMillionValues) {
  QuantileHistogram histogram;
  std::size_t after_first = 0;
  for (int round = 0; round < 10; ++round) {
    for (const double v : lateness(100'000, static_cast<std::uint64_t>(round))) histogram.add(v);
    if (round == 0) after_first = histogram.bins();
  }
  EXPECT_EQ(histogram.count(), 1'000'000u);
  // 10x the values, nearly the same bins (a few more from the tail): not 10x.
  EXPECT_LT(histogram.bins(), after_first + 200);
  EXPECT_LT(histogram.bins(), 3'500u);
}

TEST(QuantileHistogram, ExtremesAndBadArguments) {
  QuantileHistogram histogram;
  EXPECT_THROW(static_cast<void>(histogram.quantile(0.5)), std::invalid_argument);
  histogram.add(std::numeric_limits<double>::infinity());
  histogram.add(-1e300);
  histogram.add(std::nan(""));
  histogram.add(0.0);
  EXPECT_EQ(histogram.count(), 3u);
  EXPECT_EQ(histogram.quantile(0.0), -1e300);
  EXPECT_EQ(histogram.quantile(0.5), 0.0);
  EXPECT_EQ(histogram.quantile(1.0), std::numeric_limits<double>::infinity());
  EXPECT_THROW(static_cast<void>(histogram.quantile(1.5)), std::invalid_argument);
  EXPECT_THROW(QuantileHistogram(0.0), std::invalid_argument);
  EXPECT_THROW(QuantileHistogram(0.01, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace maglev
