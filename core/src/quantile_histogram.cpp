#include "maglev/core/quantile_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "maglev/core/percentile.hpp"

namespace maglev {

namespace {
// Beyond ~1e100·floor every value shares the last bin (infinities included).
constexpr double kLastBin = 1e6;
}  // namespace

QuantileHistogram::QuantileHistogram(double resolution, double floor)
    : resolution_(resolution), floor_(floor), log_step_(std::log1p(resolution)) {
  if (!(resolution > 0.0 && resolution < 1.0))
    throw std::invalid_argument("quantile histogram: resolution must be in (0, 1), got " +
                                std::to_string(resolution));
  if (!(floor > 0.0))
    throw std::invalid_argument("quantile histogram: floor must be > 0, got " +
                                std::to_string(floor));
}

std::int32_t QuantileHistogram::bin_of(double value) const {
  const double magnitude = std::abs(value);
  if (magnitude < floor_) return 0;
  // Bin k ≥ 1 holds [floor·(1+r)^(k−1), floor·(1+r)^k).
  const double k = std::min(kLastBin, 1.0 + std::floor(std::log(magnitude / floor_) / log_step_));
  const auto bin = static_cast<std::int32_t>(k);
  return value < 0 ? -bin : bin;
}

double QuantileHistogram::value_of(std::int32_t bin) const {
  if (bin == 0) return 0.0;
  // The middle of the bin: within resolution/2 of any value in it.
  const double low = floor_ * std::exp(static_cast<double>(std::abs(bin) - 1) * log_step_);
  const double middle = low * (1.0 + resolution_ / 2.0);
  return bin < 0 ? -middle : middle;
}

void QuantileHistogram::add(double value) {
  if (std::isnan(value)) return;
  if (count_ == 0) min_ = max_ = value;
  min_ = std::min(min_, value);
  max_ = std::max(max_, value);
  ++bins_[bin_of(value)];
  ++count_;
}

double QuantileHistogram::quantile(double p) const {
  const std::size_t rank = percentile_rank(static_cast<std::size_t>(count_), p);
  if (rank == 0) return min_;
  if (rank + 1 == count_) return max_;
  std::uint64_t seen = 0;
  for (const auto& [bin, n] : bins_) {
    seen += n;
    if (seen > rank) return std::clamp(value_of(bin), min_, max_);
  }
  return max_;
}

}  // namespace maglev
