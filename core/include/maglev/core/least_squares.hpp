#pragma once
// Nonlinear least squares by Levenberg–Marquardt (Marquardt 1963, with his diagonal scaling):
// minimises ½‖r(x)‖² for a residual function r, with a forward-difference Jacobian, and reports
// the standard error of each parameter from the residuals (cov = s² (JᵀJ)⁻¹, s² = ‖r‖²/(m − n)).
// Used by parameter fitting (maglev-calibrate); pure, deterministic. The interface has no Eigen
// type: core is built without -march=native, its callers may be built with it, and Eigen's
// dynamic-size objects must not cross between the two (rigs/maggy/plant/CMakeLists.txt).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace maglev {

struct LeastSquaresOptions {
  int max_iterations = 50;
  double relative_step = 1e-6;    // Jacobian: h_i = relative_step · max(|x_i|, scale_i)
  double tolerance = 1e-10;       // stop when the relative change of ‖r‖² or of x is below it
  double initial_damping = 1e-3;  // λ, relative to diag(JᵀJ)
};

struct LeastSquaresResult {
  std::vector<double> x;
  std::vector<double> standard_error;  // per parameter
  std::vector<double> covariance;      // n × n, row-major
  double initial_cost = 0.0;           // ½‖r(x₀)‖²
  double cost = 0.0;                   // ½‖r(x)‖²
  std::size_t residuals = 0;           // m
  int iterations = 0;
  bool converged = false;
};

// One named parameter of a fitted model, as a calibration reports it.
struct FittedParameter {
  std::string name;
  double initial = 0.0;
  double value = 0.0;
  double standard_error = 0.0;
};

// r(x): every call must give the same number of residuals.
using ResidualFunction = std::function<std::vector<double>(const std::vector<double>& x)>;

// `scale` (one per parameter, > 0) is each parameter's typical magnitude, for the Jacobian's
// step when x_i is near 0. Throws std::invalid_argument for bad sizes, fewer residuals than
// parameters, or a residual that is not finite at x0.
LeastSquaresResult levenberg_marquardt(const ResidualFunction& residual,
                                       const std::vector<double>& x0,
                                       const std::vector<double>& scale,
                                       const LeastSquaresOptions& options = {});

}  // namespace maglev
