// Maggy's run metrics: transient of the magnet's pose, lateral offset, peak force; solenoid
// energy and currents; field-sensor saturation and dropouts; PWM duties; a shadow plant's
// residuals. Running sums and extremes only: its memory does not grow with the run.
#include <algorithm>
#include <cmath>
#include <memory>
#include <span>

#include "maglev/core/run_metrics.hpp"
#include "maglev/core/transient_analyzer.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/registry/registry.hpp"

namespace maglev::rigs::maggy_rig {
namespace {

class MaggyObserver final : public SignalObserver {
 public:
  std::vector<SignalTypeId> signal_types() const override {
    return {signal_type<MagnetTruth>(), signal_type<SolenoidCurrents>(),
            signal_type<FieldReadings>(), signal_type<PwmDuties>(), signal_type<FieldPrediction>()};
  }

  void observe(std::int64_t time_ns, std::int64_t period_ns, const Signal& value) override {
    const double period_s = static_cast<double>(period_ns) * 1e-9;
    if (const auto* magnet = value.get_if<MagnetTruth>()) {
      const double t = static_cast<double>(time_ns) * 1e-9;
      for (std::size_t i = 0; i < 6; ++i) magnet_.pose[i].add(t, magnet->state[i]);
      // Lateral distance from the axis, the quantity a user watches for a drop.
      const double r = std::hypot(magnet->state[0], magnet->state[1]);
      magnet_.peak_lateral = std::max(magnet_.peak_lateral, r);
      magnet_.lateral_sum_sq += r * r;
      magnet_.final_lateral = r;
      ++magnet_.samples;
      magnet_.peak_force_n =
          std::max(magnet_.peak_force_n,
                   std::hypot(magnet->force_n[0], magnet->force_n[1], magnet->force_n[2]));
      return;
    }
    if (const auto* solenoid = value.get_if<SolenoidCurrents>()) {
      ++solenoids_.samples;
      for (std::size_t i = 0; i < kSolenoids; ++i) {
        solenoids_.peak_current_a =
            std::max(solenoids_.peak_current_a, std::abs(solenoid->current_a[i]));
        solenoids_.sum_sq_current += solenoid->current_a[i] * solenoid->current_a[i];
        solenoids_.limited += (solenoid->status[i] & coil_status::kCurrentLimited) ? 1 : 0;
      }
      solenoids_.energy_j += solenoid->power_w * period_s;
      solenoids_.peak_power_w = std::max(solenoids_.peak_power_w, solenoid->power_w);
      return;
    }
    if (const auto* field = value.get_if<FieldReadings>()) {
      ++fields_.samples;
      for (std::size_t i = 0; i < field->sensor_count && i < kFieldSensors; ++i) {
        fields_.saturated += (field->status[i] & field_status::kSaturated) ? 1 : 0;
        fields_.dropouts += (field->status[i] & field_status::kDropout) ? 1 : 0;
      }
      return;
    }
    if (const auto* prediction = value.get_if<FieldPrediction>()) {
      observe_shadow(*prediction);
      return;
    }
    if (const auto* pwm = value.get_if<PwmDuties>()) {
      ++pwm_.samples;
      for (const std::int16_t duty : pwm->duty)
        pwm_.peak_duty =
            std::max<std::int32_t>(pwm_.peak_duty, std::abs(static_cast<std::int32_t>(duty)));
      pwm_.clamped += (pwm->status & pwm_status::kClamped) ? 1 : 0;
      pwm_.safe_state += (pwm->status & pwm_status::kSafeState) ? 1 : 0;
      return;
    }
  }

  void report(nlohmann::json& out) const override {
    if (magnet_.samples > 0) {
      static constexpr const char* kNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
      static constexpr const char* kUnits[] = {"m", "m", "m", "rad", "rad", "rad"};
      nlohmann::json magnet;
      for (std::size_t i = 0; i < 6; ++i)
        magnet["dof"][kNames[i]] = to_json(magnet_.pose[i].result(), kUnits[i]);
      magnet["lateral"] = {
          {"unit", "m"},
          {"peak", magnet_.peak_lateral},
          {"rms", std::sqrt(magnet_.lateral_sum_sq / static_cast<double>(magnet_.samples))},
          {"final", magnet_.final_lateral}};
      magnet["peak_force_n"] = magnet_.peak_force_n;
      magnet["samples"] = magnet_.samples;
      out["magnet"] = magnet;
    }
    if (solenoids_.samples > 0) {
      out["solenoids"] = {
          {"samples", solenoids_.samples},
          {"energy_j", solenoids_.energy_j},
          {"peak_current_a", solenoids_.peak_current_a},
          {"rms_current_a", std::sqrt(solenoids_.sum_sq_current /
                                      static_cast<double>(solenoids_.samples * kSolenoids))},
          {"peak_power_w", solenoids_.peak_power_w},
          {"current_limited_samples", solenoids_.limited}};
    }
    if (pwm_.samples > 0) {
      out["pwm"] = {{"samples", pwm_.samples},
                    {"peak_duty", pwm_.peak_duty},
                    {"clamped_samples", pwm_.clamped},
                    {"safe_state_samples", pwm_.safe_state}};
    }
    if (shadow_.samples > 0) out["shadow"] = shadow_json();
    if (fields_.samples > 0) {
      out["field_sensors"] = {{"samples", fields_.samples},
                              {"saturated_readings", fields_.saturated},
                              {"dropout_readings", fields_.dropouts}};
    }
  }

 private:
  struct MagnetSeries {
    std::uint64_t samples = 0;
    std::array<TransientAnalyzer, 6> pose;  // x, y, z, ψ, θ, φ
    double peak_lateral = 0.0;
    double lateral_sum_sq = 0.0;
    double final_lateral = 0.0;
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
  // A shadow plant's residuals: RMS and peak per sensor axis over the samples it predicted
  // (those with a fresh reading, not the first after a start).
  void observe_shadow(const FieldPrediction& p) {
    ++shadow_.samples;
    shadow_.pull_backs += (p.flags & shadow_status::kPulledBack) ? 1 : 0;
    shadow_.resets += (p.flags & shadow_status::kReset) ? 1 : 0;
    shadow_.sensor_count = std::max(shadow_.sensor_count, p.sensor_count);
    if (p.flags & shadow_status::kStarting) return;
    ++shadow_.predicted;
    for (std::size_t s = 0; s < p.sensor_count && s < kFieldSensors; ++s) {
      if (!field_status::fresh(p.status[s])) continue;
      for (std::size_t axis = 0; axis < 3; ++axis) {
        auto& a = shadow_.axes[s][axis];
        const double e = p.residual_t[s][axis];
        ++a.samples;
        a.sum_sq += e * e;
        a.peak = std::max(a.peak, std::abs(e));
      }
    }
  }

  nlohmann::json shadow_json() const {
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    nlohmann::json sensors = nlohmann::json::array();
    double sum_sq = 0.0;
    std::uint64_t n = 0;
    for (std::size_t s = 0; s < shadow_.sensor_count && s < kFieldSensors; ++s) {
      nlohmann::json sensor;
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const auto& a = shadow_.axes[s][axis];
        sum_sq += a.sum_sq;
        n += a.samples;
        sensor[kAxes[axis]] = {
            {"rms", a.samples > 0 ? std::sqrt(a.sum_sq / static_cast<double>(a.samples)) : 0.0},
            {"peak", a.peak}};
      }
      sensors.push_back(sensor);
    }
    return {{"unit", "T"},
            {"samples", shadow_.samples},
            {"predicted_samples", shadow_.predicted},
            {"pull_backs", shadow_.pull_backs},
            {"resets", shadow_.resets},
            {"rms", n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0},
            {"sensors", sensors}};
  }

  struct AxisResidual {
    std::uint64_t samples = 0;
    double sum_sq = 0.0;
    double peak = 0.0;
  };
  struct ShadowStats {
    std::uint64_t samples = 0;
    std::uint64_t predicted = 0;
    std::uint64_t pull_backs = 0;
    std::uint64_t resets = 0;
    std::uint32_t sensor_count = 0;
    std::array<std::array<AxisResidual, 3>, kFieldSensors> axes{};
  } shadow_;
  struct PwmStats {
    std::uint64_t samples = 0;
    std::int32_t peak_duty = 0;
    std::uint64_t clamped = 0;
    std::uint64_t safe_state = 0;
  } pwm_;
};

}  // namespace

void register_observer(registry::Registry& registry) {
  registry.add_observer([] { return std::make_unique<MaggyObserver>(); });
  // Sensor faults: one channel per 3-axis field sensor (tesla, every axis).
  registry.add_reading_channels(signal_type<FieldReadings>(),
                                reading_channels<FieldReadings>(
                                    kFieldSensors, field_status::kDropout,
                                    [](const FieldReadings& r) {
                                      return std::min<std::size_t>(r.sensor_count, kFieldSensors);
                                    },
                                    [](FieldReadings& r, std::size_t c) {
                                      return std::pair<std::span<double>, std::uint32_t&>{
                                          std::span(r.field_t[c]), r.status[c]};
                                    }));
}

}  // namespace maglev::rigs::maggy_rig
