#pragma once
// Settings every process of a run agrees on, from the scenario with command-line overrides:
// --domain, --run-id, --qos, --log-level.

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

#include "maglev/runtime/cli.hpp"
#include "scenario.pb.h"

namespace maglev::participant {

struct RunSettings {
  std::uint32_t domain_id = 0;
  std::uint32_t run_id = 1;
  std::filesystem::path qos_file;
  std::string log_level;
};

// Option names of RunSettings (for CommandLine).
const std::set<std::string>& run_setting_options();

RunSettings run_settings(const runtime::CommandLine& args, const maglev::scenario::Scenario& scenario);

}  // namespace maglev::participant
