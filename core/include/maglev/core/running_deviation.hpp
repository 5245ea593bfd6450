#pragma once
// A stream's reference (its first value), the sum of squared deviations from it, its minimum
// and maximum: the RMS error and range of a coordinate without keeping its samples.

#include <cstdint>

namespace maglev {

class RunningDeviation {
 public:
  // Out of line, in core: `sum += d·d` rounds as a multiply then an add, as the loops over
  // stored samples it replaces did (a rig library built with -march=native would fuse them).
  void add(double x);
  std::uint64_t count() const { return count_; }
  double reference() const { return reference_; }
  double sum_sq() const { return sum_sq_; }
  double min() const { return min_; }
  double max() const { return max_; }

 private:
  std::uint64_t count_ = 0;
  double reference_ = 0.0;
  double sum_sq_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace maglev
