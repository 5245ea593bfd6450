// What a user reads and looks at after a Maggy run: its summary lines and default plots.
#include <fmt/format.h>

#include "maglev/registry/registry.hpp"
#include "maglev/registry/summary_text.hpp"

namespace maglev::rigs::maggy_rig {
namespace {

using registry::dof_row;
using registry::kDegPerRad;
using registry::kMmPerM;
using registry::number;

std::string magnet_lines(const nlohmann::json& magnet) {
  std::string text = registry::kDofHeader;
  for (const char* axis : {"x", "y", "z"})
    text += dof_row(axis, magnet["dof"][axis], kMmPerM, "mm");
  text += dof_row("roll", magnet["dof"]["roll"], kDegPerRad, "deg");
  text += dof_row("pitch", magnet["dof"]["pitch"], kDegPerRad, "deg");
  const auto& lateral = magnet["lateral"];
  text += fmt::format(
      "  lateral offset from the axis: peak {:.3f} mm, RMS {:.3f} mm, final {:.3f} mm\n",
      number(lateral, "peak") * kMmPerM, number(lateral, "rms") * kMmPerM,
      number(lateral, "final") * kMmPerM);
  return text;
}

std::string solenoid_lines(const nlohmann::json& solenoids) {
  std::string text = fmt::format(
      "  solenoids: energy {:.3f} J, peak current {:.3f} A, RMS current {:.3f} A, peak power "
      "{:.2f} W",
      number(solenoids, "energy_j"), number(solenoids, "peak_current_a"),
      number(solenoids, "rms_current_a"), number(solenoids, "peak_power_w"));
  if (number(solenoids, "current_limited_samples") > 0)
    text += fmt::format(" ({:.0f} current-limited coil steps)",
                        number(solenoids, "current_limited_samples"));
  return text + "\n";
}

std::string pwm_lines(const nlohmann::json& pwm) {
  return fmt::format("  PWM: peak duty {:.0f} of 4096, {:.0f} clamped, {:.0f} safe-state samples\n",
                     number(pwm, "peak_duty"), number(pwm, "clamped_samples"),
                     number(pwm, "safe_state_samples"));
}

std::string field_sensor_lines(const nlohmann::json& sensors) {
  return fmt::format("  field sensors: {:.0f} samples, {:.0f} saturated, {:.0f} dropouts\n",
                     number(sensors, "samples"), number(sensors, "saturated_readings"),
                     number(sensors, "dropout_readings"));
}

// The shadow's residuals, one row per sensor: RMS and peak per axis, mT.
std::string shadow_lines(const nlohmann::json& shadow) {
  std::string text = fmt::format(
      "  shadow: residual RMS {:.4f} mT over {:.0f} predicted samples ({:.0f} pull-backs, {:.0f} "
      "resets)\n",
      number(shadow, "rms") * 1e3, number(shadow, "predicted_samples"),
      number(shadow, "pull_backs"), number(shadow, "resets"));
  const auto& sensors = shadow["sensors"];
  for (std::size_t s = 0; s < sensors.size(); ++s) {
    text += fmt::format("    sensor {}:", s + 1);
    for (const char* axis : {"x", "y", "z"})
      text += fmt::format("  B{} RMS {:.4f} peak {:.4f} mT", axis,
                          number(sensors[s][axis], "rms") * 1e3,
                          number(sensors[s][axis], "peak") * 1e3);
    text += "\n";
  }
  return text;
}

std::vector<registry::PlotSeries> per_solenoid(const char* field) {
  std::vector<registry::PlotSeries> series;
  for (int i = 0; i < 4; ++i)
    series.push_back({fmt::format("{}[{}]", field, i), fmt::format("solenoid {}", i + 1), 1.0});
  return series;
}

}  // namespace

void register_presentation(registry::Registry& registry) {
  registry.add_summary({"magnet", magnet_lines});
  registry.add_summary({"solenoids", solenoid_lines});
  registry.add_summary({"pwm", pwm_lines});
  registry.add_summary({"field_sensors", field_sensor_lines});
  registry.add_summary({"shadow", shadow_lines});

  registry.add_plot_panels(
      "maglev::maggy::MagnetState",
      {{"Magnet position (lateral)",
        "position [mm]",
        {{"position_m[0]", "x", kMmPerM}, {"position_m[1]", "y", kMmPerM}}},
       {"Magnet height", "z [mm]", {{"position_m[2]", "z", kMmPerM}}},
       {"Magnet attitude",
        "angle [deg]",
        {{"euler_rad[0]", "roll ψ", kDegPerRad}, {"euler_rad[1]", "pitch θ", kDegPerRad}}}});
  registry::PlotPanel field{"Field readings", "field [mT]", {}};
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (int sensor = 0; sensor < 3; ++sensor)
    for (int axis = 0; axis < 3; ++axis)
      field.series.push_back({fmt::format("field_t[{}]", 3 * sensor + axis),
                              fmt::format("sensor {} B{}", sensor + 1, kAxes[axis]), 1e3});
  registry.add_plot_panels("maglev::maggy::FieldMeasurement", {field});
  registry::PlotPanel residual{"Shadow residuals (measured − predicted)", "residual [mT]", {}};
  for (int sensor = 0; sensor < 3; ++sensor)
    for (int axis = 0; axis < 3; ++axis)
      residual.series.push_back({fmt::format("residual_t[{}]", 3 * sensor + axis),
                                 fmt::format("sensor {} B{}", sensor + 1, kAxes[axis]), 1e3});
  registry.add_plot_panels("maglev::maggy::FieldPrediction",
                           {residual,
                            {"Shadow magnet position (lateral)",
                             "position [mm]",
                             {{"position_m[0]", "x", kMmPerM}, {"position_m[1]", "y", kMmPerM}}}});
  registry.add_plot_panels("maglev::maggy::SolenoidCurrent",
                           {{"Solenoid currents", "current [A]", per_solenoid("current_a")}});
  registry.add_plot_panels("maglev::maggy::PwmCommand",
                           {{"PWM commands", "duty [of ±4096]", per_solenoid("duty")}});
}

}  // namespace maglev::rigs::maggy_rig
