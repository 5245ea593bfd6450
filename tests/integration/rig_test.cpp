// Hardware in the loop against maglev-rig-emulator on a pseudo-terminal: the same controller
// executable (the running process's /proc/PID/exe, hashed) holds the simulated magnet in
// lockstep and the emulated rig in real time through maglev-rig-bridge; the bridge zeroes the
// duties when the controller dies or stalls.
//
// The emulator's --report is the ground truth for the rig runs: it integrates the magnet and
// sees every packet the bridge writes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "maglev/core/digest.hpp"
#include "maglev/launcher/child_process.hpp"
#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

std::string bin(const std::string& name) {
  return (bin_dir() / name).string();
}

std::string file_hash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  Digest digest;
  digest.add({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  return digest_hex(digest.value());
}

// The executables running as the scenario's participant `name`: look() (cheap, during the run)
// notes each process's executable file — its inode through /proc/PID/exe, and its path —
// and hashes() (after the run, so that hashing a 100 MB file does not load the real-time
// loop) hashes each file still at that path with that inode.
class ExecutableWitness {
 public:
  ExecutableWitness(std::filesystem::path scenario, std::string name)
      : scenario_(std::move(scenario)), name_(std::move(name)) {}
  void look() {
    for (const int pid :
         find_processes({"--scenario", scenario_.string(), "--participant", name_})) {
      if (!looked_at_.insert(pid).second) continue;
      const std::string exe = "/proc/" + std::to_string(pid) + "/exe";
      struct stat running {};
      std::error_code error;
      const auto path = std::filesystem::read_symlink(exe, error);
      if (!error && ::stat(exe.c_str(), &running) == 0)
        files_.insert({running.st_dev, running.st_ino, path});
    }
  }
  std::set<std::string> hashes() const {
    std::set<std::string> hashes;
    for (const auto& [device, inode, path] : files_) {
      struct stat now {};
      const bool same =
          ::stat(path.c_str(), &now) == 0 && now.st_dev == device && now.st_ino == inode;
      hashes.insert(same ? file_hash(path) : "replaced: " + path.string());
    }
    return hashes;
  }

 private:
  std::filesystem::path scenario_;
  std::string name_;
  std::set<int> looked_at_;
  std::set<std::tuple<dev_t, ino_t, std::filesystem::path>> files_;
};

// maglev-rig-emulator on its own thread, behind `link`; stop() interrupts it and returns its
// report.
class Emulator {
 public:
  Emulator(const TempDir& dir, std::vector<std::string> extra = {})
      : link_(dir.path("rig").string()), report_(dir.path("emulator.json")) {
    std::vector<std::string> argv = {bin("maglev-rig-emulator"), "--link", link_, "--report",
                                     report_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    thread_ = std::thread([this, argv] { result_ = run_command(argv, seconds(240)); });
    for (int i = 0; i < 200 && !std::filesystem::exists(link_); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ~Emulator() {
    if (thread_.joinable()) stop();
  }
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;
  const std::string& link() const { return link_; }
  nlohmann::json stop() {
    for (const int pid : find_processes({bin("maglev-rig-emulator"), "--link", link_}))
      kill(pid, SIGINT);
    thread_.join();
    if (result_.exit_code != 0)
      throw std::runtime_error("maglev-rig-emulator failed:\n" + result_.err);
    return read_json(report_);
  }

 private:
  std::string link_;
  std::filesystem::path report_;
  CommandResult result_;
  std::thread thread_;
};

// The rig scenario on `link`, with the given design file and duration.
std::filesystem::path emulated_scenario(const TempDir& dir, const std::string& link,
                                        const std::filesystem::path& design, double duration_s) {
  return dir.write("rig.pbtxt",
                   scenario_variant(source_dir() / "scenarios" / "maggy_rig_emulated.pbtxt",
                                    {{"duration_s", std::to_string(duration_s)},
                                     {"device", "\"" + link + "\""},
                                     {"design_file", "\"" + design.string() + "\""}}));
}

// The rig scenario with the given design and the bridge's settings replaced.
std::filesystem::path emulated_variant(
    const TempDir& dir, const std::string& link, const std::filesystem::path& design,
    double duration_s, std::vector<std::pair<std::string, std::string>> bridge_settings) {
  bridge_settings.insert(bridge_settings.begin(), {{"duration_s", std::to_string(duration_s)},
                                                   {"device", "\"" + link + "\""},
                                                   {"design_file", "\"" + design.string() + "\""}});
  return dir.write(
      "rig.pbtxt",
      scenario_variant(source_dir() / "scenarios" / "maggy_rig_emulated.pbtxt", bridge_settings));
}

// The emulator's own tick lateness: beyond 1 ms p99 the machine is too busy for a real-time
// verdict on control quality (bench/rig/rig_bench.cpp, kBusyTickP99Us).
constexpr double kBusyTickP99Us = 1000.0;

bool too_busy(const nlohmann::json& report) {
  return report["tick_lateness"]["p99_us"].get<double>() > kBusyTickP99Us;
}

std::string busy_message(const nlohmann::json& report) {
  return "the machine is too busy for a real-time rig run: the emulator's ticks were " +
         report["tick_lateness"]["p99_us"].dump() + " µs late at p99 (limit 1000 µs)";
}

// The simulated scenario and its 1 kHz design (the one both runs use).
std::filesystem::path designed_simulation(const TempDir& dir, const std::filesystem::path& design) {
  const auto file = dir.write(
      "sim.pbtxt", scenario_variant(source_dir() / "scenarios" / "maggy_rig_simulated.pbtxt",
                                    {{"design_file", "\"" + design.string() + "\""}}));
  const auto r = run_command({bin("maglev-design"), "--scenario", file.string()}, seconds(120));
  if (r.exit_code != 0) throw std::runtime_error("maglev-design failed:\n" + r.out + r.err);
  return file;
}

void expect_recording_opens(const std::filesystem::path& file, std::uint64_t steps) {
  const auto info = run_command({bin("maglev-rec"), "info", file.string(), "--json"}, seconds(60));
  ASSERT_EQ(info.exit_code, 0) << info.out << info.err;
  const auto summary =
      run_command({bin("maglev-rec"), "summary", file.string(), "--json"}, seconds(60));
  ASSERT_EQ(summary.exit_code, 0) << summary.err;
  EXPECT_EQ(nlohmann::json::parse(summary.out)["metrics"]["field_sensors"]["samples"]
                .get<std::uint64_t>(),
            steps);
}

// Levitated, in simulation: |x|, |y| and |z − z0| stay below 5 mm, no touchdown, and the magnet
// ends within 0.2 mm of the axis. Against the emulated rig (its report, the true state): it was
// never dropped while commanded, the same 5 mm bounds, controlled for the whole run, and its
// RMS lateral offset over the last 0.5 s below 0.4 mm (sensor noise and the real-time loop
// keep it moving: 0.08–0.14 mm measured; 0.39 mm once, when this test still hashed the 114 MB
// controller binary every 50 ms during the run and starved the emulator).
TEST(Rig, TheSameControllerBinaryHoldsTheSimulatedAndTheEmulatedRig) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  const auto simulation = designed_simulation(dir, design);

  ExecutableWitness simulated_controller(simulation, "controller");
  const auto sim = run_command(
      {bin("maglev-run"), simulation.string(), "--domain", std::to_string(test_domain(60)),
       "--record", dir.path("sim.mcap").string(), "--summary-json", dir.path("sim.json").string()},
      seconds(180), [&](int, double) { simulated_controller.look(); });
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto simulated = read_json(dir.path("sim.json"));
  const auto& magnet = simulated["metrics"]["magnet"];
  EXPECT_LT(magnet["lateral"]["peak"].get<double>(), 5e-3);
  EXPECT_LT(std::abs(magnet["dof"]["z"]["peak_deviation"].get<double>()), 5e-3);
  EXPECT_LT(magnet["lateral"]["final"].get<double>(), 0.2e-3);
  expect_recording_opens(dir.path("sim.mcap"), 10000);

  Emulator emulator(dir);
  const double duration_s = 4.0;
  const auto rig = emulated_scenario(dir, emulator.link(), design, duration_s);
  ExecutableWitness rig_controller(rig, "controller");
  const auto real = run_command(
      {bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(61)), "--record",
       dir.path("rig.mcap").string(), "--summary-json", dir.path("rig.json").string()},
      seconds(180), [&](int, double) { rig_controller.look(); });
  const auto report = emulator.stop();
  // Control quality is a real-time verdict: on a machine too busy for real time the magnet can
  // fall (and the bridge then rightly fails the run: loss of control). Such a run says so
  // instead of failing red; a run that held the magnet all the same is checked in full.
  const auto number_at = [](const nlohmann::json& json, const nlohmann::json::json_pointer& at,
                            double otherwise) {
    return json.contains(at) && json.at(at).is_number() ? json.at(at).get<double>() : otherwise;
  };
  using Pointer = nlohmann::json::json_pointer;
  const bool held_it = real.exit_code == 0 &&
                       report.contains(Pointer("/control/dropped_while_controlled")) &&
                       !report.at(Pointer("/control/dropped_while_controlled")).get<bool>() &&
                       number_at(report, Pointer("/control/duration_s"), 0.0) > duration_s - 0.05 &&
                       number_at(report, Pointer("/control/rms_lateral_last_0_5_s_mm"), 1e9) < 0.4;
  const auto paced = [&] {
    if (real.exit_code != 0) return false;
    const nlohmann::json run_summary = read_json(dir.path("rig.json"));
    return number_at(run_summary, Pointer("/metrics/rig/bridge/command_timeouts"), 1) == 0 &&
           number_at(run_summary, Pointer("/metrics/rig/bridge/steps_without_record"), 1) == 0;
  };
  if ((!held_it || !paced()) && too_busy(report)) GTEST_SKIP() << busy_message(report);
  ASSERT_EQ(real.exit_code, 0) << real.out << real.err;
  std::cout << "the emulator's report:\n" << report.dump(2) << "\n";

  // One controller file for both.
  const auto simulated_hashes = simulated_controller.hashes();
  ASSERT_EQ(simulated_hashes.size(), 1U);
  EXPECT_EQ(rig_controller.hashes(), simulated_hashes);
  EXPECT_EQ(*simulated_hashes.begin(), file_hash(bin("maglev-controller")));

  const auto& control = report["control"];
  EXPECT_FALSE(control["dropped_while_controlled"].get<bool>()) << report.dump(2);
  EXPECT_GT(control["duration_s"].get<double>(), duration_s - 0.05) << report.dump(2);
  EXPECT_LT(control["peak_lateral_mm"].get<double>(), 5.0);
  EXPECT_LT(control["peak_height_error_mm"].get<double>(), 5.0);
  EXPECT_LT(control["rms_lateral_last_0_5_s_mm"].get<double>(), 0.4) << report.dump(2);
  EXPECT_EQ(report["packets"]["malformed"], 0);
  EXPECT_EQ(report["watchdog_trips"], 0);  // the bridge, not the firmware, zeroed the duties

  const auto summary = read_json(dir.path("rig.json"));
  const auto steps = static_cast<std::uint64_t>(duration_s / 2e-4 + 0.5);
  EXPECT_EQ(summary["steps"], steps);
  EXPECT_EQ(summary["realtime_clock"]["source"], "rig");
  const auto& bridge = summary["metrics"]["rig"]["bridge"];
  EXPECT_EQ(bridge["command_timeouts"], 0) << bridge.dump(2);  // a healthy run never trips it
  EXPECT_EQ(bridge["steps_without_record"], 0) << bridge.dump(2);
  // No loss detector came near tripping while the magnet levitated.
  EXPECT_TRUE(!bridge.contains("lost_control") || bridge["lost_control"].is_null())
      << bridge.dump(2);
  const auto& detectors = bridge["loss_detectors"];
  std::cout << "the bridge's loss detectors:\n" << detectors.dump(2) << "\n";
  EXPECT_LT(detectors["field_band"]["peak_deviation_t"].get<double>(), 0.0075) << detectors;
  EXPECT_LT(detectors["deadline"]["longest_run_cycles"].get<std::uint32_t>(), 50U) << detectors;
  expect_recording_opens(dir.path("rig.mcap"), steps);
}

// The emulated rig's report of a run whose controller gets `signal` ~1.5 s into the run
// (then SIGKILL 0.5 s later, when it was only stopped).
struct Interrupted {
  nlohmann::json report;
  CommandResult run;
  std::filesystem::path recording;
};

// With `resume_after_s`, a stopped controller is continued (SIGCONT) that long after the
// signal instead of killed; `bridge_settings` replace the scenario's.
Interrupted interrupt_controller(
    const TempDir& dir, int signal_number, int domain, std::optional<double> resume_after_s = {},
    const std::vector<std::pair<std::string, std::string>>& bridge_settings = {}) {
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  Emulator emulator(dir);
  const auto rig = emulated_variant(dir, emulator.link(), design, 8.0, bridge_settings);
  Interrupted out;
  out.recording = dir.path("rig.mcap");
  double signalled_at = -1;
  bool killed = false;
  std::vector<std::string> argv = {
      bin("maglev-run"), rig.string(),           "--domain",  std::to_string(domain),
      "--record",        out.recording.string(), "--session", "stall"};
  // maglev-run sees a stopped child at once (waitpid) and aborts the run, the bridge zeroing
  // on the abort: to test the bridge's own command timeout — the last line when a controller
  // hangs unseen — a controller to be stopped runs outside maglev-run, as if by hand.
  std::unique_ptr<launcher::ChildProcess> by_hand;
  if (signal_number == SIGSTOP) {
    std::vector<std::string> print = argv;
    print.push_back("--print-commands");
    const auto printed = run_command(print, seconds(30));
    std::stringstream lines(printed.out);
    for (std::string line; std::getline(lines, line);)
      if (line.find("--participant controller") != std::string::npos)
        by_hand = std::make_unique<launcher::ChildProcess>(
            "controller",
            std::vector<std::string>{
                "/bin/sh", "-c",
                "exec " + line + " >" + dir.path("controller.log").string() + " 2>&1"});
    EXPECT_TRUE(by_hand != nullptr) << printed.out << printed.err;
    argv.insert(argv.end(), {"--skip", "controller"});
  }
  out.run = run_command(argv, seconds(120), [&](int, double elapsed) {
    const auto pids = find_processes({"--scenario", rig.string(), "--participant", "controller"});
    if (pids.empty()) return;
    if (signalled_at < 0 && elapsed > 2.0) {
      for (const int pid : pids) kill(pid, signal_number);
      signalled_at = elapsed;
    } else if (signalled_at >= 0 && !killed && resume_after_s &&
               elapsed > signalled_at + *resume_after_s) {
      for (const int pid : pids) kill(pid, SIGCONT);
      killed = true;
      std::cout << "controller continued at " << elapsed << " s\n";
    } else if (signalled_at >= 0 && !killed && elapsed > signalled_at + 0.5) {
      for (const int pid : pids) kill(pid, SIGKILL);
      killed = true;
    }
  });
  out.report = emulator.stop();
  std::cout << "controller signalled " << signal_number << " at " << signalled_at
            << " s; the emulator's report:\n"
            << out.report.dump(2) << "\n";
  return out;
}

// The configured command timeout is 20 ms and the bridge's safety thread runs every 1 ms; on
// two shared cores "within the configured time" is checked with 10 ms to spare. The figure is
// the bridge's own (its log: from the last command's arrival to the zeros leaving on the line):
// the emulator stamps a packet when its 200 µs tick reads it, and its ticks were seen 94 ms
// late when the run's processes tore down on these VMs. The emulator's figure is checked too,
// against the firmware watchdog's 1 s: the zeros did reach the rig, long before the watchdog.
constexpr double kTimeoutMs = 20.0;
constexpr double kSlackMs = 10.0;

// The first "zero duties sent X ms after the controller's last command" in a run's output.
std::optional<double> bridge_zeros_after_ms(const CommandResult& run) {
  const std::string output = run.out + run.err;
  const std::string marker = "zero duties sent ";
  for (auto at = output.find(marker); at != std::string::npos; at = output.find(marker, at + 1)) {
    const std::size_t number = at + marker.size();
    if (number < output.size() && std::isdigit(static_cast<unsigned char>(output[number])) != 0)
      return std::stod(output.substr(number));
  }
  return std::nullopt;
}

// The bridge declared a loss of control (loss_detectors.hpp, or the saturation).
bool lost_control(const CommandResult& run) {
  return (run.out + run.err).find("EVENT loss of control") != std::string::npos;
}

// Until the signal: not zeroed before it by a loss of control (on a starved machine the magnet
// can be lost first, and then the bridge rightly zeroes it). A loss after the command timeout's
// zeros is the magnet falling once the signal stopped its controller: that one counts as held.
bool levitated_until_the_signal(const Interrupted& r) {
  const auto& control = r.report["control"];
  const std::string output = r.run.out + r.run.err;
  const auto loss = output.find("EVENT loss of control");
  const auto timeout = output.find("EVENT command timeout");
  const bool lost_first =
      loss != std::string::npos && (timeout == std::string::npos || loss < timeout);
  return control["duration_s"].is_number() && control["duration_s"].get<double>() > 1.0 &&
         control["end_reason"] == "zero command" && !lost_first;
}

void expect_the_rig_got_zeros(const Interrupted& r) {
  ASSERT_TRUE(r.report["zero_after_commands_ms"].is_number()) << r.report.dump(2);
  EXPECT_LT(r.report["zero_after_commands_ms"].get<double>(), 1000.0) << r.report.dump(2);
  EXPECT_EQ(r.report["watchdog_trips"], 0);  // the bridge, not the firmware, zeroed the duties
  EXPECT_EQ(r.report["control"]["end_reason"], "zero command");
  EXPECT_GT(r.report["control"]["duration_s"].get<double>(), 1.0);  // it was levitating until then
}

TEST(Rig, KillingTheControllerMidRunZeroesTheDutiesWithinTheCommandTimeout) {
  TempDir dir;
  const auto r = interrupt_controller(dir, SIGKILL, test_domain(62));
  // On a machine too busy for real time the magnet can fall (or the command timeout trip on a
  // starved controller) before the signal: then the run tested nothing of it.
  if (!levitated_until_the_signal(r) && too_busy(r.report)) GTEST_SKIP() << busy_message(r.report);
  EXPECT_NE(r.run.exit_code, 0);  // the run failed, and says so
  EXPECT_NE(r.run.err.find("controller"), std::string::npos) << r.run.err;
  const auto after_ms = bridge_zeros_after_ms(r.run);
  ASSERT_TRUE(after_ms.has_value()) << r.run.out << r.run.err;
  std::cout << "the bridge: zeros " << *after_ms << " ms after the last command\n";
  EXPECT_LT(*after_ms, kTimeoutMs + kSlackMs) << r.run.out << r.run.err;
  expect_the_rig_got_zeros(r);
  // The run's recording survives the failure.
  const auto info = run_command({bin("maglev-rec"), "info", r.recording.string()}, seconds(60));
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
}

// A controller that hangs (SIGSTOP) is not an exit the launcher sees: only the bridge's command
// timeout can zero the duties, so this measures the timeout itself.
TEST(Rig, AStalledControllerTripsTheBridgesCommandTimeout) {
  TempDir dir;
  const auto r = interrupt_controller(dir, SIGSTOP, test_domain(63));
  // On a machine too busy for real time the magnet can fall (or the command timeout trip on a
  // starved controller) before the signal: then the run tested nothing of it.
  if (!levitated_until_the_signal(r) && too_busy(r.report)) GTEST_SKIP() << busy_message(r.report);
  EXPECT_NE(r.run.exit_code, 0);
  const std::string output = r.run.out + r.run.err;
  EXPECT_NE(output.find("EVENT command timeout"), std::string::npos) << output;
  const auto after_ms = bridge_zeros_after_ms(r.run);
  ASSERT_TRUE(after_ms.has_value()) << output;
  std::cout << "the bridge: zeros " << *after_ms << " ms after the last command\n";
  EXPECT_GE(*after_ms, kTimeoutMs) << output;
  EXPECT_LT(*after_ms, kTimeoutMs + kSlackMs) << output;
  expect_the_rig_got_zeros(r);
}

// The first number after `marker` in a run's output.
std::optional<double> number_after(const CommandResult& run, const std::string& marker) {
  const std::string output = run.out + run.err;
  const auto at = output.find(marker);
  if (at == std::string::npos) return std::nullopt;
  return std::stod(output.substr(at + marker.size()));
}

// Issue 12, row 9: the rig stops draining its serial line (a hung firmware, a full USB buffer).
// The bridge's writes fill the line; a write that cannot complete within the command timeout
// fails the run naming the device, and the bridge exits by itself — before, a blocking write
// held the bridge's I/O lock: the safety thread, the command listener and on_end hung, and
// maglev-run had to SIGKILL it.
TEST(Rig, ARigThatStopsReadingItsLineFailsTheRunNamingTheDeviceAndTheBridgeExits) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  Emulator emulator(dir, {"--stop-reading-at-s", "1.5"});
  // The loss-of-control checks off: this run is about the line, whatever the magnet does (the
  // duties freeze when the rig stops reading, and the field band would see the magnet fall).
  const auto rig = dir.write(
      "rig.pbtxt", scenario_variant(source_dir() / "scenarios" / "maggy_rig_emulated.pbtxt",
                                    {{"duration_s", "8"},
                                     {"device", "\"" + emulator.link() + "\""},
                                     {"design_file", "\"" + design.string() + "\""},
                                     {"saturation_timeout_s", "0"},
                                     {"field_band_t", "0"},
                                     {"latency_tolerance_s", "0"}}));
  const auto started = std::chrono::steady_clock::now();
  const auto run = run_command(
      {bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(64))}, seconds(60));
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const auto report = emulator.stop();
  const std::string output = run.out + run.err;
  std::cout << "run ended after " << took_s << " s; the emulator's report:\n"
            << report.dump(2) << "\n";
  EXPECT_EQ(run.exit_code, 1) << output;
  EXPECT_NE(output.find("write to " + emulator.link() + " did not complete within 20 ms"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("the rig stopped reading its serial line"), std::string::npos) << output;
  // It stopped by itself: nothing had to be killed.
  EXPECT_EQ(output.find("did not stop; killing it"), std::string::npos) << output;
  EXPECT_LT(took_s, 30.0) << output;  // 8 s of run at most, and the start
}

// The 1 kHz design with its LQR gain negated: it drives the magnet away and saturates.
std::filesystem::path wrong_design(const TempDir& dir) {
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  auto wrong = read_json(design);
  for (auto& row : wrong["lqr_gain"])
    for (auto& gain : row) gain = -gain.get<double>();
  const auto file = dir.path("wrong.design.json");
  std::ofstream out(file);
  out << wrong.dump();
  return file;
}

// Issue 12, row 14: a controller that cannot hold the magnet (here: its LQR gain negated, so it
// drives the magnet away and saturates) is a loss of control. The bridge zeroes the duties
// and ends the run FAILED with the reason and the time — never a "complete" run that dropped
// the magnet. The figure is the bridge's (loss declared → zeros written); the emulator
// confirms the zeros reached the rig before its 1 s watchdog. The other detectors are off: the
// field band sees this magnet go before the saturation does (loss_detectors_test.cpp; its own
// test below), and a loaded machine can miss deadlines.
TEST(Rig, AControllerPinnedAtTheDutyLimitIsALossOfControlZeroedAndFailed) {
  TempDir dir;
  const auto wrong = wrong_design(dir);
  Emulator emulator(dir);
  const auto rig = emulated_variant(dir, emulator.link(), wrong, 4.0,
                                    {{"field_band_t", "0"}, {"latency_tolerance_s", "0"}});
  const auto run =
      run_command({bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(65)),
                   "--summary-json", dir.path("rig.json").string()},
                  seconds(120));
  const auto report = emulator.stop();
  const std::string output = run.out + run.err;
  std::cout << "the emulator's report:\n" << report.dump(2) << "\n";
  EXPECT_EQ(run.exit_code, 1) << output;
  // The summary says it failed, and why: never a "complete" run that dropped the magnet.
  const auto summary = read_json(dir.path("rig.json"));
  EXPECT_EQ(summary["status"], "failed") << summary.dump(2);
  EXPECT_NE(summary["message"].get<std::string>().find("loss of control at t = "),
            std::string::npos)
      << summary.dump(2);
  EXPECT_NE(
      summary["message"].get<std::string>().find("; detector saturation): the controller held"),
      std::string::npos)
      << summary.dump(2);
  EXPECT_NE(output.find("run failed: process 'bridge' failed"), std::string::npos) << output;
  const auto at_s = number_after(run, "loss of control at t = ");
  ASSERT_TRUE(at_s.has_value()) << output;
  EXPECT_GT(*at_s, 0.25);  // at least the saturation timeout into the run
  EXPECT_LT(*at_s, 4.0);
  const auto zeros_ms = number_after(run, "zero duties on the line ");
  ASSERT_TRUE(zeros_ms.has_value()) << output;
  std::cout << "loss of control at t = " << *at_s << " s; zeros on the line " << *zeros_ms
            << " ms after it was declared\n";
  EXPECT_LT(*zeros_ms, kTimeoutMs + kSlackMs) << output;  // the same bound as the timeout's
  ASSERT_TRUE(report["zero_after_commands_ms"].is_number()) << report.dump(2);
  EXPECT_LT(report["zero_after_commands_ms"].get<double>(), 1000.0) << report.dump(2);
  EXPECT_EQ(report["watchdog_trips"], 0) << report.dump(2);  // the bridge zeroed them
}

// What a loss-of-control run must show, whichever detector saw it: exit 1, the summary FAILED
// with the time, the detector's name and its reason (maglev-run prints the same), zeros on the line
// within the command timeout's bound after the loss was declared (the bridge's figure), and the
// emulator's: zeros after the last non-zero command, long before its 1 s watchdog, which never had
// to act. Returns the loss's time.
struct LossFigures {
  double at_s = 0;               // the loss, in run time
  double zeros_ms = 0;           // the bridge: declared → zeros written
  double emulator_zeros_ms = 0;  // the emulator: last non-zero packet → first zero packet
};

// On a machine too busy for real time a run can end otherwise (the rig's records late beyond
// the stall timeout): then it tested nothing of the detector, and says so.
LossFigures expect_loss_of_control(const TempDir& dir, const CommandResult& run,
                                   const nlohmann::json& report, const std::string& detector,
                                   const std::string& reason) {
  LossFigures figures;
  const std::string output = run.out + run.err;
  std::cout << "the emulator's report:\n" << report.dump(2) << "\n";
  EXPECT_EQ(run.exit_code, 1) << output;
  const auto summary = read_json(dir.path("rig.json"));
  EXPECT_EQ(summary["status"], "failed") << summary.dump(2);
  const std::string message = summary["message"].get<std::string>();
  EXPECT_NE(message.find("loss of control at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("; detector " + detector + "): " + reason), std::string::npos) << message;
  EXPECT_NE(output.find("run failed: process 'bridge' failed"), std::string::npos) << output;
  const auto at_s = number_after(run, "loss of control at t = ");
  EXPECT_TRUE(at_s.has_value()) << output;
  const auto zeros_ms = number_after(run, "zero duties on the line ");
  EXPECT_TRUE(zeros_ms.has_value()) << output;
  if (!at_s || !zeros_ms) return figures;
  figures.at_s = *at_s;
  figures.zeros_ms = *zeros_ms;
  EXPECT_LT(*zeros_ms, kTimeoutMs + kSlackMs) << output;
  EXPECT_TRUE(report["zero_after_commands_ms"].is_number()) << report.dump(2);
  if (report["zero_after_commands_ms"].is_number())
    figures.emulator_zeros_ms = report["zero_after_commands_ms"].get<double>();
  EXPECT_LT(figures.emulator_zeros_ms, 1000.0) << report.dump(2);
  EXPECT_EQ(report["watchdog_trips"], 0) << report.dump(2);  // the bridge zeroed them
  std::cout << detector << ": loss of control at t = " << figures.at_s << " s; zeros on the line "
            << figures.zeros_ms << " ms after it was declared; the emulator saw them "
            << figures.emulator_zeros_ms << " ms after the last non-zero command\n";
  return figures;
}

// Issue 12: the field readings leave what a levitated magnet produces. The negated-gain
// controller throws the magnet off its place; with the saturation check and the deadline
// check off, the field band alone must see it: zeros, FAILED with its reason and the time.
TEST(Rig, FieldReadingsOutsideTheBandAreALossOfControlZeroedAndFailed) {
  TempDir dir;
  const auto wrong = wrong_design(dir);
  Emulator emulator(dir);
  const auto rig = emulated_variant(dir, emulator.link(), wrong, 4.0,
                                    {{"saturation_timeout_s", "0"}, {"latency_tolerance_s", "0"}});
  const auto run =
      run_command({bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(71)),
                   "--summary-json", dir.path("rig.json").string()},
                  seconds(120));
  const auto report = emulator.stop();
  if (!lost_control(run) && too_busy(report)) GTEST_SKIP() << busy_message(report);
  const auto figures =
      expect_loss_of_control(dir, run, report, "field_band", "the field readings were ");
  // 50 records beyond 7.5 mT: at least 10 ms into the run; the emulated magnet is gone in
  // ≈ 0.1 s (68 ms in emulated time, loss_detectors_test.cpp), later when the run is slow.
  EXPECT_GT(figures.at_s, 0.01);
  EXPECT_LT(figures.at_s, 4.0);
}

// Issue 12: deadline misses. A latency tolerance the loop cannot meet (20 µs: the record's
// way to the controller and back alone is ≈ 60 µs at best, docs/benchmarks.md) makes every
// command late: after 50 in a row — 50 ms into the run at 1 kHz — the bridge zeroes the duties
// and fails the run, after warning (beyond 75 % of the tolerance) from the first command on.
TEST(Rig, CommandsLaterThanTheLatencyToleranceAreALossOfControlZeroedAndFailed) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  Emulator emulator(dir);
  const auto rig = emulated_variant(
      dir, emulator.link(), design, 4.0,
      {{"saturation_timeout_s", "0"}, {"field_band_t", "0"}, {"latency_tolerance_s", "0.00002"}});
  const auto run =
      run_command({bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(72)),
                   "--summary-json", dir.path("rig.json").string()},
                  seconds(120));
  const auto report = emulator.stop();
  if (!lost_control(run) && too_busy(report)) GTEST_SKIP() << busy_message(report);
  const auto figures = expect_loss_of_control(
      dir, run, report, "deadline", "50 commands in a row came later than latency_tolerance_s");
  const std::string output = run.out + run.err;
  const auto warned = output.find("the loop is close to losing the magnet");
  EXPECT_NE(warned, std::string::npos) << output;
  EXPECT_LT(warned, output.find("EVENT loss of control")) << output;  // warned first
  EXPECT_GT(figures.at_s, 0.045);  // the 50th command (step 245) at the earliest
  EXPECT_LT(figures.at_s, 1.0);
}

// Issue 12: an injected stall. The controller is stopped for ≈ 0.2 s (by hand, so that only the
// bridge sees it) and continued: the command timeout zeroes the coils after 20 ms, and when the
// controller catches up, every command of the backlog comes 0.2 s … 0 s late — the 50th in a
// row ends the run for deadline misses. The field band and the saturation are off: the magnet
// falls during the stall, and this is about the deadlines.
TEST(Rig, AControllerThatStallsAndCatchesUpMissesItsDeadlinesAndTheRunFails) {
  TempDir dir;
  const auto r = interrupt_controller(dir, SIGSTOP, test_domain(73), 0.2,
                                      {{"saturation_timeout_s", "0"}, {"field_band_t", "0"}});
  const std::string output = r.run.out + r.run.err;
  if (!lost_control(r.run) && too_busy(r.report)) GTEST_SKIP() << busy_message(r.report);
  EXPECT_EQ(r.run.exit_code, 1) << output;
  const auto timeout = output.find("EVENT command timeout");
  const auto loss = output.find("EVENT loss of control");
  EXPECT_NE(timeout, std::string::npos) << output;
  ASSERT_NE(loss, std::string::npos) << output;
  EXPECT_LT(timeout, loss) << output;  // the zeros of the timeout first, then the loss
  EXPECT_NE(output.find("; detector deadline): 50 commands in a row came later than", loss),
            std::string::npos)
      << output;
  const auto zeros_ms = number_after(r.run, "zero duties on the line ");
  ASSERT_TRUE(zeros_ms.has_value()) << output;
  std::cout << output.substr(loss, output.find('\n', loss) - loss) << "\n";
  std::cout << "deadline after a stall: zeros on the line " << *zeros_ms
            << " ms after the loss was declared\n";
  EXPECT_LT(*zeros_ms, kTimeoutMs + kSlackMs) << output;
  EXPECT_EQ(r.report["watchdog_trips"], 0) << r.report.dump(2);
}

// A second rig in a lab runs on its own topics: the scenario remaps the bridge and the
// controller, and the bridge reads and writes the topics its ports were bound to.
TEST(Rig, ARemappedRigRunsOnTheTopicsTheScenarioBoundItsPortsTo) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  Emulator emulator(dir);
  std::string text;
  {
    std::ifstream in(emulated_scenario(dir, emulator.link(), design, 1.5));
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (const char* name : {"name: \"bridge\"", "name: \"controller\""}) {
    const auto at = text.find(name);
    ASSERT_NE(at, std::string::npos) << name;
    text.insert(at + std::string(name).size(), " remap { from: \"maggy/\" to: \"bench2/\" }");
  }
  const auto rig = dir.write("remapped.pbtxt", text);
  const auto recording = dir.path("rig.mcap");
  const auto run = run_command({bin("maglev-run"), rig.string(), "--domain",
                                std::to_string(test_domain(66)), "--record", recording.string()},
                               seconds(120));
  const auto report = emulator.stop();
  if (run.exit_code != 0 && too_busy(report)) GTEST_SKIP() << busy_message(report);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto info =
      run_command({bin("maglev-rec"), "info", recording.string(), "--json"}, seconds(60));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  std::set<std::string> topics;
  const nlohmann::json recorded = nlohmann::json::parse(info.out);
  for (const auto& topic : recorded["topics"]) topics.insert(topic["topic"].get<std::string>());
  EXPECT_EQ(topics,
            (std::set<std::string>{"bench2/field", "bench2/pwm_applied", "bench2/pwm_command"}));
  EXPECT_EQ(report["packets"]["malformed"], 0);
}

// A shadow beside the emulated rig (issue 15): against an emulator that is the model the
// residuals are the sensors' noise (0.115 mT RMS measured); against one whose physics differ
// (polarisation −3 %, a sensor offset of 0.2 mT, coil R +10 %:
// scenarios/maggy_rig_perturbed_physics.json) they grow (0.188 mT measured), so the shadow
// sees a rig that is not its model. Both runs hold the magnet; the shadow is never reset.
TEST(Rig, AShadowBesideTheEmulatedRigSeesARigThatIsNotItsModel) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  const auto residual_rms = [&](std::vector<std::string> emulator_options, int domain) {
    Emulator emulator(dir, std::move(emulator_options));
    const auto rig =
        dir.write("shadow.pbtxt",
                  scenario_variant(source_dir() / "scenarios" / "maggy_rig_emulated_shadow.pbtxt",
                                   {{"duration_s", "2"},
                                    {"device", "\"" + emulator.link() + "\""},
                                    {"design_file", "\"" + design.string() + "\""}}));
    const auto r = run_command(
        {bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(domain)),
         "--summary-json", dir.path("shadow.json").string()},
        seconds(120));
    const auto report = emulator.stop();
    if (r.exit_code != 0 && too_busy(report)) return std::optional<double>();
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    if (r.exit_code != 0) return std::optional<double>();
    const auto summary = read_json(dir.path("shadow.json"));
    const auto& shadow = summary["metrics"]["shadow"];
    EXPECT_EQ(shadow["resets"], 0) << shadow;
    EXPECT_GT(shadow["predicted_samples"].get<std::uint64_t>(), 9000u) << shadow;
    return std::optional<double>(shadow["rms"].get<double>());
  };
  const auto model = residual_rms({}, 56);
  const auto other = residual_rms(
      {"--physics", (source_dir() / "scenarios" / "maggy_rig_perturbed_physics.json").string()},
      57);
  if (!model || !other) GTEST_SKIP() << "the machine was too busy for a real-time rig run";
  EXPECT_GT(*model, 0.09e-3);
  EXPECT_LT(*model, 0.14e-3);
  EXPECT_GT(*other, 1.3 * *model) << "model " << *model << " T, perturbed rig " << *other << " T";
}

// A shadow that dies mid-run (SIGKILL at 1 s) takes nothing with it: it changes no sample, so
// maglev-run names it and the run goes on to its end, held, its recording complete.
TEST(Rig, AShadowThatDiesMidRunLeavesTheRunAndItsRecordingWhole) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  Emulator emulator(dir);
  const auto rig =
      dir.write("shadow.pbtxt",
                scenario_variant(source_dir() / "scenarios" / "maggy_rig_emulated_shadow.pbtxt",
                                 {{"duration_s", "2.5"},
                                  {"device", "\"" + emulator.link() + "\""},
                                  {"design_file", "\"" + design.string() + "\""}}));
  const auto recording = dir.path("rig.mcap");
  bool killed = false;
  const auto r =
      run_command({bin("maglev-run"), rig.string(), "--domain", std::to_string(test_domain(68)),
                   "--record", recording.string(), "--summary-json", dir.path("s.json").string()},
                  seconds(120), [&](int, double elapsed) {
                    if (killed || elapsed < 1.0) return;
                    for (const int pid :
                         find_processes({"--scenario", rig.string(), "--participant", "shadow"}))
                      killed = kill(pid, SIGKILL) == 0;
                  });
  const auto report = emulator.stop();
  if (r.exit_code != 0 && too_busy(report)) GTEST_SKIP() << busy_message(report);
  ASSERT_TRUE(killed) << r.out << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string output = r.out + r.err;
  EXPECT_NE(output.find("maglev-run: observer shadow ended (killed by signal 9"), std::string::npos)
      << output;
  EXPECT_NE(output.find("observer shadow left the run"), std::string::npos) << output;
  const auto summary = read_json(dir.path("s.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_TRUE(summary["dropped_observers"].contains("shadow")) << summary.dump(2);
  EXPECT_FALSE(summary["metrics"].contains("shadow")) << summary["metrics"].dump(2);
  const auto info =
      run_command({bin("maglev-rec"), "info", recording.string(), "--json"}, seconds(60));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json recorded = nlohmann::json::parse(info.out);
  EXPECT_TRUE(recorded["complete"].get<bool>()) << info.out;
  std::uint64_t field_samples = 0;
  for (const auto& topic : recorded["topics"])
    if (topic["topic"] == "maggy/field") field_samples = topic["messages"].get<std::uint64_t>();
  EXPECT_EQ(field_samples, 12500u) << info.out;
}

// The walk-through of README "Model against rig": a shadowed run against an emulator whose
// physics differ from the model is recorded, maglev-calibrate fits polarisation, coil
// resistance and sensor 1's Bz offset to it (each within 4 standard errors of the emulator's
// truth), writes the fitted shadow scenario, and the re-run with it has lower residuals
// (measured by hand: 0.195 -> 0.115 mT RMS).
TEST(Rig, CalibrationFromAnEmulatedRunLowersTheShadowsResiduals) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  const std::vector<std::string> perturbed = {
      "--physics", (source_dir() / "scenarios" / "maggy_rig_perturbed_physics.json").string()};
  const auto shadow_run = [&](const std::filesystem::path& scenario, int domain,
                              std::vector<std::string> extra) {
    Emulator emulator(dir, perturbed);
    const auto rig = dir.write(
        "run.pbtxt", scenario_variant(scenario, {{"duration_s", "2"},
                                                 {"device", "\"" + emulator.link() + "\""},
                                                 {"design_file", "\"" + design.string() + "\""}}));
    std::vector<std::string> argv = {bin("maglev-run"), rig.string(),
                                     "--domain",        std::to_string(test_domain(domain)),
                                     "--summary-json",  dir.path("s.json").string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const auto r = run_command(argv, seconds(120));
    const auto report = emulator.stop();
    if (r.exit_code != 0 && too_busy(report)) return std::optional<double>();
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    if (r.exit_code != 0) return std::optional<double>();
    return std::optional<double>(
        read_json(dir.path("s.json"))["metrics"]["shadow"]["rms"].get<double>());
  };
  const auto recording = dir.path("rig.mcap");
  const auto before = shadow_run(source_dir() / "scenarios" / "maggy_rig_emulated_shadow.pbtxt", 58,
                                 {"--record", recording.string()});
  if (!before) GTEST_SKIP() << "the machine was too busy for a real-time rig run";
  const auto fitted = dir.path("fitted.pbtxt");
  const auto c = run_command(
      {bin("maglev-calibrate"), recording.string(), "--fit", "polarisation,coil_r,offset1_z",
       "--out-scenario", fitted.string(), "--json", dir.path("fit.json").string()},
      seconds(120));
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  const auto fit = read_json(dir.path("fit.json"));
  const auto expect_within = [&](const char* name, double truth) {
    const auto& p = fit["parameters"][name];
    EXPECT_NEAR(p["value"].get<double>(), truth, 4 * p["standard_error"].get<double>()) << p;
  };
  expect_within("polarisation", 0.97);
  expect_within("coil_r", 4.4);
  expect_within("offset1_z", 2e-4);
  EXPECT_LT(fit["rms_after_t"].get<double>(), fit["rms_before_t"].get<double>());
  const auto after = shadow_run(fitted, 59, {});
  if (!after) GTEST_SKIP() << "the machine was too busy for a real-time rig run";
  EXPECT_LT(*after, 0.75 * *before) << "before " << *before << " T, after " << *after << " T";
}

// The identification run rehearsed (README "Model against rig"): against an emulator whose
// coils differ from the model too (L +15 %, radius factor 1.05:
// scenarios/maggy_rig_perturbed_coils.json), the excitation's duty steps let maglev-calibrate
// fit L and the radius factor beside J, R and an offset, each within 4 standard errors of the
// emulator's truth (measured by hand: 0.4, 0.4, 0.2, 0.5 and 1.1 of them), and write them into
// the fitted shadow.
TEST(Rig, AnIdentificationRunOnTheEmulatorGivesTheCoilsInductanceAndRadiusFactor) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  Emulator emulator(
      dir, {"--physics", (source_dir() / "scenarios" / "maggy_rig_perturbed_coils.json").string()});
  const auto rig =
      dir.write("excitation.pbtxt",
                scenario_variant(source_dir() / "scenarios" / "maggy_rig_emulated_excitation.pbtxt",
                                 {{"device", "\"" + emulator.link() + "\""},
                                  {"design_file", "\"" + design.string() + "\""}}));
  const auto recording = dir.path("excitation.mcap");
  const auto r = run_command({bin("maglev-run"), rig.string(), "--domain",
                              std::to_string(test_domain(67)), "--record", recording.string()},
                             seconds(120));
  const auto report = emulator.stop();
  if (r.exit_code != 0 && too_busy(report)) GTEST_SKIP() << busy_message(report);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto fitted = dir.path("fitted.pbtxt");
  const auto c =
      run_command({bin("maglev-calibrate"), recording.string(), "--model",
                   (source_dir() / "scenarios" / "maggy_rig_emulated_shadow.pbtxt").string(),
                   "--fit", "polarisation,coil_r,coil_l,radius_factor,offset1_z", "--out-scenario",
                   fitted.string(), "--json", dir.path("fit.json").string()},
                  seconds(120));
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  const auto fit = read_json(dir.path("fit.json"));
  for (const auto& [name, truth] :
       std::vector<std::pair<std::string, double>>{{"polarisation", 0.97},
                                                   {"coil_r", 4.4},
                                                   {"coil_l", 7.5e-3},
                                                   {"radius_factor", 1.05},
                                                   {"offset1_z", 2e-4}}) {
    const auto& p = fit["parameters"][name];
    EXPECT_NEAR(p["value"].get<double>(), truth, 4 * p["standard_error"].get<double>())
        << name << " " << p;
  }
  EXPECT_LT(fit["rms_after_t"].get<double>(), fit["rms_before_t"].get<double>());
  std::ifstream in(fitted);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The fitted values, as fitted, in the shadow's fields. (Not a fixed prefix: how close a
  // fit comes is its standard error's business, checked above; CI's runs gave L 6.95-8.02 mH
  // with errors to match.)
  const auto written = [&](const std::string& field) {
    const auto at = text.find(field + ": ");
    EXPECT_NE(at, std::string::npos) << field << "\n" << text;
    return at == std::string::npos ? std::nan("") : std::stod(text.substr(at + field.size() + 2));
  };
  EXPECT_DOUBLE_EQ(written("solenoid_radius_factor"),
                   fit["parameters"]["radius_factor"]["value"].get<double>());
  EXPECT_DOUBLE_EQ(written("inductance_h"), fit["parameters"]["coil_l"]["value"].get<double>());
}

// Offsets apart from J (README "Model against rig"): against an emulator whose every sensor
// has an offset (scenarios/maggy_rig_perturbed_sensors.json), a run with the magnet off the rig
// under an open-loop excitation gives the nine offsets, the radius factor and the coils' R and
// L; a hover run fitted with them in the model then gives J, which the hover run alone loses
// among the offsets.
TEST(Rig, ARunWithoutTheMagnetGivesTheOffsetsAndThenAHoverRunGivesThePolarisation) {
  TempDir dir;
  const auto design = dir.path("rig.design.json");
  designed_simulation(dir, design);
  const auto physics = (source_dir() / "scenarios" / "maggy_rig_perturbed_sensors.json").string();
  const auto rig_run = [&](const char* scenario, std::vector<std::string> emulator_args, int domain,
                           const std::filesystem::path& recording) {
    emulator_args.insert(emulator_args.end(), {"--physics", physics});
    Emulator emulator(dir, emulator_args);
    const auto file =
        dir.write(std::string(scenario) + ".pbtxt",
                  scenario_variant(source_dir() / "scenarios" / (std::string(scenario) + ".pbtxt"),
                                   {{"device", "\"" + emulator.link() + "\""},
                                    {"design_file", "\"" + design.string() + "\""}}));
    const auto r =
        run_command({bin("maglev-run"), file.string(), "--domain",
                     std::to_string(test_domain(domain)), "--record", recording.string()},
                    seconds(120));
    const auto report = emulator.stop();
    if (r.exit_code != 0 && too_busy(report)) return false;
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return r.exit_code == 0;
  };
  const auto calibrate = [&](const std::filesystem::path& recording, const std::string& model,
                             const char* fit, const std::filesystem::path& out) {
    const auto json = dir.path(out.stem().string() + ".json");
    const auto c =
        run_command({bin("maglev-calibrate"), recording.string(), "--model", model, "--fit", fit,
                     "--out-scenario", out.string(), "--json", json.string()},
                    seconds(120));
    EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
    return read_json(json);
  };
  const auto expect_within = [](const nlohmann::json& fit, const std::string& name, double truth) {
    const auto& p = fit["parameters"][name];
    EXPECT_NEAR(p["value"].get<double>(), truth, 4 * p["standard_error"].get<double>())
        << name << " " << p;
  };

  const auto no_magnet = dir.path("no_magnet.mcap");
  if (!rig_run("maggy_rig_emulated_no_magnet", {"--no-magnet"}, 69, no_magnet))
    GTEST_SKIP() << "the machine was too busy for a real-time rig run";
  const auto shadow = (source_dir() / "scenarios" / "maggy_rig_emulated_shadow.pbtxt").string();
  const auto sensors_file = dir.path("fitted_sensors.pbtxt");
  const auto sensors =
      calibrate(no_magnet, shadow, "offsets,radius_factor,coil_r,coil_l", sensors_file);
  const double offsets[3][3] = {{1e-4, -2e-4, 2e-4}, {3e-4, 0.0, -1.5e-4}, {0.0, 2.5e-4, 1e-4}};
  for (int s = 0; s < 3; ++s)
    for (int axis = 0; axis < 3; ++axis)
      expect_within(sensors, "offset" + std::to_string(s + 1) + "_" + "xyz"[axis],
                    offsets[s][axis]);
  expect_within(sensors, "radius_factor", 1.05);
  expect_within(sensors, "coil_r", 4.4);
  expect_within(sensors, "coil_l", 7.5e-3);
  // The polarisation is not in a run without the magnet; and a rig run's own scenario has no
  // model to fit.
  const auto refused = run_command(
      {bin("maglev-calibrate"), no_magnet.string(), "--model", shadow, "--fit", "polarisation"},
      seconds(60));
  EXPECT_EQ(refused.exit_code, 4) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("without the magnet"), std::string::npos) << refused.err;
  const auto no_model =
      run_command({bin("maglev-calibrate"), no_magnet.string(), "--fit", "offsets"}, seconds(60));
  EXPECT_EQ(no_model.exit_code, 4);
  EXPECT_NE(no_model.err.find("name one with --model"), std::string::npos) << no_model.err;

  const auto hover = dir.path("hover.mcap");
  if (!rig_run("maggy_rig_emulated_excitation", {}, 70, hover))
    GTEST_SKIP() << "the machine was too busy for a real-time rig run";
  const auto j = calibrate(hover, sensors_file.string(), "polarisation", dir.path("fitted.pbtxt"));
  expect_within(j, "polarisation", 0.97);
  EXPECT_LT(j["parameters"]["polarisation"]["standard_error"].get<double>(), 0.01);
}

}  // namespace
}  // namespace maglev::testing
