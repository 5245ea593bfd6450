#pragma once
// analyze_transient over a stream: the same TransientMetrics in memory independent of the run's
// length, so a one-hour run's summary costs what a one-second run's does.
//
// Everything but the settling band is a running sum or extreme. The band is relative to the
// final value, unknown until the end, so the first and last samples outside it are found from
// four envelopes: the records from the left (first sample above/below a level) and the
// monotonic stacks of suffix maxima/minima (last sample above/below a level). Whatever the final
// value and band, the first sample outside the band is a left record and the last one is on a
// suffix stack, so keeping those is exact.
//
// An envelope holds one point per strictly monotone sample: a slow monotone drift keeps them
// all. Beyond kExactPoints an envelope merges neighbours whose values lie within
// kMergeFraction of a lower bound on the final band (band_fraction · (max − min) / 2, which
// only grows), which bounds it to about 4 / (kMergeFraction · band_fraction) points. After a
// merge the first/last sample outside the band are bracketed by the exact ones for the bands
// (1 − kMergeFraction) · b and b: the settling figures are those of a band between 1.9 % and
// 2 % instead of exactly 2 %. exact() says whether the result is exact: it is unless the band
// ends inside a merged group.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "maglev/core/run_metrics.hpp"

namespace maglev {

class TransientAnalyzer {
 public:
  static constexpr std::size_t kExactPoints = 16384;  // per envelope, before any merge
  static constexpr double kMergeFraction = 0.05;

  // band_fraction > 0 (throws std::invalid_argument otherwise).
  explicit TransientAnalyzer(double band_fraction = 0.02);

  void add(double time_s, double x);
  // analyze_transient of every sample added so far.
  TransientMetrics result() const;

  std::uint64_t samples() const { return count_; }
  // Points the four envelopes hold now: the memory, which stays bounded.
  std::size_t retained_points() const;
  // The most they held at once.
  std::size_t peak_retained_points() const { return peak_retained_; }
  // False when the band of result() ends inside merged points (its settling figures are then
  // bracketed, see above).
  bool exact() const { return settling().exact; }
  // Whether any envelope has merged points so far.
  bool merged() const { return merged_; }

 private:
  // Consecutive samples of one envelope, merged or single. For the left records `first` is the
  // lowest value, `last` the highest, `index`/`time_s` those of the first sample; for a suffix
  // stack `first` is the highest, `last` a lower bound, `index` the last sample's and `time_s`
  // the time of the sample after it.
  struct Group {
    double first = 0.0;
    double last = 0.0;
    std::uint64_t index = 0;
    double time_s = 0.0;
  };
  // One side (values x for above the band, −x for below): where the samples leave it.
  struct Side {
    std::vector<Group> records;  // left records, increasing
    std::vector<Group> suffix;   // suffix maxima, decreasing
    std::size_t records_compact_at = kExactPoints;
    std::size_t suffix_compact_at = kExactPoints;
  };
  struct Crossing {
    bool found = false;
    bool exact = true;  // a single sample, not a merged group
    std::uint64_t index = 0;
    double time_s = 0.0;
  };
  struct Settling {
    double band = 0.0;
    Crossing first;  // the first sample outside the band
    Crossing last;   // the last one
    bool exact = true;
  };
  Settling settling() const;

  void add_to(Side& side, double time_s, double v);
  void compact(std::vector<Group>& groups, std::size_t& compact_at, bool keep_back);
  static Crossing first_beyond(const Side& side, double final_v, double band);
  static Crossing last_beyond(const Side& side, double final_v, double band);

  double band_fraction_;
  std::uint64_t count_ = 0;
  double first_x_ = 0.0;
  double last_x_ = 0.0;
  double min_x_ = 0.0;
  double max_x_ = 0.0;
  double sum_sq_ = 0.0;
  double peak_deviation_ = 0.0;
  double peak_time_s_ = 0.0;
  double min_since_peak_ = 0.0;  // extremes of the samples from the peak on
  double max_since_peak_ = 0.0;
  Side above_;
  Side below_;
  bool merged_ = false;
  std::size_t peak_retained_ = 0;
};

}  // namespace maglev
