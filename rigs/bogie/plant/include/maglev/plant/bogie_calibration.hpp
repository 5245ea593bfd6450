#pragma once
// Fitting the bogie model's parameters to a measured run (issue 15): the model is re-run with
// the run's own inputs (its disturbance schedule and, with coils, the coil currents that were
// applied) and its pole gaps are compared with the gap sensors' readings; Levenberg–Marquardt
// (core/least_squares.hpp) moves the named parameters to minimise the residuals. The bogie is
// stable without control (its permanent magnets), so the open-loop re-run does not drift.

#include <cstdint>
#include <string>
#include <vector>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/least_squares.hpp"
#include "maglev/plant/bogie_plant.hpp"

namespace maglev::plant {

// What was measured, in step order.
struct MeasuredGaps {
  std::uint64_t step = 0;
  PoleArray gap_m{};
  PoleFlags status{};  // flagged readings (saturated, dropout) are left out of the fit
};

struct MeasuredRun {
  std::int64_t base_step_ns = 0;
  std::uint32_t plant_period_steps = 1;
  std::vector<MeasuredGaps> gaps;
  // With coils: the current of every plant step 0, P, 2P, … (what the plant held); empty
  // without coils.
  std::vector<CoilCurrents> currents;
};

// The parameters a fit may name: k1 and k2 of seed 000 Eq. (2), c (c1, vertical damping),
// c_alpha (c2), c_beta (c3), mass.
const std::vector<std::string>& bogie_fit_parameter_names();

using maglev::FittedParameter;  // core/least_squares.hpp

struct BogieFit {
  std::vector<FittedParameter> parameters;
  double rms_before_m = 0.0;  // of the residuals, every pole and reading
  double rms_after_m = 0.0;
  std::size_t readings = 0;  // residuals used
  int iterations = 0;
  bool converged = false;
  BogiePlantConfig fitted;  // the model's configuration with the fitted values
  // Per reading (time, residual per pole), before and after.
  std::vector<std::pair<double, PoleArray>> residuals_before;
  std::vector<std::pair<double, PoleArray>> residuals_after;
};

// Throws std::invalid_argument for an unknown parameter name, a run without readings, or
// currents missing for a model with coils.
BogieFit fit_bogie(const BogiePlantConfig& model, const MeasuredRun& run,
                   const std::vector<std::string>& parameters);

// The model's pole gaps at each measured reading's step (the residuals' other side).
std::vector<PoleArray> predict_gaps(const BogiePlantConfig& model, const MeasuredRun& run);

}  // namespace maglev::plant
