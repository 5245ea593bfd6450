#pragma once
// End-of-run metrics, computed by an observer that watches published samples and never
// changes the run. Each participant host observes what it publishes and reports a partial
// summary; partials merge into the run summary (merge_partial_metrics), so the distributed
// run, the fused run and a recording give the same numbers from the same samples.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "maglev/core/signals.hpp"

namespace maglev {

// How one coordinate responded over the run. Reference: its value at t = 0 (equilibrium).
struct TransientMetrics {
  double reference = 0.0;
  double final_value = 0.0;
  double peak_deviation = 0.0;  // max |x − reference|, signed as the excursion
  double peak_time_s = 0.0;
  double overshoot_pct = 0.0;  // after the peak, swing past the final value, % of |peak − final|
  double rms_deviation = 0.0;  // RMS of x − reference
  // 2 % settling: the band is 2 % of max |x − final|. The transient runs from the first to the
  // last sample outside the band; settling_time_s is its length, settled_at_s its end.
  double settling_time_s = 0.0;
  double settled_at_s = 0.0;
  bool excited = false;  // false: the coordinate never moved measurably
  bool settled = true;   // false: it left the band within the last 10 % of the run
};

TransientMetrics analyze_transient(std::span<const double> time_s, std::span<const double> x,
                                   double band_fraction = 0.02);

nlohmann::json to_json(const TransientMetrics& m, const char* unit);

class RunObserver {
 public:
  // One published sample at t_k; period_ns is the publisher's period.
  void observe(std::int64_t time_ns, std::int64_t period_ns, const Signal& value);
  // Metrics of what this observer saw (sections only for the signals it saw).
  nlohmann::json partial() const;

 private:
  struct Series {
    std::vector<double> t, z, alpha, beta;
    std::array<std::vector<double>, kPoles> gap;
  };
  Series bogie_;
  struct MagnetSeries {
    std::vector<double> t;
    std::array<std::vector<double>, 6> pose;  // x, y, z, ψ, θ, φ
    double peak_force_n = 0.0;
  } magnet_;
  struct SolenoidStats {
    std::uint64_t samples = 0;
    double energy_j = 0.0;
    double peak_current_a = 0.0;
    double sum_sq_current = 0.0;
    double peak_power_w = 0.0;
    std::uint64_t limited = 0;
  } solenoids_;
  struct FieldStats {
    std::uint64_t samples = 0;
    std::uint64_t saturated = 0;
    std::uint64_t dropouts = 0;
  } fields_;
  struct PwmStats {
    std::uint64_t samples = 0;
    std::int32_t peak_duty = 0;
    std::uint64_t clamped = 0;
    std::uint64_t safe_state = 0;
  } pwm_;
  struct CoilStats {
    std::uint64_t samples = 0;
    double energy_j = 0.0;
    double peak_current_a = 0.0;
    double sum_sq_current = 0.0;
    std::uint64_t saturated = 0;
    std::uint64_t limited = 0;
  } coils_;
  struct GapStats {
    std::uint64_t samples = 0;
    std::uint64_t saturated = 0;
    std::uint64_t dropouts = 0;
  } gaps_;
  struct CommandStats {
    std::uint64_t samples = 0;
    double peak_voltage_v = 0.0;
  } commands_;
};

// Union of partial summaries (each section comes from exactly one participant).
nlohmann::json merge_partial_metrics(const std::vector<nlohmann::json>& partials);

}  // namespace maglev
