#pragma once
// The magnet's pose from one set of field readings: the x, y, z, roll ψ and pitch θ that make
// the measurement model (maggy::sensor_field) match the readings in the least-squares sense,
// by Levenberg–Marquardt from a starting state. Yaw φ is not observable (the magnet is a body
// of revolution) and, with the rates, is kept from the start.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "maglev/maggy/maggy_model.hpp"

namespace maglev::maggy_shadow {

inline constexpr int kPoseDof = 5;  // x, y, z, ψ, θ: state indices 0..4
using Pose = Eigen::Matrix<double, kPoseDof, 1>;

struct PoseFit {
  Pose pose = Pose::Zero();
  double rms_before_t = 0.0;  // RMS of the used readings' residuals at the start
  double rms_after_t = 0.0;   // and at the fitted pose
  int iterations = 0;
};

// `measured` stacks [B_x, B_y, B_z] per sensor (T), as sensor_field does; `used` says which
// of those sensors have a fresh reading. At least two sensors are needed (6 readings for 5
// unknowns): otherwise std::invalid_argument.
PoseFit fit_pose(const maggy::MaggyModel& model, const std::vector<Eigen::Vector3d>& sensors,
                 const Eigen::VectorXd& measured, const std::vector<bool>& used,
                 const maggy::SolenoidCurrents& currents_a, const maggy::MagnetStateVector& start,
                 int max_iterations);

}  // namespace maglev::maggy_shadow
