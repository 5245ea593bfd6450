#include "maglev/plant/bogie_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "maglev/core/least_squares.hpp"

namespace maglev::plant {
namespace {

double& parameter(BogiePlantConfig& config, const std::string& name) {
  if (name == "k1") return config.params.pole.k1;
  if (name == "k2") return config.params.pole.k2;
  if (name == "c") return config.params.damping_z_n_s_m;
  if (name == "c_alpha") return config.params.damping_alpha_n_m_s;
  if (name == "c_beta") return config.params.damping_beta_n_m_s;
  if (name == "mass") return config.params.mass_kg;
  std::string known;
  for (const auto& n : bogie_fit_parameter_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no bogie parameter '" + name + "' to fit (expected one of " + known +
                              ")");
}

bool usable(const MeasuredGaps& reading, std::size_t pole) {
  return reading.status[pole] == 0 && std::isfinite(reading.gap_m[pole]);
}

}  // namespace

const std::vector<std::string>& bogie_fit_parameter_names() {
  static const std::vector<std::string> names = {"k1", "k2", "c", "c_alpha", "c_beta", "mass"};
  return names;
}

// The plant stepped as in a run: output at each of its steps k = 0, P, 2P, …, then advance
// holding that step's coil currents. A reading at sensor step s sees the truth of the latest
// plant step <= s (the engine's sampling rule, step_engine.hpp).
std::vector<PoleArray> predict_gaps(const BogiePlantConfig& model, const MeasuredRun& run) {
  if (run.gaps.empty()) throw std::invalid_argument("calibration: the run has no gap readings");
  if (model.coils.enabled && run.currents.empty())
    throw std::invalid_argument("calibration: the model has coils but the run no coil currents");
  BogiePlant plant(model);
  const std::uint64_t period = run.plant_period_steps;
  std::vector<Signal> outputs(plant.outputs().size());
  std::vector<std::uint8_t> written(outputs.size());
  std::vector<PoleArray> predicted;
  predicted.reserve(run.gaps.size());
  std::size_t next = 0;
  const std::uint64_t last = run.gaps.back().step;
  for (std::uint64_t k = 0, n = 0; k <= last && next < run.gaps.size(); k += period, ++n) {
    const StepContext ctx{k, static_cast<std::int64_t>(k) * run.base_step_ns,
                          static_cast<std::int64_t>(period) * run.base_step_ns};
    OutputFrame out(outputs, written);
    plant.output(ctx, InputFrame({}), out);
    const BogieTruth& truth = outputs[0].get<BogieTruth>();
    while (next < run.gaps.size() && run.gaps[next].step < k + period) {
      predicted.push_back(truth.pole_gap_m);
      ++next;
    }
    Signal current;
    if (model.coils.enabled)
      current = run.currents[std::min<std::size_t>(n, run.currents.size() - 1)];
    const Signal* held[] = {&current};
    plant.advance(ctx, InputFrame(model.coils.enabled ? std::span<const Signal* const>(held)
                                                      : std::span<const Signal* const>()));
  }
  return predicted;
}

BogieFit fit_bogie(const BogiePlantConfig& model, const MeasuredRun& run,
                   const std::vector<std::string>& parameters) {
  if (parameters.empty()) throw std::invalid_argument("calibration: no parameter to fit");
  BogiePlantConfig config = model;
  std::vector<double> x0;
  std::vector<double> scale;
  for (const std::string& name : parameters) {
    x0.push_back(parameter(config, name));
    scale.push_back(std::max(std::abs(x0.back()), 1e-9));
  }

  const auto with = [&](const std::vector<double>& x) {
    BogiePlantConfig c = model;
    for (std::size_t i = 0; i < parameters.size(); ++i) parameter(c, parameters[i]) = x[i];
    return c;
  };
  const auto residuals_of = [&](const BogiePlantConfig& c) {
    const std::vector<PoleArray> predicted = predict_gaps(c, run);
    std::vector<std::pair<double, PoleArray>> out;
    for (std::size_t r = 0; r < predicted.size(); ++r) {
      PoleArray e{};
      for (std::size_t p = 0; p < kPoles; ++p)
        e[p] = usable(run.gaps[r], p) ? run.gaps[r].gap_m[p] - predicted[r][p] : 0.0;
      out.emplace_back(
          static_cast<double>(run.gaps[r].step) * static_cast<double>(run.base_step_ns) * 1e-9, e);
    }
    return out;
  };
  const auto flatten = [&](const std::vector<std::pair<double, PoleArray>>& per_reading) {
    std::vector<double> r;
    r.reserve(per_reading.size() * kPoles);
    for (const auto& [t, e] : per_reading) r.insert(r.end(), e.begin(), e.end());
    return r;
  };
  std::size_t used = 0;
  for (const MeasuredGaps& reading : run.gaps)
    for (std::size_t p = 0; p < kPoles; ++p) used += usable(reading, p) ? 1 : 0;

  BogieFit fit;
  fit.readings = used;
  fit.residuals_before = residuals_of(model);
  const LeastSquaresResult solved = levenberg_marquardt(
      [&](const std::vector<double>& x) -> std::vector<double> {
        const BogiePlantConfig c = with(x);
        // A parameter that makes the model invalid (a bogie on its rail) is a very bad fit.
        try {
          return flatten(residuals_of(c));
        } catch (const ModelError&) {
          return std::vector<double>(run.gaps.size() * kPoles, 1.0);
        }
      },
      x0, scale);
  fit.fitted = with(solved.x);
  fit.residuals_after = residuals_of(fit.fitted);
  const double n = static_cast<double>(std::max<std::size_t>(used, 1));
  fit.rms_before_m = std::sqrt(2.0 * solved.initial_cost / n);
  fit.rms_after_m = std::sqrt(2.0 * solved.cost / n);
  fit.iterations = solved.iterations;
  fit.converged = solved.converged;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    fit.parameters.push_back({parameters[i], x0[i], solved.x[i], solved.standard_error[i]});
  }
  return fit;
}

}  // namespace maglev::plant
