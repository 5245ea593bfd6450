#include "maglev/maggy_shadow/pose_fit.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace maglev::maggy_shadow {

namespace {

using maggy::MagnetStateVector;

MagnetStateVector with_pose(MagnetStateVector state, const Pose& pose) {
  state.x.head<kPoseDof>() = pose;
  return state;
}

// Finite-difference steps: well above the field kernel's rounding, well below the pose's
// scale (mm, tens of mrad).
constexpr double kStepM = 1e-7;
constexpr double kStepRad = 1e-6;

}  // namespace

PoseFit fit_pose(const maggy::MaggyModel& model, const std::vector<Eigen::Vector3d>& sensors,
                 const Eigen::VectorXd& measured, const std::vector<bool>& used,
                 const maggy::SolenoidCurrents& currents_a, const MagnetStateVector& start,
                 int max_iterations) {
  const auto n = static_cast<Eigen::Index>(sensors.size());
  if (measured.size() != 3 * n || used.size() != sensors.size())
    throw std::invalid_argument("pose fit: readings of " + std::to_string(measured.size() / 3) +
                                " sensors for " + std::to_string(sensors.size()) + " positions");
  // Readings not used weigh nothing.
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(3 * n);
  int used_sensors = 0;
  for (Eigen::Index s = 0; s < n; ++s)
    if (used[static_cast<std::size_t>(s)]) {
      weight.segment<3>(3 * s).setOnes();
      ++used_sensors;
    }
  if (used_sensors < 2)
    throw std::invalid_argument("pose fit: needs fresh readings of at least two sensors, has " +
                                std::to_string(used_sensors));
  const auto residual = [&](const Pose& pose) -> Eigen::VectorXd {
    return (measured - maggy::sensor_field(model, sensors, with_pose(start, pose), currents_a))
        .cwiseProduct(weight);
  };
  const double readings = 3.0 * used_sensors;

  PoseFit fit;
  Pose pose = start.x.head<kPoseDof>();
  Eigen::VectorXd r = residual(pose);
  double cost = r.squaredNorm();
  fit.rms_before_t = std::sqrt(cost / readings);
  double lambda = 1e-3;  // Levenberg–Marquardt damping, relative to the normal matrix's diagonal
  for (int it = 0; it < max_iterations; ++it) {
    // J = ∂r/∂pose by forward differences (r = measured − model: J = −∂model/∂pose).
    Eigen::Matrix<double, Eigen::Dynamic, kPoseDof> jacobian(3 * n, kPoseDof);
    for (int j = 0; j < kPoseDof; ++j) {
      Pose moved = pose;
      const double h = j < 3 ? kStepM : kStepRad;
      moved(j) += h;
      jacobian.col(j) = (residual(moved) - r) / h;
    }
    const Eigen::Matrix<double, kPoseDof, kPoseDof> normal = jacobian.transpose() * jacobian;
    const Pose gradient = jacobian.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, kPoseDof, kPoseDof> damped = normal;
      damped.diagonal() *= 1.0 + lambda;
      const Pose step = -damped.ldlt().solve(gradient);
      const Eigen::VectorXd r_new = residual(pose + step);
      const double cost_new = r_new.squaredNorm();
      if (std::isfinite(cost_new) && cost_new < cost) {
        pose += step;
        r = r_new;
        cost = cost_new;
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    fit.iterations = it + 1;
    if (!improved) break;  // at a minimum (to the damping's resolution)
  }
  fit.pose = pose;
  fit.rms_after_t = std::sqrt(cost / readings);
  return fit;
}

}  // namespace maglev::maggy_shadow
