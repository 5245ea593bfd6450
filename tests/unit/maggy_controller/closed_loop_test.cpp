// The decisive test: the designed controller holds the magnet of the nonlinear plant
// (MaggyModel, RK4 at 200 µs) with sensor noise on, from a 2 mm lateral start offset and
// after a lateral impulse.
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"

namespace maglev::maggy_controller {
namespace {

using testing::LoopSetup;
using testing::measure;
using testing::run_closed_loop;

const ControllerDesign& v2_design() {
  static const ControllerDesign design =
      design_controller(maggy::maggy_v2_parameters(), maggy::MaggyModelOptions{}, DesignOptions{});
  return design;
}

void report(const char* name, const testing::LoopResult& r, const testing::LoopMetrics& m) {
  std::printf(
      "[%s] steps %zu%s%s: peak lateral %.3f mm, peak |z-z0| %.3f mm, peak tilt %.3f deg, "
      "settling (0.1 mm band) %.3f s, RMS position error %.4f mm, RMS estimate error %.4f mm, "
      "peak current %.3f A, peak duty %d, clamped steps %zu, current-limited steps %zu, "
      "peak power %.2f W\n",
      name, r.steps_run, r.touched_down ? " TOUCHDOWN" : "", r.left_bounds ? " LOST" : "",
      m.peak_lateral_m * 1e3, m.peak_height_error_m * 1e3, m.peak_tilt_rad * 180.0 / M_PI,
      m.settling_time_s, m.rms_position_error_m * 1e3, m.rms_estimate_error_m * 1e3,
      m.peak_current_a, m.peak_duty, r.clamped_steps, r.current_limited_steps, r.power_peak_w);
}

TEST(ClosedLoop, V2HoldsFromTwoMillimetreLateralOffset) {
  LoopSetup setup;
  setup.controller.design = v2_design();
  setup.sensors.seed = 1;
  setup.initial_offset(0) = 2e-3;
  setup.duration_s = 1.5;
  const auto r = run_closed_loop(setup);
  const auto m = measure(r, v2_design().equilibrium_z_m, 1e-4, 1.0);
  report("V2 2 mm offset", r, m);
  EXPECT_FALSE(r.touched_down);
  EXPECT_FALSE(r.left_bounds);
}

TEST(ClosedLoop, V2RecoversFromLateralImpulse) {
  LoopSetup setup;
  setup.controller.design = v2_design();
  setup.sensors.seed = 2;
  setup.duration_s = 1.5;
  const double mass = setup.params.magnet.mass_kg;
  // 1 ms pulse at t = 0.2 s: Δv = F·1 ms/m = 5 cm/s.
  setup.disturbance_n = [mass](double t) {
    return (t >= 0.2 && t < 0.201) ? Eigen::Vector3d(mass * 0.05 / 1e-3, 0.0, 0.0)
                                   : Eigen::Vector3d::Zero();
  };
  const auto r = run_closed_loop(setup);
  const auto m = measure(r, v2_design().equilibrium_z_m, 1e-4, 1.0);
  report("V2 impulse", r, m);
  EXPECT_FALSE(r.touched_down);
  EXPECT_FALSE(r.left_bounds);
}

}  // namespace
}  // namespace maglev::maggy_controller
