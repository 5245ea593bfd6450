#pragma once
// Percentiles (percentile.hpp's lower nearest rank) of a long stream in constant memory, for
// real-time lateness and jitter: a run at 5 kHz for an hour is 18 million values, 144 MB kept
// as doubles. Values go into logarithmic bins of relative width `resolution` (values within
// `floor` of 0 into one bin), so a percentile is within max(floor, resolution·|p|) of the exact
// one; the minimum and maximum are exact. The bins in use are at most about
// 2·ln(largest / floor) / resolution (≈ 3 400 for 0.1 µs to 10⁶ s at 1 %).

#include <cstddef>
#include <cstdint>
#include <map>

namespace maglev {

class QuantileHistogram {
 public:
  // resolution in (0, 1), floor > 0 (throws std::invalid_argument otherwise).
  explicit QuantileHistogram(double resolution = 0.01, double floor = 0.1);

  void add(double value);  // NaN is not counted
  std::uint64_t count() const { return count_; }
  // The p-th percentile (p in [0, 1]; percentile_rank's errors when empty or p is outside).
  double quantile(double p) const;
  double min() const { return min_; }
  double max() const { return max_; }
  std::size_t bins() const { return bins_.size(); }

 private:
  std::int32_t bin_of(double value) const;
  double value_of(std::int32_t bin) const;

  double resolution_;
  double floor_;
  double log_step_;
  std::map<std::int32_t, std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace maglev
