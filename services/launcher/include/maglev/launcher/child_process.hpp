#pragma once
// A child process started with posix_spawn in its own process group, its stdout and stderr
// on pipes. Killed and reaped if still running when the object goes. With notices, its stdin
// is a pipe the launcher writes its notices to (maglev/runtime/launcher_notices.hpp).

#include <sys/types.h>

#include <string>
#include <vector>

namespace maglev::launcher {

class ChildProcess {
 public:
  ChildProcess(std::string name, std::vector<std::string> argv, bool notices = false);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  int stdout_fd() const { return stdout_fd_; }
  int stderr_fd() const { return stderr_fd_; }
  void close_stdout();
  void close_stderr();

  void send_signal(int signal_number) const;
  // Tells a running child with notices that `lost` died or stopped (nothing if it has none,
  // or has gone: the pipe's EPIPE is ignored).
  void tell_lost(const std::string& lost, const std::string& why) const;
  // Stopped by a signal (SIGSTOP, SIGTSTP): a waitpid(WUNTRACED) status; cleared by SIGCONT.
  void set_stopped(int stop_signal) { stop_signal_ = stop_signal; }
  int stop_signal() const { return stop_signal_; }
  bool running() const { return running_; }
  // Records the waitpid() status of this child.
  void set_exited(int wait_status);
  int exit_code() const { return exit_code_; }      // -1 if killed by a signal
  int term_signal() const { return term_signal_; }  // 0 if it exited normally
  std::string describe_exit() const;                // "exit code 1" / "killed by signal 9 (Killed)"
  // What a running child's threads are doing, from /proc: "main S futex_wait_queue, dds.udp.7412
  // S do_sys_poll, ..." (name, state, the kernel function it sleeps in). Said of a child that
  // does not exit, so that a hang names where it is.
  std::string describe_threads() const;

 private:
  std::string name_;
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int stderr_fd_ = -1;
  int notices_fd_ = -1;  // the write end of the child's stdin, with notices
  int stop_signal_ = 0;
  bool running_ = false;
  int exit_code_ = 0;
  int term_signal_ = 0;
};

// Splits a byte stream into lines.
class LineBuffer {
 public:
  // Appends bytes; returns complete lines (without '\n').
  std::vector<std::string> feed(const char* data, std::size_t size);
  // What is left without a final newline.
  std::string flush();

 private:
  std::string pending_;
};

}  // namespace maglev::launcher
