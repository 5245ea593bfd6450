#pragma once
// Settings every process of a run agrees on, from the scenario with command-line overrides:
// where its DDS traffic goes (--domain, --run-id, --session, --qos, --transport, --interface,
// --discovery-server, --peer, --udp-only, --data-sharing, --security), --log-level and --record.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "maglev/deployment/dds_settings.hpp"
#include "maglev/participant/process_layout.hpp"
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
  deployment::DdsSettings dds;
  std::string log_level;
  // Set when the run is recorded: by --record FILE, or the scenario's `record` block.
  std::optional<RecordSettings> record;
  // --live-feed: producers publish their sample batches for a live viewer (maglev-live), which
  // no producer waits for.
  bool live_feed = false;
  // The discovery servers maglev-run starts where they are local (the scenario's with
  // `start: true`, or those of --discovery-server).
  std::vector<deployment::DiscoveryServerSettings> servers_to_start;
  // Participants sharing a process: the scenario's deployment.group, or every --group.
  std::vector<ProcessGroup> groups;
};

// The run settings' options as given on a command line (add_dds_options, add_run_options),
// each value checked as it is parsed.
struct RunOptions {
  std::optional<long long> domain;
  std::optional<long long> run_id;
  std::optional<std::string> session;
  std::optional<std::string> qos;
  std::optional<std::string> transport;
  std::vector<std::string> interfaces;
  std::vector<std::string> discovery_servers;
  std::vector<std::string> peers;
  bool udp_only = false;
  bool data_sharing = false;
  std::optional<std::string> security;
  std::optional<std::string> log_level;
  std::optional<std::string> record;
  bool live_feed = false;
  std::vector<std::string> groups;  // --group [NAME=]A,B,...
};

// Where the DDS traffic goes: --domain, --run-id, --session, --qos, --transport, --interface,
// --discovery-server, --peer, --udp-only, --data-sharing, --security; and --log-level.
void add_dds_options(CLI::App& app, RunOptions& options);
// Those and what a run's every process is told: --record FILE, --live-feed, --group.
void add_run_options(CLI::App& app, RunOptions& options);

// `defaults` with the command line's DDS options applied, checked on this host (interfaces
// exist, addresses parse). Throws runtime::UsageError naming the option.
deployment::DdsSettings dds_settings(const RunOptions& options, deployment::DdsSettings defaults);

// Throws runtime::UsageError for a bad option value (naming the option).
RunSettings run_settings(const RunOptions& options, const scenario::LoadedScenario& loaded);

// The options that give another process of the same launch these DDS settings.
std::vector<std::string> dds_arguments(const deployment::DdsSettings& settings);

// The scenario's plan as this run executes it: with the recorder when the run is recorded.
scenario::ScenarioPlan effective_plan(const scenario::LoadedScenario& loaded,
                                      const RunSettings& settings);

// Which process hosts each participant of `plan` (effective_plan) in this run.
ProcessLayout process_layout(const scenario::ScenarioPlan& plan, const RunSettings& settings);

// The options that give another process of the same launch these groups.
std::vector<std::string> group_arguments(const std::vector<ProcessGroup>& groups);

}  // namespace maglev::participant
