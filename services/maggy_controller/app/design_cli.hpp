#pragma once
// maglev-design: designs the Maggy controller (LQR + Kalman filter) for a parameter set and
// writes the ControllerDesign file MaggyController reads at start (docs/maggy-control.md).
//
//   maglev-design --params V2|V4 [--fidelity seed|full] [--model fast|accurate]
//                 [--points N] [--sample-rate-hz 5000] [--delay-samples 0] [--supply-v 12]
//                 [--q LAT,HEIGHT,ANGLE,VEL,RATE,CURRENT] [--r DUTY]
//                 [--noise ACC,ANG_ACC,CURRENT_RATE] [--measurement-std-t S]
//                 [--solenoid-field previous-step-mean|instantaneous] [--z Z] --out FILE
//
// Exit status: 0 written, 2 bad arguments, 1 the design failed (no equilibrium, unstable).

#include <ostream>
#include <span>
#include <string>

namespace maglev::maggy_controller {

int run_design_cli(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace maglev::maggy_controller
