#include "maglev/core/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace maglev {

TransientMetrics analyze_transient(std::span<const double> time_s, std::span<const double> x,
                                   double band_fraction) {
  TransientMetrics m;
  if (x.empty() || time_s.size() != x.size()) return m;
  m.reference = x.front();
  m.final_value = x.back();
  double sum_sq = 0.0;
  double max_abs_from_final = 0.0;
  std::size_t peak_index = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double deviation = x[i] - m.reference;
    sum_sq += deviation * deviation;
    if (std::abs(deviation) > std::abs(m.peak_deviation)) {
      m.peak_deviation = deviation;
      m.peak_time_s = time_s[i];
      peak_index = i;
    }
    max_abs_from_final = std::max(max_abs_from_final, std::abs(x[i] - m.final_value));
  }
  m.rms_deviation = std::sqrt(sum_sq / static_cast<double>(x.size()));
  // Below this the coordinate did not move: rounding of the integrator, not a response.
  const double scale = std::max(1.0, std::abs(m.reference));
  m.excited = max_abs_from_final > 1e-12 * scale || std::abs(m.peak_deviation) > 1e-12 * scale;
  if (!m.excited) return m;

  const double band = band_fraction * max_abs_from_final;
  std::size_t first_out = x.size();
  std::size_t last_out = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs(x[i] - m.final_value) > band) {
      first_out = std::min(first_out, i);
      last_out = i;
    }
  }
  if (first_out < x.size()) {
    m.settled_at_s = time_s[std::min(last_out + 1, x.size() - 1)];
    m.settling_time_s = m.settled_at_s - time_s[first_out];
    // Still moving in the last tenth of the run: the "final" value is only a snapshot.
    m.settled = static_cast<double>(last_out) < 0.9 * static_cast<double>(x.size() - 1);
  }
  // Overshoot: after the peak, the largest swing past the final value on the other side (for
  // a step response this is the classic overshoot; for a disturbance, the rebound).
  const double peak_from_final = (m.reference + m.peak_deviation) - m.final_value;
  if (std::abs(peak_from_final) > 0.0) {
    const double sign = peak_from_final > 0.0 ? 1.0 : -1.0;
    double swing = 0.0;
    for (std::size_t i = peak_index; i < x.size(); ++i)
      swing = std::max(swing, -sign * (x[i] - m.final_value));
    m.overshoot_pct = 100.0 * swing / std::abs(peak_from_final);
  }
  return m;
}

nlohmann::json to_json(const TransientMetrics& m, const char* unit) {
  return {{"unit", unit},
          {"reference", m.reference},
          {"final", m.final_value},
          {"peak_deviation", m.peak_deviation},
          {"peak_time_s", m.peak_time_s},
          {"overshoot_pct", m.overshoot_pct},
          {"rms_deviation", m.rms_deviation},
          {"settling_time_s", m.settling_time_s},
          {"settled_at_s", m.settled_at_s},
          {"excited", m.excited},
          {"settled", m.settled}};
}

void RunObserver::observe(std::int64_t time_ns, std::int64_t period_ns, const Signal& value) {
  const double period_s = static_cast<double>(period_ns) * 1e-9;
  if (const auto* truth = std::get_if<BogieTruth>(&value)) {
    bogie_.t.push_back(static_cast<double>(time_ns) * 1e-9);
    bogie_.z.push_back(truth->z_m);
    bogie_.alpha.push_back(truth->alpha_rad);
    bogie_.beta.push_back(truth->beta_rad);
    for (std::size_t i = 0; i < kPoles; ++i) bogie_.gap[i].push_back(truth->pole_gap_m[i]);
  } else if (const auto* currents = std::get_if<CoilCurrents>(&value)) {
    ++coils_.samples;
    for (std::size_t i = 0; i < kPoles; ++i) {
      // v·i_mean·h is the exact energy of a voltage held over the step.
      coils_.energy_j += currents->voltage_v[i] * currents->current_a[i] * period_s;
      coils_.peak_current_a = std::max(coils_.peak_current_a, std::abs(currents->current_a[i]));
      coils_.sum_sq_current += currents->current_a[i] * currents->current_a[i];
      coils_.saturated += (currents->status[i] & coil_status::kSupplySaturated) ? 1 : 0;
      coils_.limited += (currents->status[i] & coil_status::kCurrentLimited) ? 1 : 0;
    }
  } else if (const auto* gaps = std::get_if<GapReadings>(&value)) {
    ++gaps_.samples;
    for (const std::uint32_t status : gaps->status) {
      gaps_.saturated +=
          (status & (gap_status::kSaturatedLow | gap_status::kSaturatedHigh)) ? 1 : 0;
      gaps_.dropouts += (status & gap_status::kDropout) ? 1 : 0;
    }
  } else if (const auto* magnet = std::get_if<MagnetTruth>(&value)) {
    magnet_.t.push_back(static_cast<double>(time_ns) * 1e-9);
    for (std::size_t i = 0; i < 6; ++i) magnet_.pose[i].push_back(magnet->state[i]);
    magnet_.peak_force_n =
        std::max(magnet_.peak_force_n,
                 std::hypot(magnet->force_n[0], magnet->force_n[1], magnet->force_n[2]));
  } else if (const auto* solenoid = std::get_if<SolenoidCurrents>(&value)) {
    ++solenoids_.samples;
    for (std::size_t i = 0; i < kSolenoids; ++i) {
      solenoids_.peak_current_a =
          std::max(solenoids_.peak_current_a, std::abs(solenoid->current_a[i]));
      solenoids_.sum_sq_current += solenoid->current_a[i] * solenoid->current_a[i];
      solenoids_.limited += (solenoid->status[i] & coil_status::kCurrentLimited) ? 1 : 0;
    }
    solenoids_.energy_j += solenoid->power_w * period_s;
    solenoids_.peak_power_w = std::max(solenoids_.peak_power_w, solenoid->power_w);
  } else if (const auto* field = std::get_if<FieldReadings>(&value)) {
    ++fields_.samples;
    for (std::size_t i = 0; i < field->sensor_count && i < kFieldSensors; ++i) {
      fields_.saturated += (field->status[i] & field_status::kSaturated) ? 1 : 0;
      fields_.dropouts += (field->status[i] & field_status::kDropout) ? 1 : 0;
    }
  } else if (const auto* pwm = std::get_if<PwmDuties>(&value)) {
    ++pwm_.samples;
    for (const std::int16_t duty : pwm->duty)
      pwm_.peak_duty =
          std::max<std::int32_t>(pwm_.peak_duty, std::abs(static_cast<std::int32_t>(duty)));
    pwm_.clamped += (pwm->status & pwm_status::kClamped) ? 1 : 0;
    pwm_.safe_state += (pwm->status & pwm_status::kSafeState) ? 1 : 0;
  } else if (const auto* command = std::get_if<CoilVoltages>(&value)) {
    ++commands_.samples;
    for (const double v : command->voltage_v)
      commands_.peak_voltage_v = std::max(commands_.peak_voltage_v, std::abs(v));
  }
}

nlohmann::json RunObserver::partial() const {
  nlohmann::json out = nlohmann::json::object();
  if (!bogie_.t.empty()) {
    nlohmann::json bogie;
    bogie["dof"]["z"] = to_json(analyze_transient(bogie_.t, bogie_.z), "m");
    bogie["dof"]["alpha"] = to_json(analyze_transient(bogie_.t, bogie_.alpha), "rad");
    bogie["dof"]["beta"] = to_json(analyze_transient(bogie_.t, bogie_.beta), "rad");
    nlohmann::json reference = nlohmann::json::array();
    nlohmann::json rms = nlohmann::json::array();
    nlohmann::json minimum = nlohmann::json::array();
    nlohmann::json maximum = nlohmann::json::array();
    double sum_sq_all = 0.0;
    for (std::size_t i = 0; i < kPoles; ++i) {
      const auto& gap = bogie_.gap[i];
      double sum_sq = 0.0;
      for (const double g : gap) sum_sq += (g - gap.front()) * (g - gap.front());
      sum_sq_all += sum_sq;
      reference.push_back(gap.front());
      rms.push_back(std::sqrt(sum_sq / static_cast<double>(gap.size())));
      minimum.push_back(*std::min_element(gap.begin(), gap.end()));
      maximum.push_back(*std::max_element(gap.begin(), gap.end()));
    }
    bogie["pole_gaps"] = {
        {"unit", "m"},
        {"reference", reference},
        {"rms_error", rms},
        {"rms_error_all", std::sqrt(sum_sq_all / static_cast<double>(kPoles * bogie_.t.size()))},
        {"min", minimum},
        {"max", maximum}};
    bogie["samples"] = bogie_.t.size();
    out["bogie"] = bogie;
  }
  if (!magnet_.t.empty()) {
    static constexpr const char* kNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
    static constexpr const char* kUnits[] = {"m", "m", "m", "rad", "rad", "rad"};
    nlohmann::json magnet;
    for (std::size_t i = 0; i < 6; ++i)
      magnet["dof"][kNames[i]] = to_json(analyze_transient(magnet_.t, magnet_.pose[i]), kUnits[i]);
    // Lateral distance from the axis, the quantity a user watches for a drop.
    double peak_lateral = 0.0;
    double sum_sq = 0.0;
    for (std::size_t k = 0; k < magnet_.t.size(); ++k) {
      const double r = std::hypot(magnet_.pose[0][k], magnet_.pose[1][k]);
      peak_lateral = std::max(peak_lateral, r);
      sum_sq += r * r;
    }
    magnet["lateral"] = {{"unit", "m"},
                         {"peak", peak_lateral},
                         {"rms", std::sqrt(sum_sq / static_cast<double>(magnet_.t.size()))},
                         {"final", std::hypot(magnet_.pose[0].back(), magnet_.pose[1].back())}};
    magnet["peak_force_n"] = magnet_.peak_force_n;
    magnet["samples"] = magnet_.t.size();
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
  if (fields_.samples > 0) {
    out["field_sensors"] = {{"samples", fields_.samples},
                            {"saturated_readings", fields_.saturated},
                            {"dropout_readings", fields_.dropouts}};
  }
  if (pwm_.samples > 0) {
    out["pwm"] = {{"samples", pwm_.samples},
                  {"peak_duty", pwm_.peak_duty},
                  {"clamped_samples", pwm_.clamped},
                  {"safe_state_samples", pwm_.safe_state}};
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
  return out;
}

nlohmann::json merge_partial_metrics(const std::vector<nlohmann::json>& partials) {
  // Sections are unions; a section several participants contribute to (realtime: one entry
  // per participant) merges key by key.
  nlohmann::json merged = nlohmann::json::object();
  for (const auto& partial : partials) merged.merge_patch(partial);
  return merged;
}

}  // namespace maglev
