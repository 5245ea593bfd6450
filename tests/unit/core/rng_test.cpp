// maglev::Random and derive_seed: reproducible streams with the right distributions.
#include "maglev/core/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace maglev {
namespace {

TEST(SplitMix64, MatchesReferenceVector) {
  // First output of SplitMix64 from state 0 (Vigna's reference implementation).
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(state, 0x9e3779b97f4a7c15ULL);
}

TEST(Random, MatchesIndependentImplementation) {
  // Golden values from an independent (Python) implementation of SplitMix64 seeding +
  // xoshiro256**: the stream must be the same on every machine and standard library.
  Random random(42);
  EXPECT_EQ(random.next_u64(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(random.next_u64(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(random.next_u64(), 0xae17533239e499a1ULL);
}

TEST(Random, SameSeedGivesSameStream) {
  Random first(12345);
  Random second(12345);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(first.next_u64(), second.next_u64());
    ASSERT_EQ(first.uniform(), second.uniform());
    ASSERT_EQ(first.normal(), second.normal());
  }
}

TEST(Random, DifferentSeedsGiveDifferentStreams) {
  Random first(1);
  Random second(2);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += first.next_u64() == second.next_u64() ? 1 : 0;
  EXPECT_EQ(equal, 0);
}

TEST(Random, UniformIsInUnitIntervalWithMeanOneHalf) {
  constexpr int kDraws = 1'000'000;
  Random random(7);
  double sum = 0.0;
  double sum_sq = 0.0;
  double smallest = 1.0;
  double largest = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = random.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
    smallest = std::min(smallest, u);
    largest = std::max(largest, u);
  }
  const double mean = sum / kDraws;
  const double variance = sum_sq / kDraws - mean * mean;
  // U(0,1): mean 1/2 (standard error sqrt(1/12/n)), variance 1/12 (std error ~sqrt(1/180/n)).
  EXPECT_NEAR(mean, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kDraws));
  EXPECT_NEAR(variance, 1.0 / 12.0, 5.0 * std::sqrt(1.0 / 180.0 / kDraws));
  EXPECT_LT(smallest, 1e-4);
  EXPECT_GT(largest, 1.0 - 1e-4);
}

TEST(Random, NormalHasZeroMeanUnitStdAndGaussianShape) {
  constexpr int kDraws = 1'000'000;
  Random random(99);
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_fourth = 0.0;
  int within_one_sigma = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = random.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
    sum_fourth += x * x * x * x;
    within_one_sigma += std::abs(x) < 1.0 ? 1 : 0;
  }
  const double n = kDraws;
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));                   // SE of the mean: 1/√n
  EXPECT_NEAR(std_dev, 1.0, 5.0 * std::sqrt(0.5 / n));          // SE of the std: 1/√(2n)
  EXPECT_NEAR(sum_fourth / n, 3.0, 5.0 * std::sqrt(96.0 / n));  // E x⁴ = 3, Var x⁴ = 96
  const double p = std::erf(1.0 / std::sqrt(2.0));              // P(|x| < 1) ≈ 0.6827
  EXPECT_NEAR(within_one_sigma / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n));
}

TEST(DeriveSeed, MatchesIndependentImplementation) {
  EXPECT_EQ(derive_seed(7, "gap", 2), 0x385967b084286f65ULL);
}

TEST(DeriveSeed, DiffersPerScenarioStreamAndIndex) {
  std::set<std::uint64_t> seeds;
  int count = 0;
  for (const std::uint64_t scenario : {0ULL, 1ULL, 2ULL, 0xdeadbeefULL}) {
    for (const char* stream : {"gap", "gaps", "plant", "amplifier", ""}) {
      for (std::uint64_t index = 0; index < 8; ++index) {
        seeds.insert(derive_seed(scenario, stream, index));
        ++count;
      }
    }
  }
  EXPECT_EQ(seeds.size(), static_cast<std::size_t>(count));
  EXPECT_EQ(derive_seed(5, "gap", 3), derive_seed(5, "gap", 3));
}

}  // namespace
}  // namespace maglev
