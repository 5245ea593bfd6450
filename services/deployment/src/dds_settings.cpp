#include "maglev/deployment/dds_settings.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/random.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <memory>
#include <stdexcept>

namespace maglev::deployment {

namespace {
constexpr std::array<std::pair<TransportProfile, std::string_view>, 4> kProfiles = {{
    {TransportProfile::kLocal, "local"},
    {TransportProfile::kLan, "lan"},
    {TransportProfile::kDiscoveryServer, "discovery-server"},
    {TransportProfile::kPeers, "peers"},
}};

bool is_ipv4(std::string_view text) {
  in_addr parsed{};
  return inet_pton(AF_INET, std::string(text).c_str(), &parsed) == 1;
}
}  // namespace

std::string_view profile_name(TransportProfile profile) {
  for (const auto& [value, name] : kProfiles)
    if (value == profile) return name;
  return "?";
}

TransportProfile parse_profile(std::string_view name) {
  for (const auto& [value, profile] : kProfiles)
    if (profile == name) return value;
  throw std::invalid_argument("unknown transport '" + std::string(name) +
                              "': expected one of local, lan, discovery-server, peers");
}

std::string run_partition(std::uint32_t run_id, std::string_view session) {
  std::string partition = "maglev-run-" + std::to_string(run_id);
  if (!session.empty()) partition += "-" + std::string(session);
  return partition;
}

std::string run_partition(const DdsSettings& settings) {
  return run_partition(settings.run_id, settings.session);
}

std::string make_session_nonce() {
  std::array<unsigned char, 6> bytes{};
  if (getrandom(bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size()))
    throw std::runtime_error("cannot read the kernel's random source for a session nonce");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string nonce;
  for (const unsigned char b : bytes) {
    nonce += kHex[b >> 4];
    nonce += kHex[b & 0xf];
  }
  return nonce;
}

void check_session(std::string_view session) {
  const bool valid_chars = std::all_of(session.begin(), session.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_';
  });
  if (session.empty() || session.size() > 32 || !valid_chars)
    throw std::invalid_argument("session '" + std::string(session) +
                                "': expected 1..32 letters, digits, '-' or '_'");
}

UdpEndpoint parse_udp_endpoint(std::string_view text, std::uint16_t default_port) {
  UdpEndpoint endpoint{std::string(text), default_port};
  if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    endpoint.address = std::string(text.substr(0, colon));
    const std::string_view port_text = text.substr(colon + 1);
    unsigned port = 0;
    const auto [end, error] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (error != std::errc() || end != port_text.data() + port_text.size() || port == 0 ||
        port > 65535)
      throw std::invalid_argument("'" + std::string(text) +
                                  "': expected a port in 1..65535 after ':'");
    endpoint.port = static_cast<std::uint16_t>(port);
  }
  if (!is_ipv4(endpoint.address))
    throw std::invalid_argument("'" + std::string(text) +
                                "': expected an IPv4 address (a.b.c.d), optionally with :port");
  return endpoint;
}

std::vector<HostInterface> host_interfaces() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) throw std::runtime_error("cannot list this host's interfaces");
  const std::unique_ptr<ifaddrs, decltype(&freeifaddrs)> owned(list, &freeifaddrs);
  std::vector<HostInterface> found;
  for (const ifaddrs* entry = list; entry != nullptr; entry = entry->ifa_next) {
    if (entry->ifa_addr == nullptr || entry->ifa_addr->sa_family != AF_INET) continue;
    sockaddr_in address{};
    std::copy_n(reinterpret_cast<const char*>(entry->ifa_addr), sizeof address,
                reinterpret_cast<char*>(&address));
    std::array<char, INET_ADDRSTRLEN> text{};
    inet_ntop(AF_INET, &address.sin_addr, text.data(), text.size());
    found.push_back({entry->ifa_name, text.data()});
  }
  return found;
}

std::vector<std::string> resolve_interfaces(const std::vector<std::string>& interfaces) {
  const auto here = host_interfaces();
  const auto describe_here = [&] {
    std::string text;
    for (const auto& i : here) text += (text.empty() ? "" : ", ") + i.name + " " + i.address;
    return text.empty() ? std::string("none") : text;
  };
  std::vector<std::string> addresses;
  for (const auto& wanted : interfaces) {
    std::size_t matches = 0;
    for (const auto& i : here) {
      if (i.name != wanted && i.address != wanted) continue;
      ++matches;
      if (std::find(addresses.begin(), addresses.end(), i.address) == addresses.end())
        addresses.push_back(i.address);
    }
    if (matches == 0)
      throw std::invalid_argument(
          std::string(is_ipv4(wanted) ? "address " : "interface ") + "'" + wanted +
          "' is not on this host (its IPv4 interfaces: " + describe_here() + ")");
  }
  return addresses;
}

void check_dds_settings(const DdsSettings& settings) {
  if (!settings.session.empty()) check_session(settings.session);
  if (settings.data_sharing && !settings.shared_memory)
    throw std::invalid_argument(
        "data-sharing with UDP only: data-sharing bypasses the transports; choose one");
  if (settings.transport == TransportProfile::kLocal) {
    if (!settings.interfaces.empty())
      throw std::invalid_argument(
          "transport local uses loopback and shared memory only: interfaces need lan, "
          "discovery-server or peers");
    return;
  }
  resolve_interfaces(settings.interfaces);
  if (settings.transport == TransportProfile::kDiscoveryServer && !settings.security_dir.empty())
    throw std::invalid_argument(
        "DDS-Security with transport discovery-server: Fast DDS 2.9.1 has no secure discovery "
        "server; use transport lan or peers with --security");
  if (settings.transport == TransportProfile::kDiscoveryServer &&
      settings.discovery_servers.empty())
    throw std::invalid_argument("transport discovery-server needs a server address");
  if (settings.transport == TransportProfile::kPeers && settings.peers.empty())
    throw std::invalid_argument("transport peers needs at least one peer address");
  for (const auto& server : settings.discovery_servers) {
    if (!is_ipv4(server.endpoint.address))
      throw std::invalid_argument("discovery server '" + server.endpoint.address +
                                  "': expected an IPv4 address");
    if (server.id > 255)
      throw std::invalid_argument("discovery server id " + std::to_string(server.id) +
                                  ": expected 0..255");
  }
  for (const auto& peer : settings.peers)
    if (!is_ipv4(peer.address))
      throw std::invalid_argument("peer '" + peer.address + "': expected an IPv4 address");
}

}  // namespace maglev::deployment
