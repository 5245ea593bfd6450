// Composed processes (issue 13): participants grouped in one maglev-group process give the
// digest, the samples and the recording of the run with every participant apart, and of the
// fused run; a bad group is refused before anything starts; a grouped process that dies is
// named.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

struct Run {
  int exit_code = -1;
  std::string out;
  std::string err;
  nlohmann::json summary;
};

Run run(const std::filesystem::path& file, const TempDir& dir, const std::string& label,
        const std::vector<std::string>& extra) {
  const auto summary = dir.path(label + ".json");
  std::vector<std::string> argv = {(bin_dir() / "maglev-run").string(), file.string(),
                                   "--summary-json", summary.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run_command(argv, seconds(120));
  Run result{r.exit_code, r.out, r.err, {}};
  if (std::filesystem::exists(summary)) result.summary = read_json(summary);
  return result;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string recording_digest(const std::filesystem::path& file) {
  const auto r = run_command(
      {(bin_dir() / "maglev-rec").string(), "summary", file.string(), "--json"}, seconds(30));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out).value("digest", "") : "";
}

// The shipped scenario cut to 1.2 s, with `extra` appended, written as LABEL.pbtxt.
std::filesystem::path bogie(const TempDir& dir, const std::string& name,
                            const std::string& extra = "", const std::string& label = "") {
  return dir.write(
      (label.empty() ? name : label) + ".pbtxt",
      scenario_variant(source_dir() / "scenarios" / (name + ".pbtxt"), {{"duration_s", "1.2"}}) +
          extra);
}

TEST(Groups, AGroupedRunIsTheDistributedRunAndTheFusedRun) {
  TempDir dir;
  const std::string domain = std::to_string(test_domain(47));
  // Two shapes: the plant with what it feeds at 0.1 ms, and a sensor with its controller (a
  // direct-feedthrough chain inside the group).
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bogie_damped", "plant,sensors,amplifier"}, {"ball_step", "sensor,controller"}};
  for (const auto& [name, group] : cases) {
    const auto file = bogie(dir, name);
    const auto apart = run(file, dir, name + "_apart",
                           {"--domain", domain, "--record", dir.path(name + "_a.mcap").string()});
    ASSERT_EQ(apart.exit_code, 0) << apart.err;
    const auto grouped = run(
        file, dir, name + "_grouped",
        {"--domain", domain, "--group", group, "--record", dir.path(name + "_g.mcap").string()});
    ASSERT_EQ(grouped.exit_code, 0) << grouped.err;
    const auto fused = run(file, dir, name + "_fused", {"--fused"});
    ASSERT_EQ(fused.exit_code, 0) << fused.err;

    EXPECT_EQ(grouped.summary["digest"], apart.summary["digest"]) << name;
    EXPECT_EQ(grouped.summary["digest"], fused.summary["digest"]) << name;
    // Every member is reported as its own participant, with its own digest and samples.
    EXPECT_EQ(grouped.summary["participants"], apart.summary["participants"]) << name;
    // The metrics too, but for the recording's size (compression) and path.
    auto metrics = grouped.summary["metrics"];
    auto apart_metrics = apart.summary["metrics"];
    metrics.erase("recording");
    apart_metrics.erase("recording");
    EXPECT_EQ(metrics, apart_metrics) << name;
    EXPECT_EQ(recording_digest(dir.path(name + "_g.mcap")),
              apart.summary["digest"].get<std::string>())
        << name;
    // The group is one process: 2 (or 3) connected, not 5 (or 6) with the recorder.
    EXPECT_NE(grouped.err.find("all " + std::to_string(name == "bogie_damped" ? 3 : 4) +
                               " participants connected"),
              std::string::npos)
        << grouped.err;
  }
  EXPECT_TRUE(find_processes({domain, "--qos"}).empty());
}

// The participants of a scenario text, in order (the `name:` first in each participant block).
std::vector<std::string> participant_names(const std::string& text) {
  std::vector<std::string> names;
  std::istringstream lines(text);
  bool in_participant = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("participant {", 0) == 0) in_participant = true;
    const auto name = line.find("name: \"");
    if (in_participant && name != std::string::npos && line.rfind("  name:", 0) == 0) {
      const auto begin = name + 7;
      names.push_back(line.substr(begin, line.find('"', begin) - begin));
      in_participant = false;
    }
  }
  return names;
}

// Every shipped scenario but the rig's, cut short, with every participant apart and with
// everything but its controllers in one group: the fused run's digest. (Apart, a topic goes on
// DDS only at the steps its readers read: ProcessLayout::delivery_stride.)
TEST(Groups, EveryShippedScenarioApartAndGroupedGivesItsFusedDigest) {
  TempDir dir;
  const std::string domain = std::to_string(test_domain(51));
  int checked = 0;
  int checked_apart = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(source_dir() / "scenarios")) {
    if (entry.path().extension() != ".pbtxt") continue;
    std::string text = read_text(entry.path());
    if (text.find("rig_bridge") != std::string::npos || text.find("REAL_TIME") != std::string::npos)
      continue;  // real time against a rig: its timing, not its samples, is the run
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(name);
    std::vector<std::pair<std::string, std::string>> changes;
    // The faults' windows end by 2.0 s; Maggy's dropout drops the magnet at 0.69 s by design.
    const bool faults = entry.path().parent_path().filename() == "faults";
    changes.push_back({"duration_s", name == "maggy_field_dropout" ? "0.6"
                                     : faults                      ? "2.2"
                                                                   : "0.5"});
    const bool designed = text.find("design_file:") != std::string::npos;
    if (designed)
      changes.push_back({"design_file", "\"" + dir.path(name + ".design.json").string() + "\""});
    const auto file = dir.write(name + ".pbtxt", scenario_variant(entry.path(), changes));
    if (designed) {
      const auto design = run_command(
          {(bin_dir() / "maglev-design").string(), "--scenario", file.string()}, seconds(120));
      ASSERT_EQ(design.exit_code, 0) << design.err;
    }
    // A re-run replays a recording it needs made first (integration_recording's Replay tests).
    if (text.find("  replay {") != std::string::npos) continue;
    const std::string fused = fused_digest(file, dir);
    const auto apart = run(file, dir, name + "_apart", {"--domain", domain});
    ASSERT_EQ(apart.exit_code, 0) << apart.err;
    EXPECT_EQ(apart.summary["digest"].get<std::string>(), fused) << "apart";
    ++checked_apart;
    std::string group;
    for (const auto& participant : participant_names(text))
      if (participant.find("controller") == std::string::npos)
        group += (group.empty() ? "" : ",") + participant;
    if (group.find(',') == std::string::npos) continue;  // nothing to group
    const auto grouped = run(file, dir, name, {"--domain", domain, "--group", group});
    ASSERT_EQ(grouped.exit_code, 0) << group << "\n" << grouped.err;
    EXPECT_EQ(grouped.summary["digest"].get<std::string>(), fused) << group;
    ++checked;
  }
  // 44 shipped: 7 against a rig (or in real time) and the controller re-run are not run here;
  // of the 36 left, the paper scenarios of one plant have nothing to group.
  EXPECT_GE(checked_apart, 36);
  EXPECT_GE(checked, 19);
}

TEST(Groups, PerTopicRecordingAndAScenarioGroup) {
  TempDir dir;
  const std::string domain = std::to_string(test_domain(48));
  // The scenario's own deployment.group, recorded per topic: every grouped output that the
  // recorder reads gets a DDS writer.
  const auto recorded =
      bogie(dir, "bogie_damped",
            "deployment { group { name: \"rig\" participant: \"amplifier\" participant: "
            "\"plant\" } }\nrecord { path: \"" +
                dir.path("topics.mcap").string() + "\" transport: PER_TOPIC }\n",
            "per_topic");
  const auto grouped = run(recorded, dir, "grouped", {"--domain", domain});
  ASSERT_EQ(grouped.exit_code, 0) << grouped.err;
  const auto fused = run(bogie(dir, "bogie_damped"), dir, "fused", {"--fused"});
  EXPECT_EQ(grouped.summary["digest"], fused.summary["digest"]);
  EXPECT_EQ(recording_digest(dir.path("topics.mcap")), fused.summary["digest"].get<std::string>());

  const auto printed = run_command({(bin_dir() / "maglev-run").string(), recorded.string(),
                                    "--domain", domain, "--print-commands"},
                                   seconds(30));
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("maglev-group"), std::string::npos) << printed.out;
  EXPECT_NE(printed.out.find("--group rig=plant,amplifier"), std::string::npos) << printed.out;
  EXPECT_NE(printed.out.find("--participant rig"), std::string::npos) << printed.out;
}

TEST(Groups, ABadGroupIsRefusedBeforeAnythingStarts) {
  TempDir dir;
  const auto file = bogie(dir, "bogie_damped");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plant,nobody", "unknown participant 'nobody'"},
      {"plant", "expected at least two participants"},
      {"sensors=plant,amplifier", "the name is already a process of the run"},
      {"plant,amplifier --group plant,sensors", "plant is already in group"},
      {"a=plant,", "empty participant name"},
      {"plant,amplifier --skip plant", "--skip plant: it runs in group 'group_plant_amplifier'"}};
  for (const auto& [group, expected] : cases) {
    std::vector<std::string> extra = {"--group"};
    std::string rest = group;
    for (std::size_t at; (at = rest.find(' ')) != std::string::npos; rest = rest.substr(at + 1))
      extra.push_back(rest.substr(0, at));
    extra.push_back(rest);
    const auto r = run(file, dir, "bad", extra);
    EXPECT_EQ(r.exit_code, 4) << group << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << group << ": " << r.err;
  }
  // In the scenario: its line and field.
  const auto in_file = bogie(dir, "bogie_damped",
                             "deployment {\n  group { participant: \"plant\" participant: "
                             "\"replay\" }\n}\n",
                             "bad_group");
  const auto r = run(in_file, dir, "bad_file", {});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(
      r.err.find("deployment.group: group 'group_plant_replay': unknown participant 'replay'"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bad_group.pbtxt:"), std::string::npos) << r.err;
}

// Beside a real-time run a shadow reads sample batches in a process of its own; in lockstep it
// may be grouped (EveryShippedScenarioGroupedGivesItsFusedDigest groups maggy_hover_shadow's).
TEST(Groups, AShadowBesideARealTimeRunIsNotGrouped) {
  TempDir dir;
  const auto file =
      dir.write("rt_shadow.pbtxt",
                scenario_variant(source_dir() / "scenarios" / "maggy_hover_shadow.pbtxt", {}) +
                    "lockstep { mode: REAL_TIME }\n");
  const auto r = run(file, dir, "rt_shadow", {"--group", "plant,shadow"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("--group: group 'group_plant_shadow': shadow is an observer beside a "
                       "real-time run, which reads sample batches in a process of its own"),
            std::string::npos)
      << r.err;
}

TEST(Groups, AGroupThatDiesIsNamed) {
  TempDir dir;
  const std::string domain = std::to_string(test_domain(49));
  const auto file = bogie(dir, "bogie_damped",
                          "faults { fault { participant: \"sensors\" start_s: 0.5 kill {} } }\n");
  const auto r =
      run(file, dir, "killed", {"--domain", domain, "--group", "plant,sensors,amplifier"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("process 'group_plant_sensors_amplifier' failed (killed by signal 9"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.summary.value("status", ""), "failed") << r.summary.dump();
  EXPECT_TRUE(find_processes({domain, "--qos"}).empty());
}

}  // namespace
}  // namespace maglev::testing
