#include "maglev/participant/run_settings.hpp"

#include <stdexcept>

#include "maglev/runtime/process.hpp"
#include "maglev/scenario/diagnostics.hpp"

namespace maglev::participant {

namespace {
using deployment::TransportProfile;

TransportProfile profile_of(scenario::Deployment::Transport transport) {
  switch (transport) {
    case scenario::Deployment::LAN:
      return TransportProfile::kLan;
    case scenario::Deployment::DISCOVERY_SERVER:
      return TransportProfile::kDiscoveryServer;
    case scenario::Deployment::PEERS:
      return TransportProfile::kPeers;
    case scenario::Deployment::LOCAL:
      break;
  }
  return TransportProfile::kLocal;
}

// "[ID@]ADDRESS[:PORT]": the id defaults to the position in the list (as ROS_DISCOVERY_SERVER).
// Throws std::invalid_argument saying what is wrong with `text`.
deployment::DiscoveryServerSettings parse_server_option(const std::string& text,
                                                        std::size_t position) {
  deployment::DiscoveryServerSettings server;
  std::string address = text;
  server.id = static_cast<std::uint32_t>(position);
  if (const auto at = text.find('@'); at != std::string::npos) {
    const std::string id = text.substr(0, at);
    if (id.empty() || id.size() > 3 || id.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(id) > 255)
      throw std::invalid_argument("'" + text + "': expected an id 0..255 before '@'");
    server.id = static_cast<std::uint32_t>(std::stoi(id));
    address = text.substr(at + 1);
  }
  server.endpoint = deployment::parse_udp_endpoint(address, 11811);
  return server;
}

void apply_deployment(const scenario::LoadedScenario& loaded, RunSettings& settings) {
  auto& dds = settings.dds;
  const auto& block = loaded.scenario.deployment();
  dds.transport = profile_of(block.transport());
  dds.interfaces.assign(block.interface().begin(), block.interface().end());
  dds.shared_memory = block.shared_memory();
  dds.data_sharing = block.data_sharing();
  for (const auto& server : block.discovery_server()) {
    deployment::DiscoveryServerSettings parsed;
    parsed.endpoint = deployment::parse_udp_endpoint(server.address(), 0);
    parsed.endpoint.port = static_cast<std::uint16_t>(server.port());
    parsed.id = server.id();
    dds.discovery_servers.push_back(parsed);
    if (server.start()) settings.servers_to_start.push_back(parsed);
  }
  for (const auto& peer : block.peer())
    dds.peers.push_back(deployment::parse_udp_endpoint(peer, 0));
  if (block.has_security_dir()) {
    const std::filesystem::path dir = block.security_dir();
    dds.security_dir = dir.is_absolute() ? dir : loaded.path.parent_path() / dir;
  }
}

// Beside a real-time run the observers read sample batches (plan.hpp).
scenario::ScenarioPlan with_observers_fed(const scenario::LoadedScenario& loaded,
                                          scenario::ScenarioPlan plan) {
  if (!scenario::effective_lockstep(loaded.scenario).real_time) return plan;
  return scenario::with_batch_fed_observers(std::move(plan));
}

// The scenario's groups, or the command line's instead; checked against the plan.
std::vector<ProcessGroup> resolve_groups(const RunOptions& options,
                                         const scenario::LoadedScenario& loaded,
                                         const deployment::DdsSettings& dds) {
  std::vector<ProcessGroup> groups;
  if (!options.groups.empty()) {
    for (const auto& text : options.groups) groups.push_back(parse_group(text));
    try {
      groups = check_groups(with_observers_fed(loaded, loaded.plan), std::move(groups));
    } catch (const std::exception& error) {
      throw runtime::UsageError(std::string("--group: ") + error.what());
    }
  } else {
    const auto& block = loaded.scenario.deployment().group();
    for (const auto& group : block) {
      ProcessGroup parsed{group.name(), {group.participant().begin(), group.participant().end()}};
      if (parsed.name.empty()) parsed.name = default_group_name(parsed.members);
      groups.push_back(std::move(parsed));
    }
    try {
      groups = check_groups(with_observers_fed(loaded, loaded.plan), std::move(groups));
    } catch (const std::exception& error) {
      const auto at = loaded.locations.find("deployment.group");
      throw scenario::ScenarioError(scenario::Diagnostic{loaded.file_label, at.line, at.column,
                                                         "deployment.group", error.what()});
    }
  }
  // DDS-Security grants each participant its own identity and topics; a group has neither.
  if (!groups.empty() && !dds.security_dir.empty())
    throw runtime::UsageError(
        "groups run without DDS-Security: each secured participant holds "
        "its own certificate and permissions");
  return groups;
}

// The run options under a heading of their own in the usage, after the program's own.
constexpr const char* kRunOptionsGroup = "Run options (the same for every process of a launch)";

void in_run_group(CLI::App& app, std::size_t first) {
  const auto added = app.get_options();
  for (std::size_t i = first; i < added.size(); ++i) added[i]->group(kRunOptionsGroup);
}

}  // namespace

void add_dds_options(CLI::App& app, RunOptions& options) {
  const std::size_t first = app.get_options().size();
  runtime::add_integer(app, "--domain", options.domain, 0, 232,
                       "DDS domain (default: the scenario's domain_id)", "N", "0..232");
  runtime::add_integer(app, "--run-id", options.run_id, 0, 0xffffffffLL,
                       "the run id every sample carries (default: the scenario's run_id)", "N",
                       "0..4294967295");
  app.add_option("--session", options.session,
                 "the launch's session, the same on every host of it (1..32 of A-Z a-z 0-9 - _)")
      ->type_name("S")
      ->check(
          runtime::check_with([](const std::string& text) { deployment::check_session(text); }));
  app.add_option("--qos", options.qos,
                 "Fast DDS QoS profiles (default: the shipped maglev_qos.xml)")
      ->type_name("FILE");
  app.add_option("--transport", options.transport,
                 "where DDS traffic goes (default: the scenario's deployment, else local)")
      ->type_name("local|lan|discovery-server|peers")
      ->check(
          runtime::check_with([](const std::string& text) { deployment::parse_profile(text); }));
  app.add_option("--interface", options.interfaces,
                 "a network interface (name or IPv4 address) for lan, discovery-server and peers")
      ->type_name("NAME")
      ->allow_extra_args(false);
  app.add_option("--discovery-server", options.discovery_servers,
                 "a discovery server (id: its position in the list unless given; port 11811)")
      ->type_name("[ID@]ADDR[:PORT]")
      ->allow_extra_args(false)
      ->check(runtime::check_with([](const std::string& text) { parse_server_option(text, 0); }));
  app.add_option("--peer", options.peers, "a peer to discover by unicast (transport peers)")
      ->type_name("ADDR[:PORT]")
      ->allow_extra_args(false)
      ->check(runtime::check_with(
          [](const std::string& text) { deployment::parse_udp_endpoint(text, 0); }));
  runtime::add_flag(app, "--udp-only", options.udp_only,
                    "UDP even between processes of one host (no shared memory)");
  runtime::add_flag(app, "--data-sharing", options.data_sharing,
                    "data-sharing delivery for the lockstep data between processes of one host");
  app.add_option("--security", options.security,
                 "DDS-Security: the lab's directory from maglev-security init")
      ->type_name("DIR");
  app.add_option("--log-level", options.log_level,
                 "trace, debug, info, warn, error, critical or off (default: $MAGLEV_LOG, else "
                 "info)")
      ->type_name("LEVEL")
      ->check(runtime::log_level_check());
  in_run_group(app, first);
}

void add_run_options(CLI::App& app, RunOptions& options) {
  add_dds_options(app, options);
  const std::size_t first = app.get_options().size();
  app.add_option("--record", options.record,
                 "record the run to this MCAP file (default: the scenario's record block)")
      ->type_name("FILE");
  // maglev-run --live asks the producers for their sample batches (for maglev-live) even when
  // the run is not recorded.
  runtime::add_flag(app, "--live-feed", options.live_feed,
                    "hand sample batches to a live viewer (maglev-run --live gives it)");
  app.add_option("--group", options.groups,
                 "run these participants in one process (maglev-group), with no DDS between "
                 "them; repeatable, replaces the scenario's deployment.group")
      ->type_name("[NAME=]A,B,...")
      ->allow_extra_args(false)
      ->check(runtime::check_with([](const std::string& text) { parse_group(text); }));
  in_run_group(app, first);
}

deployment::DdsSettings dds_settings(const RunOptions& options, deployment::DdsSettings dds) {
  // Every value was checked as it was parsed (add_dds_options): these conversions hold.
  if (options.domain) dds.domain_id = static_cast<std::uint32_t>(*options.domain);
  if (options.run_id) dds.run_id = static_cast<std::uint32_t>(*options.run_id);
  if (options.session) dds.session = *options.session;
  dds.qos_file = options.qos.value_or(runtime::default_qos_file().string());
  // A transport given on the command line replaces the scenario's deployment on this host.
  if (options.transport) dds.transport = deployment::parse_profile(*options.transport);
  if (!options.interfaces.empty()) dds.interfaces = options.interfaces;
  if (options.udp_only) dds.shared_memory = false;
  if (options.data_sharing) dds.data_sharing = true;
  if (!options.discovery_servers.empty()) {
    dds.discovery_servers.clear();
    for (std::size_t i = 0; i < options.discovery_servers.size(); ++i)
      dds.discovery_servers.push_back(parse_server_option(options.discovery_servers[i], i));
  }
  if (!options.peers.empty()) {
    dds.peers.clear();
    for (const auto& peer : options.peers)
      dds.peers.push_back(deployment::parse_udp_endpoint(peer, 0));
  }
  if (options.security) dds.security_dir = *options.security;
  try {
    deployment::check_dds_settings(dds);
  } catch (const std::invalid_argument& error) {
    throw runtime::UsageError(std::string("deployment: ") + error.what());
  }
  return dds;
}

RunSettings run_settings(const RunOptions& options, const scenario::LoadedScenario& loaded) {
  const auto& scenario = loaded.scenario;
  RunSettings settings;
  settings.dds.domain_id = scenario.domain_id();
  settings.dds.run_id = scenario.run_id();
  apply_deployment(loaded, settings);
  settings.dds = dds_settings(options, settings.dds);
  // Servers named on the command line replace the scenario's; maglev-run starts those on its
  // host (a lab that runs its own gives them `start: false` in the scenario instead).
  if (!options.discovery_servers.empty())
    settings.servers_to_start = settings.dds.discovery_servers;

  settings.groups = resolve_groups(options, loaded, settings.dds);
  settings.log_level = options.log_level.value_or("");
  settings.live_feed = options.live_feed;
  if (scenario.has_record() || options.record) {
    RecordSettings record;
    const auto& block = scenario.record();
    record.path = options.record.value_or(block.path());
    switch (block.compression()) {
      case maglev::scenario::Record::ZSTD:
        record.compression = "zstd";
        break;
      case maglev::scenario::Record::LZ4:
        record.compression = "lz4";
        break;
      case maglev::scenario::Record::NONE:
        record.compression = "";
        break;
    }
    record.chunk_size_bytes = block.chunk_size_bytes();
    record.flush_interval_s = block.flush_interval_s();
    record.batched = block.transport() == maglev::scenario::Record::BATCHED;
    settings.record = record;
  }
  return settings;
}

std::vector<std::string> dds_arguments(const deployment::DdsSettings& dds) {
  std::vector<std::string> args = {"--domain", std::to_string(dds.domain_id), "--run-id",
                                   std::to_string(dds.run_id)};
  if (!dds.session.empty()) args.insert(args.end(), {"--session", dds.session});
  args.insert(args.end(), {"--qos", dds.qos_file.string(), "--transport",
                           std::string(deployment::profile_name(dds.transport))});
  for (const auto& name : dds.interfaces) args.insert(args.end(), {"--interface", name});
  if (!dds.shared_memory) args.emplace_back("--udp-only");
  if (dds.data_sharing) args.emplace_back("--data-sharing");
  for (const auto& server : dds.discovery_servers)
    args.insert(args.end(),
                {"--discovery-server", std::to_string(server.id) + "@" + server.endpoint.address +
                                           ":" + std::to_string(server.endpoint.port)});
  for (const auto& peer : dds.peers)
    args.insert(args.end(),
                {"--peer", peer.address + (peer.port != 0 ? ":" + std::to_string(peer.port) : "")});
  if (!dds.security_dir.empty())
    args.insert(args.end(), {"--security", std::filesystem::absolute(dds.security_dir).string()});
  return args;
}

scenario::ScenarioPlan effective_plan(const scenario::LoadedScenario& loaded,
                                      const RunSettings& settings) {
  return with_observers_fed(
      loaded, settings.record ? scenario::with_recorder(loaded.plan, settings.record->batched)
                              : loaded.plan);
}

ProcessLayout process_layout(const scenario::ScenarioPlan& plan, const RunSettings& settings) {
  return ProcessLayout(plan, settings.groups);
}

std::vector<std::string> group_arguments(const std::vector<ProcessGroup>& groups) {
  std::vector<std::string> args;
  for (const auto& group : groups) {
    std::string text = group.name + "=";
    for (std::size_t i = 0; i < group.members.size(); ++i)
      text += (i == 0 ? "" : ",") + group.members[i];
    args.insert(args.end(), {"--group", text});
  }
  return args;
}

}  // namespace maglev::participant
