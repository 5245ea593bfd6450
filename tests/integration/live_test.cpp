// Watching a run live (maglev-live, maglev-run --live): independent viewers — Foxglove's own
// WebSocket client and headless Chromium on the built-in page — against real distributed runs
// and recordings. The run never notices them: same digest, no failure, whatever they do.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;
namespace fs = std::filesystem;

const fs::path kScenario = source_dir() / "scenarios" / "bogie_damped.pbtxt";
const std::vector<std::string> kDataTopics = {"bogie/truth", "bogie/gaps", "bogie/coil_command",
                                              "bogie/coil_current"};

fs::path node_tool(const std::string& name) {
  const auto tools = source_dir() / "tools" / "node";
  if (!fs::exists(tools / "node_modules" / "@foxglove" / "ws-protocol"))
    ADD_FAILURE() << "the Node packages are missing: scripts/setup installs them (npm ci in "
                     "tools/node)";
  return tools / name;
}

std::string digest_of(const fs::path& summary) {
  return read_json(summary)["digest"];
}

std::vector<std::string> live_run(const fs::path& scenario, const TempDir& dir,
                                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {(bin_dir() / "maglev-run").string(),
                                   scenario.string(),
                                   "--domain",
                                   std::to_string(test_domain()),
                                   "--summary-json",
                                   dir.path("summary.json").string(),
                                   "--live",
                                   "127.0.0.1:0",
                                   "--live-port-file",
                                   dir.path("port").string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

nlohmann::json parse_report(const CommandResult& result) {
  try {
    return nlohmann::json::parse(result.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "not a JSON report:\n" << result.out << "\n" << result.err;
    return nlohmann::json::object();
  }
}

// The acceptance test: Foxglove's own client during a real run, every sample it decodes
// against the run's recording.
TEST(Live, FoxgloveClientSeesTheRunsSamplesAsRecorded) {
  TempDir dir;
  const auto recording = dir.path("run.mcap");
  // The viewer first: it waits for the port and connects before the run's first step.
  Background viewer({"node", node_tool("live_client.mjs").string(), "--port-file",
                     dir.path("port").string(), "--recording", recording.string()});
  const auto run = run_command(
      live_run(kScenario, dir, {"--record", recording.string(), "--live-max-rate", "0"}),
      seconds(180));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto& client = viewer.wait();
  const auto report = parse_report(client);
  ASSERT_EQ(client.exit_code, 0) << client.out << client.err;

  const auto& comparison = report["comparison"]["topics"];
  for (const auto& topic : kDataTopics) {
    SCOPED_TRACE(topic);
    const auto& t = comparison[topic];
    ASSERT_TRUE(t.is_object()) << report.dump();
    EXPECT_EQ(t["mismatched"], 0) << t.dump();
    EXPECT_EQ(t["matched"], t["received"]);
    // Connected before the run, it misses at most the first batches (the server's readers
    // join when it starts, and may match after the run's first batches).
    EXPECT_GE(t["matched"].get<int>() * 2, t["recorded"].get<int>()) << t.dump();
    EXPECT_EQ(
        t["last_step"].get<int>() +
            static_cast<int>(topic == "bogie/truth" || topic == "bogie/coil_current" ? 1 : 10),
        30000)
        << "the last sample of the run reached the viewer";
  }
  const auto& c = report["clients"][0];
  EXPECT_GT(c["timeFrames"].get<int>(), 10);
  EXPECT_GT(c["runStates"].get<int>(), 3);
  EXPECT_EQ(c["channels"]["bogie/truth"]["schemaEncoding"], "omgidl");
  EXPECT_EQ(c["channels"]["bogie/truth"]["encoding"], "cdr");
  EXPECT_EQ(c["channels"]["maglev/live/run"]["encoding"], "json");
  EXPECT_NE(c["serverInfo"]["capabilities"].dump().find("time"), std::string::npos);
  EXPECT_EQ(c["serverInfo"]["capabilities"].dump().find("clientPublish"), std::string::npos)
      << "read-only by default";
  // Watching changed nothing.
  EXPECT_EQ(digest_of(dir.path("summary.json")), fused_digest(kScenario, dir));
}

// Headless Chromium opens the page during a run; the page's own counters say it received and
// drew samples; its screenshot is kept (build/artifacts/live_page.png); then the browser is
// killed mid-run, and the run goes on to the same digest.
TEST(Live, PageDrawsTheRunAndAKilledBrowserDisturbsNothing) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "scripts/setup installs Debian's chromium";
  TempDir dir;
  // Long enough for the browser to draw a good part of it before it is killed (at 3.7 x real
  // time, 20 s of it take about 5 s).
  const auto scenario =
      dir.write("bogie_damped.pbtxt", scenario_variant(kScenario, {{"duration_s", "20.0"}}));
  const auto artifacts = bin_dir().parent_path() / "artifacts";
  fs::create_directories(artifacts);
  const auto screenshot = artifacts / "live_page.png";
  fs::remove(screenshot);
  Background browser({"node", node_tool("live_page_check.mjs").string(), "--port-file",
                      dir.path("port").string(), "--screenshot", screenshot.string(),
                      "--min-samples", "2000", "--min-draws", "12", "--kill", "--ready-file",
                      dir.path("browser-ready").string()});
  // The run starts once the browser is up (it can take seconds on a loaded machine).
  for (int i = 0; i < 1200 && !fs::exists(dir.path("browser-ready")); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(dir.path("browser-ready"))) << browser.wait().err;
  const auto run = run_command(live_run(scenario, dir), seconds(180));
  const auto& page = browser.wait();
  ASSERT_EQ(page.exit_code, 0) << page.out << page.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = parse_report(page);
  EXPECT_GE(report["counters"]["samples"].get<int>(), 2000);
  EXPECT_GE(report["counters"]["draws"].get<int>(), 12);
  EXPECT_GE(report["counters"]["panels"].get<int>(), 5) << "gaps, z, α/β, coils, commands";
  EXPECT_TRUE(report["killed"].get<bool>());
  EXPECT_EQ(report["counters"]["lastRunState"]["state"], "running")
      << "killed while the run was still going";
  EXPECT_TRUE(fs::exists(screenshot)) << "the CI artefact";
  EXPECT_GT(fs::file_size(screenshot), 20000u);
  EXPECT_EQ(digest_of(dir.path("summary.json")), fused_digest(scenario, dir));
}

// Ten viewers at once, each subscribed to everything: the run completes with its digest, every
// viewer is served, and the default rate cap is what each gets (the rest counted, not lost).
TEST(Live, TenClientsAtOnce) {
  TempDir dir;
  Background viewers({"node", node_tool("live_client.mjs").string(), "--port-file",
                      dir.path("port").string(), "--clients", "10", "--count-only"});
  const auto run = run_command(live_run(kScenario, dir), seconds(180));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto& result = viewers.wait();
  const auto report = parse_report(result);
  ASSERT_EQ(result.exit_code, 0) << result.out << result.err;
  ASSERT_EQ(report["clients"].size(), 10u);
  for (const auto& client : report["clients"]) {
    for (const auto& topic : kDataTopics) EXPECT_GT(client["messages"].value(topic, 0), 0) << topic;
    EXPECT_EQ(client["end"], "closed by the server");
  }
  const auto& state = report["clients"][0]["lastRunState"];
  ASSERT_EQ(state["clients"].size(), 10u);
  std::int64_t decimated = 0;
  for (const auto& c : state["clients"]) decimated += c["decimated"].get<std::int64_t>();
  EXPECT_GT(decimated, 0) << "200 samples/s per topic and viewer by default";
  EXPECT_NE(run.err.find("[live]"), std::string::npos);
  EXPECT_EQ(run.err.find("live ended"), std::string::npos) << "the server never died";
  EXPECT_EQ(digest_of(dir.path("summary.json")), fused_digest(kScenario, dir));
}

// maglev-live started by hand for a run started elsewhere (no --live, no --record: no batches,
// so it reads the topics); a viewer that connects after the run finished sees how it ended.
TEST(Live, StandaloneServerAndAFinishedRun) {
  TempDir dir;
  const std::string domain = std::to_string(test_domain());
  const std::string session = "livetest" + std::to_string(getpid());
  Background server({(bin_dir() / "maglev-live").string(), "--scenario", kScenario.string(),
                     "--session", session, "--domain", domain, "--address", "127.0.0.1:0",
                     "--port-file", dir.path("port").string()});
  const auto run =
      run_command({(bin_dir() / "maglev-run").string(), kScenario.string(), "--session", session,
                   "--domain", domain, "--summary-json", dir.path("summary.json").string()},
                  seconds(180));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto late = run_command({"node", node_tool("live_client.mjs").string(), "--port-file",
                                 dir.path("port").string(), "--for-s", "1.5", "--count-only"},
                                seconds(60));
  server.interrupt();
  const auto& served = server.wait();
  EXPECT_EQ(served.exit_code, 0) << served.err;
  ASSERT_EQ(late.exit_code, 0) << late.out << late.err;
  const auto report = parse_report(late);
  const auto& state = report["clients"][0]["lastRunState"];
  EXPECT_EQ(state["state"], "complete") << state.dump();
  EXPECT_EQ(state["step"], 30000);
  for (const auto& p : state["participants"]) EXPECT_EQ(p["state"], "done") << p.dump();
  // The run had no batches: the server read its topics, one reader each.
  EXPECT_GT(state["feed"]["samples"].get<int>(), 10000) << state["feed"].dump();
  EXPECT_EQ(state["feed"]["topic_readers"].size(), 4u) << state["feed"].dump();
  EXPECT_NE(served.err.find("reading its topics one by one"), std::string::npos);
  EXPECT_EQ(digest_of(dir.path("summary.json")), fused_digest(kScenario, dir));
}

// A recording served the same way: paused at first, played by the viewer through the
// protocol's parameters, every sample as recorded; then a seek.
TEST(Live, ServesARecordingWithPlayPauseSeekAndRate) {
  TempDir dir;
  const auto scenario =
      dir.write("bogie_damped.pbtxt", scenario_variant(kScenario, {{"duration_s", "1.0"}}));
  const auto recording = dir.path("run.mcap");
  const auto recorded = run_command({(bin_dir() / "maglev-run").string(), scenario.string(),
                                     "--fused", "--record", recording.string()},
                                    seconds(120));
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;
  Background server({(bin_dir() / "maglev-live").string(), recording.string(), "--address",
                     "127.0.0.1:0", "--port-file", dir.path("port").string(), "--paused",
                     "--max-rate", "0"});
  const auto played =
      run_command({"node", node_tool("live_client.mjs").string(), "--port-file",
                   dir.path("port").string(), "--recording", recording.string(), "--set",
                   "playback.rate=2", "--set", "playback.paused=false", "--until-state", "ended"},
                  seconds(60));
  const auto seeked = run_command(
      {"node", node_tool("live_client.mjs").string(), "--port-file", dir.path("port").string(),
       "--recording", recording.string(), "--set", "playback.position_s=0.5", "--set",
       "playback.paused=false", "--until-state", "ended"},
      seconds(60));
  server.interrupt();
  EXPECT_EQ(server.wait().exit_code, 0);
  ASSERT_EQ(played.exit_code, 0) << played.out << played.err;
  const auto all = parse_report(played);
  for (const auto& topic : kDataTopics) {
    const auto& t = all["comparison"]["topics"][topic];
    EXPECT_EQ(t["matched"], t["recorded"]) << topic << ": every sample, as recorded";
    EXPECT_EQ(t["first_step"], 0) << topic;
  }
  EXPECT_EQ(all["clients"][0]["parameters"].size(), 2u) << "the server answered the request";
  ASSERT_EQ(seeked.exit_code, 0) << seeked.out << seeked.err;
  const auto part = parse_report(seeked);
  const auto& truth = part["comparison"]["topics"]["bogie/truth"];
  EXPECT_EQ(truth["mismatched"], 0);
  EXPECT_EQ(truth["first_step"], 5000) << "played from the seek on";
  EXPECT_EQ(truth["matched"], 5000);
}

// A bad --live address is an error before anything starts.
TEST(Live, BadAddressIsRefusedBeforeTheRunStarts) {
  const auto refused = [](const std::string& address) {
    const auto result = run_command({(bin_dir() / "maglev-run").string(), kScenario.string(),
                                     "--domain", std::to_string(test_domain()), "--live", address},
                                    seconds(30));
    EXPECT_EQ(result.exit_code, 4) << address << "\n" << result.err;
    EXPECT_EQ(result.err.find("running '"), std::string::npos) << "nothing started";
    return result.err;
  };
  EXPECT_NE(refused("127.0.0.1:99999").find("expected 0..65535"), std::string::npos);
  EXPECT_NE(refused("not-an-address:8765").find("expected an IPv4 or IPv6 address"),
            std::string::npos);
  // An address this host does not have (from the benchmarking range: nothing is sent).
  EXPECT_NE(refused("198.18.0.77:8765").find("cannot listen on 198.18.0.77:8765"),
            std::string::npos);
  // A port in use.
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t length = sizeof address;
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string busy = "127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  EXPECT_NE(refused(busy).find("Address already in use"), std::string::npos);
  close(fd);
}

}  // namespace
}  // namespace maglev::testing
