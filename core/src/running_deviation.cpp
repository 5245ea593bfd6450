#include "maglev/core/running_deviation.hpp"

#include <algorithm>

namespace maglev {

void RunningDeviation::add(double x) {
  if (count_ == 0) reference_ = min_ = max_ = x;
  sum_sq_ += (x - reference_) * (x - reference_);
  min_ = std::min(min_, x);
  max_ = std::max(max_, x);
  ++count_;
}

}  // namespace maglev
