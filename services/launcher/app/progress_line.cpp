#include "progress_line.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace maglev::launcher {

ProgressLine::ProgressLine() : tty_(isatty(STDERR_FILENO) != 0) {}

void ProgressLine::update(const nlohmann::json& p) {
  text_ = fmt::format("step {}/{} [{:3.0f} %]  sim {:.3f} s  {:.2f}x real time  {:.0f} steps/s",
                      p.value("step", 0LL), p.value("total", 0LL),
                      100.0 * p.value("step", 0.0) / std::max(1.0, p.value("total", 1.0)),
                      p.value("sim_time_s", 0.0), p.value("real_time_factor", 0.0),
                      p.value("steps_per_s", 0.0));
  if (p.contains("pacing") && p["pacing"].contains("jitter_p99_us"))
    text_ += fmt::format("  jitter p50/p99/max {:.0f}/{:.0f}/{:.0f} µs, {} overruns",
                         p["pacing"].value("jitter_p50_us", 0.0),
                         p["pacing"].value("jitter_p99_us", 0.0),
                         p["pacing"].value("jitter_max_us", 0.0), p["pacing"].value("overruns", 0));
  if (tty_) {
    draw();
  } else if (std::chrono::steady_clock::now() - last_plain_ > std::chrono::seconds(5) ||
             p.value("step", 0LL) == p.value("total", -1LL)) {
    std::fprintf(stderr, "progress: %s\n", text_.c_str());
    last_plain_ = std::chrono::steady_clock::now();
  }
}

void ProgressLine::print_line(const std::string& line) {
  clear();
  std::fprintf(stderr, "%s\n", line.c_str());
  draw();
}

void ProgressLine::finish() {
  clear();
  text_.clear();
}

void ProgressLine::clear() {
  if (tty_ && shown_) std::fputs("\r\033[K", stderr);
  shown_ = false;
}

void ProgressLine::draw() {
  if (!tty_ || text_.empty()) return;
  std::fprintf(stderr, "\r\033[K%s", text_.c_str());
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace maglev::launcher
