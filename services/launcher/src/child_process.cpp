#include "maglev/launcher/child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "maglev/runtime/launcher_notices.hpp"

extern char** environ;

namespace maglev::launcher {

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv, bool notices)
    : name_(std::move(name)) {
  int out_pipe[2];
  int err_pipe[2];
  int in_pipe[2] = {-1, -1};
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0 ||
      (notices && pipe2(in_pipe, O_CLOEXEC) != 0))
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  std::vector<std::string> environment;
  for (char** variable = environ; *variable != nullptr; ++variable)
    if (std::strncmp(*variable, runtime::kLauncherNoticesVariable,
                     std::strlen(runtime::kLauncherNoticesVariable)) != 0)
      environment.emplace_back(*variable);
  if (notices) {
    posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
    environment.push_back(std::string(runtime::kLauncherNoticesVariable) + "=0");
  }
  std::vector<char*> env;
  for (auto& variable : environment) env.push_back(variable.data());
  env.push_back(nullptr);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // Own process group: a terminal's Ctrl-C reaches the launcher only, which stops the
  // children in order instead of all at once.
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  std::vector<char*> args;
  for (auto& arg : argv) args.push_back(arg.data());
  args.push_back(nullptr);
  // posix_spawnp: a bare program name ("node") is looked up on PATH.
  const int rc = posix_spawnp(&pid_, args[0], &actions, &attributes, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (notices) close(in_pipe[0]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    if (notices) close(in_pipe[1]);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  stdout_fd_ = out_pipe[0];
  stderr_fd_ = err_pipe[0];
  notices_fd_ = notices ? in_pipe[1] : -1;
  running_ = true;
}

ChildProcess::~ChildProcess() {
  if (running_) {
    send_signal(SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  close_stdout();
  close_stderr();
  if (notices_fd_ >= 0) close(notices_fd_);
}

void ChildProcess::close_stdout() {
  if (stdout_fd_ >= 0) close(stdout_fd_);
  stdout_fd_ = -1;
}

void ChildProcess::close_stderr() {
  if (stderr_fd_ >= 0) close(stderr_fd_);
  stderr_fd_ = -1;
}

void ChildProcess::send_signal(int signal_number) const {
  if (running_) kill(pid_, signal_number);
}

void ChildProcess::tell_lost(const std::string& lost, const std::string& why) const {
  if (!running_ || notices_fd_ < 0) return;
  const std::string line = runtime::format_lost_notice({lost, why});
  // A few short lines into an empty pipe: never blocks. SIGPIPE is ignored by maglev-run.
  if (write(notices_fd_, line.data(), line.size()) < 0) return;
}

void ChildProcess::set_exited(int wait_status) {
  running_ = false;
  stop_signal_ = 0;
  if (WIFEXITED(wait_status)) {
    exit_code_ = WEXITSTATUS(wait_status);
    term_signal_ = 0;
  } else if (WIFSIGNALED(wait_status)) {
    exit_code_ = -1;
    term_signal_ = WTERMSIG(wait_status);
  }
}

std::string ChildProcess::describe_exit() const {
  if (running_) return "running";
  if (term_signal_ != 0)
    return "killed by signal " + std::to_string(term_signal_) + " (" + strsignal(term_signal_) +
           ")";
  return "exit code " + std::to_string(exit_code_);
}

namespace {
std::string read_first_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}
}  // namespace

std::string ChildProcess::describe_threads() const {
  if (!running_) return "";
  std::error_code error;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid_) + "/task";
  std::vector<std::string> threads;
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    // stat: "TID (comm) STATE ...": the state is the field after the last ')'.
    const std::string stat = read_first_line(task.path() / "stat");
    const auto close = stat.rfind(')');
    const std::string state =
        close != std::string::npos && close + 2 < stat.size() ? stat.substr(close + 2, 1) : "?";
    std::string wchan = read_first_line(task.path() / "wchan");
    if (wchan.empty() || wchan == "0") wchan = "-";
    threads.push_back(read_first_line(task.path() / "comm") + " " + state + " " + wchan);
  }
  std::string text;
  for (const auto& thread : threads) text += (text.empty() ? "" : ", ") + thread;
  return text.empty() ? "no thread readable" : text;
}

std::vector<std::string> LineBuffer::feed(const char* data, std::size_t size) {
  std::vector<std::string> lines;
  pending_.append(data, size);
  std::size_t start = 0;
  for (std::size_t newline; (newline = pending_.find('\n', start)) != std::string::npos;
       start = newline + 1)
    lines.push_back(pending_.substr(start, newline - start));
  pending_.erase(0, start);
  return lines;
}

std::string LineBuffer::flush() {
  return std::exchange(pending_, {});
}

}  // namespace maglev::launcher
