#include "maglev/launcher/summary.hpp"

#include <fmt/format.h>

#include <numbers>

namespace maglev::launcher {

namespace {
constexpr double kMmPerM = 1e3;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double number(const nlohmann::json& j, const char* key, double fallback = 0.0) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

std::string dof_row(const char* label, const nlohmann::json& m, double scale, const char* unit) {
  const bool excited = m.value("excited", false);
  if (!excited)
    return fmt::format("  {:<6} not excited (stays at {:.4f} {})\n", label,
                       number(m, "reference") * scale, unit);
  const std::string settling = m.value("settled", true)
                                   ? fmt::format("{:8.3f} s", number(m, "settling_time_s"))
                                   : std::string("  not settled");
  return fmt::format("  {:<6} {:+10.4f} {:<3} at {:6.3f} s  {:6.1f} %   {}  {:9.4f} {}\n", label,
                     number(m, "peak_deviation") * scale, unit, number(m, "peak_time_s"),
                     number(m, "overshoot_pct"), settling, number(m, "rms_deviation") * scale,
                     unit);
}
}  // namespace

std::string format_summary(const nlohmann::json& result) {
  std::string text;
  const double steps = number(result, "steps");
  text += fmt::format(
      "run '{}' ({}): {:.0f} steps, {:.3f} s simulated in {:.3f} s wall — "
      "{:.0f} steps/s, {:.2f}x real time\n",
      result.value("scenario", std::string("?")), result.value("mode", std::string("distributed")),
      steps, number(result, "sim_time_s"), number(result, "wall_time_s"),
      number(result, "steps_per_s"), number(result, "real_time_factor"));
  text += fmt::format("digest {}\n", result.value("digest", std::string("-")));
  if (result.contains("realtime_clock") && result["realtime_clock"].contains("jitter_p99_us")) {
    const auto& pacing = result["realtime_clock"];
    text += fmt::format(
        "  real time: step start jitter p50 {:.0f} µs, p99 {:.0f} µs, max {:.0f} µs; {:.0f} "
        "overruns\n",
        number(pacing, "jitter_p50_us"), number(pacing, "jitter_p99_us"),
        number(pacing, "jitter_max_us"), number(pacing, "overruns"));
  }
  if (result.contains("metrics") && result["metrics"].contains("realtime")) {
    for (const auto& [name, late] : result["metrics"]["realtime"].items())
      text += fmt::format(
          "  real time: {} finished {:.0f} of {:.0f} steps late (lateness p50 {:.0f} µs, p99 "
          "{:.0f} µs, max {:.0f} µs)\n",
          name, number(late, "late_steps"), number(late, "steps"), number(late, "lateness_p50_us"),
          number(late, "lateness_p99_us"), number(late, "lateness_max_us"));
  }
  const auto& metrics = result.contains("metrics") ? result["metrics"] : nlohmann::json::object();
  if (metrics.contains("bogie")) {
    const auto& bogie = metrics["bogie"];
    text += "  DOF    peak deviation       at      overshoot  2% settling   RMS deviation\n";
    text += dof_row("z", bogie["dof"]["z"], kMmPerM, "mm");
    text += dof_row("alpha", bogie["dof"]["alpha"], kDegPerRad, "deg");
    text += dof_row("beta", bogie["dof"]["beta"], kDegPerRad, "deg");
    const auto& gaps = bogie["pole_gaps"];
    std::string rms;
    std::string range;
    for (std::size_t i = 0; i < 4; ++i) {
      rms += fmt::format(" {:.4f}", gaps["rms_error"][i].get<double>() * kMmPerM);
      range += fmt::format(" {:.3f}..{:.3f}", gaps["min"][i].get<double>() * kMmPerM,
                           gaps["max"][i].get<double>() * kMmPerM);
    }
    text += fmt::format("  pole gaps: RMS error{} mm (all {:.4f} mm); range{} mm\n", rms,
                        number(gaps, "rms_error_all") * kMmPerM, range);
  }
  if (metrics.contains("magnet")) {
    const auto& magnet = metrics["magnet"];
    text += "  DOF    peak deviation       at      overshoot  2% settling   RMS deviation\n";
    for (const char* axis : {"x", "y", "z"})
      text += dof_row(axis, magnet["dof"][axis], kMmPerM, "mm");
    text += dof_row("roll", magnet["dof"]["roll"], kDegPerRad, "deg");
    text += dof_row("pitch", magnet["dof"]["pitch"], kDegPerRad, "deg");
    const auto& lateral = magnet["lateral"];
    text += fmt::format(
        "  lateral offset from the axis: peak {:.3f} mm, RMS {:.3f} mm, final {:.3f} mm\n",
        number(lateral, "peak") * kMmPerM, number(lateral, "rms") * kMmPerM,
        number(lateral, "final") * kMmPerM);
  }
  if (metrics.contains("solenoids")) {
    const auto& solenoids = metrics["solenoids"];
    text += fmt::format(
        "  solenoids: energy {:.3f} J, peak current {:.3f} A, RMS current {:.3f} A, peak power "
        "{:.2f} W",
        number(solenoids, "energy_j"), number(solenoids, "peak_current_a"),
        number(solenoids, "rms_current_a"), number(solenoids, "peak_power_w"));
    if (number(solenoids, "current_limited_samples") > 0)
      text += fmt::format(" ({:.0f} current-limited coil steps)",
                          number(solenoids, "current_limited_samples"));
    text += "\n";
  }
  if (metrics.contains("pwm")) {
    const auto& pwm = metrics["pwm"];
    text +=
        fmt::format("  PWM: peak duty {:.0f} of 4096, {:.0f} clamped, {:.0f} safe-state samples\n",
                    number(pwm, "peak_duty"), number(pwm, "clamped_samples"),
                    number(pwm, "safe_state_samples"));
  }
  if (metrics.contains("field_sensors")) {
    const auto& sensors = metrics["field_sensors"];
    text += fmt::format("  field sensors: {:.0f} samples, {:.0f} saturated, {:.0f} dropouts\n",
                        number(sensors, "samples"), number(sensors, "saturated_readings"),
                        number(sensors, "dropout_readings"));
  }
  if (metrics.contains("coils")) {
    const auto& coils = metrics["coils"];
    text += fmt::format("  coils: energy {:.3f} J, peak current {:.3f} A, RMS current {:.3f} A",
                        number(coils, "energy_j"), number(coils, "peak_current_a"),
                        number(coils, "rms_current_a"));
    const double saturated = number(coils, "supply_saturated_samples");
    const double limited = number(coils, "current_limited_samples");
    if (saturated > 0 || limited > 0)
      text += fmt::format(" ({:.0f} supply-saturated, {:.0f} current-limited coil steps)",
                          saturated, limited);
    text += "\n";
  }
  if (metrics.contains("recording")) {
    const auto& recording = metrics["recording"];
    text += fmt::format("  recording: {} ({:.0f} messages, {:.0f} missed, {:.1f} kB)\n",
                        recording.value("path", std::string("?")), number(recording, "messages"),
                        number(recording, "missed"), number(recording, "bytes") / 1e3);
  }
  if (metrics.contains("gap_sensors")) {
    const auto& sensors = metrics["gap_sensors"];
    text += fmt::format("  gap sensors: {:.0f} readings, {:.0f} saturated, {:.0f} dropouts\n",
                        number(sensors, "samples") * 4, number(sensors, "saturated_readings"),
                        number(sensors, "dropout_readings"));
  }
  return text;
}

nlohmann::json summary_json(const nlohmann::json& result) {
  nlohmann::json out;
  for (const char* key : {"scenario", "mode", "run_id", "status", "message", "failed_participant",
                          "steps", "sim_time_s", "wall_time_s", "steps_per_s", "real_time_factor",
                          "digest", "ready_after_s", "participants", "metrics", "realtime_clock"})
    if (result.contains(key)) out[key] = result[key];
  return out;
}

}  // namespace maglev::launcher
