// The Maggy loop end to end: design, distributed run (plant, field sensors, controller,
// H-bridge, clock, recorder), fused run, the levitation criterion.
#include <gtest/gtest.h>

#include <fstream>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

std::string bin(const std::string& name) {
  return (bin_dir() / name).string();
}

// The shipped scenario with its design file in `dir`, designed.
std::filesystem::path designed(const TempDir& dir, const std::string& name) {
  const auto design = dir.path(name + ".design.json");
  std::string text = scenario_variant(source_dir() / "scenarios" / (name + ".pbtxt"),
                                      {{"design_file", "\"" + design.string() + "\""}});
  const auto file = dir.write(name + ".pbtxt", text);
  const auto r = run_command({bin("maglev-design"), "--scenario", file.string()}, seconds(120));
  if (r.exit_code != 0) throw std::runtime_error("maglev-design failed:\n" + r.out + r.err);
  return file;
}

// Levitated: no failure (a touchdown or a magnet leaving the rig stops the run), and
// |x|, |y| < 5 mm and |z − z0| < 5 mm throughout; settled: back within 0.2 mm of the axis.
void expect_levitated(const nlohmann::json& summary) {
  const auto& magnet = summary["metrics"]["magnet"];
  EXPECT_LT(magnet["lateral"]["peak"].get<double>(), 5e-3);
  EXPECT_LT(std::abs(magnet["dof"]["z"]["peak_deviation"].get<double>()), 5e-3);
  EXPECT_LT(magnet["lateral"]["final"].get<double>(), 0.2e-3);
  EXPECT_EQ(summary["metrics"]["field_sensors"]["samples"], summary["steps"]);
}

TEST(Maggy, HoversFromATwoMillimetreOffsetDistributedAndFused) {
  TempDir dir;
  const auto file = designed(dir, "maggy_hover");
  const auto r = run_command(
      {bin("maglev-run"), file.string(), "--domain", std::to_string(test_domain(40)), "--record",
       dir.path("hover.mcap").string(), "--summary-json", dir.path("d.json").string()},
      seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto distributed = read_json(dir.path("d.json"));
  EXPECT_EQ(distributed["steps"], 7500);
  expect_levitated(distributed);
  EXPECT_NEAR(distributed["metrics"]["magnet"]["lateral"]["peak"].get<double>(), 2e-3,
              1e-5);  // the start
  const auto f = run_command(
      {bin("maglev-run"), file.string(), "--fused", "--summary-json", dir.path("f.json").string()},
      seconds(120));
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto fused = read_json(dir.path("f.json"));
  EXPECT_EQ(fused["digest"], distributed["digest"]);
  EXPECT_EQ(fused["metrics"]["magnet"], distributed["metrics"]["magnet"]);
  // The recording has the rig's topics and its summary is the run's.
  const auto s = run_command(
      {bin("maglev-rec"), "summary", dir.path("hover.mcap").string(), "--json"}, seconds(60));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["digest"], distributed["digest"]);
}

// The shadow plant beside a simulated run (issue 15) watches and changes nothing: the run's
// digest is maggy_hover's, fused and distributed. Its model is the plant's own, so what is
// left in its residuals is the sensors' noise (0.1 mT RMS) and quantisation (12 bits over
// ±160 mT: 0.023 mT RMS), plus the pull-back's share of that noise: 0.114–0.120 mT measured.
TEST(Shadow, AShadowChangesNoDigestAndItsResidualsAreTheSensorNoise) {
  TempDir dir;
  const auto design = dir.path("hover.design.json");
  const auto variant = [&](const std::string& name) {
    return dir.write(
        name + ".pbtxt",
        scenario_variant(source_dir() / "scenarios" / (name + ".pbtxt"),
                         {{"design_file", "\"" + design.string() + "\""}, {"duration_s", "0.5"}}));
  };
  const auto hover = variant("maggy_hover");
  const auto shadowed = variant("maggy_hover_shadow");
  const auto d = run_command({bin("maglev-design"), "--scenario", hover.string()}, seconds(120));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto fused = [&](const std::filesystem::path& file, const std::string& out) {
    const auto r = run_command(
        {bin("maglev-run"), file.string(), "--fused", "--summary-json", dir.path(out).string()},
        seconds(120));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_json(dir.path(out));
  };
  const auto without = fused(hover, "a.json");
  const auto with = fused(shadowed, "b.json");
  EXPECT_EQ(with["digest"], without["digest"]);
  EXPECT_EQ(with["metrics"]["magnet"], without["metrics"]["magnet"]);
  EXPECT_EQ(with["participants"]["shadow"]["samples"], 2500);
  const auto& shadow = with["metrics"]["shadow"];
  EXPECT_EQ(shadow["predicted_samples"], 2499);  // all but the first, which starts it
  EXPECT_EQ(shadow["pull_backs"], 500);
  EXPECT_EQ(shadow["resets"], 0);
  ASSERT_EQ(shadow["sensors"].size(), 3u);
  for (const auto& sensor : shadow["sensors"])
    for (const char* axis : {"x", "y", "z"}) {
      EXPECT_GT(sensor[axis]["rms"].get<double>(), 0.09e-3) << sensor;
      EXPECT_LT(sensor[axis]["rms"].get<double>(), 0.15e-3) << sensor;
    }
  const auto r = run_command(
      {bin("maglev-run"), shadowed.string(), "--domain", std::to_string(test_domain(55)),
       "--record", dir.path("shadow.mcap").string(), "--summary-json", dir.path("c.json").string()},
      seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto distributed = read_json(dir.path("c.json"));
  EXPECT_EQ(distributed["digest"], without["digest"]);
  EXPECT_EQ(distributed["metrics"]["shadow"], shadow);
  EXPECT_NE(r.out.find("shadow: residual RMS"), std::string::npos) << r.out;
  const auto info = run_command(
      {bin("maglev-rec"), "info", dir.path("shadow.mcap").string(), "--json"}, seconds(60));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("maggy/shadow"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("maglev::maggy::FieldPrediction"), std::string::npos) << info.out;
}

// A shadow takes its pose from the readings: a scenario that gives it one is told so, at the
// line.
TEST(Shadow, AShadowWithAStartingPoseIsRefusedAtItsLine) {
  TempDir dir;
  std::ifstream in(source_dir() / "scenarios" / "maggy_hover_shadow.pbtxt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string anchor = "      points: 100\n    }\n    channel {";
  const auto at = text.rfind(anchor);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + std::string("      points: 100\n").size(), "      initial { x_m: 0.001 }\n");
  const auto file = dir.write("bad.pbtxt", text);
  const auto r = run_command({bin("maglev-run"), file.string(), "--fused"}, seconds(60));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("bad.pbtxt:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("maggy_shadow.model.initial"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fitted to the first readings"), std::string::npos) << r.err;
}

// The identification run: the excitation moves the magnet (mostly in z: the lateral loop
// rejects it), which stays levitated, and the run is the same fused and distributed (the PRBS
// is a function of the sample and the seed).
TEST(Maggy, AnExcitedHoverStaysUpAndMovesTheMagnet) {
  TempDir dir;
  const auto file = designed(dir, "maggy_excitation");
  const auto r =
      run_command({bin("maglev-run"), file.string(), "--domain", std::to_string(test_domain(52)),
                   "--summary-json", dir.path("d.json").string()},
                  seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_json(dir.path("d.json"));
  const auto& magnet = summary["metrics"]["magnet"];
  EXPECT_LT(magnet["lateral"]["peak"].get<double>(), 5e-3);
  EXPECT_LT(std::abs(magnet["dof"]["z"]["peak_deviation"].get<double>()), 5e-3);
  EXPECT_EQ(fused_digest(file, dir), summary["digest"]);

  // The same hover without the excitation block: z moves much less.
  std::ifstream in(file);
  std::string text{std::istreambuf_iterator<char>(in), {}};
  const auto begin = text.find("    excitation {");
  ASSERT_NE(begin, std::string::npos);
  text.erase(begin, text.find("    }\n", begin) + 6 - begin);
  const auto plain = dir.write("plain.pbtxt", text);
  const auto p = run_command(
      {bin("maglev-run"), plain.string(), "--fused", "--summary-json", dir.path("p.json").string()},
      seconds(120));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto without = read_json(dir.path("p.json"));
  EXPECT_NE(without["digest"], summary["digest"]);
  const double z_rms = magnet["dof"]["z"]["rms_deviation"].get<double>();
  const double plain_z_rms =
      without["metrics"]["magnet"]["dof"]["z"]["rms_deviation"].get<double>();
  EXPECT_GT(z_rms, 2.0 * plain_z_rms) << z_rms << " against " << plain_z_rms;
}

// Lookahead (issue 13): a controller designed with a one-sample compute delay publishes step
// k's command before step k's readings arrive, and the samples are the same distributed as
// fused; the magnet still hovers.
TEST(Maggy, AComputeDelayRunsAheadWithTheSameSamples) {
  TempDir dir;
  const auto design = dir.path("delayed.design.json");
  std::string text =
      scenario_variant(source_dir() / "scenarios" / "maggy_hover.pbtxt",
                       {{"design_file", "\"" + design.string() + "\""}, {"duration_s", "0.5"}});
  const auto at = text.find("  maggy_controller {\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 21, "    compute_delay_samples: 1\n");
  const auto file = dir.write("delayed.pbtxt", text);
  const auto d = run_command({bin("maglev-design"), "--scenario", file.string()}, seconds(120));
  ASSERT_EQ(d.exit_code, 0) << d.out << d.err;
  const auto r =
      run_command({bin("maglev-run"), file.string(), "--domain", std::to_string(test_domain(74)),
                   "--summary-json", dir.path("d.json").string()},
                  seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_json(dir.path("d.json"));
  EXPECT_EQ(fused_digest(file, dir), summary["digest"]);
  EXPECT_LT(summary["metrics"]["magnet"]["lateral"]["peak"].get<double>(), 5e-3);

  // A design made for another delay than the scenario declares is refused, by name.
  const auto other =
      dir.write("other.pbtxt", scenario_variant(file, {{"compute_delay_samples", "2"}}));
  const auto refused = run_command({bin("maglev-run"), other.string(), "--fused"}, seconds(60));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("the design was made for compute_delay_samples 1"), std::string::npos)
      << refused.err;
}

TEST(Maggy, RecoversFromALateralImpulse) {
  TempDir dir;
  const auto file = designed(dir, "maggy_impulse");
  const auto r =
      run_command({bin("maglev-run"), file.string(), "--domain", std::to_string(test_domain(41)),
                   "--summary-json", dir.path("d.json").string()},
                  seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = read_json(dir.path("d.json"));
  expect_levitated(summary);
  // The impulse did move it: 5 cm/s at 0.2 s.
  EXPECT_GT(summary["metrics"]["magnet"]["lateral"]["peak"].get<double>(), 0.5e-3);
  EXPECT_GT(summary["metrics"]["magnet"]["dof"]["x"]["peak_time_s"].get<double>(), 0.2);
}

TEST(Maggy, WithoutItsDesignFileTheScenarioSaysHowToMakeOne) {
  TempDir dir;
  const auto file =
      dir.write("nodesign.pbtxt",
                scenario_variant(source_dir() / "scenarios" / "maggy_hover.pbtxt",
                                 {{"design_file", "\"" + dir.path("none.json").string() + "\""}}));
  const auto r = run_command({bin("maglev-run"), file.string()}, seconds(60));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("nodesign.pbtxt:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("none.json"), std::string::npos) << r.err;
}

TEST(Maggy, ModelExplorerAndDesignReadTheScenario) {
  const auto scenario = (source_dir() / "scenarios" / "maggy_hover.pbtxt").string();
  const auto r =
      run_command({bin("maglev-model"), "equilibrium", "--scenario", scenario}, seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto equilibria = nlohmann::json::parse(r.out);
  ASSERT_FALSE(equilibria["equilibria"].empty()) << r.out;
  EXPECT_NEAR(equilibria["equilibria"][0]["z_m"].get<double>(), 0.036502, 5e-6);
  EXPECT_EQ(equilibria["config"]["fidelity"], "full");
  // An explicit option overrides the scenario's.
  const auto v4 = run_command(
      {bin("maglev-model"), "equilibrium", "--scenario", scenario, "--params", "V4"}, seconds(60));
  ASSERT_EQ(v4.exit_code, 0) << v4.err;
  EXPECT_NEAR(nlohmann::json::parse(v4.out)["equilibria"][0]["z_m"].get<double>(), 0.030120, 5e-6);
  const auto lin =
      run_command({bin("maglev-model"), "linearize", "--scenario", scenario}, seconds(60));
  ASSERT_EQ(lin.exit_code, 0) << lin.err;
  EXPECT_NE(lin.out.find("eigenvalues"), std::string::npos);
}

}  // namespace
}  // namespace maglev::testing
