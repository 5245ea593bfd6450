// maglev-calibrate: fit a model's parameters to a recorded run (issue 15).
//
//   maglev-calibrate RECORDING --fit k1,k2,c [--model SCENARIO] [--out-scenario FILE]
//                    [--plot PNG] [--json FILE]
//
// The bogie: the recording's gap readings against the model re-run with the run's own inputs
// (its disturbance schedule and recorded coil currents); see maglev/plant/bogie_calibration.hpp.
// Maggy: the field readings against the measurement model at fitted poses, with the coil
// currents re-run from the applied duties; see maglev/maggy_shadow/maggy_calibration.hpp.
// The model is the recording's own scenario unless --model names another (the nominal model a
// lab starts from). --out-scenario writes that scenario with the fitted values.
#include <fmt/format.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "maglev/bogie/model_configs.hpp"
#include "maglev/bogie/signals.hpp"
#include "maglev/maggy/model_configs.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy_shadow/maggy_calibration.hpp"
#include "maglev/plant/bogie_calibration.hpp"
#include "maglev/recording/gnuplot.hpp"
#include "maglev/recording/recording.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/runtime/signal_codec.hpp"
#include "maglev/scenario/scenario.hpp"

namespace {

using namespace maglev;

constexpr int kExitBadFile = 2;
constexpr int kExitUsage = 4;

struct Arguments {
  std::string recording;
  std::vector<std::string> fit;
  std::optional<std::string> model;
  std::optional<std::string> out_scenario;
  std::optional<std::string> plot;
  std::optional<std::string> json;
  bool no_magnet = false;
};

// The scenario's bogie plant participant (the only one a fit can be about, for now).
scenario::Participant* bogie_plant_of(scenario::Scenario& scenario, const std::string& file) {
  for (auto& participant : *scenario.mutable_participant())
    if (participant.has_bogie_plant()) return &participant;
  throw runtime::UsageError(file + " has no bogie_plant participant");
}

// The recording's gap readings and, for a model with coils, its coil currents: one pass over
// the file.
plant::MeasuredRun measured_run(const recording::Recording& recording,
                                const scenario::Participant& plant, bool coils) {
  plant::MeasuredRun run;
  run.base_step_ns = recording.base_step_ns();
  run.plant_period_steps = plant.period_steps();
  const auto& gap_codec = registry::codec_for<GapReadings>();
  const auto& current_codec = registry::codec_for<CoilCurrents>();
  const auto gap_sample = gap_codec.make_sample();
  const auto current_sample = current_codec.make_sample();
  recording.for_each([&](const recording::RecordedTopic& topic, const mcap::MessageView& message) {
    const bool gaps = topic.type_name == gap_codec.idl_type_name();
    if (!gaps && !(coils && topic.type_name == current_codec.idl_type_name())) return;
    const auto& codec = gaps ? gap_codec : current_codec;
    void* sample = gaps ? gap_sample.get() : current_sample.get();
    codec.deserialize(message.data.data(), message.data.size(), sample);
    Signal value;
    const runtime::Stamp stamp = codec.decode(sample, value);
    if (gaps) {
      const auto& readings = value.get<GapReadings>();
      run.gaps.push_back({stamp.step, readings.gap_m, readings.status});
    } else {
      run.currents.push_back(value.get<CoilCurrents>());
    }
  });
  if (run.gaps.empty())
    throw std::runtime_error(recording.path().string() + " has no gap readings (GapReadings)");
  return run;
}

// Residual rows (time, one value per channel) before and after a fit, as two panels.
struct ResidualPlot {
  std::vector<std::pair<double, std::vector<double>>> before, after;
  std::vector<std::string> labels;  // per channel
  double scale = 1.0;               // SI × scale = plotted
  std::string unit;
  double rms_before = 0.0, rms_after = 0.0;  // SI
  std::string what;                          // "measured − model gap"
};

void plot_residuals(const ResidualPlot& plot, const std::string& png) {
  const recording::PrivateTempDir temp("maglev-calibrate");
  for (const auto& [name, rows] :
       {std::pair{"before", &plot.before}, std::pair{"after", &plot.after}}) {
    std::ofstream data(temp.path() / (std::string(name) + ".dat"));
    data.precision(10);
    for (const auto& [t, e] : *rows) {
      data << t;
      for (const double v : e) data << ' ' << v * plot.scale;
      data << '\n';
    }
  }
  std::string script =
      "set terminal pngcairo noenhanced size 1200,700 font 'DejaVu Sans,10'\nset output " +
      recording::gnuplot_quote(png) + "\nset multiplot layout 2,1\nset grid\nset xlabel 'time " +
      "[s]'\nset ylabel 'residual [" + plot.unit + "]'\nset key outside right\n";
  for (const char* name : {"before", "after"}) {
    const double rms = std::string(name) == "before" ? plot.rms_before : plot.rms_after;
    script += fmt::format("set title '{}, {} the fit (RMS {:.3g} {})'\nplot ", plot.what, name,
                          rms * plot.scale, plot.unit);
    for (std::size_t c = 0; c < plot.labels.size(); ++c)
      script += fmt::format(
          "{}{} using 1:{} with points pt 7 ps 0.3 title '{}'", c > 0 ? ", " : "",
          recording::gnuplot_quote((temp.path() / (std::string(name) + ".dat")).string()), c + 2,
          plot.labels[c]);
    script += "\n";
  }
  script += "unset multiplot\n";
  recording::run_gnuplot(temp.path(), script);
}

template <std::size_t N>
std::vector<std::pair<double, std::vector<double>>> rows_of(
    const std::vector<std::pair<double, std::array<double, N>>>& rows) {
  std::vector<std::pair<double, std::vector<double>>> out;
  for (const auto& [t, e] : rows) out.emplace_back(t, std::vector<double>(e.begin(), e.end()));
  return out;
}

struct FitReport {
  std::vector<FittedParameter> parameters;  // the bogie's or Maggy's
  std::size_t readings = 0;
  int iterations = 0;
  bool converged = false;
  double rms_before = 0.0, rms_after = 0.0;  // SI
  double display_scale = 1.0;                // SI × scale = printed
  std::string unit;                          // "µm", "mT"
  std::string si_suffix;                     // of the JSON keys: "m", "t"
};

void print_and_write(const FitReport& fit, const Arguments& args, const std::string& model_file,
                     const std::string& what) {
  std::printf("fitted %zu %s of %s against %s (%d iterations%s)\n", fit.readings, what.c_str(),
              args.recording.c_str(), model_file.c_str(), fit.iterations,
              fit.converged ? "" : ", NOT converged");
  int width = 8;
  for (const auto& p : fit.parameters) width = std::max(width, static_cast<int>(p.name.size()));
  std::printf("  %-*s %14s %14s %14s\n", width, "param", "model", "fitted", "std error");
  for (const auto& p : fit.parameters)
    std::printf("  %-*s %14.6g %14.6g %14.3g\n", width, p.name.c_str(), p.initial, p.value,
                p.standard_error);
  std::printf("  residual RMS %.3f %s -> %.3f %s\n", fit.rms_before * fit.display_scale,
              fit.unit.c_str(), fit.rms_after * fit.display_scale, fit.unit.c_str());
  if (!args.json) return;
  nlohmann::json out = {{"readings", fit.readings},
                        {"iterations", fit.iterations},
                        {"converged", fit.converged},
                        {"rms_before_" + fit.si_suffix, fit.rms_before},
                        {"rms_after_" + fit.si_suffix, fit.rms_after},
                        {"parameters", nlohmann::json::object()}};
  for (const auto& p : fit.parameters)
    out["parameters"][p.name] = {
        {"model", p.initial}, {"value", p.value}, {"standard_error", p.standard_error}};
  std::ofstream(*args.json) << out.dump(2) << "\n";
}

void write_scenario_text(const scenario::Scenario& scenario, const std::string& from,
                         const std::string& recording, const std::string& rms_text,
                         const std::string& out) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(scenario, &text);
  std::ofstream file(out);
  file << "# proto-file: idl/scenario.proto\n# proto-message: maglev.scenario.Scenario\n#\n"
       << "# " << from << " with the parameters maglev-calibrate fitted to " << recording << " ("
       << rms_text << ").\n\n"
       << text;
  if (!file) throw std::runtime_error("cannot write " + out);
}

void write_fitted_scenario(scenario::Scenario scenario, const std::string& from,
                           const plant::BogieFit& fit, const std::string& recording,
                           const std::string& out) {
  auto& parameters = *bogie_plant_of(scenario, from)->mutable_bogie_plant()->mutable_parameters();
  // Each of plant::bogie_fit_parameter_names() as the scenario writes it.
  using Parameters = scenario::BogieParameters;
  static const std::map<std::string, std::function<void(Parameters&, double)>> setters = {
      {"k1", [](Parameters& p, double v) { p.mutable_pole()->set_k1(v); }},
      {"k2", [](Parameters& p, double v) { p.mutable_pole()->set_k2(v); }},
      {"c", [](Parameters& p, double v) { p.set_damping_z_n_s_m(v); }},
      {"c_alpha", [](Parameters& p, double v) { p.set_damping_alpha_n_m_s(v); }},
      {"c_beta", [](Parameters& p, double v) { p.set_damping_beta_n_m_s(v); }},
      {"mass", [](Parameters& p, double v) { p.set_mass_kg(v); }}};
  for (const auto& p : fit.parameters) setters.at(p.name)(parameters, p.value);
  write_scenario_text(scenario, from, recording,
                      fmt::format("residual RMS {:.3g} -> {:.3g} µm", fit.rms_before_m * 1e6,
                                  fit.rms_after_m * 1e6),
                      out);
}

// ---------------------------------------------------------------- Maggy

// The model scenario's shadow participant, or its plant (with its amplifier's channel).
scenario::Participant* maggy_model_participant(scenario::Scenario& scenario) {
  for (auto& participant : *scenario.mutable_participant())
    if (participant.has_maggy_shadow()) return &participant;
  for (auto& participant : *scenario.mutable_participant())
    if (participant.has_maggy_plant()) return &participant;
  return nullptr;
}

maggy_shadow::MaggyShadowConfig maggy_model_of(scenario::Scenario& scenario) {
  const scenario::Participant& p = *maggy_model_participant(scenario);
  if (p.has_maggy_shadow()) return rigs::maggy_rig::to_maggy_shadow_config(p.maggy_shadow());
  const maggy::MaggyPlantConfig plant = rigs::maggy_rig::to_maggy_plant_config(p.maggy_plant());
  maggy_shadow::MaggyShadowConfig config;
  config.params = plant.params;
  config.options = plant.options;
  config.equilibrium_z_m = plant.equilibrium_z_m;
  for (const auto& other : scenario.participant())
    if (other.has_hbridge_amplifier())
      config.channel = rigs::maggy_rig::to_hbridge_config(other.hbridge_amplifier()).channels[0];
  return config;
}

// The recording's field readings and the duties applied at each step: the rig's
// maggy/pwm_applied when it has them, else the controller's commands. One pass over the file.
maggy_shadow::MaggyMeasuredRun maggy_measured_run(const recording::Recording& recording) {
  const auto& field_codec = registry::codec_for<FieldReadings>();
  const auto& duty_codec = registry::codec_for<PwmDuties>();
  bool applied = false;
  for (const auto& topic : recording.topics())
    if (topic.type_name == duty_codec.idl_type_name() &&
        topic.topic.find("pwm_applied") != std::string::npos)
      applied = true;
  std::map<std::uint64_t, FieldReadings> fields;
  std::map<std::uint64_t, PwmDuties> duties;
  const auto field_sample = field_codec.make_sample();
  const auto duty_sample = duty_codec.make_sample();
  recording.for_each([&](const recording::RecordedTopic& topic, const mcap::MessageView& message) {
    const bool field = topic.type_name == field_codec.idl_type_name();
    const bool duty = topic.type_name == duty_codec.idl_type_name() &&
                      (topic.topic.find("pwm_applied") != std::string::npos) == applied;
    if (!field && !duty) return;
    const auto& codec = field ? field_codec : duty_codec;
    void* sample = field ? field_sample.get() : duty_sample.get();
    codec.deserialize(message.data.data(), message.data.size(), sample);
    Signal value;
    const runtime::Stamp stamp = codec.decode(sample, value);
    if (field)
      fields[stamp.step] = value.get<FieldReadings>();
    else
      duties[stamp.step] = value.get<PwmDuties>();
  });
  if (fields.empty() || duties.empty())
    throw std::runtime_error(recording.path().string() +
                             " has no field readings (FieldMeasurement) or no duties (PwmCommand)");
  maggy_shadow::MaggyMeasuredRun run;
  run.sample_period_s = static_cast<double>(recording.base_step_ns()) * 1e-9;
  const std::uint64_t last = std::max(fields.rbegin()->first, duties.rbegin()->first);
  // A step without a reading is a dropout (not used); without a duty, the last one holds (what
  // the firmware does until the next command).
  FieldReadings missing;
  missing.sensor_count = kFieldSensors;
  missing.status.fill(field_status::kDropout);
  PwmDuties held;
  for (std::uint64_t k = 0; k <= last; ++k) {
    const auto f = fields.find(k);
    run.fields.push_back(f != fields.end() ? f->second : missing);
    if (const auto d = duties.find(k); d != duties.end()) held = d->second;
    run.duties.push_back(held);
  }
  return run;
}

// A run under an open-loop controller had the magnet off the rig: it could not have hovered.
bool has_open_loop_controller(const scenario::Scenario& scenario) {
  return std::any_of(scenario.participant().begin(), scenario.participant().end(),
                     [](const scenario::Participant& p) {
                       return p.has_maggy_controller() && p.maggy_controller().open_loop();
                     });
}

int calibrate_maggy(const Arguments& args, const recording::Recording& recording,
                    scenario::LoadedScenario& loaded, const std::string& model_file) {
  std::vector<std::string> names;
  try {
    names = maggy_shadow::expand_maggy_fit_names(args.fit);
  } catch (const std::invalid_argument& error) {
    throw runtime::UsageError(std::string("--fit: ") + error.what());
  }
  // How the run was made is in its own scenario: `loaded` unless --model named another.
  bool no_magnet = args.no_magnet;
  if (!no_magnet && !args.model) no_magnet = has_open_loop_controller(loaded.scenario);
  if (!no_magnet && args.model)
    no_magnet = has_open_loop_controller(
        scenario::parse_scenario(recording.run_value("scenario"),
                                 args.recording + " (its scenario)", scenario::PlanMode::kSkip)
            .scenario);
  if (no_magnet && std::find(names.begin(), names.end(), "polarisation") != names.end())
    throw runtime::UsageError(
        "--fit: polarisation: the run was recorded without the magnet (" +
        std::string(args.no_magnet ? "--no-magnet" : "its controller was open loop") +
        "), whose polarisation is then not in the readings; fit it from a hover run with "
        "--model set to this fit's --out-scenario");
  // Without the magnet no pose is fitted, and ten times the samples cost less than the 200
  // poses of a hover run.
  const maggy_shadow::MaggyFitOptions options{no_magnet ? 2000u : 200u, !no_magnet};
  const maggy_shadow::MaggyShadowConfig model = maggy_model_of(loaded.scenario);
  const maggy_shadow::MaggyFit fit =
      maggy_shadow::fit_maggy(model, maggy_measured_run(recording), names, options);
  const FitReport report{fit.parameters,
                         fit.readings,
                         fit.iterations,
                         fit.converged,
                         fit.rms_before_t,
                         fit.rms_after_t,
                         1e3,
                         "mT",
                         "t"};
  print_and_write(
      report, args,
      model_file + fmt::format(", {} samples{}", fit.samples,
                               no_magnet ? ", the magnet off the rig" : " with their poses"),
      "field readings");
  if (args.out_scenario) {
    scenario::Participant* participant = maggy_model_participant(loaded.scenario);
    if (!participant->has_maggy_shadow())
      throw runtime::UsageError("--out-scenario: " + model_file +
                                " has no maggy_shadow participant to write the fit into");
    auto& shadow = *participant->mutable_maggy_shadow();
    shadow.set_magnet_polarisation_t(fit.fitted.params.magnet.polarisation_t);
    shadow.mutable_channel()->set_resistance_ohm(fit.fitted.channel.resistance_ohm);
    shadow.mutable_channel()->set_inductance_h(fit.fitted.channel.inductance_h);
    shadow.set_solenoid_radius_factor(fit.fitted.solenoid_radius_factor);
    shadow.clear_sensor();
    for (std::size_t s = 0; s < kFieldSensors; ++s) {
      auto& sensor = *shadow.add_sensor();
      const auto& c = fit.fitted.sensors[s];
      sensor.set_index(static_cast<std::uint32_t>(s + 1));
      sensor.set_offset_x_t(c.offset_t[0]);
      sensor.set_offset_y_t(c.offset_t[1]);
      sensor.set_offset_z_t(c.offset_t[2]);
      sensor.set_gain(c.gain);
    }
    write_scenario_text(loaded.scenario, model_file, args.recording,
                        fmt::format("static residual RMS {:.4g} -> {:.4g} mT",
                                    fit.rms_before_t * 1e3, fit.rms_after_t * 1e3),
                        *args.out_scenario);
  }
  if (args.plot) {
    ResidualPlot plot{rows_of(fit.residuals_before),
                      rows_of(fit.residuals_after),
                      {},
                      1e3,
                      "mT",
                      fit.rms_before_t,
                      fit.rms_after_t,
                      "measured − model field"};
    for (int s = 1; s <= 3; ++s)
      for (const char* axis : {"x", "y", "z"})
        plot.labels.push_back(fmt::format("sensor {} B{}", s, axis));
    plot_residuals(plot, *args.plot);
  }
  return 0;
}

int run(int argc, char** argv) {
  Arguments args;
  CLI::App app(
      "Fits a model's parameters to a recorded run: the bogie's k1, k2 (seed 000 Eq. 2), damping "
      "and mass from its gap readings; Maggy's magnet polarisation, coil resistance and "
      "inductance, solenoid radius factor and field sensor offsets and gains from its field "
      "readings.",
      "maglev-calibrate");
  app.add_option("RECORDING", args.recording, "the recorded run (MCAP)")->required();
  std::string bogie_names;
  for (const auto& name : plant::bogie_fit_parameter_names())
    bogie_names += (bogie_names.empty() ? "" : ", ") + name;
  app.add_option("--fit", args.fit,
                 "parameters to fit, comma-separated. Bogie: " + bogie_names +
                     ". Maggy: polarisation, coil_r, coil_l, radius_factor, offsets (or "
                     "offset1_x ... offset3_z), gains (or gain1 ... gain3)")
      ->required()
      ->delimiter(',');
  app.add_option("--model", args.model,
                 "the scenario whose model starts the fit (default: the recording's own)")
      ->type_name("SCENARIO");
  app.add_option("--out-scenario", args.out_scenario,
                 "write the model scenario, fitted (Maggy: into its maggy_shadow participant)")
      ->type_name("FILE");
  app.add_option("--plot", args.plot, "the residuals before and after, as a PNG")->type_name("PNG");
  runtime::add_flag(app, "--no-magnet", args.no_magnet,
                    "Maggy: the run was recorded with the magnet off the rig (implied when its "
                    "controller was open loop): no poses, and no polarisation to fit");
  app.add_option("--json", args.json, "the fit as JSON")->type_name("FILE");
  app.footer("Exit codes: 0 fitted, 2 a bad file, 4 bad usage.");
  if (const auto done = runtime::parse_command_line(app, argc, argv, kExitUsage)) return *done;

  const auto recording = recording::Recording::open(args.recording);
  const std::string model_file = args.model.value_or(args.recording + " (its scenario)");
  scenario::LoadedScenario loaded =
      args.model ? scenario::load_scenario(*args.model, scenario::PlanMode::kSkip)
                 : scenario::parse_scenario(recording.run_value("scenario"), model_file,
                                            scenario::PlanMode::kSkip);
  if (maggy_model_participant(loaded.scenario) != nullptr)
    return calibrate_maggy(args, recording, loaded, model_file);
  // A rig run's own scenario has the rig and its controller, not a model of them.
  for (const auto& participant : loaded.scenario.participant())
    if (participant.has_rig_bridge() || participant.has_maggy_controller())
      throw runtime::UsageError(model_file +
                                " has no Maggy model to fit (a maggy_shadow or maggy_plant "
                                "participant): name one with --model SCENARIO, e.g. "
                                "scenarios/maggy_rig_emulated_shadow.pbtxt");

  const std::vector<std::string>& names = args.fit;
  for (const auto& name : names)
    if (std::find(plant::bogie_fit_parameter_names().begin(),
                  plant::bogie_fit_parameter_names().end(),
                  name) == plant::bogie_fit_parameter_names().end())
      throw runtime::UsageError("--fit: no bogie parameter '" + name +
                                "' to fit (expected one of " + bogie_names + ")");
  const scenario::Participant& plant = *bogie_plant_of(loaded.scenario, model_file);
  const plant::BogiePlantConfig model = rigs::bogie_rig::to_bogie_plant_config(plant.bogie_plant());
  const plant::MeasuredRun run = measured_run(recording, plant, model.coils.enabled);
  const plant::BogieFit fit = plant::fit_bogie(model, run, names);

  const FitReport report{fit.parameters,
                         fit.readings,
                         fit.iterations,
                         fit.converged,
                         fit.rms_before_m,
                         fit.rms_after_m,
                         1e6,
                         "µm",
                         "m"};
  print_and_write(report, args, model_file, "readings");
  if (args.out_scenario)
    write_fitted_scenario(loaded.scenario, model_file, fit, args.recording, *args.out_scenario);
  if (args.plot)
    plot_residuals({rows_of(fit.residuals_before),
                    rows_of(fit.residuals_after),
                    {"pole 1", "pole 2", "pole 3", "pole 4"},
                    1e6,
                    "µm",
                    fit.rms_before_m,
                    fit.rms_after_m,
                    "measured − model gap"},
                   *args.plot);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const runtime::UsageError& error) {
    std::fprintf(stderr, "maglev-calibrate: %s\n", error.what());
    return kExitUsage;
  } catch (const scenario::ScenarioError& error) {
    std::fprintf(stderr, "maglev-calibrate: %s\n", error.what());
    return kExitUsage;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "maglev-calibrate: %s\n", error.what());
    return kExitBadFile;
  }
}
