#pragma once
// Fast DDS's shared-memory transport leaves its files in /dev/shm when a process is killed
// (fastrtps_<16 hex> segments, fastrtps_port<N> ports, each with an "_el" lock file that its
// owners hold locked). The launcher notes what is there before a launch and, once every child
// has exited, removes what the launch added and nobody holds any more — the same test as
// `fastdds shm clean`, restricted to files this launch could have made.

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>

namespace maglev::runtime {

class ShmJanitor {
 public:
  explicit ShmJanitor(std::filesystem::path dir = "/dev/shm");
  // Removes the Fast DDS files that appeared since construction and whose lock is free;
  // returns how many segments and ports it removed.
  std::size_t sweep() const;

 private:
  std::filesystem::path dir_;
  std::set<std::string> before_;
};

}  // namespace maglev::runtime
