// maglev-calibrate: fit a model's parameters to a recorded run (issue 15).
//
//   maglev-calibrate RECORDING --fit k1,k2,c [--model SCENARIO] [--out-scenario FILE]
//                    [--plot PNG] [--json FILE]
//
// The bogie: the recording's gap readings against the model re-run with the run's own inputs
// (its disturbance schedule and recorded coil currents); see maglev/plant/bogie_calibration.hpp.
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
};

// The scenario's bogie plant participant (the only one a fit can be about, for now).
scenario::Participant* bogie_plant_of(scenario::Scenario& scenario, const std::string& file) {
  for (auto& participant : *scenario.mutable_participant())
    if (participant.has_bogie_plant()) return &participant;
  throw runtime::UsageError(file +
                            " has no bogie_plant participant: maglev-calibrate fits the "
                            "bogie model (Maggy: not yet)");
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
  std::string text;
  google::protobuf::TextFormat::PrintToString(scenario, &text);
  std::ofstream file(out);
  file << "# proto-file: idl/scenario.proto\n# proto-message: maglev.scenario.Scenario\n#\n"
       << "# " << from << " with the parameters maglev-calibrate fitted to " << recording
       << fmt::format(" (residual RMS {:.3g} -> {:.3g} µm).\n\n", fit.rms_before_m * 1e6,
                      fit.rms_after_m * 1e6)
       << text;
  if (!file) throw std::runtime_error("cannot write " + out);
}

void plot_residuals(const plant::BogieFit& fit, const std::string& png) {
  const recording::PrivateTempDir temp("maglev-calibrate");
  for (const auto& [name, rows] :
       {std::pair{"before", &fit.residuals_before}, std::pair{"after", &fit.residuals_after}}) {
    std::ofstream data(temp.path() / (std::string(name) + ".dat"));
    data.precision(10);
    for (const auto& [t, e] : *rows)
      data << t << ' ' << e[0] * 1e6 << ' ' << e[1] * 1e6 << ' ' << e[2] * 1e6 << ' ' << e[3] * 1e6
           << '\n';
  }
  std::string script =
      "set terminal pngcairo noenhanced size 1200,700 font 'DejaVu Sans,10'\nset output " +
      recording::gnuplot_quote(png) +
      "\nset multiplot layout 2,1\nset grid\nset xlabel 'time [s]'\nset ylabel 'residual [µm]'\n";
  for (const char* name : {"before", "after"}) {
    const double rms = std::string(name) == "before" ? fit.rms_before_m : fit.rms_after_m;
    script += fmt::format("set title 'measured − model gap, {} the fit (RMS {:.3g} µm)'\nplot ",
                          name, rms * 1e6);
    for (int pole = 1; pole <= 4; ++pole)
      script += fmt::format(
          "{}{} using 1:{} with points pt 7 ps 0.3 title 'pole {}'", pole > 1 ? ", " : "",
          recording::gnuplot_quote((temp.path() / (std::string(name) + ".dat")).string()), pole + 1,
          pole);
    script += "\n";
  }
  script += "unset multiplot\n";
  recording::run_gnuplot(temp.path(), script);
}

int run(int argc, char** argv) {
  Arguments args;
  CLI::App app(
      "Fits a model's parameters to a recorded run: the bogie's k1, k2 (seed 000 "
      "Eq. 2), damping and mass from its gap readings.",
      "maglev-calibrate");
  app.add_option("RECORDING", args.recording, "the recorded run (MCAP)")->required();
  std::string known;
  for (const auto& name : plant::bogie_fit_parameter_names())
    known += (known.empty() ? "" : ", ") + name;
  app.add_option("--fit", args.fit, "parameters to fit, comma-separated: " + known)
      ->required()
      ->delimiter(',');
  app.add_option("--model", args.model,
                 "the scenario whose model starts the fit (default: the recording's own)")
      ->type_name("SCENARIO");
  app.add_option("--out-scenario", args.out_scenario, "write the model scenario, fitted")
      ->type_name("FILE");
  app.add_option("--plot", args.plot, "the residuals before and after, as a PNG")->type_name("PNG");
  app.add_option("--json", args.json, "the fit as JSON")->type_name("FILE");
  app.footer("Exit codes: 0 fitted, 2 a bad file, 4 bad usage.");
  if (const auto done = runtime::parse_command_line(app, argc, argv, kExitUsage)) return *done;

  const std::vector<std::string>& names = args.fit;
  for (const auto& name : names)
    if (std::find(plant::bogie_fit_parameter_names().begin(),
                  plant::bogie_fit_parameter_names().end(),
                  name) == plant::bogie_fit_parameter_names().end())
      throw runtime::UsageError("--fit: no bogie parameter '" + name +
                                "' to fit (expected one of " + known + ")");
  const auto recording = recording::Recording::open(args.recording);
  const std::string model_file = args.model.value_or(args.recording + " (its scenario)");
  scenario::LoadedScenario loaded =
      args.model ? scenario::load_scenario(*args.model, scenario::PlanMode::kSkip)
                 : scenario::parse_scenario(recording.run_value("scenario"), model_file,
                                            scenario::PlanMode::kSkip);
  const scenario::Participant& plant = *bogie_plant_of(loaded.scenario, model_file);
  const plant::BogiePlantConfig model = rigs::bogie_rig::to_bogie_plant_config(plant.bogie_plant());
  const plant::MeasuredRun run = measured_run(recording, plant, model.coils.enabled);
  const plant::BogieFit fit = plant::fit_bogie(model, run, names);

  std::printf("fitted %zu readings of %s against %s (%d iterations%s)\n", fit.readings,
              args.recording.c_str(), model_file.c_str(), fit.iterations,
              fit.converged ? "" : ", NOT converged");
  std::printf("  %-8s %14s %14s %14s\n", "param", "model", "fitted", "std error");
  for (const auto& p : fit.parameters)
    std::printf("  %-8s %14.6g %14.6g %14.3g\n", p.name.c_str(), p.initial, p.value,
                p.standard_error);
  std::printf("  residual RMS %.3f µm -> %.3f µm\n", fit.rms_before_m * 1e6, fit.rms_after_m * 1e6);
  if (args.out_scenario)
    write_fitted_scenario(loaded.scenario, model_file, fit, args.recording, *args.out_scenario);
  if (args.plot) plot_residuals(fit, *args.plot);
  if (args.json) {
    nlohmann::json out = {
        {"readings", fit.readings},       {"iterations", fit.iterations},
        {"converged", fit.converged},     {"rms_before_m", fit.rms_before_m},
        {"rms_after_m", fit.rms_after_m}, {"parameters", nlohmann::json::object()}};
    for (const auto& p : fit.parameters)
      out["parameters"][p.name] = {
          {"model", p.initial}, {"value", p.value}, {"standard_error", p.standard_error}};
    std::ofstream(*args.json) << out.dump(2) << "\n";
  }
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
