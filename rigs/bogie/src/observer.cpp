// The bogie's run metrics: transient of the three DOF and the pole gaps, coil energy and
// currents, sensor saturation and dropouts, peak command voltage. Running sums and extremes
// only: its memory does not grow with the run.
#include <algorithm>
#include <cmath>
#include <memory>
#include <span>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/core/running_deviation.hpp"
#include "maglev/core/transient_analyzer.hpp"
#include "maglev/registry/registry.hpp"

namespace maglev::rigs::bogie_rig {
namespace {

class BogieObserver final : public SignalObserver {
 public:
  std::vector<SignalTypeId> signal_types() const override {
    return {signal_type<BogieTruth>(), signal_type<CoilCurrents>(), signal_type<GapReadings>(),
            signal_type<CoilVoltages>()};
  }

  void observe(std::int64_t time_ns, std::int64_t period_ns, const Signal& value) override {
    const double period_s = static_cast<double>(period_ns) * 1e-9;
    if (const auto* truth = value.get_if<BogieTruth>()) {
      const double t = static_cast<double>(time_ns) * 1e-9;
      bogie_.z.add(t, truth->z_m);
      bogie_.alpha.add(t, truth->alpha_rad);
      bogie_.beta.add(t, truth->beta_rad);
      for (std::size_t i = 0; i < kPoles; ++i) bogie_.gap[i].add(truth->pole_gap_m[i]);
      ++bogie_.samples;
      return;
    }
    if (const auto* currents = value.get_if<CoilCurrents>()) {
      ++coils_.samples;
      for (std::size_t i = 0; i < kPoles; ++i) {
        // v·i_mean·h is the exact energy of a voltage held over the step.
        coils_.energy_j += currents->voltage_v[i] * currents->current_a[i] * period_s;
        coils_.peak_current_a = std::max(coils_.peak_current_a, std::abs(currents->current_a[i]));
        coils_.sum_sq_current += currents->current_a[i] * currents->current_a[i];
        coils_.saturated += (currents->status[i] & coil_status::kSupplySaturated) ? 1 : 0;
        coils_.limited += (currents->status[i] & coil_status::kCurrentLimited) ? 1 : 0;
      }
      return;
    }
    if (const auto* gaps = value.get_if<GapReadings>()) {
      ++gaps_.samples;
      for (const std::uint32_t status : gaps->status) {
        gaps_.saturated +=
            (status & (gap_status::kSaturatedLow | gap_status::kSaturatedHigh)) ? 1 : 0;
        gaps_.dropouts += (status & gap_status::kDropout) ? 1 : 0;
      }
      return;
    }
    if (const auto* command = value.get_if<CoilVoltages>()) {
      ++commands_.samples;
      for (const double v : command->voltage_v)
        commands_.peak_voltage_v = std::max(commands_.peak_voltage_v, std::abs(v));
      return;
    }
  }

  void report(nlohmann::json& out) const override {
    if (bogie_.samples > 0) {
      nlohmann::json bogie;
      bogie["dof"]["z"] = to_json(bogie_.z.result(), "m");
      bogie["dof"]["alpha"] = to_json(bogie_.alpha.result(), "rad");
      bogie["dof"]["beta"] = to_json(bogie_.beta.result(), "rad");
      nlohmann::json reference = nlohmann::json::array();
      nlohmann::json rms = nlohmann::json::array();
      nlohmann::json minimum = nlohmann::json::array();
      nlohmann::json maximum = nlohmann::json::array();
      double sum_sq_all = 0.0;
      for (std::size_t i = 0; i < kPoles; ++i) {
        const RunningDeviation& gap = bogie_.gap[i];
        sum_sq_all += gap.sum_sq();
        reference.push_back(gap.reference());
        rms.push_back(std::sqrt(gap.sum_sq() / static_cast<double>(bogie_.samples)));
        minimum.push_back(gap.min());
        maximum.push_back(gap.max());
      }
      bogie["pole_gaps"] = {
          {"unit", "m"},
          {"reference", reference},
          {"rms_error", rms},
          {"rms_error_all", std::sqrt(sum_sq_all / static_cast<double>(kPoles * bogie_.samples))},
          {"min", minimum},
          {"max", maximum}};
      bogie["samples"] = bogie_.samples;
      out["bogie"] = bogie;
    }
    if (coils_.samples > 0) {
      out["coils"] = {{"samples", coils_.samples},
                      {"energy_j", coils_.energy_j},
                      {"peak_current_a", coils_.peak_current_a},
                      {"rms_current_a", std::sqrt(coils_.sum_sq_current /
                                                  static_cast<double>(coils_.samples * kPoles))},
                      {"supply_saturated_samples", coils_.saturated},
                      {"current_limited_samples", coils_.limited}};
    }
    if (gaps_.samples > 0) {
      out["gap_sensors"] = {{"samples", gaps_.samples},
                            {"saturated_readings", gaps_.saturated},
                            {"dropout_readings", gaps_.dropouts}};
    }
    if (commands_.samples > 0) {
      out["coil_commands"] = {{"samples", commands_.samples},
                              {"peak_voltage_v", commands_.peak_voltage_v}};
    }
  }

 private:
  struct Series {
    std::uint64_t samples = 0;
    TransientAnalyzer z, alpha, beta;
    std::array<RunningDeviation, kPoles> gap;
  } bogie_;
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

}  // namespace

void register_observer(registry::Registry& registry) {
  registry.add_observer([] { return std::make_unique<BogieObserver>(); });
  // Sensor faults: one channel per pole's gap sensor (metres).
  registry.add_reading_channels(
      signal_type<GapReadings>(),
      reading_channels<GapReadings>(
          kPoles, gap_status::kDropout, [](const GapReadings&) { return kPoles; },
          [](GapReadings& r, std::size_t c) {
            return std::pair<std::span<double>, std::uint32_t&>{std::span(&r.gap_m[c], 1),
                                                                r.status[c]};
          }));
}

}  // namespace maglev::rigs::bogie_rig
