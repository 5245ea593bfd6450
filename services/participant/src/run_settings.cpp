#include "maglev/participant/run_settings.hpp"

#include <stdexcept>

#include "maglev/runtime/process.hpp"

namespace maglev::participant {

namespace {
using deployment::TransportProfile;

const std::set<std::string> kValueOptions = {"domain",    "run-id", "session",   "qos",
                                             "log-level", "record", "transport", "security"};
// --live-feed: maglev-run --live asks the producers for their sample batches (for maglev-live)
// even when the run is not recorded.
const std::set<std::string> kFlags = {"udp-only", "live-feed"};
const std::set<std::string> kRepeatable = {"interface", "discovery-server", "peer"};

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
deployment::DiscoveryServerSettings parse_server_option(const std::string& text,
                                                        std::size_t position) {
  deployment::DiscoveryServerSettings server;
  std::string address = text;
  server.id = static_cast<std::uint32_t>(position);
  if (const auto at = text.find('@'); at != std::string::npos) {
    const std::string id = text.substr(0, at);
    if (id.empty() || id.size() > 3 || id.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(id) > 255)
      throw runtime::UsageError("--discovery-server '" + text +
                                "': expected an id 0..255 before '@'");
    server.id = static_cast<std::uint32_t>(std::stoi(id));
    address = text.substr(at + 1);
  }
  try {
    server.endpoint = deployment::parse_udp_endpoint(address, 11811);
  } catch (const std::invalid_argument& error) {
    throw runtime::UsageError("--discovery-server " + std::string(error.what()));
  }
  return server;
}

void apply_deployment(const scenario::LoadedScenario& loaded, RunSettings& settings) {
  auto& dds = settings.dds;
  const auto& block = loaded.scenario.deployment();
  dds.transport = profile_of(block.transport());
  dds.interfaces.assign(block.interface().begin(), block.interface().end());
  dds.shared_memory = block.shared_memory();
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
}  // namespace

runtime::CommandLine run_command_line(int argc, char** argv, std::set<std::string> options,
                                      std::set<std::string> flags,
                                      std::set<std::string> repeatable) {
  options.insert(kValueOptions.begin(), kValueOptions.end());
  flags.insert(kFlags.begin(), kFlags.end());
  repeatable.insert(kRepeatable.begin(), kRepeatable.end());
  return runtime::CommandLine(argc, argv, options, flags, repeatable);
}

deployment::DdsSettings dds_settings(const runtime::CommandLine& args,
                                     deployment::DdsSettings dds) {
  if (const auto domain = args.integer("domain")) {
    if (*domain < 0 || *domain > 232)
      throw runtime::UsageError("--domain: expected 0..232, got " + std::to_string(*domain));
    dds.domain_id = static_cast<std::uint32_t>(*domain);
  }
  if (const auto run_id = args.integer("run-id")) {
    if (*run_id < 0 || *run_id > 0xffffffffLL)
      throw runtime::UsageError("--run-id: expected 0..4294967295, got " + std::to_string(*run_id));
    dds.run_id = static_cast<std::uint32_t>(*run_id);
  }
  if (const auto session = args.value("session")) {
    try {
      deployment::check_session(*session);
    } catch (const std::invalid_argument& error) {
      throw runtime::UsageError(std::string("--session: ") + error.what());
    }
    dds.session = *session;
  }
  dds.qos_file = args.value("qos").value_or(runtime::default_qos_file().string());
  // A transport given on the command line replaces the scenario's deployment on this host.
  if (const auto transport = args.value("transport")) {
    try {
      dds.transport = deployment::parse_profile(*transport);
    } catch (const std::invalid_argument& error) {
      throw runtime::UsageError(std::string("--transport: ") + error.what());
    }
  }
  if (!args.values("interface").empty()) dds.interfaces = args.values("interface");
  if (args.flag("udp-only")) dds.shared_memory = false;
  if (const auto servers = args.values("discovery-server"); !servers.empty()) {
    dds.discovery_servers.clear();
    for (std::size_t i = 0; i < servers.size(); ++i)
      dds.discovery_servers.push_back(parse_server_option(servers[i], i));
  }
  if (const auto peers = args.values("peer"); !peers.empty()) {
    dds.peers.clear();
    for (const auto& peer : peers) {
      try {
        dds.peers.push_back(deployment::parse_udp_endpoint(peer, 0));
      } catch (const std::invalid_argument& error) {
        throw runtime::UsageError(std::string("--peer ") + error.what());
      }
    }
  }
  if (const auto dir = args.value("security")) dds.security_dir = *dir;
  try {
    deployment::check_dds_settings(dds);
  } catch (const std::invalid_argument& error) {
    throw runtime::UsageError(std::string("deployment: ") + error.what());
  }
  return dds;
}

RunSettings run_settings(const runtime::CommandLine& args, const scenario::LoadedScenario& loaded) {
  const auto& scenario = loaded.scenario;
  RunSettings settings;
  settings.dds.domain_id = scenario.domain_id();
  settings.dds.run_id = scenario.run_id();
  apply_deployment(loaded, settings);
  settings.dds = dds_settings(args, settings.dds);
  // Servers named on the command line replace the scenario's; maglev-run starts those on its
  // host (a lab that runs its own gives them `start: false` in the scenario instead).
  if (!args.values("discovery-server").empty())
    settings.servers_to_start = settings.dds.discovery_servers;

  settings.log_level = args.value("log-level").value_or("");
  settings.live_feed = args.flag("live-feed");
  if (scenario.has_record() || args.value("record")) {
    RecordSettings record;
    const auto& block = scenario.record();
    record.path = args.value("record").value_or(block.path());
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
  return settings.record ? scenario::with_recorder(loaded.plan, settings.record->batched)
                         : loaded.plan;
}

}  // namespace maglev::participant
