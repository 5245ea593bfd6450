#pragma once
// Test "hosts" on one machine: network namespaces joined by a bridge, addresses from
// 198.18.0.0/15 (reserved for network benchmarking), each with its own eth0 and loopback.
// Made by the test, removed (with everything in them) when the object goes. Needs root and
// iproute2; available() says whether this machine can make them.

#include <string>
#include <vector>

namespace maglev::testing {

class TestHosts {
 public:
  // Hosts named `names` ("a", "b", ...) with addresses 198.18.0.1, .2, ... on one switch.
  explicit TestHosts(const std::vector<std::string>& names);
  ~TestHosts();
  TestHosts(const TestHosts&) = delete;
  TestHosts& operator=(const TestHosts&) = delete;

  static bool available();  // root, `ip`, and a namespace can be made

  // argv run inside host `name`.
  std::vector<std::string> on(const std::string& name, std::vector<std::string> argv) const;
  std::string address(const std::string& name) const;
  // Cuts (or restores) the host's link to the switch.
  void set_link(const std::string& name, bool up) const;
  // Packets the host has sent on its eth0 since it was made.
  long tx_packets(const std::string& name) const;

 private:
  std::string ns(const std::string& name) const { return prefix_ + "-" + name; }
  void remove_all() const;
  std::string prefix_;
  std::vector<std::string> names_;
};

}  // namespace maglev::testing
