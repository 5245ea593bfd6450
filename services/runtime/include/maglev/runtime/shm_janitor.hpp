#pragma once
// Fast DDS's shared-memory transport leaves its files in /dev/shm when a process is killed
// (fastrtps_<16 hex> segments, fastrtps_port<N> ports, each with an "_el" lock file that its
// owners hold locked). The launcher notes what is there before a launch and, once every child
// has exited, removes what the launch added and nobody holds any more — the same test as
// `fastdds shm clean`, restricted to files this launch could have made: ports of its own
// domain only, and files at least a second old — another launch running beside it (another
// domain, or one just starting) creates its files and then locks them, and a sweep that
// locked one in between broke that participant's shared memory (seen in CI).
// Data-sharing pools (fast_datasharing_<writer GUID>_<entity>, runs with --data-sharing) have
// no lock: their GUID prefix carries the low 16 bits of the writer's pid, and a pool is left
// over when no running process has such a pid.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

namespace maglev::runtime {

class ShmJanitor {
 public:
  // `domain`: the launch's DDS domain (its ports are 7400 + 250 * domain + 0..249); unset:
  // ports of any domain.
  explicit ShmJanitor(std::filesystem::path dir = "/dev/shm",
                      std::optional<std::uint32_t> domain = std::nullopt);
  // Removes the Fast DDS files that appeared since construction and whose lock is free (or,
  // for a data-sharing pool, whose writer's process is gone); returns how many segments,
  // ports and pools it removed.
  std::size_t sweep() const;

 private:
  std::filesystem::path dir_;
  std::set<std::string> before_;
  std::optional<std::uint32_t> domain_;
};

}  // namespace maglev::runtime
