// Faults in a distributed run (issue 12, "Detection and policy"): a participant, the recorder
// or the clock killed or stopped, under maglev-run and started by hand. Whoever failed is named
// (in maglev-run's verdict and in the recording's end record), every other process exits with
// its documented code, and nobody is left behind. No timing thresholds: the bench
// (bench/faults/fault_matrix.py) measures how fast.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "maglev/launcher/child_process.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/shm_janitor.hpp"
#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using runtime::ExitCode;
using std::chrono::seconds;

// A recorded bogie_damped run long enough (60 s of simulated time) to be signalled mid-run.
std::filesystem::path long_recorded_run(const TempDir& dir) {
  std::string text =
      scenario_variant(source_dir() / "scenarios" / "bogie_damped.pbtxt", {{"duration_s", "60"}});
  text += "record { path: \"" + dir.path("run.mcap").string() + "\" }\n";
  return dir.write("long.pbtxt", text);
}

std::string end_reason(const std::filesystem::path& recording) {
  const auto info = run_command(
      {(bin_dir() / "maglev-rec").string(), "info", recording.string(), "--json"}, seconds(30));
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  if (info.exit_code != 0) return "";
  return nlohmann::json::parse(info.out)["end"].value("reason", "");
}

// Who to signal: a participant by name, or the clock.
std::vector<int> pids_of(const std::string& who, int domain) {
  if (who == "clock")
    return find_processes({(bin_dir() / "maglev-clock").string(), std::to_string(domain)});
  return find_processes({"--participant", who, std::to_string(domain)});
}

// maglev-run; `who` gets `signal` two seconds into the run.
CommandResult supervised_run_with(const std::filesystem::path& file, int domain,
                                  const std::string& who, int signal) {
  bool sent = false;
  const auto r = run_command(
      {(bin_dir() / "maglev-run").string(), file.string(), "--domain", std::to_string(domain)},
      seconds(90), [&](int, double elapsed) {
        if (sent || elapsed < 2.0) return;
        const auto pids = pids_of(who, domain);
        if (pids.empty()) return;
        kill(pids.front(), signal);
        sent = true;
      });
  EXPECT_TRUE(sent);
  return r;
}

TEST(Fault, AKilledParticipantIsNamedByMaglevRunAndInTheRecordingsEnd) {
  TempDir dir;
  const int domain = test_domain(40);
  const auto r = supervised_run_with(long_recorded_run(dir), domain, "plant", SIGKILL);
  EXPECT_EQ(r.exit_code, ExitCode::kExitFailed) << r.err;
  EXPECT_NE(r.err.find("process 'plant' failed (killed by signal 9"), std::string::npos) << r.err;
  // The clock heard it from maglev-run and aborted the run naming it: that is what the
  // recorder closed its file with (before: the first neighbour stopped by SIGTERM).
  const std::string reason = end_reason(dir.path("run.mcap"));
  EXPECT_NE(reason.find("participant 'plant' killed by signal 9"), std::string::npos) << reason;
  EXPECT_EQ(r.err.find("did not stop; killing it"), std::string::npos) << r.err;
  EXPECT_TRUE(find_processes({std::to_string(domain), "--qos"}).empty()) << "processes left behind";
}

TEST(Fault, AStoppedParticipantIsNamedAndEveryProcessEnds) {
  TempDir dir;
  const int domain = test_domain(41);
  const auto r = supervised_run_with(long_recorded_run(dir), domain, "sensors", SIGSTOP);
  EXPECT_EQ(r.exit_code, ExitCode::kExitFailed) << r.err;
  EXPECT_NE(r.err.find("process 'sensors' failed (stopped by signal 19"), std::string::npos)
      << r.err;
  const std::string reason = end_reason(dir.path("run.mcap"));
  EXPECT_NE(reason.find("participant 'sensors' stopped by signal 19"), std::string::npos) << reason;
  // maglev-run resumed it to hear the abort and exit: no need for the grace period's kill.
  EXPECT_EQ(r.err.find("did not stop; killing it"), std::string::npos) << r.err;
  EXPECT_TRUE(find_processes({std::to_string(domain), "--qos"}).empty()) << "processes left behind";
}

TEST(Fault, AKilledClockIsNamedInTheRecordingsEnd) {
  TempDir dir;
  const int domain = test_domain(42);
  const auto r = supervised_run_with(long_recorded_run(dir), domain, "clock", SIGKILL);
  EXPECT_EQ(r.exit_code, ExitCode::kExitFailed) << r.err;
  EXPECT_NE(r.err.find("the clock ended the run (killed by signal 9"), std::string::npos) << r.err;
  const std::string reason = end_reason(dir.path("run.mcap"));
  EXPECT_NE(reason.find("lost the clock: killed by signal 9"), std::string::npos) << reason;
  EXPECT_EQ(r.err.find("did not stop; killing it"), std::string::npos) << r.err;
  EXPECT_TRUE(find_processes({std::to_string(domain), "--qos"}).empty()) << "processes left behind";
}

// The printed commands, each a process of its own: nobody supervises, so the culprit is seen
// by its silence (the heartbeats) and named by the clock; the others hear the abort.
TEST(Fault, ByHandAKilledParticipantIsNamedAndTheOthersExitAborted) {
  TempDir dir;
  const auto file = long_recorded_run(dir);
  const int domain = test_domain(43);
  const auto printed = run_command({(bin_dir() / "maglev-run").string(), file.string(), "--domain",
                                    std::to_string(domain), "--print-commands"},
                                   seconds(30));
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  // What the killed controller leaves in /dev/shm, removed at the end as maglev-run would.
  const runtime::ShmJanitor janitor("/dev/shm", static_cast<std::uint32_t>(domain));
  std::map<std::string, std::unique_ptr<launcher::ChildProcess>> processes;
  std::stringstream split(printed.out);
  for (std::string line; std::getline(split, line);) {
    std::string name = "clock";
    if (const auto at = line.find(" --participant "); at != std::string::npos)
      name = line.substr(at + 15, line.find(' ', at + 15) - at - 15);
    if (name == "clock") line += " --result-json " + dir.path("result.json").string();
    // As from a shell, its output into a file (shown when the test fails).
    const std::string log = dir.path(name + ".log").string();
    processes[name] = std::make_unique<launcher::ChildProcess>(
        name, std::vector<std::string>{"/bin/sh", "-c", "exec " + line + " >" + log + " 2>&1"});
  }
  ASSERT_EQ(processes.size(), 6u) << printed.out;  // four participants, the recorder, the clock
  const auto started = std::chrono::steady_clock::now();
  bool killed = false;
  while (std::chrono::steady_clock::now() - started < seconds(90)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!killed && std::chrono::steady_clock::now() - started > seconds(3)) {
      processes["controller"]->send_signal(SIGKILL);
      killed = true;
    }
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;)
      for (auto& [name, process] : processes)
        if (process->pid() == pid) process->set_exited(status);
    bool any_running = false;
    for (const auto& [name, process] : processes) any_running |= process->running();
    if (!any_running) break;
  }
  const auto log_of = [&](const std::string& name) {
    std::ifstream in(dir.path(name + ".log"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const auto& [name, process] : processes) {
    ASSERT_FALSE(process->running()) << name << " still running\n" << log_of(name);
    if (name == "controller") {
      EXPECT_EQ(process->term_signal(), SIGKILL);
    } else if (name == "clock") {
      EXPECT_EQ(process->exit_code(), ExitCode::kExitFailed) << log_of(name);
    } else {
      EXPECT_EQ(process->exit_code(), ExitCode::kExitAborted) << name << ": " << log_of(name);
    }
  }
  std::this_thread::sleep_for(seconds(1));  // the janitor leaves files younger than 1 s
  janitor.sweep();
  const auto result = read_json(dir.path("result.json"));
  EXPECT_EQ(result["failed_participant"], "controller") << result.dump();
  const std::string reason = end_reason(dir.path("run.mcap"));
  EXPECT_NE(reason.find("participant 'controller' stopped responding"), std::string::npos)
      << reason;
}

}  // namespace
}  // namespace maglev::testing
