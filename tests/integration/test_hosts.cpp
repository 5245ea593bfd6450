#include "test_hosts.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>

#include "process_runner.hpp"

namespace maglev::testing {

namespace {

void ip(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"ip"};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto r = run_command(argv, std::chrono::seconds(10));
  if (r.exit_code != 0) {
    std::string line;
    for (const auto& a : argv) line += a + " ";
    throw std::runtime_error("test hosts: `" + line + "` failed: " + r.err);
  }
}

}  // namespace

bool TestHosts::available() {
  if (geteuid() != 0) return false;
  const std::string probe = "mlvprobe" + std::to_string(getpid());
  const auto made = run_command({"ip", "netns", "add", probe}, std::chrono::seconds(10));
  if (made.exit_code != 0) return false;
  run_command({"ip", "netns", "del", probe}, std::chrono::seconds(10));
  return true;
}

TestHosts::TestHosts(const std::vector<std::string>& names)
    : prefix_("mlv" + std::to_string(getpid())), names_(names) {
  ip({"netns", "add", ns("sw")});
  try {
    // The switch: a bridge in a namespace of its own, so the machine itself is not touched.
    ip({"-n", ns("sw"), "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"});
    ip({"-n", ns("sw"), "link", "set", "br0", "up"});
    for (std::size_t i = 0; i < names_.size(); ++i) {
      const std::string host = ns(names_[i]);
      const std::string port = prefix_ + names_[i] + "p";
      const std::string end = prefix_ + names_[i] + "h";
      ip({"netns", "add", host});
      ip({"link", "add", port, "netns", ns("sw"), "type", "veth", "peer", "name", end, "netns",
          host});
      ip({"-n", ns("sw"), "link", "set", port, "master", "br0", "up"});
      ip({"-n", host, "link", "set", end, "name", "eth0"});
      ip({"-n", host, "addr", "add", address(names_[i]) + "/24", "dev", "eth0"});
      ip({"-n", host, "link", "set", "eth0", "up"});
      ip({"-n", host, "link", "set", "lo", "up"});
      // No IPv6 router solicitations: the host's traffic is only what the run sends.
      run_command(on(names_[i], {"sysctl", "-qw", "net.ipv6.conf.all.disable_ipv6=1"}),
                  std::chrono::seconds(10));
    }
  } catch (...) {
    remove_all();
    throw;
  }
}

TestHosts::~TestHosts() {
  remove_all();
}

// Deleting a namespace deletes its ends of the veth pairs, and so the pairs.
void TestHosts::remove_all() const {
  for (const auto& name : names_)
    run_command({"ip", "netns", "del", ns(name)}, std::chrono::seconds(10));
  run_command({"ip", "netns", "del", ns("sw")}, std::chrono::seconds(10));
}

std::vector<std::string> TestHosts::on(const std::string& name,
                                       std::vector<std::string> argv) const {
  argv.insert(argv.begin(), {"ip", "netns", "exec", ns(name)});
  return argv;
}

std::string TestHosts::address(const std::string& name) const {
  const auto at = std::find(names_.begin(), names_.end(), name);
  if (at == names_.end()) throw std::invalid_argument("no test host " + name);
  return "198.18.0." + std::to_string(1 + (at - names_.begin()));
}

void TestHosts::set_link(const std::string& name, bool up) const {
  ip({"-n", ns(name), "link", "set", "eth0", up ? "up" : "down"});
}

long TestHosts::tx_packets(const std::string& name) const {
  const auto r = run_command(on(name, {"cat", "/sys/class/net/eth0/statistics/tx_packets"}),
                             std::chrono::seconds(10));
  if (r.exit_code != 0) throw std::runtime_error("cannot read eth0's counters of " + name);
  return std::stol(r.out);
}

}  // namespace maglev::testing
