#pragma once
// Where a process's DDS traffic goes and which run it belongs to: the domain, the run's
// partition (run id and the launch's session nonce), the transport profile and, when the run
// is secured, the DDS-Security files. Every process of one launch gets the same settings
// (maglev-run passes them on; --print-commands prints them), so they meet; two launches of the
// same scenario differ in their session and never see each other.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace maglev::deployment {

enum class TransportProfile {
  kLocal,            // shared memory + UDP on 127.0.0.1 only: nothing leaves the host
  kLan,              // UDP on named interfaces (+ shared memory), simple (multicast) discovery
  kDiscoveryServer,  // UDP on named interfaces, clients of fast-discovery-server(s)
  kPeers,            // UDP on named interfaces, unicast discovery to listed peers, no multicast
};

// "local", "lan", "discovery-server", "peers".
std::string_view profile_name(TransportProfile profile);
// Throws std::invalid_argument naming the value and the accepted names.
TransportProfile parse_profile(std::string_view name);

struct UdpEndpoint {
  std::string address;  // dotted IPv4
  std::uint16_t port = 0;
  bool operator==(const UdpEndpoint&) const = default;
};

struct DiscoveryServerSettings {
  UdpEndpoint endpoint{"", 11811};
  std::uint32_t id = 0;  // 0..255: the server's GUID prefix 44.53.<id>.5f.45.50.52.4f.53.49.4d.41
  bool operator==(const DiscoveryServerSettings&) const = default;
};

// How a participant takes part in discovery-server discovery.
enum class DiscoveryRole {
  kClient,       // learns only what its own endpoints match (every lockstep participant)
  kSuperClient,  // learns every endpoint of the run (the recorder, observers)
};

struct DdsSettings {
  std::uint32_t domain_id = 0;
  std::uint32_t run_id = 1;
  // A nonce per launch, "" for none: the partition is maglev-run-<run_id>[-<session>].
  std::string session;
  std::filesystem::path qos_file;
  TransportProfile transport = TransportProfile::kLocal;
  // lan / discovery-server / peers: interface names or IPv4 addresses; empty: every interface.
  std::vector<std::string> interfaces;
  // Off: UDP only, even between processes on one host (test "hosts" in network namespaces
  // share /dev/shm; a lab may want one path to firewall).
  bool shared_memory = true;
  std::vector<DiscoveryServerSettings> discovery_servers;  // discovery-server
  std::vector<UdpEndpoint> peers;                          // peers (port 0: the domain's ports)
  // DDS-Security on: the directory maglev-security init wrote ("" = off).
  std::filesystem::path security_dir;
  // Data-sharing delivery for the lockstep data profiles (runtime::DdsContext).
  bool data_sharing = false;
};

// The partition every entity of the run lives in: two runs (or two launches) never meet.
std::string run_partition(const DdsSettings& settings);
std::string run_partition(std::uint32_t run_id, std::string_view session = {});

// A fresh session nonce: 12 hex digits from the kernel's random source.
std::string make_session_nonce();
// Letters, digits, '-' and '_', 1..32 characters; throws std::invalid_argument otherwise.
void check_session(std::string_view session);

// "198.18.0.3" or "198.18.0.3:11811" (port 1..65535). Throws std::invalid_argument saying
// what is wrong with `text`.
UdpEndpoint parse_udp_endpoint(std::string_view text, std::uint16_t default_port);

// The IPv4 addresses of this host's interfaces, by name ("lo" -> {"127.0.0.1"}).
struct HostInterface {
  std::string name;
  std::string address;
};
std::vector<HostInterface> host_interfaces();

// `interfaces` (names or addresses) as this host's IPv4 addresses. Throws
// std::invalid_argument naming an interface this host does not have (and listing those it
// has), or an address that is not one of its own.
std::vector<std::string> resolve_interfaces(const std::vector<std::string>& interfaces);

// Checks what can be checked before anything starts: interfaces exist here, addresses parse,
// the profile has what it needs (a server for discovery-server, peers for peers). Throws
// std::invalid_argument with the reason.
void check_dds_settings(const DdsSettings& settings);

}  // namespace maglev::deployment
