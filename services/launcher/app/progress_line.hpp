#pragma once
// The launcher's progress line on stderr: redrawn in place on a terminal, a plain line every
// few seconds otherwise. Log lines of the children are printed above it.

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

namespace maglev::launcher {

class ProgressLine {
 public:
  ProgressLine();
  // {step, total, sim_time_s, real_time_factor, steps_per_s[, pacing]} as the clock reports it.
  void update(const nlohmann::json& progress);
  void print_line(const std::string& line);
  void finish();

 private:
  void clear();
  void draw();
  bool tty_;
  bool shown_ = false;
  std::string text_;
  std::chrono::steady_clock::time_point last_plain_{};
};

}  // namespace maglev::launcher
