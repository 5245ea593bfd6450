// End-to-end tests of the lockstep backbone: real processes, real DDS participants.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "maglev/launcher/child_process.hpp"
#include "process_runner.hpp"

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

std::string short_damped(const TempDir& dir, const std::string& duration = "0.3") {
  return dir
      .write("damped.pbtxt",
             scenario_variant(scenario("bogie_damped.pbtxt"), {{"duration_s", duration}}))
      .string();
}

TEST(Lockstep, DistributedRunCompletesWithTheExpectedSteps) {
  TempDir dir;
  const auto file = short_damped(dir);
  const auto summary = dir.path("summary.json");
  const auto r = run_command(run_argv(file, test_domain(0), {"--summary-json", summary.string()}),
                             seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = read_json(summary);
  EXPECT_EQ(s["steps"], 3000);
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 0.3, 1e-12);
  EXPECT_GT(s["steps_per_s"].get<double>(), 0.0);
  EXPECT_EQ(s["digest"].get<std::string>().size(), 16u);
  // Multi-rate: plant and amplifier every 0.1 ms step, sensors and controller every 1 ms.
  EXPECT_EQ(s["participants"]["plant"]["samples"], 3000);
  EXPECT_EQ(s["participants"]["amplifier"]["samples"], 3000);
  EXPECT_EQ(s["participants"]["sensors"]["samples"], 300);
  EXPECT_EQ(s["participants"]["controller"]["samples"], 300);
  EXPECT_TRUE(s["metrics"].contains("bogie"));
  EXPECT_TRUE(s["metrics"].contains("coils"));
  EXPECT_NE(r.out.find("digest " + s["digest"].get<std::string>()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("settling"), std::string::npos) << r.out;
}

TEST(Lockstep, SameScenarioSameDigestWhateverTheLoad) {
  TempDir dir;
  const auto file = short_damped(dir);
  const auto quiet = run_command(
      run_argv(file, test_domain(1), {"--summary-json", dir.path("a.json").string()}), seconds(60));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  // Again with both cores saturated by busy loops: scheduling changes, samples must not.
  const auto loaded = run_command(
      {"/bin/sh", "-c",
       "(while :; do :; done) & a=$!; (while :; do :; done) & b=$!; \"$0\" \"$@\"; rc=$?; "
       "kill $a $b; exit $rc",
       run_argv(file, test_domain(2))[0], file, "--domain", std::to_string(test_domain(2)),
       "--summary-json", dir.path("b.json").string()},
      seconds(120));
  ASSERT_EQ(loaded.exit_code, 0) << loaded.err;
  const auto a = read_json(dir.path("a.json"));
  const auto b = read_json(dir.path("b.json"));
  EXPECT_EQ(a["digest"], b["digest"]);
  EXPECT_EQ(a["participants"], b["participants"]);
  // The digest does see a change: another seed gives other sensor noise.
  const auto reseeded = dir.write(
      "reseeded.pbtxt",
      scenario_variant(scenario("bogie_damped.pbtxt"), {{"duration_s", "0.3"}, {"seed", "2"}}));
  const auto other =
      run_command(run_argv(reseeded, test_domain(3),
                           {"--fused", "--summary-json", dir.path("c.json").string()}),
                  seconds(60));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(read_json(dir.path("c.json"))["digest"], a["digest"]);
}

TEST(Lockstep, FusedRunEqualsDistributedRun) {
  TempDir dir;
  for (const char* name : {"bogie_damped.pbtxt", "bogie_passive.pbtxt", "bogie_step2.pbtxt"}) {
    const auto file = dir.write(name, scenario_variant(scenario(name), {{"duration_s", "1.2"}}));
    const auto distributed =
        run_command(run_argv(file, test_domain(4), {"--summary-json", dir.path("d.json").string()}),
                    seconds(90));
    ASSERT_EQ(distributed.exit_code, 0) << name << distributed.err;
    const auto fused = run_command(
        run_argv(file, test_domain(4), {"--fused", "--summary-json", dir.path("f.json").string()}),
        seconds(60));
    ASSERT_EQ(fused.exit_code, 0) << name << fused.err;
    const auto d = read_json(dir.path("d.json"));
    const auto f = read_json(dir.path("f.json"));
    EXPECT_EQ(d["digest"], f["digest"]) << name;
    EXPECT_EQ(d["participants"], f["participants"]) << name;
    EXPECT_EQ(d["metrics"], f["metrics"]) << name;
    EXPECT_EQ(f["mode"], "fused");
  }
}

// --cpus (a rig PC's spare cores) reaches the named process only and changes no sample; a CPU
// the host lacks is refused by that process, saying so.
TEST(Lockstep, APinnedProcessRunsTheSameRun) {
  TempDir dir;
  const auto file = short_damped(dir);
  const auto printed = run_command(
      run_argv(file, test_domain(50), {"--cpus", "controller=0", "--print-commands"}), seconds(30));
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  std::istringstream lines(printed.out);
  int pinned = 0;
  for (std::string line; std::getline(lines, line);)
    if (line.find("--cpus 0") != std::string::npos) {
      ++pinned;
      EXPECT_NE(line.find("--participant controller"), std::string::npos) << line;
    }
  EXPECT_EQ(pinned, 1) << printed.out;

  const auto apart =
      run_command(run_argv(file, test_domain(50), {"--summary-json", dir.path("a.json").string()}),
                  seconds(60));
  ASSERT_EQ(apart.exit_code, 0) << apart.err;
  const auto pinned_run = run_command(run_argv(file, test_domain(50),
                                               {"--cpus", "controller=0", "--cpus", "plant=0-1",
                                                "--summary-json", dir.path("p.json").string()}),
                                      seconds(60));
  ASSERT_EQ(pinned_run.exit_code, 0) << pinned_run.err;
  EXPECT_EQ(read_json(dir.path("p.json"))["digest"], read_json(dir.path("a.json"))["digest"]);

  // The process refuses a CPU this host lacks before it joins anything (exit 4, usage).
  const auto missing = run_command({(bin_dir() / "maglev-controller").string(), "--scenario", file,
                                    "--participant", "controller", "--cpus", "1000"},
                                   seconds(30));
  EXPECT_EQ(missing.exit_code, 4) << missing.err;
  EXPECT_NE(missing.err.find("--cpus: the kernel refused the CPU set"), std::string::npos)
      << missing.err;
  const auto unknown =
      run_command(run_argv(file, test_domain(50), {"--cpus", "nobody=0"}), seconds(30));
  EXPECT_EQ(unknown.exit_code, 4);
  EXPECT_NE(unknown.err.find("no participant process 'nobody'"), std::string::npos) << unknown.err;
}

// A declared compute delay lets the controller publish step k's command before step k's
// readings (lookahead): the same samples distributed as fused.
TEST(Lockstep, AComputeDelayRunsAheadWithTheSameSamples) {
  TempDir dir;
  std::string text = scenario_variant(source_dir() / "bench/scenarios/bogie_lockstep_1ms.pbtxt",
                                      {{"duration_s", "0.5"}});
  const auto at = text.find("  bogie_controller {\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 21, "    compute_delay_samples: 1\n");
  const auto file = dir.write("delayed.pbtxt", text);
  const auto r =
      run_command(run_argv(file, test_domain(53), {"--summary-json", dir.path("d.json").string()}),
                  seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_json(dir.path("d.json"))["digest"], fused_digest(file, dir));
}

// Data-sharing delivery (opt-in, docs/architecture.md "Data-sharing"): the same samples, every
// process ends (Fast DDS 2.9.1 could hang a data-sharing reader's deletion), and no pool file is
// left behind; with UDP only it is refused before anything starts.
TEST(Lockstep, DataSharingDeliveryGivesTheSameSamplesAndEveryProcessEnds) {
  TempDir dir;
  const auto file = short_damped(dir, "0.5");
  const auto pools = [] {
    std::size_t n = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/shm"))
      n += entry.path().filename().string().rfind("fast_datasharing_", 0) == 0 ? 1 : 0;
    return n;
  };
  const std::size_t before = pools();
  for (int round = 0; round < 3; ++round) {
    const auto r =
        run_command(run_argv(file, test_domain(75),
                             {"--data-sharing", "--summary-json", dir.path("d.json").string()}),
                    seconds(60));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_json(dir.path("d.json"))["digest"], fused_digest(file, dir)) << round;
  }
  EXPECT_EQ(pools(), before);
  const auto refused =
      run_command(run_argv(file, test_domain(75), {"--data-sharing", "--udp-only"}), seconds(30));
  EXPECT_EQ(refused.exit_code, 4);
  EXPECT_NE(refused.err.find("data-sharing with UDP only"), std::string::npos) << refused.err;
}

TEST(Lockstep, BadScenarioFailsBeforeAnyProcessStarts) {
  TempDir dir;
  const auto bad = dir.write("bad.pbtxt", scenario_variant(scenario("bogie_damped.pbtxt"),
                                                           {{"force_per_amp_n_per_a", "-40"}}));
  const auto r = run_command(run_argv(bad, test_domain(5)), seconds(30));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("bad.pbtxt:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bogie_plant.coils.force_per_amp_n_per_a"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got -40"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[plant]"), std::string::npos) << "a process was started:\n" << r.err;
  EXPECT_EQ(r.err.find("[clock]"), std::string::npos) << r.err;
}

TEST(Lockstep, AParticipantThatNeverStartsIsNamed) {
  TempDir dir;
  const auto file = short_damped(dir);
  const auto r = run_command(
      run_argv(file, test_domain(6), {"--skip", "sensors", "--ready-timeout", "2"}), seconds(60));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("never started: sensors"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("never started: plant"), std::string::npos) << r.err;
}

// Issue 12 row 15: a foreign reader of a run's topic (a monitor, a viewer, here a recorder the
// scenario does not have) must not stand in for the scenario's own consumer.
TEST(Lockstep, AForeignReaderDoesNotCountAsTheConsumer) {
  TempDir dir;
  const auto file = short_damped(dir);
  const auto foreign = dir.write("foreign.pbtxt", scenario_variant(file, {}) + "record { path: \"" +
                                                      dir.path("foreign.mcap").string() +
                                                      "\" transport: PER_TOPIC }\n");
  const int domain = test_domain(11);
  const std::vector<std::string> session = {"--session", "foreign"};
  // It reads every data topic of the run, bogie/truth included, from before the run starts.
  launcher::ChildProcess reader(
      "foreign",
      {(bin_dir() / "maglev-recorder").string(), "--scenario", foreign.string(), "--participant",
       "recorder", "--domain", std::to_string(domain), "--session", "foreign"});
  auto argv = run_argv(file, domain, {"--skip", "sensors", "--ready-timeout", "3"});
  argv.insert(argv.end(), session.begin(), session.end());
  const auto r = run_command(argv, seconds(60));
  reader.send_signal(SIGINT);  // a clean exit: no shared-memory segments left behind
  for (int i = 0; i < 100 && reader.running(); ++i) {
    int status = 0;
    if (waitpid(reader.pid(), &status, WNOHANG) == reader.pid()) reader.set_exited(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("plant (waiting for readers of bogie/truth 0/1 (sensors))"),
            std::string::npos)
      << r.err;
}

TEST(Lockstep, AParticipantThatDiesIsNamed) {
  TempDir dir;
  const auto file = short_damped(dir, "60");
  const int domain = test_domain(7);
  bool killed = false;
  const auto r = run_command(run_argv(file, domain), seconds(60), [&](int, double elapsed) {
    if (killed || elapsed < 2.0) return;
    const auto pids = find_processes({"--participant", "controller", std::to_string(domain)});
    if (pids.empty()) return;
    kill(pids.front(), SIGKILL);
    killed = true;
  });
  ASSERT_TRUE(killed);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("process 'controller' failed (killed by signal 9"), std::string::npos)
      << r.err;
  EXPECT_TRUE(find_processes({std::to_string(domain), "--qos"}).empty()) << "processes left behind";
}

// DIR/bin: the build's programs, linked, but for `program`, which the caller writes (a
// wrapper). maglev-run finds the others beside its own resolved path: it is a copy, not a link.
std::filesystem::path bin_with_a_wrapper_slot(const TempDir& dir, const std::string& program) {
  const auto bin = dir.path("bin");
  std::filesystem::create_directory(bin);
  for (const auto& entry : std::filesystem::directory_iterator(bin_dir()))
    std::filesystem::create_symlink(entry.path(), bin / entry.path().filename());
  std::filesystem::remove(bin / "maglev-run");
  std::filesystem::copy_file(bin_dir() / "maglev-run", bin / "maglev-run");
  std::filesystem::remove(bin / program);
  return bin;
}

// A process that hangs in its teardown after a run that ended well (seen once in CI: a run
// complete, then maglev-run waiting for ever) is named with its threads and killed, and the
// run, whose results are all in, succeeds. The stand-in: maglev-sensors behind a wrapper that
// runs it and then waits, deaf to SIGTERM, in a bin directory of its own.
TEST(Lockstep, AProcessThatHangsAfterTheRunIsNamedAndKilled) {
  TempDir dir;
  const auto bin = bin_with_a_wrapper_slot(dir, "maglev-sensors");
  const auto wrapper = dir.write("bin/maglev-sensors",
                                 "#!/usr/bin/env python3\n"
                                 "import os, signal, subprocess, sys, time\n"
                                 "env = dict(os.environ, MAGLEV_LAUNCHER_PID=str(os.getpid()))\n"
                                 "subprocess.call(['" +
                                     (bin_dir() / "maglev-sensors").string() +
                                     "'] + sys.argv[1:], env=env)\n"
                                     "signal.signal(signal.SIGTERM, signal.SIG_IGN)\n"
                                     "signal.signal(signal.SIGINT, signal.SIG_IGN)\n"
                                     "time.sleep(600)\n");
  std::filesystem::permissions(wrapper, std::filesystem::perms::owner_all);
  const auto file = short_damped(dir);
  const int domain = test_domain(54);
  const auto started = std::chrono::steady_clock::now();
  const auto r =
      run_command({(bin / "maglev-run").string(), file, "--domain", std::to_string(domain),
                   "--summary-json", dir.path("s.json").string()},
                  seconds(90));
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_FALSE(r.timed_out) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string all = r.out + r.err;
  EXPECT_NE(all.find("maglev-run: sensors has not exited 15 s after the run ended (its threads: "),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("killing it. The run's results are complete"), std::string::npos) << all;
  EXPECT_LT(took, 60.0);
  const auto s = read_json(dir.path("s.json"));
  EXPECT_EQ(s["participants"]["sensors"]["samples"], 300);
  EXPECT_TRUE(find_processes({std::to_string(domain), "--qos"}).empty()) << "processes left behind";
}

// The clock's result is written while it is still on the bus, before its DDS teardown: in CI
// (2026-12-24) a clock hung in that teardown after "run complete", and its result, then
// written after it, was lost with the run. The wrapper hands the clock a FIFO for its result,
// stops it the moment it opens it, and counts its threads: Fast DDS's are still there.
TEST(Lockstep, TheClocksResultIsWrittenBeforeItsDdsTeardown) {
  TempDir dir;
  const auto bin = bin_with_a_wrapper_slot(dir, "maglev-clock");
  const auto threads_file = dir.path("clock_threads");
  const auto wrapper =
      dir.write("bin/maglev-clock",
                "#!/usr/bin/env python3\n"
                "import os, shutil, signal, subprocess, sys\n"
                "args = sys.argv[1:]\n"
                "at = args.index('--result-json') + 1\n"
                "result = args[at]\n"
                "args[at] = result + '.fifo'\n"
                "os.mkfifo(args[at])\n"
                "env = dict(os.environ, MAGLEV_LAUNCHER_PID=str(os.getpid()))\n"
                "clock = subprocess.Popen(['" +
                    (bin_dir() / "maglev-clock").string() +
                    "'] + args, env=env)\n"
                    "fifo = os.open(args[at], os.O_RDONLY)\n"
                    "os.kill(clock.pid, signal.SIGSTOP)\n"
                    "threads = len(os.listdir('/proc/%d/task' % clock.pid))\n"
                    "os.kill(clock.pid, signal.SIGCONT)\n"
                    "open('" +
                    threads_file.string() +
                    "', 'w').write(str(threads))\n"
                    "with os.fdopen(fifo, 'rb') as src, open(result, 'wb') as dst:\n"
                    "  shutil.copyfileobj(src, dst)\n"
                    "os.remove(args[at])\n"
                    "sys.exit(clock.wait())\n");
  std::filesystem::permissions(wrapper, std::filesystem::perms::owner_all);
  const auto file = short_damped(dir);
  const auto r =
      run_command({(bin / "maglev-run").string(), file, "--domain", std::to_string(test_domain(76)),
                   "--summary-json", dir.path("s.json").string()},
                  seconds(90));
  ASSERT_FALSE(r.timed_out) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_json(dir.path("s.json"))["participants"]["sensors"]["samples"], 300);
  // Alone, after its teardown, the clock has one thread; Fast DDS runs several of its own.
  std::ifstream threads(threads_file);
  int count = 0;
  ASSERT_TRUE(threads >> count) << "the wrapper did not see the clock write its result";
  EXPECT_GT(count, 3) << "threads when the result was written";
}

TEST(Lockstep, AModelErrorStopsTheRunAndIsNamed) {
  TempDir dir;
  // 20 kN down for 0.1 s drives the bogie onto the rail.
  const auto file = dir.write("crash.pbtxt",
                              scenario_variant(scenario("bogie_damped.pbtxt"),
                                               {{"duration_s", "1.3"}, {"amplitude", "-20000.0"}}));
  const auto r = run_command(run_argv(file, test_domain(8)), seconds(60));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("process 'plant' failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("touched the rail"), std::string::npos) << r.err;
  // The fused run says the same, writes its summary, and closes its recording saying why.
  const auto fused = run_command(run_argv(file, test_domain(8),
                                          {"--fused", "--summary-json", dir.path("f.json").string(),
                                           "--record", dir.path("f.mcap").string()}),
                                 seconds(60));
  EXPECT_EQ(fused.exit_code, 1) << fused.err;
  const auto summary = read_json(dir.path("f.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["failed_participant"], "plant");
  EXPECT_NE(summary["message"].get<std::string>().find("touched the rail"), std::string::npos);
  const auto info = run_command(
      {(bin_dir() / "maglev-rec").string(), "info", dir.path("f.mcap").string(), "--json"},
      seconds(30));
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(
      nlohmann::json::parse(info.out)["end"]["reason"].get<std::string>().find("'plant' failed"),
      std::string::npos);
}

TEST(Lockstep, InterruptStopsEveryProcessCleanly) {
  TempDir dir;
  const auto file = short_damped(dir, "60");
  const int domain = test_domain(9);
  bool interrupted = false;
  double interrupted_at = 0;
  const auto r = run_command(run_argv(file, domain), seconds(60), [&](int pid, double elapsed) {
    if (!interrupted && elapsed > 2.5) {
      kill(pid, SIGINT);
      interrupted = true;
      interrupted_at = elapsed;
    }
  });
  ASSERT_TRUE(interrupted);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_EQ(r.err.find("did not stop; killing it"), std::string::npos) << r.err;
  EXPECT_TRUE(find_processes({std::to_string(domain), "--qos"}).empty()) << "processes left behind";
}

TEST(Lockstep, PrintedCommandsRunTheScenarioByHand) {
  TempDir dir;
  const auto file = short_damped(dir);
  const int domain = test_domain(10);
  const auto printed = run_command(run_argv(file, domain, {"--print-commands"}), seconds(30));
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  std::vector<std::string> lines;
  std::stringstream split(printed.out);
  for (std::string line; std::getline(split, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u) << printed.out;  // four participants and the clock
  EXPECT_NE(lines.back().find("maglev-clock"), std::string::npos);
  // Start them all as a user would, from a shell, and wait for the clock.
  std::string script;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) script += lines[i] + " & ";
  script += lines.back() + " --result-json " + dir.path("result.json").string() +
            "; rc=$?; wait; exit $rc";
  const auto r = run_command({"/bin/sh", "-c", script}, seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = read_json(dir.path("result.json"));
  EXPECT_EQ(result["status"], "ok");
  const auto fused = run_command(
      run_argv(file, domain, {"--fused", "--summary-json", dir.path("f.json").string()}),
      seconds(60));
  ASSERT_EQ(fused.exit_code, 0);
  EXPECT_EQ(result["digest"], read_json(dir.path("f.json"))["digest"]);
}

}  // namespace
}  // namespace maglev::testing
