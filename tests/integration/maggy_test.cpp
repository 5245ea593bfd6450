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
