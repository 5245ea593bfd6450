// MaggyControlLaw / MaggyController: ports, start-up, dropouts, clamping, non-finite values,
// the computation delay, full-state mode; and the maglev-design command.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "design_cli.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"
#include "maglev/maggy_controller/maggy_controller.hpp"

namespace maglev::maggy_controller {
namespace {

const ControllerDesign& v2() {
  static const ControllerDesign d =
      design_controller(maggy::maggy_v2_parameters(), {}, DesignOptions{});
  return d;
}

// Readings of the linear measurement model at design-state deviation ξ (previous duty 0).
FieldReadings readings_at(const ControllerDesign& d, const Eigen::VectorXd& deviation) {
  Eigen::VectorXd full = Eigen::VectorXd::Zero(d.c.cols());  // no sensor offsets
  full.head(deviation.size()) = deviation;
  const Eigen::VectorXd y = d.y0 + d.c * full;
  FieldReadings r;
  r.sensor_count = static_cast<std::uint32_t>(d.sensor_count);
  for (std::size_t s = 0; s < d.sensor_count; ++s)
    for (std::size_t a = 0; a < 3; ++a) r.field_t[s][a] = y(static_cast<Eigen::Index>(3 * s + a));
  return r;
}

Eigen::VectorXd lateral(double x_m) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(14);
  v(0) = x_m;
  return v;
}

MaggyControllerConfig config_for(const ControllerDesign& d) {
  MaggyControllerConfig c;
  c.design = d;
  return c;
}

// Steps a controller by hand at its design's period: step k's context, and its output.
class ControllerSteps {
 public:
  explicit ControllerSteps(const ControllerDesign& d) {
    ctx_.period_ns = static_cast<std::int64_t>(std::llround(d.sample_period_s * 1e9));
  }
  const StepContext& at(std::uint64_t k) {
    ctx_.step = k;
    ctx_.time_ns = static_cast<std::int64_t>(k) * ctx_.period_ns;
    return ctx_;
  }
  PwmDuties output(MaggyController& controller, std::uint64_t k, const InputFrame& in) {
    controller.output(at(k), in, out_);
    return outputs_[0].get<PwmDuties>();
  }

 private:
  StepContext ctx_;
  std::array<Signal, 1> outputs_{};
  std::array<std::uint8_t, 1> written_{};
  OutputFrame out_{outputs_, written_};
};

TEST(MaggyController, PortsFollowTheMode) {
  MaggyController field_mode(config_for(v2()));
  ASSERT_EQ(field_mode.inputs().size(), 1u);
  EXPECT_EQ(field_mode.inputs()[0].topic, topics::kMaggyField);
  EXPECT_EQ(field_mode.inputs()[0].signal_type, signal_type<FieldReadings>());
  EXPECT_EQ(field_mode.inputs()[0].feedthrough, Feedthrough::kDirect);
  ASSERT_EQ(field_mode.outputs().size(), 1u);
  EXPECT_EQ(field_mode.outputs()[0].topic, topics::kMaggyPwm);
  EXPECT_EQ(field_mode.outputs()[0].signal_type, signal_type<PwmDuties>());
  MaggyControllerConfig full = config_for(v2());
  full.mode = EstimatorMode::kFullState;
  MaggyController full_mode(full);
  ASSERT_EQ(full_mode.inputs().size(), 2u);
  EXPECT_EQ(full_mode.inputs()[1].topic, topics::kMaggyTruth);
  EXPECT_EQ(full_mode.inputs()[1].feedthrough, Feedthrough::kDirect);
}

TEST(MaggyController, RejectsAnotherPeriodOrSensorCount) {
  MaggyController controller(config_for(v2()));
  const Signal readings = readings_at(v2(), Eigen::VectorXd::Zero(14));
  const std::array<const Signal*, 1> inputs{&readings};
  std::array<Signal, 1> outputs{};
  std::array<std::uint8_t, 1> written{};
  const InputFrame in(inputs);
  OutputFrame out(outputs, written);
  StepContext ctx;
  ctx.period_ns = 1'000'000;  // 1 kHz: not what it was designed for
  EXPECT_THROW(controller.output(ctx, in, out), ModelError);
  MaggyControlLaw law(config_for(v2()));
  FieldReadings two = readings_at(v2(), Eigen::VectorXd::Zero(14));
  two.sensor_count = 2;
  EXPECT_THROW(law.update(two), ModelError);
}

TEST(PrbsExcitation, ASequencePerSolenoidHeldAndOnlyInItsWindow) {
  PrbsExcitation e;
  e.amplitude_duty = 200;
  e.hold_samples = 5;
  e.start_sample = 10;
  e.end_sample = 5010;
  e.seed = 7;
  EXPECT_EQ(e.at(9), (std::array<double, 4>{}));
  EXPECT_EQ(e.at(5010), (std::array<double, 4>{}));
  std::array<int, 4> positive{};
  bool solenoids_differ = false;
  for (std::uint64_t k = 10; k < 5010; ++k) {
    const auto now = e.at(k);
    for (std::size_t s = 0; s < 4; ++s) {
      EXPECT_EQ(std::abs(now[s]), 200.0);
      positive[s] += now[s] > 0 && (k - 10) % 5 == 0 ? 1 : 0;
    }
    solenoids_differ = solenoids_differ || now[0] != now[1];
    if ((k - 10) % 5 != 0) {
      EXPECT_EQ(now, e.at(k - 1)) << "held within its 5 samples, " << k;
    }
  }
  EXPECT_TRUE(solenoids_differ);
  // 1 000 values per solenoid: about half of them positive (binomial, 6 sigma = 95).
  for (const int count : positive) {
    EXPECT_GT(count, 400);
    EXPECT_LT(count, 600);
  }
  PrbsExcitation other = e;
  other.seed = 8;
  bool seeds_differ = false;
  for (std::uint64_t k = 10; k < 60; ++k) seeds_differ = seeds_differ || other.at(k) != e.at(k);
  EXPECT_TRUE(seeds_differ);
}

TEST(MaggyController, AnExcitationIsAddedToTheDutyTheEstimatorSees) {
  MaggyControllerConfig config = config_for(v2());
  config.excitation.amplitude_duty = 100;
  config.excitation.seed = 3;
  MaggyController excited(config);
  MaggyController plain(config_for(v2()));
  const Signal readings = readings_at(v2(), Eigen::VectorXd::Zero(14));
  const std::array<const Signal*, 1> inputs{&readings};
  const InputFrame in(inputs);
  ControllerSteps steps(v2());
  EXPECT_EQ(steps.output(plain, 0, in).duty, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  // At the equilibrium the feedback commands nothing: the duty is the excitation itself.
  const auto added = config.excitation.at(0);
  const PwmDuties first = steps.output(excited, 0, in);
  for (std::size_t s = 0; s < 4; ++s) EXPECT_EQ(first.duty[s], static_cast<std::int16_t>(added[s]));
  // The next command answers the estimate the excited duty moved (the estimator saw it).
  const auto next = steps.output(excited, 1, in).duty;
  const auto added_next = config.excitation.at(1);
  bool feedback = false;
  for (std::size_t s = 0; s < 4; ++s) feedback = feedback || next[s] != added_next[s];
  EXPECT_TRUE(feedback);
}

// Open loop (a run with the magnet off the rig): the duties are the excitation's alone,
// whatever the readings say, and zero outside its window; without one it is refused.
TEST(MaggyController, OpenLoopPublishesTheExcitationAlone) {
  MaggyControllerConfig config = config_for(v2());
  config.open_loop = true;
  EXPECT_THROW(MaggyController{config}, std::invalid_argument);
  config.excitation.amplitude_duty = 400;
  config.excitation.seed = 5;
  config.excitation.start_sample = 2;
  config.excitation.end_sample = 40;
  MaggyController open(config);
  // Readings far from the hover point: a closed loop would answer them.
  const Signal readings = readings_at(v2(), lateral(3e-3));
  const std::array<const Signal*, 1> inputs{&readings};
  ControllerSteps steps(v2());
  for (std::uint64_t k = 0; k < 45; ++k) {
    const PwmDuties duties = steps.output(open, k, InputFrame(inputs));
    const auto added = config.excitation.at(k);
    for (std::size_t s = 0; s < 4; ++s) {
      EXPECT_EQ(duties.duty[s], static_cast<std::int16_t>(added[s])) << k;
      EXPECT_EQ(std::abs(added[s]), k >= 2 && k < 40 ? 400.0 : 0.0) << k;
    }
  }
}

TEST(MaggyControlLaw, AtTheEquilibriumCommandsNothing) {
  MaggyControlLaw law(config_for(v2()));
  for (int k = 0; k < 10; ++k) {
    const PwmDuties d = law.update(readings_at(v2(), Eigen::VectorXd::Zero(14)));
    EXPECT_EQ(d.duty, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
    EXPECT_EQ(d.status, 0u);
  }
  EXPECT_LT((law.estimate() - v2().x0).norm(), 1e-12);
}

TEST(MaggyControlLaw, FirstReadingFitsThePositionAndPushesBack) {
  MaggyControlLaw law(config_for(v2()));
  const PwmDuties d = law.update(readings_at(v2(), lateral(0.5e-3)));
  EXPECT_NEAR(law.estimate()(0), 0.5e-3, 1e-9);  // least squares on exact readings
  // The magnet is at +x: solenoid 1 (+x) is driven against the magnet's sense (pushes),
  // solenoid 3 (−x) with it (pulls) — ∂ẍ/∂I1 > 0 (docs/maggy-physics.md).
  EXPECT_LT(d.duty[0], 0);
  EXPECT_GT(d.duty[2], 0);
  EXPECT_NEAR(d.duty[0], -d.duty[2], 0.05 * std::abs(d.duty[0]));
}

TEST(MaggyControlLaw, DropoutsAndSaturationSkipTheUpdate) {
  const ControllerDesign& d = v2();
  MaggyControlLaw law(config_for(d));
  const PwmDuties first = law.update(readings_at(d, lateral(0.3e-3)));
  const Eigen::VectorXd after_first = law.estimate() - d.x0;
  Eigen::VectorXd applied(4);
  for (int j = 0; j < 4; ++j) applied(j) = first.duty[static_cast<std::size_t>(j)];
  const Eigen::VectorXd predicted = d.a * after_first + d.b * applied;
  for (const std::uint32_t flag : {field_status::kDropout, field_status::kSaturated}) {
    MaggyControlLaw twin(config_for(d));
    twin.update(readings_at(d, lateral(0.3e-3)));
    FieldReadings garbage = readings_at(d, lateral(5e-3));  // would move the estimate a lot
    garbage.status[1] = flag;
    twin.update(garbage);
    EXPECT_FALSE(twin.last_update_used_measurement());
    EXPECT_EQ(twin.skipped_updates(), 1u);
    EXPECT_LT((twin.estimate() - d.x0 - predicted).norm(), 1e-12 * predicted.norm());
  }
  MaggyControlLaw nan_law(config_for(d));
  FieldReadings nan_reading = readings_at(d, Eigen::VectorXd::Zero(14));
  nan_reading.field_t[0][2] = std::nan("");
  const PwmDuties from_nan = nan_law.update(nan_reading);
  EXPECT_EQ(nan_law.skipped_updates(), 1u);
  EXPECT_EQ(from_nan.status & pwm_status::kNotFinite, 0u);  // a bad reading is not a bad command
}

TEST(MaggyControlLaw, ClampsAndFlagsLargeCommands) {
  MaggyControlLaw law(config_for(v2()));
  const PwmDuties d = law.update(readings_at(v2(), lateral(8e-3)));
  EXPECT_NE(d.status & pwm_status::kClamped, 0u);
  EXPECT_EQ(std::abs(d.duty[0]), 4096);
}

TEST(MaggyControlLaw, NonFiniteCommandGivesZeroDutiesAndAFlag) {
  ControllerDesign broken = v2();
  broken.lqr_gain(0, 0) = std::nan("");
  MaggyControlLaw law(config_for(broken));
  const PwmDuties d = law.update(readings_at(broken, lateral(0.2e-3)));
  EXPECT_EQ(d.duty, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  EXPECT_NE(d.status & pwm_status::kNotFinite, 0u);
}

TEST(MaggyControlLaw, ComputationDelayPublishesCommandsLater) {
  DesignOptions options;
  options.compute_delay_samples = 2;
  const ControllerDesign d = design_controller(maggy::maggy_v2_parameters(), {}, options);
  ASSERT_EQ(d.lqr_gain.cols(), 14 + 8);
  MaggyControlLaw law(config_for(d));
  std::vector<PwmDuties> published;
  published.push_back(law.update(readings_at(d, lateral(0.4e-3))));
  // The command of k = 0: the fitted state, an empty (u0) history: c_0 = −K_ξ ξ̂_0.
  const Eigen::VectorXd first = -d.lqr_gain.leftCols(14) * (law.estimate() - d.x0);
  for (int k = 1; k < 4; ++k) published.push_back(law.update(readings_at(d, lateral(0.4e-3))));
  EXPECT_EQ(published[0].duty, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  EXPECT_EQ(published[1].duty, (std::array<std::int16_t, 4>{0, 0, 0, 0}));
  for (int j = 0; j < 4; ++j)
    EXPECT_EQ(published[2].duty[static_cast<std::size_t>(j)], std::round(first(j)));
  EXPECT_LT(published[2].duty[0], 0);
}

// With a delay the component's inputs are not direct feedthrough: output(k) publishes c_{k−D}
// before step k's readings, advance(k) takes them; the duties are the law's, sample for sample.
TEST(MaggyController, WithAComputeDelayItPublishesAheadTheLawsCommands) {
  DesignOptions options;
  options.compute_delay_samples = 2;
  const ControllerDesign d = design_controller(maggy::maggy_v2_parameters(), {}, options);
  MaggyControllerConfig config = config_for(d);
  MaggyController ahead(config);
  EXPECT_EQ(ahead.inputs()[0].feedthrough, Feedthrough::kNone);
  MaggyController direct(config_for(v2()));
  EXPECT_EQ(direct.inputs()[0].feedthrough, Feedthrough::kDirect);
  MaggyControlLaw law(config);
  ControllerSteps steps(d);
  for (std::uint64_t k = 0; k < 20; ++k) {
    const FieldReadings r =
        readings_at(d, lateral(0.4e-3 * std::cos(0.3 * static_cast<double>(k))));
    const Signal readings = r;
    const std::array<const Signal*, 1> inputs{&readings};
    // No readings of step k yet.
    EXPECT_EQ(steps.output(ahead, k, InputFrame({})).duty, law.update(r).duty) << k;
    ahead.advance(steps.at(k), InputFrame(inputs));
  }
  // A scenario that declares another delay than its design's is refused.
  config.declared_delay_samples = 1;
  EXPECT_THROW(MaggyController{config}, std::invalid_argument);
}

TEST(MaggyControlLaw, FullStateModeUsesTheTruth) {
  MaggyControllerConfig config = config_for(v2());
  config.mode = EstimatorMode::kFullState;
  MaggyControlLaw law(config);
  MagnetTruth truth;
  truth.state[2] = v2().equilibrium_z_m;
  truth.state[0] = 0.5e-3;
  truth.state[5] = 1.0;  // yaw: not a design state, ignored
  const PwmDuties d = law.update_full_state(truth);
  EXPECT_DOUBLE_EQ(law.estimate()(0), 0.5e-3);
  Eigen::VectorXd deviation = Eigen::VectorXd::Zero(14);
  deviation(0) = 0.5e-3;
  const Eigen::VectorXd expected = -v2().lqr_gain * deviation;
  for (int j = 0; j < 4; ++j)
    EXPECT_EQ(d.duty[static_cast<std::size_t>(j)],
              static_cast<std::int16_t>(std::round(expected(j))));
}

// ---------------------------------------------------------------- maglev-design

int run_cli(const std::vector<std::string>& args, std::string& out, std::string& err) {
  std::ostringstream o, e;
  const int rc = run_design_cli(args, o, e);
  out = o.str();
  err = e.str();
  return rc;
}

TEST(DesignCli, WritesAFileTheControllerLoadsAndPrintsStableEigenvalues) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "maglev_design_cli_v4.json").string();
  std::string out, err;
  const int rc = run_cli({"--params", "V4", "--fidelity", "seed", "--sample-rate-hz", "5000", "--q",
                          "1e-3,1e-3,0.05,0.05,2,0.5", "--r", "1000", "--out", path},
                         out, err);
  ASSERT_EQ(rc, 0) << err;
  EXPECT_NE(out.find("closed loop A - B K (14, largest |z| = 0."), std::string::npos) << out;
  EXPECT_NE(out.find("estimator (I - M C) A (23, largest |z| = 0."), std::string::npos) << out;
  EXPECT_EQ(out.find("NOT STABLE"), std::string::npos);
  const ControllerDesign d = load_design(path);
  std::filesystem::remove(path);
  EXPECT_EQ(d.provenance.parameter_set, "V4");
  EXPECT_EQ(d.provenance.fidelity, "seed");
  EXPECT_NE(d.provenance.tool.find("maglev-design"), std::string::npos);
  EXPECT_DOUBLE_EQ(d.sample_period_s, 2e-4);
  EXPECT_NO_THROW(MaggyController{config_for(d)});
}

TEST(DesignCli, BadArgumentsExitTwo) {
  std::string out, err;
  EXPECT_EQ(run_cli({"--params", "V3", "--out", "/tmp/x.json"}, out, err), 2);
  EXPECT_NE(err.find("V2 or V4"), std::string::npos) << err;
  EXPECT_EQ(run_cli({"--params", "V2"}, out, err), 2);  // no --out
  EXPECT_EQ(run_cli({"--q", "1,2,3", "--out", "/tmp/x.json"}, out, err), 2);
  EXPECT_EQ(run_cli({"--bogus", "1", "--out", "/tmp/x.json"}, out, err), 2);
  EXPECT_EQ(run_cli({"--sample-rate-hz", "-5", "--out", "/tmp/x.json"}, out, err), 2);
}

}  // namespace
}  // namespace maglev::maggy_controller
