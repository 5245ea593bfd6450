#include "maglev/core/transient_analyzer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace maglev {

TransientAnalyzer::TransientAnalyzer(double band_fraction) : band_fraction_(band_fraction) {
  // A zero band would leave nothing to merge by: the envelopes could grow without bound.
  if (!(band_fraction > 0.0 && band_fraction < 1.0))
    throw std::invalid_argument("transient analysis: band fraction must be in (0, 1), got " +
                                std::to_string(band_fraction));
}

void TransientAnalyzer::add(double time_s, double x) {
  if (count_ == 0) {
    first_x_ = min_x_ = max_x_ = x;
    min_since_peak_ = max_since_peak_ = x;
  }
  // The same operations in the same order as analyze_transient: bit-identical sums.
  const double deviation = x - first_x_;
  sum_sq_ += deviation * deviation;
  if (std::abs(deviation) > std::abs(peak_deviation_)) {
    peak_deviation_ = deviation;
    peak_time_s_ = time_s;
    min_since_peak_ = max_since_peak_ = x;
  } else {
    min_since_peak_ = std::min(min_since_peak_, x);
    max_since_peak_ = std::max(max_since_peak_, x);
  }
  min_x_ = std::min(min_x_, x);
  max_x_ = std::max(max_x_, x);
  last_x_ = x;
  add_to(above_, time_s, x);
  add_to(below_, time_s, -x);
  ++count_;
  peak_retained_ = std::max(peak_retained_, retained_points());
}

void TransientAnalyzer::add_to(Side& side, double time_s, double v) {
  const std::uint64_t k = count_;
  if (side.records.empty() || v > side.records.back().last)
    side.records.push_back({v, v, k, time_s});
  auto& suffix = side.suffix;
  if (!suffix.empty()) suffix.back().time_s = time_s;  // its last sample is k − 1
  while (!suffix.empty() && suffix.back().first <= v) suffix.pop_back();
  // A merged group only partly above v: its samples at or below v leave it, its last index
  // stays as an upper bound (see the header for what that does to the result).
  if (!suffix.empty() && suffix.back().last <= v) suffix.back().last = v;
  suffix.push_back({v, v, k, 0.0});
  if (side.records.size() > side.records_compact_at)
    compact(side.records, side.records_compact_at, false);
  if (suffix.size() > side.suffix_compact_at) compact(suffix, side.suffix_compact_at, true);
}

void TransientAnalyzer::compact(std::vector<Group>& groups, std::size_t& compact_at, bool suffix) {
  // The final band is at least band_fraction · max |x − final| ≥ band_fraction · (max − min)/2.
  if (groups.size() < 3) return;
  const double tolerance = kMergeFraction * band_fraction_ * (max_x_ - min_x_) / 2.0;
  // The newest point of a suffix stack waits for the time of the sample after it.
  const std::size_t end = suffix ? groups.size() - 1 : groups.size();
  std::size_t out = 0;
  for (std::size_t i = 1; i < end; ++i) {
    Group& current = groups[out];
    const Group& next = groups[i];
    if (std::abs(next.last - current.first) <= tolerance) {
      current.last = next.last;
      if (suffix) {
        current.index = next.index;
        current.time_s = next.time_s;
      }
      merged_ = true;
    } else {
      groups[++out] = next;
    }
  }
  for (std::size_t i = end; i < groups.size(); ++i) groups[++out] = groups[i];
  groups.resize(out + 1);
  compact_at = std::max(kExactPoints, 2 * groups.size());
}

TransientAnalyzer::Crossing TransientAnalyzer::first_beyond(const Side& side, double final_v,
                                                            double band) {
  for (const Group& g : side.records)
    if (g.last - final_v > band) return {true, g.first == g.last, g.index, g.time_s};
  return {};
}

TransientAnalyzer::Crossing TransientAnalyzer::last_beyond(const Side& side, double final_v,
                                                           double band) {
  for (auto g = side.suffix.rbegin(); g != side.suffix.rend(); ++g)
    if (g->first - final_v > band) return {true, g->first == g->last, g->index, g->time_s};
  return {};
}

std::size_t TransientAnalyzer::retained_points() const {
  return above_.records.size() + above_.suffix.size() + below_.records.size() +
         below_.suffix.size();
}

TransientAnalyzer::Settling TransientAnalyzer::settling() const {
  Settling out;
  if (count_ == 0) return out;
  // max over the samples of |x − final|: x − final rounds monotonically, so the extremes give it.
  const double max_abs_from_final = std::max(max_x_ - last_x_, last_x_ - min_x_);
  out.band = band_fraction_ * max_abs_from_final;
  const Crossing first_up = first_beyond(above_, last_x_, out.band);
  const Crossing first_down = first_beyond(below_, -last_x_, out.band);
  const Crossing last_up = last_beyond(above_, last_x_, out.band);
  const Crossing last_down = last_beyond(below_, -last_x_, out.band);
  out.first = !first_down.found                    ? first_up
              : !first_up.found                    ? first_down
              : first_up.index <= first_down.index ? first_up
                                                   : first_down;
  out.last = !last_down.found                   ? last_up
             : !last_up.found                   ? last_down
             : last_up.index >= last_down.index ? last_up
                                                : last_down;
  out.exact = first_up.exact && first_down.exact && last_up.exact && last_down.exact;
  return out;
}

TransientMetrics TransientAnalyzer::result() const {
  TransientMetrics m;
  if (count_ == 0) return m;
  m.reference = first_x_;
  m.final_value = last_x_;
  m.peak_deviation = peak_deviation_;
  m.peak_time_s = peak_time_s_;
  m.rms_deviation = std::sqrt(sum_sq_ / static_cast<double>(count_));
  const double max_abs_from_final = std::max(max_x_ - m.final_value, m.final_value - min_x_);
  const double scale = std::max(1.0, std::abs(m.reference));
  m.excited = max_abs_from_final > 1e-12 * scale || std::abs(m.peak_deviation) > 1e-12 * scale;
  if (!m.excited) return m;

  const Settling settled = settling();
  if (settled.first.found) {
    m.settled_at_s = settled.last.time_s;
    m.settling_time_s = m.settled_at_s - settled.first.time_s;
    m.settled = static_cast<double>(settled.last.index) < 0.9 * static_cast<double>(count_ - 1);
  }
  const double peak_from_final = (m.reference + m.peak_deviation) - m.final_value;
  if (std::abs(peak_from_final) > 0.0) {
    const double sign = peak_from_final > 0.0 ? 1.0 : -1.0;
    // −sign·(x − final) is largest at the extreme on the other side of the final value.
    const double extreme = sign > 0.0 ? min_since_peak_ : max_since_peak_;
    const double swing = std::max(0.0, -sign * (extreme - m.final_value));
    m.overshoot_pct = 100.0 * swing / std::abs(peak_from_final);
  }
  return m;
}

}  // namespace maglev
