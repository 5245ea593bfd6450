// What a ball run reports and shows: the gap's transient (settling, overshoot, peak deviation,
// RMS), the coil's energy and currents, the sensor's saturation; summary lines and plots. The
// observer keeps running sums and extremes only: its memory does not grow with the run.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "maglev/ball/signals.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/core/status_flags.hpp"
#include "maglev/core/transient_analyzer.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/registry/summary_text.hpp"

namespace maglev::ball {
namespace {

class BallObserver final : public SignalObserver {
 public:
  std::vector<SignalTypeId> signal_types() const override {
    return {signal_type<BallTruth>(), signal_type<CoilState>(), signal_type<BallGapReading>()};
  }

  void observe(std::int64_t time_ns, std::int64_t period_ns, const Signal& value) override {
    if (const auto* truth = value.get_if<BallTruth>()) {
      if (gap_.samples() == 0) min_gap_m_ = truth->gap_m;
      gap_.add(static_cast<double>(time_ns) * 1e-9, truth->gap_m);
      min_gap_m_ = std::min(min_gap_m_, truth->gap_m);
      peak_force_n_ = std::max(peak_force_n_, truth->magnetic_force_n);
    } else if (const auto* coil = value.get_if<CoilState>()) {
      ++coil_samples_;
      coil_energy_j_ += coil->power_w * static_cast<double>(period_ns) * 1e-9;
      peak_current_a_ = std::max(peak_current_a_, std::abs(coil->current_a));
      sum_sq_current_ += coil->current_a * coil->current_a;
      saturated_ += (coil->status & coil_status::kSupplySaturated) ? 1 : 0;
      limited_ += (coil->status & coil_status::kCurrentLimited) ? 1 : 0;
    } else if (const auto* gap = value.get_if<BallGapReading>()) {
      ++readings_;
      out_of_range_ +=
          (gap->status & (gap_status::kSaturatedLow | gap_status::kSaturatedHigh)) ? 1 : 0;
      dropouts_ += (gap->status & gap_status::kDropout) ? 1 : 0;
    }
  }

  void report(nlohmann::json& out) const override {
    if (gap_.samples() > 0)
      out["ball"] = {{"gap", to_json(gap_.result(), "m")},
                     {"min_gap_m", min_gap_m_},
                     {"peak_force_n", peak_force_n_},
                     {"samples", gap_.samples()}};
    if (coil_samples_ > 0)
      out["ball_coil"] = {
          {"samples", coil_samples_},
          {"energy_j", coil_energy_j_},
          {"peak_current_a", peak_current_a_},
          {"rms_current_a", std::sqrt(sum_sq_current_ / static_cast<double>(coil_samples_))},
          {"supply_saturated_samples", saturated_},
          {"current_limited_samples", limited_}};
    if (readings_ > 0)
      out["ball_sensor"] = {{"samples", readings_},
                            {"out_of_range_readings", out_of_range_},
                            {"dropout_readings", dropouts_}};
  }

 private:
  TransientAnalyzer gap_;
  double min_gap_m_ = 0.0;
  double peak_force_n_ = 0.0;
  std::uint64_t coil_samples_ = 0, saturated_ = 0, limited_ = 0;
  double coil_energy_j_ = 0.0, peak_current_a_ = 0.0, sum_sq_current_ = 0.0;
  std::uint64_t readings_ = 0, out_of_range_ = 0, dropouts_ = 0;
};

using registry::kMmPerM;
using registry::number;

std::string ball_lines(const nlohmann::json& ball) {
  std::string text = registry::kDofHeader;
  text += registry::dof_row("gap", ball["gap"], kMmPerM, "mm");
  text += fmt::format(
      "  ball: final gap {:.3f} mm, closest to the magnet {:.3f} mm, peak pull {:.3f} N\n",
      number(ball["gap"], "final") * kMmPerM, number(ball, "min_gap_m") * kMmPerM,
      number(ball, "peak_force_n"));
  return text;
}

std::string sensor_lines(const nlohmann::json& sensor) {
  return fmt::format("  gap sensor: {:.0f} readings, {:.0f} out of range, {:.0f} dropouts\n",
                     number(sensor, "samples"), number(sensor, "out_of_range_readings"),
                     number(sensor, "dropout_readings"));
}

}  // namespace

void register_metrics(registry::Registry& registry) {
  registry.add_observer([] { return std::make_unique<BallObserver>(); });
  // Sensor faults: the optical sensor is one channel (metres).
  registry.add_reading_channels(
      signal_type<BallGapReading>(),
      reading_channels<BallGapReading>(
          1, gap_status::kDropout, [](const BallGapReading&) { return std::size_t{1}; },
          [](BallGapReading& r, std::size_t) {
            return std::pair<std::span<double>, std::uint32_t&>{std::span(&r.gap_m, 1), r.status};
          }));
  registry.add_summary({"ball", ball_lines});
  registry.add_summary({"ball_coil", [](const nlohmann::json& section) {
                          return registry::coil_energy_line("coil", "steps", section);
                        }});
  registry.add_summary({"ball_sensor", sensor_lines});
  registry.add_plot_panels("maglev::ball::PlantState",
                           {{"Ball gap", "gap [mm]", {{"gap_m", "gap (true)", kMmPerM}}},
                            {"Magnetic force", "force [N]", {{"magnetic_force_n", "pull", 1.0}}}});
  registry.add_plot_panels("maglev::ball::GapMeasurement",
                           {{"Ball gap", "gap [mm]", {{"gap_m", "gap (measured)", kMmPerM}}}});
  registry.add_plot_panels("maglev::ball::CoilCurrent",
                           {{"Coil current", "current [A]", {{"current_a", "coil", 1.0}}}});
  registry.add_plot_panels("maglev::ball::CoilCommand",
                           {{"Coil voltage", "voltage [V]", {{"voltage_v", "command", 1.0}}}});
}

}  // namespace maglev::ball
