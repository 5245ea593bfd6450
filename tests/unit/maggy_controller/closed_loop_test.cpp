// The decisive tests: the designed controller holds the magnet of the nonlinear plant
// (MaggyModel, full fidelity, n = 100, RK4 one step per 200 µs) with the default sensor
// noise and quantisation on, through the H-bridge's R-L coils and 1.1 A limit:
//   (a) from a 2 mm lateral start offset (V2; V4 from 1.5 mm, see below),
//   (b) after a 1 ms lateral force pulse (5 cm/s for V2, 6 cm/s for V4).
// Criterion "levitated": no touchdown, and throughout |x|, |y| < 5 mm, |z − z0| < 5 mm,
// |ψ|, |θ| < 10°. "Settled": √(x² + y²) < 0.2 mm (10 % of the 2 mm offset) from the settling
// time on, and the RMS position error over the last 0.5 s < 0.1 mm.
#include "closed_loop.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <numbers>

namespace maglev::maggy_controller {
namespace {

using testing::LoopMetrics;
using testing::LoopResult;
using testing::LoopSetup;
using testing::measure;
using testing::run_closed_loop;

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kSettleBandM = 0.2e-3;

const ControllerDesign& design_for(const maggy::MaggyParameters& params) {
  static const ControllerDesign v2 = design_controller(maggy::maggy_v2_parameters(), {}, {});
  static const ControllerDesign v4 = design_controller(maggy::maggy_v4_parameters(), {}, {});
  return params.name == "V4" ? v4 : v2;
}

LoopSetup setup_for(const maggy::MaggyParameters& params, std::uint64_t seed) {
  LoopSetup setup;
  setup.params = params;
  setup.controller.design = design_for(params);
  setup.sensors.seed = seed;
  setup.duration_s = 1.5;
  return setup;
}

// A 1 ms force pulse along x at t = 0.2 s giving the magnet Δv = F·1 ms/m.
void add_lateral_pulse(LoopSetup& setup, double delta_v_m_s) {
  const double force_n = setup.params.magnet.mass_kg * delta_v_m_s / 1e-3;
  setup.disturbance_n = [force_n](double t) {
    return (t >= 0.2 && t < 0.2 + 1e-3 - 1e-9) ? Eigen::Vector3d(force_n, 0.0, 0.0)
                                               : Eigen::Vector3d::Zero();
  };
}

LoopMetrics check_levitated_and_settled(const char* name, const LoopSetup& setup,
                                        const LoopResult& r, double settle_by_s) {
  const double z0 = setup.controller.design.equilibrium_z_m;
  const LoopMetrics m = measure(r, z0, kSettleBandM, setup.duration_s - 0.5);
  std::printf(
      "[%s] %zu steps%s: peak lateral %.3f mm, peak |z - z0| %.3f mm, peak tilt %.2f deg, "
      "settling time (0.2 mm band) %.3f s, RMS position error (last 0.5 s) %.4f mm, RMS "
      "estimate error %.4f mm, peak current %.3f A, RMS current (last 0.5 s) %.3f A, peak duty "
      "%d, clamped steps %zu, current-limited steps %zu, peak power %.1f W\n",
      name, r.steps_run, r.touched_down ? " TOUCHDOWN" : (r.left_bounds ? " LOST" : ""),
      m.peak_lateral_m * 1e3, m.peak_height_error_m * 1e3, m.peak_tilt_rad / kDegree,
      m.settling_time_s, m.rms_position_error_m * 1e3, m.rms_estimate_error_m * 1e3,
      m.peak_current_a, m.rms_current_a, m.peak_duty, r.clamped_steps, r.current_limited_steps,
      r.power_peak_w);
  EXPECT_FALSE(r.touched_down) << name;
  EXPECT_FALSE(r.left_bounds) << name;
  for (const auto& s : r.samples) {
    if (std::abs(s.x(0)) >= 5e-3 || std::abs(s.x(1)) >= 5e-3 || std::abs(s.x(2) - z0) >= 5e-3 ||
        std::abs(s.x(3)) >= 10 * kDegree || std::abs(s.x(4)) >= 10 * kDegree) {
      ADD_FAILURE() << name << ": left the levitation envelope at t = " << s.t_s;
      break;
    }
  }
  EXPECT_LT(m.settling_time_s, settle_by_s) << name;
  EXPECT_LT(m.rms_position_error_m, 0.1e-3) << name;
  EXPECT_LT(m.rms_estimate_error_m, 0.1e-3) << name;
  return m;
}

TEST(ClosedLoop, V2HoldsFromTwoMillimetreLateralOffset) {
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 1);
  setup.initial_offset(0) = 2e-3;
  const LoopResult r = run_closed_loop(setup);
  const LoopMetrics m = check_levitated_and_settled("V2, 2 mm x offset", setup, r, 0.4);
  EXPECT_NEAR(m.peak_lateral_m, 2e-3, 0.1e-3);  // it goes back, not further out first
  EXPECT_LE(m.peak_current_a, 1.1 + 1e-12);
}

TEST(ClosedLoop, V2HoldsFromTwoMillimetreOffsetAlongY) {
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 3);
  setup.initial_offset(1) = -2e-3;
  check_levitated_and_settled("V2, -2 mm y offset", setup, run_closed_loop(setup), 0.4);
}

TEST(ClosedLoop, V2RecoversFromALateralImpulse) {
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 2);
  add_lateral_pulse(setup, 0.05);
  const LoopResult r = run_closed_loop(setup);
  const LoopMetrics m = check_levitated_and_settled("V2, 5 cm/s impulse", setup, r, 0.8);
  EXPECT_GT(m.peak_lateral_m, 0.5e-3);  // the pulse did push it
}

TEST(ClosedLoop, V4HoldsFromOneAndAHalfMillimetreOffsetAndRecoversFromAnImpulse) {
  LoopSetup offset = setup_for(maggy::maggy_v4_parameters(), 4);
  offset.initial_offset(0) = 1.5e-3;
  check_levitated_and_settled("V4, 1.5 mm x offset", offset, run_closed_loop(offset), 0.4);
  LoopSetup pulse = setup_for(maggy::maggy_v4_parameters(), 5);
  add_lateral_pulse(pulse, 0.06);
  check_levitated_and_settled("V4, 6 cm/s impulse", pulse, run_closed_loop(pulse), 0.8);
}

// Why V4 is not asked for 2 mm: on its linearisation the lateral unstable mode z_u (left
// eigenvector w, ż_u = λ z_u + wᵀb·δi) can be brought back only while |z_u| < |wᵀb|·i_max/λ
// with the 1.1 A limit on the differential current — even with no coil lag at all. That
// bound is 2.0 mm for V4 (2.7 mm for V2).
double null_controllable_offset_m(const maggy::MaggyParameters& params) {
  const DesignModel dm = build_design_model(params, {}, DesignOptions{});
  const int idx[4] = {0, 4, 6, 10};  // x, θ, ẋ, θ̇
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a(r, c) = dm.plant_a(idx[r], idx[c]);
    b(r) = dm.plant_b(idx[r], 0) - dm.plant_b(idx[r], 2);  // +δ in solenoid 1, −δ in 3
  }
  const Eigen::EigenSolver<Eigen::Matrix4d> left(a.transpose());
  for (int k = 0; k < 4; ++k) {
    const std::complex<double> lambda = left.eigenvalues()(k);
    if (lambda.real() > 0.0 && std::abs(lambda.imag()) < 1e-9) {
      const Eigen::Vector4d w = left.eigenvectors().col(k).real();
      return std::abs(w.dot(b)) * 1.1 / lambda.real() / std::abs(w(0));
    }
  }
  return 0.0;
}

TEST(ClosedLoop, TwoMillimetresIsAtTheEdgeOfWhatV4CanRecoverWithTheCurrentLimit) {
  const double v2 = null_controllable_offset_m(maggy::maggy_v2_parameters());
  const double v4 = null_controllable_offset_m(maggy::maggy_v4_parameters());
  std::printf(
      "null-controllable lateral offset at 1.1 A (linear, no coil lag): V2 %.3f mm, "
      "V4 %.3f mm\n",
      v2 * 1e3, v4 * 1e3);
  EXPECT_GT(v2, 2.5e-3);
  EXPECT_LT(v4, 2.05e-3);
  EXPECT_GT(v4, 1.5e-3);
}

TEST(ClosedLoop, V2FullStateModeHoldsTighter) {
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 6);
  setup.controller.mode = EstimatorMode::kFullState;
  setup.initial_offset(0) = 2e-3;
  const LoopResult r = run_closed_loop(setup);
  const LoopMetrics m = check_levitated_and_settled("V2, full state, 2 mm", setup, r, 0.4);
  EXPECT_LT(m.rms_position_error_m, 1e-6);  // no sensor noise in the loop
}

TEST(ClosedLoop, V2HoldsWithDropoutsAndAOneSampleComputationDelay) {
  DesignOptions options;
  options.compute_delay_samples = 1;
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 7);
  setup.controller.design = design_controller(setup.params, {}, options);
  for (auto& sensor : setup.sensors.sensors) sensor.dropout_probability = 0.05;
  setup.initial_offset(0) = 2e-3;
  check_levitated_and_settled("V2, 2 mm, 5 % dropouts, 1-sample delay", setup,
                              run_closed_loop(setup), 0.4);
}

TEST(ClosedLoop, V2AccurateModelHoldsFromTwoMillimetres) {
  // Plant and design on the current-sheet model (6 loops per solenoid, 4 per base magnet,
  // 3 rings for the magnet): 12× the cost per step, so 1 s.
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 8);
  setup.model.source_model = maggy::SourceModel::kAccurate;
  setup.controller.design = design_controller(setup.params, setup.model, {});
  setup.initial_offset(0) = 2e-3;
  setup.duration_s = 1.0;
  check_levitated_and_settled("V2 accurate model, 2 mm", setup, run_closed_loop(setup), 0.4);
}

// A 1 mT offset on one sensor axis (the z axis of sensor 2, the most position-sensitive one):
// the offset states find it from the force balance and the magnet goes back to the centre;
// without them it is lost.
TEST(ClosedLoop, V2SensorOffsetIsEstimatedAndWithoutOffsetStatesIsFatal) {
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 9);
  setup.sensors.sensors[1].bias_t[2] = 1e-3;
  const LoopResult r = run_closed_loop(setup);
  const LoopMetrics m =
      check_levitated_and_settled("V2, 1 mT offset on sensor 2 z", setup, r, setup.duration_s);
  double offset_estimate = 0.0;
  double mean_lateral = 0.0;
  std::size_t count = 0;
  for (const auto& s : r.samples)
    if (s.t_s >= 1.0) {
      offset_estimate += s.estimate(14 + 5);  // offset_s2_z
      mean_lateral += std::hypot(s.x(0), s.x(1));
      ++count;
    }
  offset_estimate /= static_cast<double>(count);
  mean_lateral /= static_cast<double>(count);
  std::printf("  offset estimate over the last 0.5 s %.4f mT (true 1 mT), mean |lateral| %.3f mm\n",
              offset_estimate * 1e3, mean_lateral * 1e3);
  EXPECT_NEAR(offset_estimate, 1e-3, 0.1e-3);
  EXPECT_LT(mean_lateral, 0.1e-3);
  (void)m;

  DesignOptions no_offsets;
  no_offsets.estimator.estimate_sensor_offsets = false;
  LoopSetup blind = setup;
  blind.controller.design = design_controller(blind.params, {}, no_offsets);
  const LoopResult lost = run_closed_loop(blind);
  EXPECT_TRUE(lost.touched_down || lost.left_bounds);
}

TEST(ClosedLoop, RunsAreDeterministicPerSeed) {
  LoopSetup setup = setup_for(maggy::maggy_v2_parameters(), 11);
  setup.initial_offset(0) = 1e-3;
  setup.duration_s = 0.1;
  const LoopResult a = run_closed_loop(setup);
  const LoopResult b = run_closed_loop(setup);
  setup.sensors.seed = 12;
  const LoopResult c = run_closed_loop(setup);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].x, b.samples[k].x) << k;
    ASSERT_EQ(a.samples[k].duty, b.samples[k].duty) << k;
  }
  EXPECT_NE(a.samples.back().x, c.samples.back().x);
}

}  // namespace
}  // namespace maglev::maggy_controller
