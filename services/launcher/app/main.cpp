// maglev-run: runs a scenario end to end.
//
//   maglev-run SCENARIO [--fused] [--summary-json FILE] [--print-commands] [--skip NAME]...
//              [--domain N] [--run-id N] [--qos FILE] [--ready-timeout S] [--log-level LEVEL]
//
// Distributed (default): every participant and the clock run as their own OS process; their
// logs are forwarded with a [name] prefix; a progress line shows step, simulated time and
// real-time factor; the end-of-run summary goes to stdout. --fused runs the same components
// in this process without DDS (same digest). --print-commands prints each process's command
// line (to start them by hand, on other hosts too); --skip NAME leaves one out for that.
//
// Exit codes: 0 complete; 1 a process failed (named); 3 timeout (who is missing is named);
// 4 bad usage or scenario (nothing started); 130 interrupted.

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "maglev/launcher/child_process.hpp"
#include "maglev/launcher/fused_runner.hpp"
#include "maglev/launcher/summary.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/scenario/scenario.hpp"

namespace {

using namespace maglev;
using runtime::ExitCode;
using SteadyClock = std::chrono::steady_clock;

struct Command {
  std::string name;  // participant name, or "clock"
  std::vector<std::string> argv;
};

std::string shell_quote(const std::string& arg) {
  if (arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:") ==
      std::string::npos)
    return arg;
  std::string quoted = "'";
  for (const char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The progress line: redrawn in place on a terminal, a plain line every few seconds otherwise.
class ProgressLine {
 public:
  ProgressLine() : tty_(isatty(STDERR_FILENO) != 0) {}
  void update(const nlohmann::json& p) {
    text_ = fmt::format("step {}/{} [{:3.0f} %]  sim {:.3f} s  {:.2f}x real time  {:.0f} steps/s",
                        p.value("step", 0LL), p.value("total", 0LL),
                        100.0 * p.value("step", 0.0) / std::max(1.0, p.value("total", 1.0)),
                        p.value("sim_time_s", 0.0), p.value("real_time_factor", 0.0),
                        p.value("steps_per_s", 0.0));
    if (p.contains("pacing") && p["pacing"].contains("jitter_p99_us"))
      text_ += fmt::format("  jitter p50/p99/max {:.0f}/{:.0f}/{:.0f} µs, {} overruns",
                           p["pacing"].value("jitter_p50_us", 0.0), p["pacing"].value("jitter_p99_us", 0.0),
                           p["pacing"].value("jitter_max_us", 0.0), p["pacing"].value("overruns", 0));
    if (tty_) {
      draw();
    } else if (SteadyClock::now() - last_plain_ > std::chrono::seconds(5) ||
               p.value("step", 0LL) == p.value("total", -1LL)) {
      std::fprintf(stderr, "progress: %s\n", text_.c_str());
      last_plain_ = SteadyClock::now();
    }
  }
  void print_line(const std::string& line) {
    clear();
    std::fprintf(stderr, "%s\n", line.c_str());
    draw();
  }
  void finish() {
    clear();
    text_.clear();
  }

 private:
  void clear() {
    if (tty_ && shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
  }
  void draw() {
    if (!tty_ || text_.empty()) return;
    std::fprintf(stderr, "\r\033[K%s", text_.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  bool tty_;
  bool shown_ = false;
  std::string text_;
  SteadyClock::time_point last_plain_{};
};

void write_json(const std::string& path, const nlohmann::json& value) {
  std::ofstream out(path);
  out << value.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::optional<nlohmann::json> read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

struct Outcome {
  int exit_code = ExitCode::kExitOk;
  std::string message;
};

// Starts every command, forwards output, watches exits; returns when all have exited.
Outcome supervise(const std::vector<Command>& commands, const std::filesystem::path& result_file,
                  ProgressLine& progress) {
  std::vector<std::unique_ptr<launcher::ChildProcess>> children;
  std::map<int, std::pair<launcher::ChildProcess*, std::unique_ptr<launcher::LineBuffer>>> streams;
  for (const auto& command : commands) {
    children.push_back(std::make_unique<launcher::ChildProcess>(command.name, command.argv));
    auto* child = children.back().get();
    streams[child->stdout_fd()] = {child, std::make_unique<launcher::LineBuffer>()};
    streams[child->stderr_fd()] = {child, std::make_unique<launcher::LineBuffer>()};
  }
  const auto handle_line = [&](const launcher::ChildProcess& child, const std::string& line) {
    if (child.name() == "clock" && line.rfind("@progress ", 0) == 0) {
      try {
        progress.update(nlohmann::json::parse(line.substr(10)));
      } catch (const std::exception&) {
      }
      return;
    }
    progress.print_line("[" + child.name() + "] " + line);
  };

  std::vector<const launcher::ChildProcess*> exit_order;
  std::set<const launcher::ChildProcess*> stopped_by_launcher;
  bool stopping = false;
  std::optional<SteadyClock::time_point> stop_deadline;
  bool interrupted = false;
  char buffer[65536];
  for (;;) {
    std::vector<pollfd> fds;
    for (const auto& [fd, stream] : streams) fds.push_back({fd, POLLIN, 0});
    const bool any_running = std::any_of(children.begin(), children.end(),
                                         [](const auto& c) { return c->running(); });
    if (fds.empty() && !any_running) break;
    poll(fds.data(), fds.size(), 50);
    for (const pollfd& p : fds) {
      if ((p.revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      auto& [child, lines] = streams[p.fd];
      const ssize_t n = read(p.fd, buffer, sizeof buffer);
      if (n > 0) {
        for (const auto& line : lines->feed(buffer, static_cast<std::size_t>(n))) handle_line(*child, line);
      } else {
        if (const auto rest = lines->flush(); !rest.empty()) handle_line(*child, rest);
        if (p.fd == child->stdout_fd()) child->close_stdout();
        else child->close_stderr();
        streams.erase(p.fd);
      }
    }
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      for (auto& child : children) {
        if (child->pid() != pid) continue;
        child->set_exited(status);
        exit_order.push_back(child.get());
        const bool abnormal = child->term_signal() != 0 || child->exit_code() != 0;
        if (abnormal && !stopping && !interrupted) {
          // A participant that reported its failure lets the clock abort the others; one that
          // died silently (a signal, an odd exit) is named here, and the rest are stopped now.
          const bool reported = child->exit_code() == ExitCode::kExitFailed ||
                                child->exit_code() == ExitCode::kExitAborted;
          if (child->name() != "clock" && !reported) {
            stopping = true;
            for (auto& other : children)
              if (other->running()) {
                other->send_signal(SIGTERM);
                stopped_by_launcher.insert(other.get());
              }
          }
          if (!stop_deadline) stop_deadline = SteadyClock::now() + std::chrono::seconds(5);
        }
      }
    }
    if (runtime::stop_requested() && !interrupted) {
      interrupted = true;
      progress.print_line("maglev-run: stopping every process (signal " +
                          std::to_string(runtime::stop_signal()) + ")");
      for (auto& child : children) {
        child->send_signal(SIGINT);
        stopped_by_launcher.insert(child.get());
      }
      stop_deadline = SteadyClock::now() + std::chrono::seconds(5);
    }
    if (stop_deadline && SteadyClock::now() > *stop_deadline) {
      for (auto& child : children)
        if (child->running()) {
          progress.print_line("maglev-run: " + child->name() + " did not stop; killing it");
          child->send_signal(SIGKILL);
          stopped_by_launcher.insert(child.get());
        }
      stop_deadline.reset();
    }
  }
  progress.finish();

  Outcome outcome;
  const auto result = read_json(result_file);
  if (interrupted) return {ExitCode::kExitInterrupted, "interrupted"};
  const auto abnormal = [](const launcher::ChildProcess* c) {
    return c->term_signal() != 0 || c->exit_code() != 0;
  };
  // The culprit: the first participant that failed on its own (not aborted by the clock, not
  // stopped by us), else the clock, else whoever exited abnormally first.
  const launcher::ChildProcess* first_failure = nullptr;
  for (const auto* c : exit_order)
    if (!first_failure && c->name() != "clock" && abnormal(c) &&
        c->exit_code() != ExitCode::kExitAborted && stopped_by_launcher.count(c) == 0)
      first_failure = c;
  for (const auto* c : exit_order)
    if (!first_failure && c->name() == "clock" && abnormal(c)) first_failure = c;
  for (const auto* c : exit_order)
    if (!first_failure && abnormal(c)) first_failure = c;
  if (first_failure == nullptr) {
    if (!result || result->value("status", "") != "ok")
      return {ExitCode::kExitFailed, "the clock ended without a result"};
    return outcome;
  }
  // Name the process that failed first. The clock's account says why when it is about the
  // same process (a participant that reported its error), or when the clock ended the run.
  std::string clock_message;
  std::string clock_names;
  if (result && result->contains("message")) clock_message = (*result)["message"].get<std::string>();
  if (result && result->contains("failed_participant"))
    clock_names = (*result)["failed_participant"].get<std::string>();
  if (first_failure->name() == "clock") {
    outcome.exit_code = first_failure->exit_code() == ExitCode::kExitTimeout ? ExitCode::kExitTimeout
                                                                              : ExitCode::kExitFailed;
    outcome.message = "the clock ended the run (" + first_failure->describe_exit() + ")" +
                      (clock_message.empty() ? "" : ": " + clock_message);
  } else {
    outcome.exit_code = ExitCode::kExitFailed;
    outcome.message = "process '" + first_failure->name() + "' failed (" +
                      first_failure->describe_exit() + ")" +
                      (clock_names == first_failure->name() && !clock_message.empty()
                           ? ": " + clock_message
                           : "");
  }
  return outcome;
}

int run(int argc, char** argv) {
  auto options = participant::run_setting_options();
  options.insert({"summary-json", "ready-timeout", "progress-interval"});
  const runtime::CommandLine args(argc, argv, options, {"fused", "print-commands", "help"}, {"skip"});
  if (args.flag("help") || args.positional().size() != 1) {
    std::fputs(
        "usage: maglev-run SCENARIO [--fused] [--record FILE] [--summary-json FILE] [--print-commands]\n"
        "                  [--skip NAME]... [--domain N] [--run-id N] [--qos FILE]\n"
        "                  [--ready-timeout S] [--log-level LEVEL]\n",
        args.flag("help") ? stdout : stderr);
    return args.flag("help") ? ExitCode::kExitOk : ExitCode::kExitUsage;
  }
  runtime::setup_logging(args.value("log-level").value_or(""));
  runtime::install_stop_signals();
  const std::filesystem::path scenario_path = std::filesystem::absolute(args.positional()[0]);
  const auto loaded = scenario::load_scenario(args.positional()[0]);
  const auto settings = participant::run_settings(args, loaded.scenario);
  const double progress_interval = args.number("progress-interval").value_or(1.0);
  ProgressLine progress;

  nlohmann::json result;
  if (args.flag("fused")) {
    launcher::FusedOptions fused;
    fused.run_id = settings.run_id;
    fused.progress_interval_s = progress_interval;
    fused.on_progress = [&](const nlohmann::json& p) { progress.update(p); };
    if (settings.record) fused.record_settings = settings;
    result = launcher::run_fused(loaded, fused);
    progress.finish();
    if (result.value("status", "") == "failed") {
      spdlog::error("run failed: {}", result.value("message", std::string()));
      if (const auto path = args.value("summary-json")) write_json(*path, launcher::summary_json(result));
      return ExitCode::kExitFailed;
    }
  } else {
    for (const auto& skipped : args.values("skip")) loaded.plan.participant(skipped);  // must exist
    const auto bin = runtime::executable_dir();
    std::vector<std::string> common = {"--scenario", scenario_path.string(),
                                       "--domain", std::to_string(settings.domain_id),
                                       "--run-id", std::to_string(settings.run_id),
                                       "--qos", settings.qos_file.string()};
    if (!settings.log_level.empty()) common.insert(common.end(), {"--log-level", settings.log_level});
    // Every process must know the run is recorded: the writers wait for the recorder's readers.
    if (const auto record = args.value("record")) common.insert(common.end(), {"--record", *record});
    const auto plan = participant::effective_plan(loaded, settings);
    std::vector<Command> commands;
    Command clock{"clock", {(bin / "maglev-clock").string()}};
    clock.argv.insert(clock.argv.end(), common.begin(), common.end());
    if (const auto timeout = args.value("ready-timeout"))
      clock.argv.insert(clock.argv.end(), {"--ready-timeout", *timeout});
    for (const auto& p : plan.participants) {
      Command command{p.name, {(bin / p.executable).string()}};
      command.argv.insert(command.argv.end(), common.begin(), common.end());
      command.argv.insert(command.argv.end(), {"--participant", p.name});
      const auto skipped = args.values("skip");
      if (std::find(skipped.begin(), skipped.end(), p.name) == skipped.end() ||
          args.flag("print-commands"))
        commands.push_back(std::move(command));
    }
    if (args.flag("print-commands")) {
      for (const auto& command : std::vector<Command>{clock}) (void)command;
      std::vector<Command> all = commands;
      all.push_back(clock);
      for (const auto& command : all) {
        std::string line;
        for (const auto& arg : command.argv) line += (line.empty() ? "" : " ") + shell_quote(arg);
        std::printf("%s\n", line.c_str());
      }
      return ExitCode::kExitOk;
    }
    const auto result_file = std::filesystem::temp_directory_path() /
                             fmt::format("maglev-run-{}-result.json", getpid());
    std::filesystem::remove(result_file);
    clock.argv.insert(clock.argv.end(), {"--machine-progress", "--result-json", result_file.string(),
                                         "--progress-interval", fmt::format("{}", progress_interval)});
    commands.insert(commands.begin(), clock);
    setenv(runtime::kLauncherPidVariable, std::to_string(getpid()).c_str(), 1);
    spdlog::info("running '{}': {} processes, {} steps of {} ns, domain {}, run {}",
                 loaded.scenario.name(), commands.size(), loaded.plan.total_steps,
                 loaded.plan.base_step_ns, settings.domain_id, settings.run_id);
    const Outcome outcome = supervise(commands, result_file, progress);
    const auto clock_result = read_json(result_file);
    std::filesystem::remove(result_file);
    if (outcome.exit_code != ExitCode::kExitOk) {
      spdlog::error("run failed: {}", outcome.message);
      if (const auto path = args.value("summary-json")) {
        nlohmann::json failed = clock_result ? launcher::summary_json(*clock_result) : nlohmann::json{};
        failed["status"] = "failed";
        failed["message"] = outcome.message;
        write_json(*path, failed);
      }
      return outcome.exit_code;
    }
    result = *clock_result;
    result["mode"] = "distributed";
  }
  std::fputs(launcher::format_summary(result).c_str(), stdout);
  std::fflush(stdout);
  if (const auto path = args.value("summary-json")) write_json(*path, launcher::summary_json(result));
  return ExitCode::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return participant::guarded_main("maglev-run", [&] { return run(argc, argv); });
}
