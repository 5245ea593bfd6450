#include "maglev/rig/loss_detectors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace maglev::rig {

const char* detector_name(LossDetector detector) {
  switch (detector) {
    case LossDetector::kSaturation:
      return "saturation";
    case LossDetector::kFieldBand:
      return "field_band";
    case LossDetector::kDeadline:
      return "deadline";
  }
  return "?";
}

bool WarningLimiter::should_warn(std::int64_t now_ns) {
  ++occurrences_;
  if (warnings_ > 0 && now_ns - last_ns_ < interval_ns_) return false;
  last_ns_ = now_ns;
  ++warnings_;
  return true;
}

FieldBandCheck::FieldBandCheck(FieldBandOptions options) : options_(options) {
  if (!(options_.band_t >= 0.0) || !std::isfinite(options_.band_t))
    throw std::invalid_argument("field band: expected a band >= 0 T (0: off)");
  if (options_.records < 1) throw std::invalid_argument("field band: expected >= 1 record");
}

double FieldBandCheck::deviation_t(const FieldReadings& a, const FieldReadings& b) {
  const std::size_t sensors = std::min<std::size_t>(a.sensor_count, kFieldSensors);
  if (sensors == 0) return 0.0;
  double sum = 0.0;
  for (std::size_t s = 0; s < sensors; ++s)
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double d = a.field_t[s][axis] - b.field_t[s][axis];
      sum += d * d;
    }
  return std::sqrt(sum / static_cast<double>(sensors));
}

bool FieldBandCheck::on_record(const FieldReadings& readings) {
  if (!enabled() || tripped_) return false;
  if (!have_reference_) {
    reference_ = readings;
    have_reference_ = true;
    return false;
  }
  last_deviation_t_ = deviation_t(readings, reference_);
  peak_deviation_t_ = std::max(peak_deviation_t_, last_deviation_t_);
  if (last_deviation_t_ <= options_.band_t) {
    run_ = 0;
    run_peak_t_ = 0.0;
    return false;
  }
  ++run_;
  run_peak_t_ = std::max(run_peak_t_, last_deviation_t_);
  longest_run_ = std::max(longest_run_, run_);
  if (run_ < options_.records) return false;
  tripped_ = true;
  return true;
}

DeadlineCheck::DeadlineCheck(DeadlineOptions options)
    : options_(options), warnings_(options.warn_interval_ns) {
  if (options_.tolerance_ns < 0)
    throw std::invalid_argument("deadline: expected a tolerance >= 0 (0: off)");
  if (options_.cycles < 1) throw std::invalid_argument("deadline: expected >= 1 cycle");
  if (!(options_.warn_fraction > 0.0 && options_.warn_fraction <= 1.0))
    throw std::invalid_argument("deadline: expected a warning fraction in (0, 1]");
}

DeadlineCheck::Verdict DeadlineCheck::on_command(std::int64_t latency_ns, std::int64_t now_ns) {
  Verdict verdict;
  if (!enabled() || tripped_) return verdict;
  ++commands_;
  worst_ns_ = std::max(worst_ns_, latency_ns);
  const auto tolerance = static_cast<double>(options_.tolerance_ns);
  if (static_cast<double>(latency_ns) > options_.warn_fraction * tolerance)
    verdict.warn = warnings_.should_warn(now_ns);
  if (latency_ns <= options_.tolerance_ns) {
    run_ = 0;
    run_worst_ns_ = 0;
    return verdict;
  }
  ++misses_;
  ++run_;
  run_worst_ns_ = std::max(run_worst_ns_, latency_ns);
  longest_run_ = std::max(longest_run_, run_);
  if (run_ >= options_.cycles) {
    tripped_ = true;
    verdict.lost = true;
  }
  return verdict;
}

}  // namespace maglev::rig
