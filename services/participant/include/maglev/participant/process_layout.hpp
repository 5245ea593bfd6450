#pragma once
// Which OS process hosts each participant. By default every participant is a process of its
// own; a group (`maglev-run --group plant,sensors,amplifier`, or the scenario's
// `deployment.group`) puts several in one `maglev-group` process, where they step under one
// engine loop with no DDS between them. On DDS a group is one participant named after it:
// every process asks this layout whose readers and writers it must see matched, and the
// clock which statuses to wait for.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "maglev/scenario/plan.hpp"

namespace maglev::participant {

struct ProcessGroup {
  std::string name;                  // its process (and DDS participant) name
  std::vector<std::string> members;  // participants, in scenario order
};

// "[NAME=]A,B,...": the name defaults to the members joined by '_' after "group_"
// (group_plant_sensors_amplifier). Throws std::invalid_argument saying what is wrong.
ProcessGroup parse_group(const std::string& text);
// "group_" and the members joined by '_'.
std::string default_group_name(const std::vector<std::string>& members);

// Checks `groups` against the plan and puts each one's members in scenario order. Throws
// std::invalid_argument naming the group: a member the scenario does not have, in two groups,
// a rig bridge (its serial and safety threads stay a process of their own), an observer
// beside a real-time run (plan.batch_fed_observers: it reads batches alone), the recorder, a
// group of fewer than two, or a name that is not a valid participant name or is already one.
std::vector<ProcessGroup> check_groups(const scenario::ScenarioPlan& plan,
                                       std::vector<ProcessGroup> groups);

class ProcessLayout {
 public:
  ProcessLayout(const scenario::ScenarioPlan& plan, std::vector<ProcessGroup> groups);

  // The process hosting `participant` (its own name when it is not in a group, and for a name
  // the plan does not have).
  std::string process_of(const std::string& participant) const;
  // The processes hosting `participants`, each once, in their order.
  std::vector<std::string> processes_of(const std::vector<std::string>& participants) const;
  // The processes other than `process` that read `topic`: its writer waits for exactly these.
  std::vector<std::string> outside_readers(const std::string& topic,
                                           const std::string& process) const;
  // Which of `topic`'s samples another process reads: every `stride`-th step. The gcd of the
  // periods of its readers outside `process` when the writer's period `writer_period` divides
  // it (each reader takes the sample of its own steps, step_engine.hpp), else 1; 1 without
  // readers. A sample of another step reaches the digest and the batches, not DDS.
  std::uint32_t delivery_stride(const std::string& topic, const std::string& process,
                                std::uint32_t writer_period) const;
  // Whether `topic` travels several steps per message (SampleBatch messages on
  // topics::block_topic) instead of one sample each: it may (scenario::may_travel_in_blocks),
  // a process other than its writer's reads it, and its writer knows more of its samples at
  // once (its lookahead) than it sends one at a time (its period, the delivery stride).
  bool delivered_in_blocks(const std::string& topic) const;
  // The process that writes `topic`.
  std::string writer_of(const std::string& topic) const;
  // The group a process is, or nullptr.
  const ProcessGroup* group(const std::string& process) const;
  // Every process of the plan, in scenario order (a group where its first member is).
  const std::vector<std::string>& processes() const { return processes_; }
  const std::vector<ProcessGroup>& groups() const { return groups_; }

 private:
  std::vector<ProcessGroup> groups_;
  std::map<std::string, std::string> process_of_;
  std::vector<std::string> processes_;
  std::map<std::string, std::string> producer_of_topic_;
  std::map<std::string, std::vector<std::string>> consumers_of_topic_;
  std::map<std::string, std::uint32_t> period_of_;
  std::map<std::string, std::uint64_t> lookahead_of_;  // in base steps
  std::set<std::string> may_block_;                    // scenario::may_travel_in_blocks
};

}  // namespace maglev::participant
