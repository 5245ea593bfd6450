#pragma once
// Settings every process of a run agrees on, from the scenario with command-line overrides:
// --domain, --run-id, --qos, --log-level.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "maglev/runtime/cli.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::participant {

struct RecordSettings {
  std::filesystem::path path;
  std::string compression = "zstd";  // "zstd", "lz4" or "" (none)
  std::uint32_t chunk_size_bytes = 1 << 20;
  double flush_interval_s = 1.0;
  bool batched = true;  // producers hand their samples over in batches (Record.transport)
};

struct RunSettings {
  std::uint32_t domain_id = 0;
  std::uint32_t run_id = 1;
  std::filesystem::path qos_file;
  std::string log_level;
  // Set when the run is recorded: by --record FILE, or the scenario's `record` block.
  std::optional<RecordSettings> record;
};

// Option names of RunSettings (for CommandLine).
const std::set<std::string>& run_setting_options();

RunSettings run_settings(const runtime::CommandLine& args,
                         const maglev::scenario::Scenario& scenario);

// The scenario's plan as this run executes it: with the recorder when the run is recorded.
scenario::ScenarioPlan effective_plan(const scenario::LoadedScenario& loaded,
                                      const RunSettings& settings);

}  // namespace maglev::participant
