#pragma once
// Runs this host's processes of a launch and follows them: starts the services (discovery
// servers) and then the participants, forwards their output with a [name] prefix, draws the
// clock's progress, stops everyone on a silent death or a signal, and says who failed.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "maglev/launcher/launch_plan.hpp"
#include "progress_line.hpp"

namespace maglev::launcher {

struct Outcome {
  int exit_code = 0;
  std::string message;
};

struct SuperviseOptions {
  std::vector<Command> processes;     // the clock (if here) and the participants
  std::vector<Command> services;      // started first, stopped with SIGINT once the rest exited
  std::filesystem::path result_file;  // the clock's result (when the clock runs here)
  bool clock_here = true;
  std::optional<std::uint32_t> domain;  // the launch's DDS domain: the shared-memory sweep's ports
  // Called every poll (≈ 50 ms) from the supervising thread: remote progress.
  std::function<void(ProgressLine&)> on_tick;
  // How the run ended as seen from outside (a host without the clock): "" or the abort reason.
  std::function<std::string()> remote_abort_reason;
};

Outcome supervise(const SuperviseOptions& options, ProgressLine& progress);

// A JSON file as it is now: nullopt when it is missing or not (yet) whole JSON.
std::optional<nlohmann::json> read_json(const std::filesystem::path& path);

}  // namespace maglev::launcher
