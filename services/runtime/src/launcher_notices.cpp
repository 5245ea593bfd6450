#include "maglev/runtime/launcher_notices.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <utility>

namespace maglev::runtime {

std::string format_lost_notice(const LostProcess& lost) {
  return "lost " + lost.name + " " + lost.why + "\n";
}

std::optional<LostProcess> parse_lost_notice(std::string_view line) {
  constexpr std::string_view kVerb = "lost ";
  if (line.substr(0, kVerb.size()) != kVerb) return std::nullopt;
  line.remove_prefix(kVerb.size());
  const auto space = line.find(' ');
  if (space == 0 || space == std::string_view::npos || space + 1 == line.size())
    return std::nullopt;
  return LostProcess{std::string(line.substr(0, space)), std::string(line.substr(space + 1))};
}

LauncherNotices::LauncherNotices(Handler handler) : handler_(std::move(handler)) {
  const char* fd_text = std::getenv(kLauncherNoticesVariable);
  if (fd_text == nullptr) return;
  char* end = nullptr;
  const long fd = std::strtol(fd_text, &end, 10);
  if (end == fd_text || *end != '\0' || fd < 0 || fd > 1024) {
    spdlog::warn("${}='{}' is not a file descriptor: maglev-run's notices ignored",
                 kLauncherNoticesVariable, fd_text);
    return;
  }
  thread_ = std::thread([this, fd] { read_loop(static_cast<int>(fd)); });
}

LauncherNotices::~LauncherNotices() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

// Polled in short slices so that the destructor never waits on a blocked read.
void LauncherNotices::read_loop(int fd) {
  std::string pending;
  char buffer[1024];
  while (!stop_.load()) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) return;  // the launcher closed its end (or went): no more notices
    pending.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t newline; (newline = pending.find('\n')) != std::string::npos;) {
      const std::string line = pending.substr(0, newline);
      pending.erase(0, newline + 1);
      if (const auto lost = parse_lost_notice(line)) {
        handler_(*lost);
      } else {
        spdlog::warn("ignored a line from maglev-run that is not a notice: '{}'", line);
      }
    }
  }
}

}  // namespace maglev::runtime
