#include "maglev/core/least_squares.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace maglev {
namespace {

bool all_finite(const Eigen::VectorXd& v) {
  return v.allFinite();
}

// The caller's function on Eigen vectors (the interface keeps Eigen inside core).
class Residuals {
 public:
  Residuals(const ResidualFunction& f, std::size_t m) : f_(f), m_(m) {}
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const {
    const std::vector<double> r = f_(std::vector<double>(x.data(), x.data() + x.size()));
    if (m_ != 0 && r.size() != m_) throw std::invalid_argument("residual size changed with x");
    return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  }

 private:
  const ResidualFunction& f_;
  std::size_t m_;
};

Eigen::MatrixXd jacobian(const Residuals& residual, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& r, const Eigen::VectorXd& scale,
                         double relative_step) {
  Eigen::MatrixXd j(r.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = relative_step * std::max(std::abs(x(i)), scale(i));
    Eigen::VectorXd shifted = x;
    shifted(i) += h;
    j.col(i) = (residual(shifted) - r) / h;
  }
  return j;
}

}  // namespace

// Each iteration solves (JᵀJ + λ·diag(JᵀJ)) δ = −Jᵀr; a step that lowers the cost is taken
// and λ divided by 3, otherwise λ is multiplied by 4 and the step retried.
LeastSquaresResult levenberg_marquardt(const ResidualFunction& function,
                                       const std::vector<double>& initial,
                                       const std::vector<double>& scales,
                                       const LeastSquaresOptions& options) {
  if (scales.size() != initial.size() ||
      std::any_of(scales.begin(), scales.end(), [](double s) { return !(s > 0.0); }))
    throw std::invalid_argument("least squares: one scale > 0 per parameter");
  const auto n = static_cast<Eigen::Index>(initial.size());
  const Eigen::VectorXd scale = Eigen::Map<const Eigen::VectorXd>(scales.data(), n);
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(initial.data(), n);
  Eigen::VectorXd r = Residuals(function, 0)(x);
  if (r.size() < n) throw std::invalid_argument("least squares: fewer residuals than parameters");
  if (!all_finite(r)) throw std::invalid_argument("least squares: residual not finite at x0");
  const Residuals residual(function, static_cast<std::size_t>(r.size()));
  LeastSquaresResult result;
  result.residuals = static_cast<std::size_t>(r.size());
  result.initial_cost = 0.5 * r.squaredNorm();
  result.cost = result.initial_cost;
  double lambda = options.initial_damping;
  Eigen::MatrixXd j = jacobian(residual, x, r, scale, options.relative_step);
  for (result.iterations = 0; result.iterations < options.max_iterations; ++result.iterations) {
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd gradient = j.transpose() * r;
    bool stepped = false;
    for (int attempt = 0; attempt < 30 && !stepped; ++attempt) {
      Eigen::MatrixXd damped = jtj;
      damped.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-300);
      const Eigen::VectorXd delta = damped.ldlt().solve(-gradient);
      const Eigen::VectorXd candidate = x + delta;
      const Eigen::VectorXd rc = residual(candidate);
      const double cost = all_finite(rc) ? 0.5 * rc.squaredNorm() : INFINITY;
      if (cost < result.cost) {
        const double cost_change = (result.cost - cost) / std::max(result.cost, 1e-300);
        const double x_change = delta.norm() / std::max(x.norm(), 1e-300);
        x = candidate;
        r = rc;
        result.cost = cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        stepped = true;
        if (cost_change < options.tolerance || x_change < options.tolerance) {
          result.converged = true;
        }
      } else {
        lambda *= 4.0;
      }
    }
    if (!stepped) {
      result.converged = true;  // no step lowers the cost: a minimum to working precision
    }
    j = jacobian(residual, x, r, scale, options.relative_step);
    if (result.converged) break;
  }
  const Eigen::Index dof = std::max<Eigen::Index>(r.size() - n, 1);
  const double variance = 2.0 * result.cost / static_cast<double>(dof);
  const Eigen::MatrixXd covariance =
      variance * (j.transpose() * j).ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  result.x.assign(x.data(), x.data() + n);
  for (Eigen::Index i = 0; i < n; ++i) {
    result.standard_error.push_back(std::sqrt(std::max(covariance(i, i), 0.0)));
    for (Eigen::Index k = 0; k < n; ++k) result.covariance.push_back(covariance(i, k));
  }
  return result;
}

}  // namespace maglev
