// Deployment: isolated launches, transport profiles, and runs spread over several hosts —
// network namespaces made by the test, joined by a bridge, addresses from 198.18.0.0/15.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <regex>

#include "process_runner.hpp"
#include "test_hosts.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

std::filesystem::path scenario(const std::string& name) {
  return source_dir() / "scenarios" / name;
}

std::vector<std::string> run_argv(const std::filesystem::path& file, int domain,
                                  std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {(bin_dir() / "maglev-run").string(), file.string(), "--domain",
                                   std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

std::string damped(const TempDir& dir, const std::string& duration) {
  return dir
      .write("damped.pbtxt",
             scenario_variant(scenario("bogie_damped.pbtxt"), {{"duration_s", duration}}))
      .string();
}

TEST(Deployment, TwoLaunchesOfOneScenarioOnOneDomainBothGiveTheSoloDigest) {
  TempDir dir;
  const auto file = damped(dir, "1.0");
  const std::string solo = fused_digest(file, dir);
  const int domain = test_domain(0);
  // Same scenario, same run id, same domain, same time: only the launches' sessions differ.
  auto first = std::async(std::launch::async, [&] {
    return run_command(run_argv(file, domain, {"--summary-json", dir.path("a.json").string()}),
                       seconds(180));
  });
  auto second = std::async(std::launch::async, [&] {
    return run_command(run_argv(file, domain, {"--summary-json", dir.path("b.json").string()}),
                       seconds(180));
  });
  const auto a = first.get();
  const auto b = second.get();
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_json(dir.path("a.json"))["digest"], solo);
  EXPECT_EQ(read_json(dir.path("b.json"))["digest"], solo);
}

TEST(Deployment, PrintedCommandsCarryOneSessionPerLaunch) {
  const auto file = scenario("bogie_damped.pbtxt");
  const auto sessions_of = [&](const std::vector<std::string>& extra) {
    auto argv = run_argv(file, 7, {"--print-commands"});
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto r = run_command(argv, seconds(30));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::set<std::string> sessions;
    std::size_t lines = 0;
    const std::regex session(R"(--session ([A-Za-z0-9_-]+))");
    std::stringstream out(r.out);
    for (std::string line; std::getline(out, line); ++lines) {
      std::smatch match;
      EXPECT_TRUE(std::regex_search(line, match, session)) << line;
      sessions.insert(match[1]);
      EXPECT_NE(line.find("--domain 7"), std::string::npos) << line;
      for (const auto& option : extra) EXPECT_NE(line.find(option), std::string::npos) << line;
    }
    EXPECT_EQ(lines, 5u) << r.out;  // plant, sensors, controller, amplifier, clock
    EXPECT_EQ(sessions.size(), 1u) << r.out;
    return sessions.empty() ? std::string() : *sessions.begin();
  };
  const std::string one = sessions_of({});
  const std::string two = sessions_of({});
  EXPECT_NE(one, two);  // each launch its own
  sessions_of({"--transport", "lan", "--interface", "lo", "--udp-only"});
  // A given session is kept: that is how hosts of one launch meet.
  EXPECT_EQ(sessions_of({"--session", "bench-7"}), "bench-7");
}

TEST(Deployment, ABadInterfaceOrAddressIsAnErrorBeforeAnythingStarts) {
  TempDir dir;
  const auto file = scenario("bogie_damped.pbtxt");
  const auto interface =
      run_command(run_argv(file, 7, {"--transport", "lan", "--interface", "nosuch0"}), seconds(30));
  EXPECT_EQ(interface.exit_code, 4);
  EXPECT_NE(interface.err.find("interface 'nosuch0' is not on this host"), std::string::npos)
      << interface.err;
  const auto peer = run_command(
      run_argv(file, 7, {"--transport", "peers", "--peer", "198.18.0.300"}), seconds(30));
  EXPECT_EQ(peer.exit_code, 4);
  EXPECT_NE(peer.err.find("'198.18.0.300': expected an IPv4 address"), std::string::npos)
      << peer.err;
  const auto transport = run_command(run_argv(file, 7, {"--transport", "wifi"}), seconds(30));
  EXPECT_EQ(transport.exit_code, 4);
  EXPECT_NE(transport.err.find("unknown transport 'wifi'"), std::string::npos) << transport.err;
  const auto here = run_command(run_argv(file, 7, {"--here", "plant"}), seconds(30));
  EXPECT_EQ(here.exit_code, 4);
  EXPECT_NE(here.err.find("--here needs --session"), std::string::npos) << here.err;
  const auto unknown =
      run_command(run_argv(file, 7, {"--here", "plant,pump", "--session", "x"}), seconds(30));
  EXPECT_EQ(unknown.exit_code, 4);
  EXPECT_NE(unknown.err.find("no process 'pump'"), std::string::npos) << unknown.err;

  // In the scenario: file, line and field, before any process starts.
  const auto bad = dir.write("bad.pbtxt", scenario_variant(file, {}) + R"(
deployment {
  transport: DISCOVERY_SERVER
  discovery_server { address: "198.18.0.3:11811" }
}
)");
  const auto scenario_error = run_command(run_argv(bad, 7), seconds(30));
  EXPECT_EQ(scenario_error.exit_code, 4);
  EXPECT_NE(scenario_error.err.find("bad.pbtxt:"), std::string::npos) << scenario_error.err;
  EXPECT_NE(scenario_error.err.find("deployment.discovery_server[0].address: expected an IPv4 "
                                    "address without a port"),
            std::string::npos)
      << scenario_error.err;
  EXPECT_EQ(find_processes({"--scenario", bad.string()}).size(), 0u);
}

// ---------------------------------------------------------------- several hosts

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!TestHosts::available())
      GTEST_SKIP() << "network namespaces need root and iproute2 (ip netns)";
  }
};

TEST_F(MultiHost, TheLocalProfileSendsNothingOffTheHost) {
  TempDir dir;
  const auto file = damped(dir, "0.3");
  TestHosts hosts({"a", "b"});
  const int domain = test_domain(1);
  const long before = hosts.tx_packets("a");
  const auto local = run_command(hosts.on("a", run_argv(file, domain)), seconds(120));
  ASSERT_EQ(local.exit_code, 0) << local.err;
  EXPECT_EQ(hosts.tx_packets("a"), before) << "the local profile sent packets on eth0";
  // The same run on the LAN profile does use the network: the counter can see traffic.
  const auto lan = run_command(
      hosts.on("a", run_argv(file, domain, {"--transport", "lan", "--interface", "eth0"})),
      seconds(120));
  ASSERT_EQ(lan.exit_code, 0) << lan.err;
  EXPECT_GT(hosts.tx_packets("a"), before);
}

struct HostRun {
  CommandResult plant_host;       // plant, sensors, amplifier
  CommandResult controller_host;  // controller
  CommandResult clock_host;       // clock, recorder (and the discovery server)
  double cut_to_clock_exit_s = 0;
};

// The bogie loop over three hosts, UDP only: plant+sensors+amplifier on a, the controller on
// b, clock+recorder on c. `cut_at_s`: the controller's link goes down that long after start.
HostRun run_on_three_hosts(const TestHosts& hosts, const std::string& file, int domain,
                           const std::vector<std::string>& transport, const TempDir& dir,
                           double cut_at_s = 0) {
  std::vector<std::string> common = {"--session",
                                     "multihost",
                                     "--udp-only",
                                     "--interface",
                                     "eth0",
                                     "--record",
                                     dir.path("run.mcap").string()};
  common.insert(common.end(), transport.begin(), transport.end());
  const auto host_argv = [&](const std::string& host, const std::string& here) {
    auto extra = common;
    extra.insert(extra.end(), {"--here", here});
    if (host == "c")
      extra.insert(extra.end(), {"--summary-json", dir.path("summary.json").string()});
    return hosts.on(host, run_argv(file, domain, extra));
  };
  const bool server =
      std::find(transport.begin(), transport.end(), "discovery-server") != transport.end();
  HostRun run;
  auto a = std::async(std::launch::async, [&] {
    return run_command(host_argv("a", "plant,sensors,amplifier"), seconds(180));
  });
  auto b = std::async(std::launch::async,
                      [&] { return run_command(host_argv("b", "controller"), seconds(180)); });
  std::optional<std::chrono::steady_clock::time_point> cut_time;
  run.clock_host =
      run_command(host_argv("c", server ? "clock,recorder,discovery-server" : "clock,recorder"),
                  seconds(180), [&](int, double elapsed) {
                    if (cut_at_s > 0 && !cut_time && elapsed > cut_at_s) {
                      hosts.set_link("b", false);
                      cut_time = std::chrono::steady_clock::now();
                    }
                  });
  if (cut_time)
    run.cut_to_clock_exit_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - *cut_time).count();
  run.plant_host = a.get();
  run.controller_host = b.get();
  return run;
}

TEST_F(MultiHost, ThreeHostsWithSimpleDiscoveryGiveTheOneHostDigest) {
  TempDir dir;
  const auto file = damped(dir, "0.5");
  const std::string solo = fused_digest(file, dir);
  TestHosts hosts({"a", "b", "c"});
  const auto run = run_on_three_hosts(hosts, file, test_domain(2), {"--transport", "lan"}, dir);
  ASSERT_EQ(run.clock_host.exit_code, 0) << run.clock_host.err;
  ASSERT_EQ(run.plant_host.exit_code, 0) << run.plant_host.err;
  ASSERT_EQ(run.controller_host.exit_code, 0) << run.controller_host.err;
  EXPECT_EQ(read_json(dir.path("summary.json"))["digest"], solo);
  // Every host shows progress; the clock's host prints the summary.
  EXPECT_NE(run.plant_host.err.find("progress: step"), std::string::npos) << run.plant_host.err;
  EXPECT_NE(run.controller_host.err.find("run complete"), std::string::npos);
  EXPECT_NE(run.clock_host.out.find("digest " + solo), std::string::npos) << run.clock_host.out;
}

TEST_F(MultiHost, ThreeHostsWithADiscoveryServerGiveTheOneHostDigest) {
  TempDir dir;
  const auto file = damped(dir, "0.5");
  const std::string solo = fused_digest(file, dir);
  TestHosts hosts({"a", "b", "c"});
  const auto run = run_on_three_hosts(
      hosts, file, test_domain(3),
      {"--transport", "discovery-server", "--discovery-server", hosts.address("c") + ":11811"},
      dir);
  ASSERT_EQ(run.clock_host.exit_code, 0) << run.clock_host.err;
  ASSERT_EQ(run.plant_host.exit_code, 0) << run.plant_host.err;
  ASSERT_EQ(run.controller_host.exit_code, 0) << run.controller_host.err;
  EXPECT_EQ(read_json(dir.path("summary.json"))["digest"], solo);
  // maglev-run started the server on c and stopped it at the end (SIGINT: a clean shutdown).
  EXPECT_NE(run.clock_host.err.find("[discovery-server]"), std::string::npos) << run.clock_host.err;
  EXPECT_EQ(find_processes({"fast-discovery-server", "-l", hosts.address("c")}).size(), 0u);
}

// What the README recommends for a secured lab: unicast peers (no discovery server in 2.9.1).
TEST_F(MultiHost, ThreeHostsSecuredWithUnicastPeersGiveTheOneHostDigest) {
  TempDir dir;
  const auto file = damped(dir, "0.5");
  const std::string solo = fused_digest(file, dir);
  const auto lab = dir.path("lab");
  const auto init = run_command(
      {(bin_dir() / "maglev-security").string(), "init", lab.string(), "--scenario", file},
      seconds(120));
  ASSERT_EQ(init.exit_code, 0) << init.err;
  TestHosts hosts({"a", "b", "c"});
  const auto run = run_on_three_hosts(
      hosts, file, test_domain(5),
      {"--transport", "peers", "--peer", hosts.address("a"), "--peer", hosts.address("b"), "--peer",
       hosts.address("c"), "--security", lab.string()},
      dir);
  ASSERT_EQ(run.clock_host.exit_code, 0) << run.clock_host.err;
  ASSERT_EQ(run.plant_host.exit_code, 0) << run.plant_host.err;
  ASSERT_EQ(run.controller_host.exit_code, 0) << run.controller_host.err;
  EXPECT_EQ(read_json(dir.path("summary.json"))["digest"], solo);
}

TEST_F(MultiHost, ACutLinkStopsTheRunNamingWhoWasLost) {
  TempDir dir;
  const auto file = damped(dir, "3.0");
  TestHosts hosts({"a", "b", "c"});
  const auto run =
      run_on_three_hosts(hosts, file, test_domain(4), {"--transport", "lan"}, dir, 2.0);
  EXPECT_EQ(run.clock_host.exit_code, 1) << run.clock_host.err;
  EXPECT_NE(run.clock_host.err.find("participant 'controller' stopped responding"),
            std::string::npos)
      << run.clock_host.err;
  // Seen by its silence (heartbeats), not by the 10 s stall timeout.
  EXPECT_NE(run.clock_host.err.find("nothing from it for"), std::string::npos);
  EXPECT_NE(run.plant_host.exit_code, 0);
  EXPECT_NE(run.controller_host.err.find("lost the clock"), std::string::npos)
      << run.controller_host.err;
  std::printf("link cut -> clock host exited in %.2f s\n", run.cut_to_clock_exit_s);
  // The recording is closed, says why, and reads to its last complete step.
  const auto info = run_command(
      {(bin_dir() / "maglev-rec").string(), "info", dir.path("run.mcap").string()}, seconds(30));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("stopped responding"), std::string::npos) << info.out;
  const auto summary = run_command(
      {(bin_dir() / "maglev-rec").string(), "summary", dir.path("run.mcap").string()}, seconds(30));
  EXPECT_EQ(summary.exit_code, 0) << summary.err;
}

}  // namespace
}  // namespace maglev::testing
