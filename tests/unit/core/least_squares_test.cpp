// Levenberg–Marquardt on problems whose answer is known.
#include "maglev/core/least_squares.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "maglev/core/rng.hpp"

namespace maglev {
namespace {

// y = a·e^{−b t} on t = 0, 0.01, …, 1.99, plus noise of std `noise`.
std::vector<double> decay(double a, double b, double noise, std::uint64_t seed) {
  Random random(seed);
  std::vector<double> y(200);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = a * std::exp(-b * 0.01 * static_cast<double>(i)) + noise * random.normal();
  return y;
}

ResidualFunction against(const std::vector<double>& y) {
  return [y](const std::vector<double>& x) {
    std::vector<double> r(y.size());
    for (std::size_t i = 0; i < y.size(); ++i)
      r[i] = y[i] - x[0] * std::exp(-x[1] * 0.01 * static_cast<double>(i));
    return r;
  };
}

TEST(LevenbergMarquardt, FindsTheExactParametersOfNoiselessData) {
  const auto result = levenberg_marquardt(against(decay(3.0, 1.7, 0.0, 1)), {1.0, 0.2}, {1.0, 1.0});
  EXPECT_TRUE(result.converged);
  EXPECT_NEAR(result.x[0], 3.0, 1e-7);
  EXPECT_NEAR(result.x[1], 1.7, 1e-7);
  EXPECT_LT(result.cost, 1e-12);
  EXPECT_GT(result.initial_cost, 1.0);
}

// Over many noisy data sets, the reported standard error is the spread of the estimates.
TEST(LevenbergMarquardt, StandardErrorsMatchTheSpreadOfTheEstimates) {
  double sum = 0.0, sum_sq = 0.0, reported = 0.0;
  constexpr int kSets = 200;
  for (int s = 0; s < kSets; ++s) {
    const auto result =
        levenberg_marquardt(against(decay(3.0, 1.7, 0.05, 100 + static_cast<std::uint64_t>(s))),
                            {2.0, 1.0}, {1.0, 1.0});
    sum += result.x[1];
    sum_sq += result.x[1] * result.x[1];
    reported += result.standard_error[1];
  }
  const double mean = sum / kSets;
  const double spread = std::sqrt(sum_sq / kSets - mean * mean);
  EXPECT_NEAR(mean, 1.7, 0.01);
  EXPECT_NEAR(reported / kSets, spread, 0.2 * spread);
}

TEST(LevenbergMarquardt, RefusesFewerResidualsThanParametersAndBadScales) {
  const ResidualFunction one = [](const std::vector<double>& x) {
    return std::vector<double>{x[0] + x[1]};
  };
  EXPECT_THROW(levenberg_marquardt(one, {1.0, 1.0}, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(levenberg_marquardt(against(decay(1, 1, 0, 1)), {1.0, 1.0}, {1.0, 0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace maglev
