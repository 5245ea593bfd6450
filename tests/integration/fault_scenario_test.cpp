// Faults as scenario data (issue 12): a scheduled fault changes the run the same way fused and
// distributed, twice alike; its start and end are in the recording's events channel and on the
// plot; a kill fault stops the run naming the participant, a pause in lockstep changes no
// sample.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

std::string run_digest(const std::vector<std::string>& extra, const std::filesystem::path& file,
                       const std::filesystem::path& summary, int* exit_code = nullptr) {
  std::vector<std::string> argv = {(bin_dir() / "maglev-run").string(), file.string(),
                                   "--summary-json", summary.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run_command(argv, seconds(120));
  if (exit_code != nullptr) *exit_code = r.exit_code;
  if (r.exit_code != 0) return "failed: " + r.err;
  return read_json(summary).value("digest", "");
}

// bogie_coil_open cut to 2.2 s (the coil opens at 0.9 s and closes at 2.0 s).
std::filesystem::path coil_open(const TempDir& dir) {
  return dir.write("coil_open.pbtxt",
                   scenario_variant(source_dir() / "scenarios/faults/bogie_coil_open.pbtxt",
                                    {{"duration_s", "2.2"}}));
}

TEST(FaultScenario, SameDigestFusedTwiceAndDistributedAndItChangesTheRun) {
  TempDir dir;
  const auto file = coil_open(dir);
  const std::string fused = run_digest({"--fused"}, file, dir.path("a.json"));
  ASSERT_EQ(fused.size(), 16U) << fused;
  EXPECT_EQ(run_digest({"--fused"}, file, dir.path("b.json")), fused);
  const std::string distributed = run_digest(
      {"--domain", std::to_string(test_domain(44)), "--record", dir.path("run.mcap").string()},
      file, dir.path("c.json"));
  EXPECT_EQ(distributed, fused);
  const auto summary = read_json(dir.path("c.json"));
  ASSERT_TRUE(summary.contains("faults")) << summary.dump();
  EXPECT_EQ(summary["faults"]["began"], 1);

  // Without the fault the run is another one.
  const auto healthy = dir.write(
      "healthy.pbtxt", scenario_variant(source_dir() / "scenarios/bogie_damped.pbtxt",
                                        {{"duration_s", "2.2"}, {"name", "\"bogie_coil_open\""}}));
  EXPECT_NE(run_digest({"--fused"}, healthy, dir.path("d.json")), fused);

  // The events channel: the start at 0.9 s and the end at 2.0 s, before their steps' samples.
  const auto exported =
      run_command({(bin_dir() / "maglev-rec").string(), "export", dir.path("run.mcap").string(),
                   "--topic", "maglev/events", "--csv", dir.path("events.csv").string()},
                  seconds(30));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  std::ifstream csv(dir.path("events.csv"));
  std::string header, start, end, extra;
  std::getline(csv, header);
  std::getline(csv, start);
  std::getline(csv, end);
  EXPECT_FALSE(std::getline(csv, extra)) << extra;
  EXPECT_NE(start.find(",9000,900000000,amplifier,coil_open,true,"), std::string::npos) << start;
  EXPECT_NE(end.find(",20000,2000000000,amplifier,coil_open,false,"), std::string::npos) << end;

  // The recording's digest is the run's: the events channel is nobody's samples.
  const auto check = run_command(
      {(bin_dir() / "maglev-rec").string(), "summary", dir.path("run.mcap").string(), "--json"},
      seconds(30));
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_EQ(nlohmann::json::parse(check.out).value("digest", ""), fused);

  const auto plot =
      run_command({(bin_dir() / "maglev-rec").string(), "plot", dir.path("run.mcap").string(),
                   "--out", dir.path("run.png").string()},
                  seconds(60));
  EXPECT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_GT(std::filesystem::file_size(dir.path("run.png")), 10'000U);
}

// bogie_damped for 1 s with one fault block.
std::filesystem::path with_fault(const TempDir& dir, const std::string& name,
                                 const std::string& fault) {
  std::string text =
      scenario_variant(source_dir() / "scenarios/bogie_damped.pbtxt", {{"duration_s", "1.0"}});
  text += "record { path: \"" + dir.path(name + ".mcap").string() + "\" }\n";
  text += "faults { fault { " + fault + " } }\n";
  return dir.write(name + ".pbtxt", text);
}

nlohmann::json recording_info(const std::filesystem::path& file) {
  const auto info = run_command(
      {(bin_dir() / "maglev-rec").string(), "info", file.string(), "--json"}, seconds(30));
  EXPECT_EQ(info.exit_code, 0) << info.err;
  return info.exit_code == 0 ? nlohmann::json::parse(info.out) : nlohmann::json::object();
}

std::uint64_t event_count(const nlohmann::json& info) {
  for (const auto& topic : info.value("topics", nlohmann::json::array()))
    if (topic.value("topic", "") == "maglev/events") return topic.value("messages", 0U);
  return 0;
}

TEST(FaultScenario, AKillFaultStopsTheRunNamingTheParticipantFusedAndDistributed) {
  TempDir dir;
  const auto file = with_fault(dir, "kill", R"(participant: "sensors" start_s: 0.5 kill {})");
  int code = 0;
  const std::string fused = run_digest({"--fused", "--record", dir.path("fused.mcap").string()},
                                       file, dir.path("f.json"), &code);
  EXPECT_EQ(code, 1) << fused;
  EXPECT_NE(fused.find("participant 'sensors' failed: killed by its fault"), std::string::npos)
      << fused;
  // The fused recording holds every step before the kill, and the kill.
  const auto fused_info = recording_info(dir.path("fused.mcap"));
  EXPECT_EQ(event_count(fused_info), 1U) << fused_info.dump();
  EXPECT_EQ(fused_info["end"].value("last_step", ""), "4999");

  const std::string distributed =
      run_digest({"--domain", std::to_string(test_domain(45))}, file, dir.path("d.json"), &code);
  EXPECT_EQ(code, 1) << distributed;
  EXPECT_NE(distributed.find("process 'sensors' failed (killed by signal 9"), std::string::npos)
      << distributed;
  EXPECT_EQ(read_json(dir.path("d.json"))["status"], "failed");
  // Distributed, the recording keeps the steps every participant completed (a few short of
  // the kill) and its end record names who was killed.
  const auto info = recording_info(dir.path("kill.mcap"));
  EXPECT_NE(info["end"].value("reason", "").find("participant 'sensors' killed by signal 9"),
            std::string::npos)
      << info.dump();
  EXPECT_TRUE(find_processes({std::to_string(test_domain(45)), "--qos"}).empty());
}

TEST(FaultScenario, APauseInLockstepChangesNoSample) {
  TempDir dir;
  const auto paused =
      with_fault(dir, "paused", R"(participant: "controller" start_s: 0.3 pause { wall_s: 0.4 })");
  const auto plain = dir.write(
      "plain.pbtxt",
      scenario_variant(source_dir() / "scenarios/bogie_damped.pbtxt", {{"duration_s", "1.0"}}));
  const std::string expected = run_digest({"--fused"}, plain, dir.path("p.json"));
  ASSERT_EQ(expected.size(), 16U) << expected;
  EXPECT_EQ(run_digest({"--domain", std::to_string(test_domain(46))}, paused, dir.path("d.json")),
            expected);
  const auto summary = read_json(dir.path("d.json"));
  EXPECT_GT(summary.value("wall_time_s", 0.0), 0.4) << "the pause happened";
}

}  // namespace
}  // namespace maglev::testing
