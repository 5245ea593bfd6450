#pragma once
// Where a process's threads run: the CPUs it may use and a real-time priority (SCHED_FIFO),
// for a rig PC with cores to spare (docs/benchmarks.md, "The rig loop's tail"). Applied
// before the process starts any thread, so every thread it makes (DDS's, the bridge's)
// inherits it.

#include <optional>
#include <string>
#include <vector>

namespace maglev::runtime {

struct Scheduling {
  std::vector<int> cpus;  // none: every CPU
  std::optional<int> rt_priority;
};

// "0,2-3" -> {0, 2, 3}. Throws std::invalid_argument saying what is wrong.
std::vector<int> parse_cpu_list(const std::string& text);

// Throws std::runtime_error naming what the kernel refused: a CPU this host does not have, a
// priority without CAP_SYS_NICE.
void apply_scheduling(const Scheduling& scheduling);

// The lowest CFS priority (nice 19) for this thread and every thread it starts after: for a
// process beside a real-time loop (a shadow plant), which then takes only the CPU the loop
// leaves. A failure is logged, not thrown: it is an economy, not a condition of the run.
void run_in_background();

}  // namespace maglev::runtime
