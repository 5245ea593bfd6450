#pragma once
// What maglev-run tells the processes it started: it sees a child die or stop at once
// (waitpid), long before the others could tell from its silence. One line per notice on the
// child's stdin (a pipe only when $MAGLEV_LAUNCHER_NOTICES is set): "lost NAME WHY".

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

namespace maglev::runtime {

// Set by maglev-run for the children whose stdin carries its notices.
inline constexpr const char* kLauncherNoticesVariable = "MAGLEV_LAUNCHER_NOTICES";

// The clock's name in a launch's notices (maglev-run's kClockName).
inline constexpr const char* kClockProcessName = "clock";

struct LostProcess {
  std::string name;  // the process's name in the launch ("plant", "clock")
  std::string why;   // "killed by signal 9 (Killed)", "stopped by signal 19 (Stopped (signal))"
};

std::string format_lost_notice(const LostProcess& lost);  // one line, with its '\n'
// nullopt for a line that is not a notice (a name with spaces, no reason, another verb).
std::optional<LostProcess> parse_lost_notice(std::string_view line);

// Reads the notices on a thread while it lives, when started by maglev-run with notices;
// otherwise does nothing (a process started by hand keeps its terminal's stdin).
class LauncherNotices {
 public:
  using Handler = std::function<void(const LostProcess&)>;
  explicit LauncherNotices(Handler handler);
  ~LauncherNotices();
  LauncherNotices(const LauncherNotices&) = delete;
  LauncherNotices& operator=(const LauncherNotices&) = delete;

 private:
  void read_loop(int fd);
  Handler handler_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace maglev::runtime
