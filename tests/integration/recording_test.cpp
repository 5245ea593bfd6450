// Recording and replay, end to end: real processes, real MCAP files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "maglev/mcap/reader.hpp"
#include "maglev/mcap/writer.hpp"
#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

std::filesystem::path scenario(const std::string& name) {
  return source_dir() / "scenarios" / name;
}
std::string bin(const std::string& name) {
  return (bin_dir() / name).string();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> csv_row(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream split(line);
  for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
  return cells;
}

// One recorded run of the damped bogie, shared by the tests below (made once per process).
struct RecordedRun {
  TempDir dir;
  std::filesystem::path scenario_file;
  std::filesystem::path recording;
  nlohmann::json summary;

  RecordedRun() {
    scenario_file = dir.write(
        "damped.pbtxt", scenario_variant(scenario("bogie_damped.pbtxt"), {{"duration_s", "1.3"}}));
    recording = dir.path("run.mcap");
    const auto result = run_command(
        {bin("maglev-run"), scenario_file.string(), "--domain", std::to_string(test_domain(20)),
         "--record", recording.string(), "--summary-json", dir.path("summary.json").string()},
        seconds(120));
    if (result.exit_code != 0)
      throw std::runtime_error(
          "recorded run failed (exit code " + std::to_string(result.exit_code) + ", signal " +
          std::to_string(result.term_signal) + "):\n" + result.out + result.err);
    summary = read_json(dir.path("summary.json"));
  }
};

const RecordedRun& recorded_run() {
  static const RecordedRun run;
  return run;
}

// A copy of `in` whose schema of `type` has `from` replaced by `to`: a recording made by a
// build with other IDL types.
void forge_schema(const std::filesystem::path& in, const std::filesystem::path& out,
                  const std::string& type, const std::string& from, const std::string& to) {
  const auto reader = mcap::Reader::open(in);
  mcap::Writer writer(out, mcap::WriterOptions{});
  for (const auto& [name, values] : reader.metadata()) writer.write_metadata(name, values);
  std::map<std::uint16_t, std::uint16_t> schema_ids;
  for (const auto& [id, schema] : reader.schemas()) {
    std::string text(schema.data.begin(), schema.data.end());
    if (schema.name == type) {
      const auto at = text.find(from);
      if (at == std::string::npos) throw std::runtime_error("schema has no '" + from + "'");
      text.replace(at, from.size(), to);
    }
    schema_ids[id] = writer.add_schema(schema.name, schema.encoding, text);
  }
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  for (const auto& [id, channel] : reader.channels())
    channel_ids[id] = writer.add_channel(schema_ids.at(channel.schema_id), channel.topic,
                                         channel.message_encoding, channel.metadata);
  reader.for_each_message([&](const mcap::MessageView& m) {
    writer.write_message(channel_ids.at(m.channel_id), m.sequence, m.log_time, m.publish_time,
                         m.data);
  });
  writer.close();
}

TEST(Recording, InfoListsTopicsCountsAndMetadata) {
  const auto& run = recorded_run();
  const auto r =
      run_command({bin("maglev-rec"), "info", run.recording.string(), "--json"}, seconds(30));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_TRUE(info["complete"].get<bool>());
  EXPECT_EQ(info["messages"], 13000 + 1300 + 1300 + 13000);
  EXPECT_EQ(info["first_step"], 0);
  EXPECT_EQ(info["last_step"], 12999);
  EXPECT_EQ(info["metadata"]["scenario_name"], "bogie_damped");
  EXPECT_EQ(info["metadata"]["seed"], "1");
  EXPECT_FALSE(info["metadata"]["software_version"].get<std::string>().empty());
  EXPECT_FALSE(info["metadata"]["host"].get<std::string>().empty());
  EXPECT_EQ(info["end"]["reason"], "complete");
  std::map<std::string, int> counts;
  for (const auto& topic : info["topics"]) counts[topic["topic"]] = topic["messages"];
  EXPECT_EQ(counts["bogie/truth"], 13000);
  EXPECT_EQ(counts["bogie/gaps"], 1300);
  EXPECT_EQ(counts["bogie/coil_command"], 1300);
  EXPECT_EQ(counts["bogie/coil_current"], 13000);
  EXPECT_EQ(run.summary["metrics"]["recording"]["messages"], 28600);
  EXPECT_EQ(run.summary["metrics"]["recording"]["missed"], 0);
}

TEST(Recording, SummaryFromTheRecordingEqualsTheRunsSummary) {
  const auto& run = recorded_run();
  const auto r =
      run_command({bin("maglev-rec"), "summary", run.recording.string(), "--json"}, seconds(30));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto recomputed = nlohmann::json::parse(r.out);
  EXPECT_EQ(recomputed["digest"], run.summary["digest"]);
  auto live = run.summary["metrics"];
  live.erase("recording");
  EXPECT_EQ(recomputed["metrics"], live);
  for (const char* participant : {"plant", "sensors", "controller", "amplifier"})
    EXPECT_EQ(recomputed["participants"][participant], run.summary["participants"][participant])
        << participant;
}

TEST(Recording, TheRecorderIsNotInTheDigestAndFusedRecordingsEqualDistributedOnes) {
  const auto& run = recorded_run();
  TempDir dir;
  const auto fused = dir.path("fused.mcap");
  const auto r = run_command({bin("maglev-run"), run.scenario_file.string(), "--fused", "--record",
                              fused.string(), "--summary-json", dir.path("f.json").string()},
                             seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_json(dir.path("f.json"))["digest"], run.summary["digest"]);
  const auto d =
      run_command({bin("maglev-rec"), "diff", run.recording.string(), fused.string()}, seconds(60));
  EXPECT_EQ(d.exit_code, 0) << d.out << d.err;
  EXPECT_NE(d.out.find("equal (tolerance 0)"), std::string::npos) << d.out;
}

TEST(Recording, TwoRunsGiveIdenticalRecordingsButForWallClockFields) {
  const auto& run = recorded_run();
  TempDir dir;
  const auto again = dir.path("again.mcap");
  const auto r = run_command({bin("maglev-run"), run.scenario_file.string(), "--domain",
                              std::to_string(test_domain(21)), "--record", again.string()},
                             seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = run_command(
      {bin("maglev-rec"), "diff", run.recording.string(), again.string(), "--json"}, seconds(60));
  ASSERT_EQ(d.exit_code, 0) << d.out;
  const auto report = nlohmann::json::parse(d.out);
  EXPECT_TRUE(report["equal"].get<bool>());
  for (const auto& topic : report["topics"]) EXPECT_GT(topic["samples_compared"].get<int>(), 0);
}

TEST(Recording, PerTopicRecordingEqualsBatchedRecording) {
  const auto& run = recorded_run();
  TempDir dir;
  const auto per_topic = dir.path("per_topic.mcap");
  std::string text = read_file(run.scenario_file);
  text += "record { path: \"" + per_topic.string() + "\" transport: PER_TOPIC }\n";
  const auto file = dir.write("per_topic.pbtxt", text);
  const auto r =
      run_command({bin("maglev-run"), file.string(), "--domain", std::to_string(test_domain(27)),
                   "--summary-json", dir.path("s.json").string()},
                  seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_json(dir.path("s.json"))["digest"], run.summary["digest"]);
  const auto d = run_command(
      {bin("maglev-rec"), "diff", run.recording.string(), per_topic.string()}, seconds(60));
  EXPECT_EQ(d.exit_code, 0) << d.out;
  EXPECT_EQ(read_json(dir.path("s.json"))["metrics"]["recording"]["messages"], 28600);
}

TEST(Recording, ExportWritesOneColumnPerFieldWithUnits) {
  const auto& run = recorded_run();
  TempDir dir;
  const auto csv = dir.path("truth.csv");
  const auto r = run_command({bin("maglev-rec"), "export", run.recording.string(), "--topic",
                              "bogie/truth", "--csv", csv.string()},
                             seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  const auto columns = csv_row(header);
  EXPECT_EQ(columns[0], "time_s [s]");
  const auto has = [&](const std::string& name) {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  };
  EXPECT_TRUE(has("stamp.step"));
  EXPECT_TRUE(has("z_m [m]"));
  EXPECT_TRUE(has("alpha_rate_rad_s [rad/s]"));
  EXPECT_TRUE(has("pole_gap_m[3] [m]"));
  EXPECT_TRUE(has("disturbance.force_z_n [N]"));
  EXPECT_TRUE(has("disturbance.pole_load_n[0] [N]"));
  std::size_t rows = 0;
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 13000u);
  const auto cells = csv_row(last);
  ASSERT_EQ(cells.size(), columns.size());
  const auto index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                    columns.begin());
  };
  EXPECT_EQ(cells[index("stamp.step")], "12999");
  EXPECT_NEAR(std::stod(cells[index("z_m [m]")]), 0.0272, 0.003);
}

TEST(Recording, PlotWritesAPng) {
  const auto& run = recorded_run();
  TempDir dir;
  const auto png = dir.path("run.png");
  const auto r = run_command(
      {bin("maglev-rec"), "plot", run.recording.string(), "--out", png.string()}, seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = read_file(png);
  ASSERT_GT(bytes.size(), 10000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const auto sized = dir.path("sized.png");
  ASSERT_EQ(run_command({bin("maglev-rec"), "plot", run.recording.string(), "--out", sized.string(),
                         "--size", "800x600"},
                        seconds(60))
                .exit_code,
            0);
  // PNG IHDR: width and height, big-endian, at bytes 16 and 20.
  const std::string header = read_file(sized).substr(16, 8);
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(header[at]) << 24) |
           (static_cast<unsigned char>(header[at + 1]) << 16) |
           (static_cast<unsigned char>(header[at + 2]) << 8) |
           static_cast<unsigned char>(header[at + 3]);
  };
  EXPECT_EQ(be32(0), 800);
  EXPECT_EQ(be32(4), 600);
  const auto custom = dir.path("custom.png");
  const auto c = run_command(
      {bin("maglev-rec"), "plot", run.recording.string(), "--out", custom.string(), "--topic",
       "bogie/coil_current", "--field", "current_a[0]", "--field", "voltage_v[0]"},
      seconds(60));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(read_file(custom).substr(1, 3), "PNG");
  const auto bad =
      run_command({bin("maglev-rec"), "plot", run.recording.string(), "--out", custom.string(),
                   "--topic", "bogie/coil_current", "--field", "nope"},
                  seconds(60));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("no field nope"), std::string::npos) << bad.err;
}

std::string rerun_scenario(const std::filesystem::path& recording,
                           const std::filesystem::path& record_to, const std::string& kd) {
  const std::string damped = read_file(scenario("bogie_damped.pbtxt"));
  const auto begin = damped.find("participant {\n  name: \"controller\"");
  const auto end = damped.find("participant {\n  name: \"amplifier\"");
  std::string controller = damped.substr(begin, end - begin);
  const auto kd_at = controller.find("kd: 2000.0");
  controller.replace(kd_at, 10, "kd: " + kd);
  return "name: \"rerun\"\nrun_id: 1\nbase_step_s: 1e-4\nduration_s: 1.3\n"
         "participant {\n  name: \"replay\"\n  period_steps: 10\n  replay { file: \"" +
         recording.string() + "\" topic: \"bogie/gaps\" }\n}\n" + controller + "record { path: \"" +
         record_to.string() + "\" }\n";
}

TEST(Replay, SameControllerReRunGivesZeroDifferenceAndAChangedGainIsFound) {
  const auto& run = recorded_run();
  TempDir dir;
  // The real controller binary, as its own process, against the replayed sensor samples.
  const auto same =
      dir.write("same.pbtxt", rerun_scenario(run.recording, dir.path("same.mcap"), "2000.0"));
  const auto r =
      run_command({bin("maglev-run"), same.string(), "--domain", std::to_string(test_domain(22)),
                   "--summary-json", dir.path("same.json").string()},
                  seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The replay published the recorded bytes: its digest is the original sensors' digest.
  EXPECT_EQ(read_json(dir.path("same.json"))["participants"]["replay"]["digest"],
            run.summary["participants"]["sensors"]["digest"]);
  const auto equal = run_command({bin("maglev-rec"), "diff", run.recording.string(),
                                  dir.path("same.mcap").string(), "--topic", "bogie/coil_command"},
                                 seconds(60));
  EXPECT_EQ(equal.exit_code, 0) << equal.out;

  const auto changed =
      dir.write("changed.pbtxt", rerun_scenario(run.recording, dir.path("changed.mcap"), "2500.0"));
  const auto c = run_command(
      {bin("maglev-run"), changed.string(), "--domain", std::to_string(test_domain(23))},
      seconds(120));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto d =
      run_command({bin("maglev-rec"), "diff", run.recording.string(),
                   dir.path("changed.mcap").string(), "--topic", "bogie/coil_command", "--json"},
                  seconds(60));
  EXPECT_EQ(d.exit_code, 1) << d.out;
  const auto report = nlohmann::json::parse(d.out);
  // The gain acts where the derivative term first acts: the first non-zero command.
  const auto csv = dir.path("commands.csv");
  ASSERT_EQ(run_command({bin("maglev-rec"), "export", run.recording.string(), "--topic",
                         "bogie/coil_command", "--csv", csv.string()},
                        seconds(60))
                .exit_code,
            0);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  long first_acting = -1;
  while (std::getline(in, line)) {
    const auto cells = csv_row(line);
    if (std::stod(cells[4]) != 0.0) {  // time, run_id, step, sim_time_ns, voltage_v[0]
      first_acting = std::stol(cells[2]);
      break;
    }
  }
  ASSERT_GE(first_acting, 0);
  EXPECT_EQ(report["topics"][0]["first_step"].get<long>(), first_acting);
}

TEST(Replay, ARecordingWithOtherTypesIsRefusedNamingTheType) {
  const auto& run = recorded_run();
  TempDir dir;
  // Forge a recording whose GapMeasurement schema has 3 status flags instead of 4.
  const auto forged = dir.path("forged.mcap");
  forge_schema(run.recording, forged, "maglev::bogie::GapMeasurement", "unsigned long status[4];",
               "unsigned long status[3];");
  const auto paced =
      run_command({bin("maglev-replay"), forged.string(), "--wait-readers", "0"}, seconds(60));
  EXPECT_NE(paced.exit_code, 0);
  EXPECT_NE(paced.err.find("maglev::bogie::GapMeasurement"), std::string::npos) << paced.err;
  EXPECT_NE(paced.err.find("differs from this build"), std::string::npos) << paced.err;
  const auto rerun = dir.write("rerun.pbtxt", rerun_scenario(forged, dir.path("x.mcap"), "2000.0"));
  const auto r = run_command({bin("maglev-run"), rerun.string()}, seconds(60));
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("maglev::bogie::GapMeasurement"), std::string::npos) << r.err;
}

TEST(Replay, PacedReplayPublishesTheRecordedSamplesInRealTime) {
  const auto& run = recorded_run();
  TempDir dir;
  const auto started = std::chrono::steady_clock::now();
  const auto r =
      run_command({bin("maglev-replay"), run.recording.string(), "--rate", "4", "--topics",
                   "bogie/gaps,bogie/coil_command", "--from-time", "0.5", "--to-time", "1.0",
                   "--wait-readers", "0", "--domain", std::to_string(test_domain(24))},
                  seconds(60));
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 0.5 s of recording at 4x: about 0.125 s of pacing (plus start-up).
  EXPECT_GT(elapsed, 0.12);
  EXPECT_NE(r.err.find("published 1002 samples in"), std::string::npos)
      << r.err;  // 501 steps of each topic
}

// A file system that fills up mid-run (issue 12, row 10): the recorder's failing write, inside
// its DDS listener, is a FAILED status with the reason — the run stops naming the recorder and
// the cause — never std::terminate. A 256 KB tmpfs mounted by the test (root only).
TEST(CrashSafety, AFullFileSystemFailsTheRecorderWithTheReasonNotATerminate) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  TempDir dir;
  const auto mount_point = dir.path("full");
  std::filesystem::create_directories(mount_point);
  const auto mounted =
      run_command({"mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", mount_point.string()},
                  std::chrono::seconds(30));
  if (mounted.exit_code != 0) GTEST_SKIP() << "cannot mount a tmpfs: " << mounted.err;
  struct Unmount {
    std::string path;
    ~Unmount() { run_command({"umount", path}, std::chrono::seconds(30)); }
  } unmount{mount_point.string()};
  const auto file = mount_point / "run.mcap";
  const auto run =
      run_command({bin("maglev-run"), (source_dir() / "scenarios" / "bogie_damped.pbtxt").string(),
                   "--domain", std::to_string(test_domain(28)), "--record", file.string()},
                  std::chrono::seconds(120));
  const std::string output = run.out + run.err;
  EXPECT_EQ(run.exit_code, 1) << output;
  EXPECT_NE(output.find("recorder failed at step"), std::string::npos) << output;
  EXPECT_NE(output.find("participant 'recorder' failed: cannot write " + file.string() +
                        ": No space left on device"),
            std::string::npos)
      << output;
  EXPECT_EQ(output.find("terminate called"), std::string::npos) << output;
  EXPECT_EQ(output.find("did not stop; killing it"), std::string::npos) << output;
}

TEST(CrashSafety, AfterSigkillOfTheRecorderEveryCompletedChunkIsReadableAndRecoverable) {
  TempDir dir;
  // Small chunks, flushed at least every 0.2 s, and a long run.
  std::string text = scenario_variant(scenario("bogie_damped.pbtxt"), {{"duration_s", "30"}});
  text += "record { path: \"" + dir.path("crash.mcap").string() +
          "\" chunk_size_bytes: 65536 flush_interval_s: 0.2 }\n";
  const auto file = dir.write("long.pbtxt", text);
  const int domain = test_domain(25);
  bool killed = false;
  const auto r = run_command(
      {bin("maglev-run"), file.string(), "--domain", std::to_string(domain)}, seconds(90),
      [&](int, double elapsed) {
        if (killed || elapsed < 3.0) return;
        for (const int pid : find_processes({bin("maglev-recorder"), std::to_string(domain)}))
          kill(pid, SIGKILL);
        killed = true;
      });
  ASSERT_TRUE(killed);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("process 'recorder' failed (killed by signal 9"), std::string::npos)
      << r.err;

  const auto crashed = dir.path("crash.mcap");
  const auto info = run_command({bin("maglev-rec"), "info", crashed.string()}, seconds(30));
  EXPECT_EQ(info.exit_code, 2) << info.out;
  EXPECT_NE(info.out.find("no summary"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("maglev-rec recover"), std::string::npos) << info.out;

  const auto fixed = dir.path("fixed.mcap");
  const auto rec =
      run_command({bin("maglev-rec"), "recover", crashed.string(), fixed.string()}, seconds(60));
  ASSERT_EQ(rec.exit_code, 0) << rec.err << rec.out;
  EXPECT_NE(rec.out.find("lost:"), std::string::npos) << rec.out;
  const auto fixed_info =
      run_command({bin("maglev-rec"), "info", fixed.string(), "--json"}, seconds(30));
  ASSERT_EQ(fixed_info.exit_code, 0) << fixed_info.out;
  const auto j = nlohmann::json::parse(fixed_info.out);
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_GT(j["chunks"].get<int>(), 3);
  EXPECT_GT(j["last_step"].get<int>(), 1000);
  // What was recovered is a consistent prefix of the run: the fused run of the same scenario
  // has the same samples for those steps.
  const auto fused = dir.path("fused.mcap");
  const std::string fused_text =
      scenario_variant(scenario("bogie_damped.pbtxt"), {{"duration_s", "30"}});
  ASSERT_EQ(run_command({bin("maglev-run"), dir.write("fused.pbtxt", fused_text).string(),
                         "--fused", "--record", fused.string()},
                        seconds(120))
                .exit_code,
            0);
  const auto d = run_command({bin("maglev-rec"), "diff", fixed.string(), fused.string(), "--json"},
                             seconds(120));
  const auto report = nlohmann::json::parse(d.out);
  for (const auto& topic : report["topics"]) {
    EXPECT_EQ(topic["only_in_a"], 0) << topic["topic"];
    EXPECT_TRUE(topic["first_step"].is_null()) << topic["topic"] << " differs";
    EXPECT_GT(topic["samples_compared"].get<int>(), 0);
  }
}

class BadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto& run = recorded_run();
    good_ = read_file(run.recording);
    truncated_ = dir_.path("truncated.mcap");
    std::ofstream(truncated_, std::ios::binary) << good_.substr(0, good_.size() / 2);
    flipped_ = dir_.path("flipped.mcap");
    std::string flipped = good_;
    flipped[good_.size() / 3] = static_cast<char>(flipped[good_.size() / 3] ^ 0x10);
    std::ofstream(flipped_, std::ios::binary) << flipped;
    not_mcap_ = dir_.write("notes.mcap", "these are my notes, not a recording\n");
  }
  TempDir dir_;
  std::string good_;
  std::filesystem::path truncated_;
  std::filesystem::path flipped_;
  std::filesystem::path not_mcap_;
};

TEST_F(BadFiles, InfoExportAndReplayNameTheByteOffsetAndWhatWasExpected) {
  // What was expected, in the reader's words: a flipped bit is caught by a CRC, by the
  // decompressor or by an index that no longer matches, depending on where it falls.
  using Expectations = std::vector<std::string>;
  for (const auto& [file, expected] : std::vector<std::pair<std::filesystem::path, Expectations>>{
           {truncated_, {"file ends inside"}},
           {flipped_, {"CRC", "cannot decompress", "does not point"}},
           {not_mcap_, {"not an MCAP file"}}}) {
    SCOPED_TRACE(file.filename().string());
    const auto info = run_command({bin("maglev-rec"), "info", file.string()}, seconds(30));
    EXPECT_EQ(info.exit_code, 2);
    const std::string info_text = info.out + info.err;
    EXPECT_NE(info_text.find("byte "), std::string::npos) << info_text;
    const auto exported = run_command({bin("maglev-rec"), "export", file.string(), "--topic",
                                       "bogie/truth", "--csv", dir_.path("x.csv").string()},
                                      seconds(30));
    EXPECT_EQ(exported.exit_code, 2);
    EXPECT_NE(exported.err.find("byte "), std::string::npos) << exported.err;
    EXPECT_TRUE(std::any_of(expected.begin(), expected.end(), [&](const std::string& e) {
      return exported.err.find(e) != std::string::npos;
    })) << exported.err;
    const auto replay =
        run_command({bin("maglev-replay"), file.string(), "--wait-readers", "0"}, seconds(30));
    EXPECT_NE(replay.exit_code, 0);
    EXPECT_NE(replay.err.find("byte "), std::string::npos) << replay.err;
  }
}

TEST_F(BadFiles, RecoverSalvagesWhatIsValid) {
  for (const auto& file : {truncated_, flipped_}) {
    SCOPED_TRACE(file.filename().string());
    const auto out = dir_.path(file.stem().string() + "-fixed.mcap");
    const auto r =
        run_command({bin("maglev-rec"), "recover", file.string(), out.string()}, seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("damage: byte "), std::string::npos) << r.out;
    const auto info = run_command({bin("maglev-rec"), "info", out.string(), "--json"}, seconds(30));
    ASSERT_EQ(info.exit_code, 0) << info.out;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_TRUE(j["complete"].get<bool>());
    EXPECT_GT(j["messages"].get<int>(), 0);
    // Recovery goes on past the damage (issue 12 row 4): the flip costs at most its chunk,
    // nothing when it falls in a MessageIndex record, which recovery rebuilds anyway.
    EXPECT_LE(j["messages"].get<int>(), 28600);
    if (file == truncated_) {
      EXPECT_LT(j["messages"].get<int>(), 28600);
    }
    // The salvaged part equals the original where both have samples.
    const auto d = run_command(
        {bin("maglev-rec"), "diff", out.string(), recorded_run().recording.string(), "--json"},
        seconds(60));
    for (const auto& topic : nlohmann::json::parse(d.out)["topics"]) {
      EXPECT_EQ(topic["only_in_a"], 0);
      EXPECT_TRUE(topic["first_step"].is_null());
    }
  }
  const auto r =
      run_command({bin("maglev-rec"), "recover", not_mcap_.string(), dir_.path("n.mcap").string()},
                  seconds(30));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an MCAP file"), std::string::npos) << r.err;
}

TEST(Replay, TheReadmeRegressionWorkflowRunsAsWritten) {
  // In a scratch working directory, as a user would from the repository root.
  TempDir dir;
  std::filesystem::create_directories(dir.path("scenarios"));
  std::filesystem::copy_file(scenario("bogie_damped.pbtxt"),
                             dir.path("scenarios/bogie_damped.pbtxt"));
  std::filesystem::copy_file(scenario("rerun_bogie_controller.pbtxt"),
                             dir.path("scenarios/rerun_bogie_controller.pbtxt"));
  const std::string domain = std::to_string(test_domain(26));
  const std::string script =
      "cd " + dir.path("").string() + " && mkdir -p out && " + bin("maglev-run") +
      " scenarios/bogie_damped.pbtxt --fused --record out/base.mcap && " + bin("maglev-run") +
      " scenarios/rerun_bogie_controller.pbtxt --domain " + domain + " && " + bin("maglev-rec") +
      " diff out/base.mcap out/rerun.mcap --topic bogie/coil_command";
  const auto r = run_command({"/bin/sh", "-c", script}, seconds(180));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("bogie/coil_command: 3000 samples compared — equal"), std::string::npos)
      << r.out;
}

// Flattens a decoded JSON message into "stamp.step" / "gap_m[2]" paths, as `export` names
// its columns.
void flatten_json(const nlohmann::json& value, const std::string& path,
                  std::map<std::string, std::string>& out) {
  if (value.is_object()) {
    for (const auto& [key, child] : value.items())
      flatten_json(child, path.empty() ? key : path + "." + key, out);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      flatten_json(value[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out[path] = value.is_string() ? value.get<std::string>() : value.dump();
  }
}

TEST(IndependentCheck, OfficialNodeReaderAndFoxgloveDecoderAgreeWithMaglevRec) {
  const auto& run = recorded_run();
  const auto tools = source_dir() / "tools" / "node";
  ASSERT_TRUE(std::filesystem::exists(tools / "node_modules" / "@mcap" / "core"))
      << "the Node packages are missing: scripts/setup installs them (npm ci in tools/node)";
  // @mcap/core's indexed and stream readers: CRCs, summary, statistics, DataEnd.
  const auto readable = run_command(
      {"node", (tools / "check_mcap_readable.mjs").string(), run.recording.string()}, seconds(120));
  ASSERT_EQ(readable.exit_code, 0) << readable.out << readable.err;
  // Decode every message with @foxglove/omgidl-serialization.
  const auto decoded = run_command({"node", (tools / "check_recording.mjs").string(),
                                    run.recording.string(), "bogie/truth", "bogie/gaps"},
                                   seconds(180));
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  const auto node = nlohmann::json::parse(decoded.out);
  // Counts equal `maglev-rec info`.
  const auto info = nlohmann::json::parse(
      run_command({bin("maglev-rec"), "info", run.recording.string(), "--json"}, seconds(30)).out);
  for (const auto& topic : info["topics"])
    EXPECT_EQ(node["topics"][topic["topic"].get<std::string>()]["messages"], topic["messages"])
        << topic["topic"];
  // Values equal `maglev-rec export`, field by field, sample by sample, exactly.
  TempDir dir;
  for (const std::string topic : {"bogie/truth", "bogie/gaps"}) {
    SCOPED_TRACE(topic);
    const auto csv = dir.path("export.csv");
    ASSERT_EQ(run_command({bin("maglev-rec"), "export", run.recording.string(), "--topic", topic,
                           "--csv", csv.string()},
                          seconds(60))
                  .exit_code,
              0);
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> columns;
    for (auto name : csv_row(line)) columns.push_back(name.substr(0, name.find(" [")));
    const auto& samples = node["samples"][topic];
    std::size_t row = 0;
    std::size_t compared = 0;
    while (std::getline(in, line)) {
      ASSERT_LT(row, samples.size());
      std::map<std::string, std::string> fields;
      flatten_json(samples[row]["message"], "", fields);
      const auto cells = csv_row(line);
      for (std::size_t c = 1; c < columns.size(); ++c) {
        ASSERT_TRUE(fields.count(columns[c])) << "Foxglove's decoder has no field " << columns[c];
        EXPECT_EQ(std::stod(fields[columns[c]]), std::stod(cells[c]))
            << columns[c] << " at row " << row;
        ++compared;
      }
      ++row;
    }
    EXPECT_EQ(row, samples.size());
    EXPECT_GT(compared, 10000u);
  }
}

}  // namespace
}  // namespace maglev::testing
