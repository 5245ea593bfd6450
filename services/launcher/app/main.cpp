// maglev-run: runs a scenario end to end.
//
//   maglev-run SCENARIO [--fused] [--record FILE] [--summary-json FILE] [--print-commands]
//              [--here NAME,...] [--skip NAME]... [--session S] [--domain N] [--run-id N]
//              [--qos FILE] [--transport local|lan|discovery-server|peers] [--interface NAME]...
//              [--discovery-server [ID@]ADDR[:PORT]]... [--peer ADDR[:PORT]]... [--udp-only]
//              [--security DIR] [--ready-timeout S] [--log-level LEVEL]
//              [--live [ADDR:PORT]] [--live-port-file FILE] [--live-max-rate HZ]
//
// Distributed (default): every participant and the clock run as their own OS process; their
// logs are forwarded with a [name] prefix; a progress line shows step, simulated time and
// real-time factor; the end-of-run summary goes to stdout. --fused runs the same components
// in this process without DDS (same digest). --print-commands prints each process's command
// line (to start them by hand, on other hosts too); --skip NAME leaves one out for that.
// --here NAME,... runs only those processes (participants, "clock", "discovery-server") on
// this host: one maglev-run per host, all with the same --session, make one launch.
// --live [ADDR:PORT] serves the run to Foxglove/Lichtblick and the built-in page (maglev-live,
// default 127.0.0.1:8765; port 0 picks a free one, written to --live-port-file; at most
// --live-max-rate samples per second and topic to each viewer, default 200, 0 for all).
//
// Exit codes: 0 complete; 1 a process failed (named); 3 timeout (who is missing is named);
// 4 bad usage or scenario (nothing started); 130 interrupted.

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>

#include "live_option.hpp"
#include "maglev/launcher/fused_runner.hpp"
#include "maglev/launcher/launch_plan.hpp"
#include "maglev/launcher/summary.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/runtime/run_monitor.hpp"
#include "maglev/runtime/scheduling.hpp"
#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/faults.hpp"
#include "maglev/scenario/scenario.hpp"
#include "maglev/security/access_policy.hpp"
#include "maglev/security/check.hpp"
#include "maglev_common.h"
#include "progress_line.hpp"
#include "supervisor.hpp"

namespace {

using namespace maglev;
using runtime::ExitCode;
using SteadyClock = std::chrono::steady_clock;

// maglev-run's own options, and the run options every process of the launch gets.
struct LaunchOptions {
  std::string scenario;
  bool fused = false;
  bool print_commands = false;
  std::optional<std::string> summary_json;
  std::vector<std::string> here;
  std::vector<std::string> skip;
  std::optional<double> ready_timeout;
  std::optional<std::string> ready_timeout_text;  // passed on to the clock as given
  std::optional<double> progress_interval;
  std::optional<std::string> live;
  std::optional<std::string> live_port_file;
  std::optional<double> live_max_rate;
  std::optional<std::string> live_max_rate_text;
  participant::RunOptions run;
  std::vector<std::string> cpus;         // NAME=LIST
  std::vector<std::string> rt_priority;  // NAME=P
};

// The text an option was given as (nothing when it was not).
std::optional<std::string> given_text(const CLI::Option* option) {
  if (option->count() == 0) return std::nullopt;
  return option->results().back();
}

void add_launch_options(CLI::App& app, LaunchOptions& options) {
  app.add_option("SCENARIO", options.scenario, "the scenario file (Protobuf text format)")
      ->type_name("")
      ->required();
  runtime::add_flag(app, "--fused", options.fused,
                    "the same components in this process, without DDS (the same digest)");
  app.add_option("--summary-json", options.summary_json, "write the run's summary as JSON here")
      ->type_name("FILE");
  runtime::add_flag(app, "--print-commands", options.print_commands,
                    "print every process's command line (to start them by hand) and exit");
  app.add_option("--here", options.here,
                 "run only these processes here: participants, clock, discovery-server (with "
                 "--session)")
      ->type_name("NAMES")
      ->allow_extra_args(false);
  app.add_option("--skip", options.skip, "leave this process out (to start it by hand)")
      ->type_name("NAME")
      ->allow_extra_args(false);
  app.add_option("--cpus", options.cpus,
                 "run that participant's process on these CPUs only (repeatable; a rig PC)")
      ->type_name("NAME=LIST")
      ->allow_extra_args(false)
      ->check(runtime::check_with([](const std::string& text) {
        const auto equals = text.find('=');
        if (equals == std::string::npos || equals == 0)
          throw std::invalid_argument("expected NAME=LIST, got '" + text + "'");
        runtime::parse_cpu_list(text.substr(equals + 1));
      }));
  app.add_option("--rt-priority", options.rt_priority,
                 "run that participant's process SCHED_FIFO at P (1..99; repeatable; needs "
                 "CAP_SYS_NICE)")
      ->type_name("NAME=P")
      ->allow_extra_args(false)
      ->check(runtime::check_with([](const std::string& text) {
        const auto equals = text.find('=');
        if (equals == std::string::npos || equals == 0 ||
            !runtime::parse_integer(text.substr(equals + 1), 1, 99))
          throw std::invalid_argument("expected NAME=P with P in 1..99, got '" + text + "'");
      }));
  // Every number checked before anything starts (the clock gets --ready-timeout as given).
  runtime::add_number(app, "--ready-timeout", options.ready_timeout, runtime::positive("s"),
                      "how long the clock waits for every participant (default: the scenario's)",
                      "S");
  runtime::add_number(app, "--progress-interval", options.progress_interval, runtime::positive("s"),
                      "seconds between progress updates (default 1)", "S");
  app.add_option("--live", options.live,
                 "serve the run to Foxglove and the built-in page (default " +
                     std::string(launcher::kDefaultLiveAddress) + "; port 0: any free one)")
      ->type_name("[ADDR:PORT]");
  app.add_option("--live-port-file", options.live_port_file,
                 "write the port --live listens on here")
      ->type_name("FILE");
  runtime::add_number(app, "--live-max-rate", options.live_max_rate,
                      runtime::at_least(0.0, "samples/s"),
                      "at most this many samples per second and topic to each viewer (default "
                      "200, 0: all)",
                      "HZ");
  participant::add_run_options(app, options.run);
  app.footer(
      "Exit codes: 0 complete; 1 a process failed (named); 3 timeout (who is missing is named);\n"
      "4 bad usage or scenario (nothing started); 130 interrupted.");
}

void write_json(const std::string& path, const nlohmann::json& value) {
  std::ofstream out(path);
  out << value.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

// On a host without the clock: the run's progress and end, from the statuses and grants.
class RemoteProgress {
 public:
  RemoteProgress(const deployment::DdsSettings& dds, const std::vector<std::string>& names,
                 std::int64_t total_steps, std::int64_t base_step_ns)
      : total_(total_steps), base_step_ns_(base_step_ns), started_(SteadyClock::now()) {
    for (const auto& name : names) completed_[name] = -1;
    runtime::MonitorCallbacks callbacks;
    callbacks.on_status = [this](const runtime::MonitoredStatus& status) {
      const std::lock_guard lock(mutex_);
      if (status.state == control::RUNNING || status.state == control::DONE)
        completed_[status.name] = std::max(completed_[status.name], status.completed_step);
      if (status.state == control::FAILED && failure_.empty())
        failure_ = "participant '" + status.name + "' failed: " + status.detail;
      changed_ = true;
    };
    callbacks.on_grant = [this](const runtime::MonitoredGrant& grant) {
      const std::lock_guard lock(mutex_);
      if (grant.abort) abort_reason_ = grant.reason;
    };
    monitor_ = std::make_unique<runtime::RunMonitor>(dds, names, std::move(callbacks));
  }

  void tick(launcher::ProgressLine& progress) {
    const std::lock_guard lock(mutex_);
    if (!changed_ || SteadyClock::now() - last_drawn_ < std::chrono::milliseconds(500)) return;
    changed_ = false;
    last_drawn_ = SteadyClock::now();
    std::int64_t minimum = total_ - 1;
    for (const auto& [name, completed] : completed_) minimum = std::min(minimum, completed);
    if (minimum < 0) return;
    const double wall_s = std::chrono::duration<double>(SteadyClock::now() - started_).count();
    const double sim_s =
        static_cast<double>(minimum + 1) * static_cast<double>(base_step_ns_) * 1e-9;
    progress.update({{"step", minimum + 1},
                     {"total", total_},
                     {"sim_time_s", sim_s},
                     {"steps_per_s", static_cast<double>(minimum + 1) / wall_s},
                     {"real_time_factor", sim_s / wall_s}});
  }

  std::string abort_reason() {
    const std::lock_guard lock(mutex_);
    if (!abort_reason_.empty()) return abort_reason_;
    return failure_;
  }

 private:
  std::int64_t total_;
  std::int64_t base_step_ns_;
  SteadyClock::time_point started_;
  SteadyClock::time_point last_drawn_{};
  std::mutex mutex_;
  std::map<std::string, std::int64_t> completed_;
  std::string abort_reason_;
  std::string failure_;
  bool changed_ = false;
  std::unique_ptr<runtime::RunMonitor> monitor_;
};

// The scenario's faults and whether the run reached each (it ran through its last step).
void add_fault_summary(nlohmann::json& result, const scenario::LoadedScenario& loaded) {
  if (loaded.faults.empty()) return;
  const std::int64_t last =
      result.value("status", "") == "ok"
          ? loaded.plan.total_steps - 1
          : result.value("completed_step", result.value("failed_at_step", std::int64_t{0}) - 1);
  result["faults"] = scenario::fault_summary(loaded, last);
}

int run_fused(const LaunchOptions& args, const scenario::LoadedScenario& loaded,
              const participant::RunSettings& settings, double progress_interval) {
  launcher::ProgressLine progress;
  launcher::FusedOptions fused;
  fused.run_id = settings.dds.run_id;
  fused.progress_interval_s = progress_interval;
  fused.on_progress = [&](const nlohmann::json& p) { progress.update(p); };
  if (settings.record) fused.record_settings = settings;
  nlohmann::json result = launcher::run_fused(loaded, fused);
  progress.finish();
  add_fault_summary(result, loaded);
  if (const std::string status = result.value("status", ""); status != "ok") {
    spdlog::error("run {}: {}", status, result.value("message", std::string()));
    if (const auto& path = args.summary_json) write_json(*path, launcher::summary_json(result));
    return status == "interrupted" ? ExitCode::kExitInterrupted : ExitCode::kExitFailed;
  }
  std::fputs(launcher::format_summary(result).c_str(), stdout);
  std::fflush(stdout);
  if (const auto& path = args.summary_json) write_json(*path, launcher::summary_json(result));
  return ExitCode::kExitOk;
}

// With DDS-Security, every identity this host is about to start is checked first: a missing,
// expired or tampered file stops the launch before any process starts, naming the file.
void check_security_here(const launcher::LaunchPlan& launch, const std::filesystem::path& dir,
                         bool live_here) {
  std::vector<std::string> identities;
  for (const auto& command : launch.participants) identities.push_back(command.name);
  if (launch.clock) identities.emplace_back(security::kClockIdentity);
  if (!launch.clock || live_here) identities.emplace_back(security::kObserverIdentity);
  for (const auto& identity : identities) security::check_security_files(dir, identity);
}

// This host's part of the launch. A launch's processes share a session nonce, so a second
// launch of the same scenario on the same domain never meets them: one is made here (into
// `settings`) unless given; hosts of one launch must be given the same one.
launcher::LaunchPlan plan_launch(const LaunchOptions& args, const scenario::LoadedScenario& loaded,
                                 participant::RunSettings& settings) {
  launcher::LaunchRequest request;
  request.scenario = std::filesystem::absolute(args.scenario);
  if (!args.here.empty()) request.here = launcher::parse_name_list(args.here, "here");
  request.skip = launcher::parse_name_list(args.skip, "skip");
  request.record = args.run.record;
  request.ready_timeout = args.ready_timeout_text;
  request.bin_dir = runtime::executable_dir();
  for (const auto& [option, values] :
       {std::pair{"--cpus", &args.cpus}, std::pair{"--rt-priority", &args.rt_priority}})
    for (const auto& text : *values) {
      const auto equals = text.find('=');
      auto& own = request.process_options[text.substr(0, equals)];
      own.insert(own.end(), {option, text.substr(equals + 1)});
    }
  if (settings.dds.session.empty()) {
    if (request.here)
      throw runtime::UsageError(
          "--here needs --session S, the same on every host of the launch (maglev-run SCENARIO "
          "--print-commands prints one)");
    settings.dds.session = deployment::make_session_nonce();
  }
  auto launch = launcher::make_launch_plan(loaded, settings, request);
  if (args.live)
    launcher::add_live_service(launch, request, settings, *args.live, args.live_port_file,
                               args.live_max_rate_text);
  return launch;
}

void print_commands(const launcher::LaunchPlan& launch) {
  for (const auto& command : launch.services)
    std::printf("%s\n", launcher::shell_line(command).c_str());
  for (const auto& command : launch.participants)
    std::printf("%s\n", launcher::shell_line(command).c_str());
  if (launch.clock) std::printf("%s\n", launcher::shell_line(*launch.clock).c_str());
}

// The clock as this host runs it: its result goes to a private file of ours (mkstemp: no
// predictable name), its progress to its stdout for the progress line.
launcher::Command clock_reporting_to(launcher::Command clock, double progress_interval,
                                     std::filesystem::path& result_file) {
  char result_template[] = "/tmp/maglev-run-result-XXXXXX";
  const int fd = mkstemp(result_template);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file in /tmp");
  close(fd);
  result_file = result_template;
  clock.argv.insert(clock.argv.end(),
                    {"--machine-progress", "--result-json", result_file.string(),
                     "--progress-interval", fmt::format("{}", progress_interval)});
  return clock;
}

// What runs here, and how its end is read: the clock's result file, or (the clock elsewhere)
// a monitor of the run's statuses and grants, which `remote` then holds.
launcher::SuperviseOptions supervision(const launcher::LaunchPlan& launch,
                                       const scenario::LoadedScenario& loaded,
                                       const participant::RunSettings& settings,
                                       double progress_interval,
                                       std::unique_ptr<RemoteProgress>& remote) {
  launcher::SuperviseOptions supervise;
  supervise.services = launch.services;
  supervise.clock_here = launch.clock.has_value();
  supervise.domain = settings.dds.domain_id;
  if (launch.clock) {
    supervise.processes.push_back(
        clock_reporting_to(*launch.clock, progress_interval, supervise.result_file));
  } else {
    remote = std::make_unique<RemoteProgress>(settings.dds, launch.all_participants,
                                              loaded.plan.total_steps, loaded.plan.base_step_ns);
    supervise.on_tick = [watch = remote.get()](launcher::ProgressLine& progress) {
      watch->tick(progress);
    };
    supervise.remote_abort_reason = [watch = remote.get()] { return watch->abort_reason(); };
  }
  supervise.processes.insert(supervise.processes.end(), launch.participants.begin(),
                             launch.participants.end());
  return supervise;
}

// How the launch ended, on stdout (the summary) or in the log (why it failed), and in
// --summary-json. `never_started`: failed before step 0 was granted (see run_distributed).
int report_outcome(const LaunchOptions& args, const scenario::LoadedScenario& loaded,
                   const launcher::Outcome& outcome, bool clock_here,
                   const std::optional<nlohmann::json>& clock_result, bool& never_started) {
  if (outcome.exit_code != ExitCode::kExitOk) {
    never_started = clock_result && !clock_result->value("started", true) &&
                    outcome.exit_code != ExitCode::kExitInterrupted && !runtime::stop_requested();
    spdlog::error("run failed: {}", outcome.message);
    if (const auto& path = args.summary_json) {
      nlohmann::json failed =
          clock_result ? launcher::summary_json(*clock_result) : nlohmann::json{};
      failed["status"] = "failed";
      failed["message"] = outcome.message;
      add_fault_summary(failed, loaded);
      write_json(*path, failed);
    }
    return outcome.exit_code;
  }
  if (!clock_here) {
    spdlog::info("run complete; its summary is on the host that runs the clock");
    return ExitCode::kExitOk;
  }
  nlohmann::json result = *clock_result;
  result["mode"] = "distributed";
  add_fault_summary(result, loaded);
  std::fputs(launcher::format_summary(result).c_str(), stdout);
  std::fflush(stdout);
  if (const auto& path = args.summary_json) write_json(*path, launcher::summary_json(result));
  return ExitCode::kExitOk;
}

// A distributed launch that fails before step 0 was granted leaves no sample anywhere:
// `never_started` says so, for the one relaunch of a secured run (see run()).
int run_distributed(const LaunchOptions& args, const scenario::LoadedScenario& loaded,
                    participant::RunSettings settings, double progress_interval,
                    bool& never_started) {
  never_started = false;
  const launcher::LaunchPlan launch = plan_launch(args, loaded, settings);
  if (args.print_commands) {
    print_commands(launch);
    return ExitCode::kExitOk;
  }
  // Every model this host starts, built once here: a rejected configuration (a missing design
  // file, a plant below its rail) is reported before any process starts.
  std::vector<std::string> starting;
  for (const launcher::Command& command : launch.participants) starting.push_back(command.name);
  scenario::check_components(loaded, starting);
  if (!settings.dds.security_dir.empty())
    check_security_here(launch, settings.dds.security_dir, args.live.has_value());

  std::unique_ptr<RemoteProgress> remote;
  const launcher::SuperviseOptions supervise =
      supervision(launch, loaded, settings, progress_interval, remote);
  setenv(runtime::kLauncherPidVariable, std::to_string(getpid()).c_str(), 1);
  spdlog::info(
      "running '{}': {} processes here, {} steps of {} ns, domain {}, run {}, session {}, "
      "transport {}",
      loaded.scenario.name(), supervise.processes.size() + supervise.services.size(),
      loaded.plan.total_steps, loaded.plan.base_step_ns, settings.dds.domain_id,
      settings.dds.run_id, settings.dds.session, deployment::profile_name(settings.dds.transport));
  launcher::ProgressLine progress;
  const launcher::Outcome outcome = launcher::supervise(supervise, progress);
  remote.reset();
  std::optional<nlohmann::json> clock_result;
  if (launch.clock) {
    clock_result = launcher::read_json(supervise.result_file);
    std::filesystem::remove(supervise.result_file);
  }
  return report_outcome(args, loaded, outcome, launch.clock.has_value(), clock_result,
                        never_started);
}

int run(int argc, char** argv) {
  LaunchOptions args;
  CLI::App app(
      "Runs a scenario end to end: every participant and the lockstep clock as their own "
      "process\n(or, --fused, in this one), with a progress line and the run's summary.",
      "maglev-run");
  add_launch_options(app, args);
  if (const auto done = runtime::parse_command_line(app, launcher::with_live_value(argc, argv)))
    return *done;
  args.ready_timeout_text = given_text(app.get_option("--ready-timeout"));
  args.live_max_rate_text = given_text(app.get_option("--live-max-rate"));
  const double progress_interval = args.progress_interval.value_or(1.0);
  runtime::setup_logging(args.run.log_level.value_or(""));
  runtime::install_stop_signals();
  // A child gone before reading maglev-run's notices must not kill the launcher (EPIPE).
  std::signal(SIGPIPE, SIG_IGN);
  const auto loaded = scenario::load_scenario(args.scenario);
  const auto settings = participant::run_settings(args.run, loaded);
  if (args.live) {
    if (args.fused) throw runtime::UsageError("--live watches a distributed run, not --fused");
    if (!args.print_commands) launcher::check_live_address(*args.live);
  }
  if (args.fused) return run_fused(args, loaded, settings, progress_interval);
  // Fast DDS 2.9.1 with DDS-Security now and then never matches one pair of endpoints after
  // their participants authenticated (measured: 1 launch in 16 on one host, nothing logged).
  // Such a launch fails before step 0 with no sample written, so a launch whose processes are
  // all on this host (no --here) is made again, up to twice (CI saw two in a row fail once,
  // 2026-12-18: a participant that never started, then a pair never matched).
  const bool may_relaunch = !settings.dds.security_dir.empty() && args.here.empty();
  constexpr int kSecuredLaunches = 3;
  bool never_started = false;
  int code = run_distributed(args, loaded, settings, progress_interval, never_started);
  for (int launch = 2;
       launch <= kSecuredLaunches && code != ExitCode::kExitOk && never_started && may_relaunch;
       ++launch) {
    spdlog::warn("the secured launch never started (see above): launching again ({} of {})", launch,
                 kSecuredLaunches);
    code = run_distributed(args, loaded, settings, progress_interval, never_started);
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  return participant::guarded_main("maglev-run", [&] { return run(argc, argv); });
}
