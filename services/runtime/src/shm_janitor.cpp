#include "maglev/runtime/shm_janitor.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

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

}  // namespace

ShmJanitor::ShmJanitor(std::filesystem::path dir) : dir_(std::move(dir)), before_(entries(dir_)) {}

std::size_t ShmJanitor::sweep() const {
  static const std::regex segment_lock("fastrtps_[0-9a-z]{16}_el");
  static const std::regex port_lock("fastrtps_port[0-9]{1,5}_el");
  std::size_t removed = 0;
  std::error_code ignored;
  for (const auto& name : entries(dir_)) {
    if (before_.count(name) > 0) continue;
    const bool segment = std::regex_match(name, segment_lock);
    const bool port = !segment && std::regex_match(name, port_lock);
    if ((!segment && !port) || !unlocked(dir_ / name)) continue;
    const std::string base = name.substr(0, name.size() - 3);
    std::filesystem::remove(dir_ / base, ignored);
    std::filesystem::remove(dir_ / name, ignored);
    if (port) std::filesystem::remove(dir_ / ("sem." + base + "_mutex"), ignored);
    ++removed;
  }
  return removed;
}

}  // namespace maglev::runtime
