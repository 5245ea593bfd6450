#include "supervisor.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "maglev/launcher/child_process.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/runtime/shm_janitor.hpp"

namespace maglev::launcher {

namespace {

using runtime::ExitCode;
using SteadyClock = std::chrono::steady_clock;
constexpr auto kStopGrace = std::chrono::seconds(5);
// How long the processes told that the clock is lost, or a stopped one resumed, have to stop
// on their own before SIGTERM.
constexpr auto kTellGrace = std::chrono::milliseconds(500);
// How long the others have to exit once the run ended well: a process exits 0 only after the
// run's end (the clock once it has written its result, the others when it said so). Every result is
// written by then: the clock's before it exits, a participant's digest in its DONE, the recorder's
// file when the run ends. A process still there hangs in its teardown (seen once in CI: nothing
// said, maglev-run waited forever), so it is named with what its threads are doing and killed.
constexpr auto kExitGrace = std::chrono::seconds(15);

bool abnormal(const ChildProcess& child) {
  return child.term_signal() != 0 || child.exit_code() != 0;
}

class Supervisor {
 public:
  Supervisor(const SuperviseOptions& options, ProgressLine& progress)
      : options_(options), progress_(progress), janitor_("/dev/shm", options.domain) {}

  Outcome run() {
    for (const auto& command : options_.services) start(command, services_, false);
    for (const auto& command : options_.processes) {
      if (command.observer) observers_.insert(command.name);
      start(command, processes_, true);
    }
    while (!streams_.empty() || any_running(processes_) || any_running(services_)) {
      pump_output();
      reap();
      if (!any_running(processes_)) stop_services();
      if (runtime::stop_requested() && !interrupted_) interrupt();
      enforce_deadline();
      terminate_if_due();
      if (options_.on_tick) options_.on_tick(progress_);
    }
    progress_.finish();
    // Killed children leave their shared-memory files behind (issue 12 row 12).
    if (const std::size_t removed = janitor_.sweep(); removed > 0)
      progress_.print_line(
          "maglev-run: removed " + std::to_string(removed) +
          " shared-memory segments and ports left by processes that did not exit cleanly");
    return outcome();
  }

 private:
  using Children = std::vector<std::unique_ptr<ChildProcess>>;

  static bool any_running(const Children& children) {
    return std::any_of(children.begin(), children.end(),
                       [](const auto& c) { return c->running(); });
  }

  void start(const Command& command, Children& into, bool notices) {
    into.push_back(std::make_unique<ChildProcess>(command.name, command.argv, notices));
    auto* child = into.back().get();
    streams_[child->stdout_fd()] = {child, std::make_unique<LineBuffer>()};
    streams_[child->stderr_fd()] = {child, std::make_unique<LineBuffer>()};
  }

  void handle_line(const ChildProcess& child, const std::string& line) {
    if (child.name() == kClockName && line.rfind("@progress ", 0) == 0) {
      try {
        progress_.update(nlohmann::json::parse(line.substr(10)));
      } catch (const std::exception&) {
      }
      return;
    }
    progress_.print_line("[" + child.name() + "] " + line);
  }

  void pump_output() {
    std::vector<pollfd> fds;
    for (const auto& [fd, stream] : streams_) fds.push_back({fd, POLLIN, 0});
    poll(fds.data(), fds.size(), 50);
    for (const pollfd& p : fds) {
      if ((p.revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      auto& [child, lines] = streams_[p.fd];
      const ssize_t n = read(p.fd, buffer_, sizeof buffer_);
      if (n > 0) {
        for (const auto& line : lines->feed(buffer_, static_cast<std::size_t>(n)))
          handle_line(*child, line);
        continue;
      }
      if (const auto rest = lines->flush(); !rest.empty()) handle_line(*child, rest);
      if (p.fd == child->stdout_fd())
        child->close_stdout();
      else
        child->close_stderr();
      streams_.erase(p.fd);
    }
  }

  void reap() {
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG | WUNTRACED)) > 0;) {
      if (WIFSTOPPED(status)) {
        for (auto& child : processes_)
          if (child->pid() == pid && child->stop_signal() == 0)
            on_stopped(*child, WSTOPSIG(status));
        continue;
      }
      for (auto& service : services_)
        if (service->pid() == pid) {
          service->set_exited(status);
          if (!services_stopping_)
            progress_.print_line("maglev-run: " + service->name() + " ended (" +
                                 service->describe_exit() + ")");
        }
      for (auto& child : processes_) {
        if (child->pid() != pid) continue;
        child->set_exited(status);
        exit_order_.push_back(child.get());
        if (child->name() == kClockName) kill_the_unresponsive();
        if (!abnormal(*child) && !exit_deadline_) exit_deadline_ = SteadyClock::now() + kExitGrace;
        if (abnormal(*child) && !stopping_ && !interrupted_ &&
            hung_at_exit_.count(child.get()) == 0) {
          if (observers_.count(child->name()) > 0)
            on_observer_exit(*child);
          else
            on_abnormal_exit(*child);
        }
      }
    }
  }

  ChildProcess* running_clock() const {
    for (const auto& child : processes_)
      if (child->name() == kClockName && child->running()) return child.get();
    return nullptr;
  }

  // A participant that reported its failure lets the clock abort the others; one that died
  // silently (a signal, an odd exit) is named here and to the clock, which aborts the run
  // naming it (its abort is what the recorder's end record says). When the clock itself dies
  // by a signal, the others are told that the clock is lost: the recorder still closes its
  // file saying so, and nobody is left to be killed. Without the clock on this host, the
  // rest are stopped with SIGTERM.
  void on_abnormal_exit(const ChildProcess& child) {
    const bool reported = child.name() == kClockName
                              ? child.term_signal() == 0
                              : child.exit_code() == ExitCode::kExitFailed ||
                                    child.exit_code() == ExitCode::kExitAborted;
    if (!reported) on_lost(child, child.describe_exit());
    if (!stop_deadline_) stop_deadline_ = SteadyClock::now() + kStopGrace;
  }

  // An observer (a shadow plant) changes no sample: the run goes on without it. The clock
  // drops it too (told here when it died without saying why).
  void on_observer_exit(const ChildProcess& child) {
    dropped_observers_.insert(&child);
    progress_.print_line("maglev-run: observer " + child.name() + " ended (" +
                         child.describe_exit() + "); the run goes on without it");
    ChildProcess* clock = running_clock();
    if (options_.clock_here && clock != nullptr)
      clock->tell_lost(child.name(), child.describe_exit());
  }

  // A child stopped by a signal (SIGSTOP: frozen) is lost like a dead one, at once instead
  // of after its heartbeats' silence. Then it is resumed (SIGCONT), so that it hears the abort
  // and exits on its own, closing its files and DDS resources; SIGTERM a moment later if it
  // is still there, SIGKILL after the grace period.
  void on_stopped(ChildProcess& child, int stop_signal) {
    child.set_stopped(stop_signal);
    if (stopping_ || interrupted_) return;
    const std::string why =
        "stopped by signal " + std::to_string(stop_signal) + " (" + strsignal(stop_signal) + ")";
    if (observers_.count(child.name()) > 0) {
      // A frozen observer holds nothing up: it is killed, and leaves the run when reaped.
      progress_.print_line("maglev-run: observer " + child.name() + " " + why + "; killing it");
      child.send_signal(SIGKILL);
      return;
    }
    stopped_how_[&child] = why;
    on_lost(child, why);
    child.send_signal(SIGCONT);
    stopped_by_launcher_.insert(&child);
    if (!terminate_at_) terminate_at_ = SteadyClock::now() + kTellGrace;
    if (!stop_deadline_) stop_deadline_ = SteadyClock::now() + kStopGrace;
  }

  void on_lost(const ChildProcess& child, const std::string& why) {
    if (first_lost_ == nullptr) first_lost_ = &child;
    ChildProcess* clock = running_clock();
    if (options_.clock_here && clock != nullptr && child.name() != kClockName) {
      progress_.print_line("maglev-run: " + child.name() + " " + why + "; the clock stops the run");
      clock->tell_lost(child.name(), why);
      return;
    }
    stopping_ = true;
    if (child.name() == kClockName) {
      progress_.print_line("maglev-run: the clock " + why + "; stopping every process");
      for (auto& other : processes_) other->tell_lost(kClockName, why);
      // The told ones fail on their own at once ("lost the clock: ..."): SIGTERM only for
      // those that are still there a moment later.
      terminate_at_ = SteadyClock::now() + kTellGrace;
      return;
    }
    for (auto& other : processes_)
      if (other->running() && other.get() != &child) {
        other->send_signal(SIGTERM);
        stopped_by_launcher_.insert(other.get());
      }
  }

  void terminate_if_due() {
    if (!terminate_at_ || SteadyClock::now() < *terminate_at_) return;
    terminate_at_.reset();
    for (auto& other : processes_)
      if (other->running()) {
        other->send_signal(SIGTERM);
        stopped_by_launcher_.insert(other.get());
      }
  }

  // The clock ended the run because a participant stopped responding (frozen, stopped, cut
  // off): that one will not react to a signal it can handle either, so it is killed now
  // rather than after the grace period.
  void kill_the_unresponsive() {
    // Once maglev-run itself saw who was lost, the others are stopping because it said so.
    if (!options_.clock_here || first_lost_ != nullptr) return;
    const auto result = read_json(options_.result_file);
    if (!result || result->value("message", "").find("stopped responding") == std::string::npos)
      return;
    const std::string culprit = result->value("failed_participant", "");
    for (auto& child : processes_)
      if (child->name() == culprit && child->running()) {
        progress_.print_line("maglev-run: " + culprit + " stopped responding; killing it");
        child->send_signal(SIGKILL);
        stopped_by_launcher_.insert(child.get());
      }
  }

  void interrupt() {
    interrupted_ = true;
    progress_.print_line("maglev-run: stopping every process (signal " +
                         std::to_string(runtime::stop_signal()) + ")");
    for (auto& child : processes_) {
      child->send_signal(SIGINT);
      stopped_by_launcher_.insert(child.get());
    }
    stop_deadline_ = SteadyClock::now() + kStopGrace;
  }

  // Discovery servers go last: the participants' teardown still talks to them. SIGINT is the
  // signal fast-discovery-server 2.9.1 shuts down cleanly on.
  void stop_services() {
    if (services_stopping_ || !any_running(services_)) return;
    services_stopping_ = true;
    for (auto& service : services_) service->send_signal(SIGINT);
    services_deadline_ = SteadyClock::now() + kStopGrace;
  }

  void enforce_deadline() {
    const auto now = SteadyClock::now();
    if (stop_deadline_ && now > *stop_deadline_) {
      for (auto& child : processes_)
        if (child->running()) {
          progress_.print_line("maglev-run: " + child->name() + " did not stop; killing it");
          child->send_signal(SIGKILL);
          stopped_by_launcher_.insert(child.get());
        }
      stop_deadline_.reset();
    }
    if (exit_deadline_ && now > *exit_deadline_) {
      for (auto& child : processes_)
        if (child->running()) {
          progress_.print_line("maglev-run: " + child->name() + " has not exited " +
                               std::to_string(std::chrono::seconds(kExitGrace).count()) +
                               " s after the run ended (its threads: " + child->describe_threads() +
                               "); killing it. The run's results are complete");
          child->send_signal(SIGKILL);
          hung_at_exit_.insert(child.get());
        }
      exit_deadline_.reset();
    }
    if (services_deadline_ && now > *services_deadline_) {
      for (auto& service : services_)
        if (service->running()) {
          progress_.print_line("maglev-run: " + service->name() + " did not stop; killing it");
          service->send_signal(SIGKILL);
        }
      services_deadline_.reset();
    }
  }

  // The culprit: the first child seen dying or stopped without saying why, else the first
  // participant that failed on its own (not aborted by the clock, not stopped by us), else
  // the clock, else whoever exited abnormally first.
  // One killed for hanging after a run that ended well failed nothing: it is not a culprit.
  const ChildProcess* culprit() const {
    if (first_lost_ != nullptr) return first_lost_;
    const auto failed = [&](const ChildProcess* c) {
      return abnormal(*c) && hung_at_exit_.count(c) == 0 && dropped_observers_.count(c) == 0;
    };
    for (const auto* c : exit_order_)
      if (c->name() != kClockName && failed(c) && c->exit_code() != ExitCode::kExitAborted &&
          stopped_by_launcher_.count(c) == 0)
        return c;
    for (const auto* c : exit_order_)
      if (c->name() == kClockName && failed(c)) return c;
    for (const auto* c : exit_order_)
      if (failed(c)) return c;
    return nullptr;
  }

  Outcome outcome() const {
    if (interrupted_) return {ExitCode::kExitInterrupted, "interrupted"};
    const auto result = options_.clock_here ? read_json(options_.result_file) : std::nullopt;
    const ChildProcess* failure = culprit();
    const std::string remote_abort =
        options_.remote_abort_reason ? options_.remote_abort_reason() : std::string();
    if (failure == nullptr) {
      if (!options_.clock_here)
        return remote_abort.empty()
                   ? Outcome{}
                   : Outcome{ExitCode::kExitFailed, "the run was aborted: " + remote_abort};
      if (!result || result->value("status", "") != "ok")
        return {ExitCode::kExitFailed, "the clock ended without a result"};
      return {};
    }
    // Name the process that failed first. The clock's account says why when it is about the
    // same process (a participant that reported its error), or when the clock ended the run.
    std::string clock_message;
    std::string clock_names;
    if (result && result->contains("message"))
      clock_message = (*result)["message"].get<std::string>();
    if (result && result->contains("failed_participant"))
      clock_names = (*result)["failed_participant"].get<std::string>();
    const auto stopped = stopped_how_.find(failure);
    const std::string how =
        stopped != stopped_how_.end() ? stopped->second : failure->describe_exit();
    if (failure->name() == kClockName)
      return {failure->exit_code() == ExitCode::kExitTimeout ? ExitCode::kExitTimeout
                                                             : ExitCode::kExitFailed,
              "the clock ended the run (" + how + ")" +
                  (clock_message.empty() ? "" : ": " + clock_message)};
    if (failure->exit_code() == ExitCode::kExitAborted && !remote_abort.empty())
      return {ExitCode::kExitFailed, "the run was aborted: " + remote_abort};
    return {
        ExitCode::kExitFailed,
        "process '" + failure->name() + "' failed (" + how + ")" +
            (clock_names == failure->name() && !clock_message.empty() ? ": " + clock_message : "")};
  }

  const SuperviseOptions& options_;
  ProgressLine& progress_;
  const runtime::ShmJanitor janitor_;  // what /dev/shm held before the launch
  Children processes_;
  Children services_;
  std::map<int, std::pair<ChildProcess*, std::unique_ptr<LineBuffer>>> streams_;
  std::vector<const ChildProcess*> exit_order_;
  std::set<const ChildProcess*> stopped_by_launcher_;
  std::set<const ChildProcess*> hung_at_exit_;       // killed after the run had ended well
  std::set<std::string> observers_;                  // from the commands
  std::set<const ChildProcess*> dropped_observers_;  // observers that ended abnormally
  const ChildProcess* first_lost_ = nullptr;         // the first seen dying or stopped unannounced
  std::map<const ChildProcess*, std::string> stopped_how_;  // "stopped by signal 19 (...)"
  std::optional<SteadyClock::time_point> terminate_at_;
  bool stopping_ = false;
  bool interrupted_ = false;
  bool services_stopping_ = false;
  std::optional<SteadyClock::time_point> stop_deadline_;
  std::optional<SteadyClock::time_point> services_deadline_;
  std::optional<SteadyClock::time_point> exit_deadline_;
  char buffer_[65536];
};

}  // namespace

Outcome supervise(const SuperviseOptions& options, ProgressLine& progress) {
  return Supervisor(options, progress).run();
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

}  // namespace maglev::launcher
