#include "maglev/runtime/scheduling.hpp"

#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace maglev::runtime {

namespace {

int parse_cpu(const std::string& text, const std::string& list) {
  if (text.empty() || text.size() > 4 || text.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("expected CPU numbers like 0,2-3, got '" + list + "'");
  const int cpu = std::stoi(text);
  if (cpu >= CPU_SETSIZE)
    throw std::invalid_argument("CPU " + text + " is beyond " + std::to_string(CPU_SETSIZE - 1));
  return cpu;
}

}  // namespace

std::vector<int> parse_cpu_list(const std::string& text) {
  std::vector<int> cpus;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    const auto dash = item.find('-');
    const int first = parse_cpu(item.substr(0, dash), text);
    const int last = dash == std::string::npos ? first : parse_cpu(item.substr(dash + 1), text);
    if (last < first) throw std::invalid_argument("'" + item + "' is an empty range");
    for (int cpu = first; cpu <= last; ++cpu) cpus.push_back(cpu);
  }
  if (cpus.empty() || text.back() == ',')
    throw std::invalid_argument("expected CPU numbers like 0,2-3, got '" + text + "'");
  return cpus;
}

void apply_scheduling(const Scheduling& scheduling) {
  if (!scheduling.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (const int cpu : scheduling.cpus) CPU_SET(cpu, &set);
    if (::sched_setaffinity(0, sizeof(set), &set) != 0)
      throw std::runtime_error("--cpus: the kernel refused the CPU set (" +
                               std::string(std::strerror(errno)) +
                               "): does this host have those CPUs?");
  }
  if (scheduling.rt_priority) {
    sched_param param{};
    param.sched_priority = *scheduling.rt_priority;
    if (::sched_setscheduler(0, SCHED_FIFO, &param) != 0)
      throw std::runtime_error("--rt-priority " + std::to_string(*scheduling.rt_priority) +
                               ": SCHED_FIFO refused (" + std::strerror(errno) +
                               "): it needs root or CAP_SYS_NICE");
  }
  if (!scheduling.cpus.empty() || scheduling.rt_priority)
    spdlog::debug("scheduling: {} CPU(s), {}", scheduling.cpus.size(),
                  scheduling.rt_priority ? "SCHED_FIFO " + std::to_string(*scheduling.rt_priority)
                                         : std::string("normal priority"));
}

void run_in_background() {
  // On Linux this is the calling thread's nice value, which threads made later inherit.
  if (::setpriority(PRIO_PROCESS, 0, 19) != 0)
    spdlog::warn("could not lower this process to nice 19 ({})", std::strerror(errno));
}

}  // namespace maglev::runtime
