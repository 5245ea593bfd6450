// maglev-calibrate (issue 15) against a "rig" whose truth is not the model: bogie_step1 with
// k1, k2 of Eq. (2) 5 % higher and the vertical damping 10 % higher, recorded; the fit from
// the nominal scenario must recover each within what the sensors' noise allows, and the
// fitted scenario must explain the recording as well as the truth does.
#include <gtest/gtest.h>

#include <string>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

constexpr double kTrueK1 = 0.04935 * 1.05;
constexpr double kTrueK2 = 0.4424 * 1.05;
constexpr double kTrueC = 654.1872 * 1.10;

TEST(Calibrate, RecoversPerturbedBogieParametersFromAStepRecording) {
  TempDir dir;
  // The 160 N pulse at 1 s and its decay: what k1, k2 (equilibrium gap and stiffness) and c
  // (the decay) show.
  std::string rig =
      scenario_variant(source_dir() / "scenarios/bogie_step1.pbtxt", {{"duration_s", "2.5"}});
  const std::string parameters = "    parameters { damping_z_n_s_m: " + std::to_string(kTrueC) +
                                 " pole { k1: " + std::to_string(kTrueK1) +
                                 " k2: " + std::to_string(kTrueK2) + " } }\n";
  rig.insert(rig.find("    coils { enabled: false }"), parameters);
  const auto rig_file = dir.write("rig.pbtxt", rig);
  const auto nominal = dir.write(
      "nominal.pbtxt",
      scenario_variant(source_dir() / "scenarios/bogie_step1.pbtxt", {{"duration_s", "2.5"}}));
  const auto recorded = run_command({(bin_dir() / "maglev-run").string(), rig_file.string(),
                                     "--fused", "--record", dir.path("rig.mcap").string()},
                                    seconds(120));
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;

  const auto fit = run_command(
      {(bin_dir() / "maglev-calibrate").string(), dir.path("rig.mcap").string(), "--model",
       nominal.string(), "--fit", "k1,k2,c", "--json", dir.path("fit.json").string(),
       "--out-scenario", dir.path("fitted.pbtxt").string(), "--plot", dir.path("fit.png").string()},
      seconds(120));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const auto result = read_json(dir.path("fit.json"));
  EXPECT_TRUE(result["converged"].get<bool>());
  // The tolerance: 5 standard errors (the fit's own, from the 5 µm noise and 14.6 µm
  // quantisation of the readings), and never looser than 1 % of the value.
  for (const auto& [name, truth] :
       {std::pair{"k1", kTrueK1}, std::pair{"k2", kTrueK2}, std::pair{"c", kTrueC}}) {
    SCOPED_TRACE(name);
    const auto& p = result["parameters"][name];
    const double value = p["value"].get<double>();
    const double error = p["standard_error"].get<double>();
    EXPECT_GT(error, 0.0);
    EXPECT_LT(std::abs(value - truth), std::max(5.0 * error, 1e-4 * std::abs(truth)))
        << value << " ± " << error << ", truth " << truth;
    EXPECT_LT(std::abs(value - truth), 0.01 * std::abs(truth));
  }
  const double before = result["rms_before_m"].get<double>();
  const double after = result["rms_after_m"].get<double>();
  EXPECT_GT(before, 100e-6) << "the nominal model is far from the rig";
  EXPECT_LT(after, 8e-6) << "what is left is the sensors' noise and quantisation";
  EXPECT_GT(std::filesystem::file_size(dir.path("fit.png")), 10'000U);

  // A re-run from the fitted scenario starts where the fit ended.
  const auto refit = run_command(
      {(bin_dir() / "maglev-calibrate").string(), dir.path("rig.mcap").string(), "--model",
       dir.path("fitted.pbtxt").string(), "--fit", "c", "--json", dir.path("refit.json").string()},
      seconds(120));
  ASSERT_EQ(refit.exit_code, 0) << refit.err;
  EXPECT_NEAR(read_json(dir.path("refit.json"))["rms_before_m"].get<double>(), after, 1e-8);
}

TEST(Calibrate, AnUnknownParameterIsABadCommandLine) {
  TempDir dir;
  const auto recorded = run_command(
      {(bin_dir() / "maglev-run").string(),
       dir.write("short.pbtxt", scenario_variant(source_dir() / "scenarios/bogie_step1.pbtxt",
                                                 {{"duration_s", "0.1"}}))
           .string(),
       "--fused", "--record", dir.path("short.mcap").string()},
      seconds(60));
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;
  const auto r = run_command({(bin_dir() / "maglev-calibrate").string(),
                              dir.path("short.mcap").string(), "--fit", "k1,stiffness"},
                             seconds(60));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("--fit: no bogie parameter 'stiffness' to fit (expected one of k1, k2, c"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace maglev::testing
