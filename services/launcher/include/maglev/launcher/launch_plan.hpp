#pragma once
// Which processes maglev-run starts on this host, with which command lines: the clock, the
// scenario's participants (the recorder when the run is recorded), and the discovery servers
// the deployment asks it to start. --here NAME,... picks this host's share of a run spread
// over several hosts; --print-commands prints every command of the launch.

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "maglev/participant/run_settings.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::launcher {

// Names --here accepts besides the participants'.
inline constexpr const char* kClockName = "clock";
inline constexpr const char* kDiscoveryServerName = "discovery-server";

struct Command {
  std::string name;  // a participant's name, "clock" or "discovery-server"
  std::vector<std::string> argv;
  // An observer (a shadow) beside a real-time run: its failure fails nothing. In lockstep it
  // paces the run like any participant, and its failure is the run's.
  bool observer = false;
};

struct LaunchRequest {
  std::filesystem::path scenario;             // as the children will open it
  std::optional<std::set<std::string>> here;  // unset: everything on this host
  std::set<std::string> skip;                 // participants left out (started by hand)
  std::optional<std::string> record;          // --record FILE
  std::optional<std::string> ready_timeout;   // --ready-timeout S, for the clock
  std::filesystem::path bin_dir;              // where the maglev executables are
  // Options for one process only, by its name (--cpus NAME=LIST, --rt-priority NAME=P).
  std::map<std::string, std::vector<std::string>> process_options;
};

struct LaunchPlan {
  std::optional<Command> clock;               // when the clock runs on this host
  std::vector<Command> participants;          // scenario order (the recorder last)
  std::vector<Command> services;              // started first, stopped (SIGINT) after the rest
  std::vector<std::string> all_participants;  // every participant of the run, wherever it runs
};

// Throws runtime::UsageError naming an unknown --here/--skip name, or a discovery server this
// host was asked to start whose address is not one of its own.
LaunchPlan make_launch_plan(const scenario::LoadedScenario& loaded,
                            const participant::RunSettings& settings, const LaunchRequest& request);

// The command as one shell line (arguments quoted where needed).
std::string shell_line(const Command& command);

// "a,b" "c" -> {a, b, c}; empty items are an error.
std::set<std::string> parse_name_list(const std::vector<std::string>& values,
                                      const std::string& option);

}  // namespace maglev::launcher
