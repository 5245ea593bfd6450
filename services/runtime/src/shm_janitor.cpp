#include "maglev/runtime/shm_janitor.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <regex>
#include <system_error>

namespace maglev::runtime {

namespace {

std::set<std::string> entries(const std::filesystem::path& dir) {
  std::set<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error))
    names.insert(entry.path().filename().string());
  return names;
}

// A lock file nobody holds: we get the exclusive lock at once (and drop it with the fd).
bool unlocked(const std::filesystem::path& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

// Younger than this, a lock file may belong to a participant that has not locked it yet.
constexpr auto kMinimumAge = std::chrono::seconds(1);

bool old_enough(const std::filesystem::path& file) {
  std::error_code error;
  const auto written = std::filesystem::last_write_time(file, error);
  return !error && std::filesystem::file_time_type::clock::now() - written > kMinimumAge;
}

// The low 16 bits (all a GUID prefix keeps of a pid) of every running process's pid.
std::set<unsigned> running_low_pids() {
  std::set<unsigned> pids;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", error)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    pids.insert(static_cast<unsigned>(std::stoul(name) & 0xFFFFUL));
  }
  return pids;
}

bool port_of_domain(const std::string& lock_name, std::uint32_t domain) {
  // fastrtps_port<N>_el: N is one of the domain's RTPS ports.
  const std::string digits = lock_name.substr(13, lock_name.size() - 16);
  const unsigned long port = std::stoul(digits);
  const unsigned long base = 7400UL + 250UL * domain;
  return port >= base && port < base + 250UL;
}

}  // namespace

ShmJanitor::ShmJanitor(std::filesystem::path dir, std::optional<std::uint32_t> domain)
    : dir_(std::move(dir)), before_(entries(dir_)), domain_(domain) {}

std::size_t ShmJanitor::sweep() const {
  static const std::regex segment_lock("fastrtps_[0-9a-z]{16}_el");
  static const std::regex port_lock("fastrtps_port[0-9]{1,5}_el");
  // fast_datasharing_<vendor 01.0f>.<host id, 2 octets>.<pid, low octet first>.<…>_<entity>
  static const std::regex pool(
      "fast_datasharing_01\\.0f\\.[0-9a-f]{2}\\.[0-9a-f]{2}\\.([0-9a-f]{2})\\.([0-9a-f]{2})\\..*");
  std::size_t removed = 0;
  std::error_code ignored;
  std::optional<std::set<unsigned>> running;  // read once, when a pool is found
  for (const auto& name : entries(dir_)) {
    if (before_.count(name) > 0) continue;
    if (std::smatch octets; std::regex_match(name, octets, pool)) {
      const unsigned pid16 = static_cast<unsigned>(std::stoul(octets[1].str(), nullptr, 16) |
                                                   (std::stoul(octets[2].str(), nullptr, 16) << 8));
      if (!old_enough(dir_ / name)) continue;
      if (!running) running = running_low_pids();
      if (running->count(pid16) == 0 && std::filesystem::remove(dir_ / name, ignored)) ++removed;
      continue;
    }
    const bool segment = std::regex_match(name, segment_lock);
    const bool port = !segment && std::regex_match(name, port_lock);
    if (!segment && !port) continue;
    if (port && domain_ && !port_of_domain(name, *domain_)) continue;
    if (!old_enough(dir_ / name) || !unlocked(dir_ / name)) continue;
    const std::string base = name.substr(0, name.size() - 3);
    std::filesystem::remove(dir_ / base, ignored);
    std::filesystem::remove(dir_ / name, ignored);
    if (port) std::filesystem::remove(dir_ / ("sem." + base + "_mutex"), ignored);
    ++removed;
  }
  return removed;
}

}  // namespace maglev::runtime
