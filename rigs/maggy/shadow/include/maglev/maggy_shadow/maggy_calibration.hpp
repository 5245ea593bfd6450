#pragma once
// Fitting the Maggy model's parameters to a recorded run (issue 15, maglev-calibrate). The
// magnet is unstable without control, so its motion is not re-run open loop (it would drift):
// the fit is static. At M samples spread over the run, each with its own unknown pose (x, y,
// z, roll, pitch), the readings are compared with the measurement model
//   reading_s = gain_s · (B_sources(p_s; i) + (J/J₀)·B_magnet(p_s; pose)) + offset_s
// (the magnet's field is linear in its polarisation J; B_sources is the base magnets' and the
// solenoids', whose thin loops' radius carries the fitted factor), with the coil currents i of
// each sample re-run from the recorded duties through the H-bridge model (so the coils' R, and
// after each duty step their L, show in them). Levenberg–Marquardt (core/least_squares.hpp) moves
// the named parameters and the M poses together; the parameters' standard errors account for the
// poses. A run recorded with the magnet off the rig has no poses and no magnet term
// (MaggyFitOptions::magnet_on_rig).

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "maglev/core/least_squares.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy_shadow/maggy_shadow.hpp"

namespace maglev::maggy_shadow {

// What was recorded, one entry per sample in step order: the readings of sample k and the
// duties applied over it (the rig's maggy/pwm_applied; a simulated run's pwm_command).
struct MaggyMeasuredRun {
  double sample_period_s = 2e-4;
  std::vector<FieldReadings> fields;
  std::vector<PwmDuties> duties;
};

// polarisation (the magnet's J, T), coil_r and coil_l (every coil's resistance, Ω, and
// inductance, H), radius_factor (every solenoid's radius × it), offset1_x … offset3_z (T),
// gain1 … gain3.
const std::vector<std::string>& maggy_fit_parameter_names();
// The names with the groups "offsets" (all nine) and "gains" (all three) expanded; throws
// std::invalid_argument naming an unknown one.
std::vector<std::string> expand_maggy_fit_names(const std::vector<std::string>& names);

struct MaggyFit {
  std::vector<FittedParameter> parameters;  // core/least_squares.hpp
  double rms_before_t = 0.0;  // every used reading, the model as given (each pose fitted)
  double rms_after_t = 0.0;
  std::size_t samples = 0;   // M
  std::size_t readings = 0;  // residuals
  int iterations = 0;
  bool converged = false;
  MaggyShadowConfig fitted;  // the model with the fitted values
  // Per used sample: (time, residual per sensor axis), before and after.
  std::vector<std::pair<double, std::array<double, 9>>> residuals_before;
  std::vector<std::pair<double, std::array<double, 9>>> residuals_after;
};

struct MaggyFitOptions {
  // How many samples the fit uses, spread evenly over those with three fresh readings (200:
  // about 2 s with the magnet on the rig; the cost grows with its square, the poses' count).
  std::size_t samples = 200;
  // False: the run was recorded with the magnet taken off the rig (an open-loop excitation,
  // scenarios/maggy_rig_no_magnet.pbtxt). The readings are then the base's and the coils'
  // field alone, reading_s = gain_s · B_sources(p_s; i) + offset_s, with no pose to fit: the
  // sensors' offsets and gains, the radius factor and the coils' R and L come out apart from
  // the magnet's polarisation, which a hover run alone cannot separate from the offsets (with
  // the poses free, an offset and J trade off). Fitting the polarisation is then refused.
  bool magnet_on_rig = true;
};

// Throws std::invalid_argument for unknown names, a run with too few samples, or the
// polarisation asked of a run without the magnet.
MaggyFit fit_maggy(const MaggyShadowConfig& model, const MaggyMeasuredRun& run,
                   const std::vector<std::string>& parameters, const MaggyFitOptions& options = {});

}  // namespace maglev::maggy_shadow
