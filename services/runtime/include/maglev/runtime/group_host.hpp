#pragma once
// Hosts several components in one process as one lockstep DDS participant (maglev-group):
// inside, their StepEngines hand samples to each other in memory, exactly as the fused runner
// does; outside, the group has one reader per topic it reads from other processes and one
// writer per output another process reads. Each member keeps its own publish path (digest,
// observer, recording), so a grouped run publishes the samples and the digest of the same run
// with every participant in its own process.

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/step_engine.hpp"
#include "maglev/deployment/dds_settings.hpp"

namespace maglev::runtime {

struct GroupMember {
  std::string name;
  Component* component = nullptr;  // outlives the host
  StepEngineConfig engine;
  // Per output port, the processes outside the group that read it: a DDS writer only if any.
  std::vector<std::vector<std::string>> outside_readers;
  // Per output port, as HostOptions::delivery_strides.
  std::vector<std::uint32_t> delivery_strides;
  // Per output port, as HostOptions::block_outputs.
  std::vector<bool> block_outputs;
};

struct GroupHostOptions {
  std::string name;  // the group's process and DDS participant name
  deployment::DdsSettings dds;
  std::vector<GroupMember> members;  // in feedthrough order
  // Every topic a member reads that no member writes, with the process that writes it.
  std::map<std::string, std::string> outside_producers;
  // Those of them that travel in blocks (HostOptions::block_inputs).
  std::set<std::string> block_inputs;
  std::uint32_t window_steps = 64;
  double ready_timeout_s = 30.0;
  double stall_timeout_s = 10.0;
  double liveliness_timeout_s = 0.5;
  bool record_batches = false;
  bool unwaited_batches = false;  // as HostOptions'
  bool real_time = false;
};

// The key of a group's DONE summary under which each member's digest, sample count and
// partial summary travel; the clock reports them as the members' own.
inline constexpr const char* kGroupMembersKey = "group_members";

class GroupHost {
 public:
  explicit GroupHost(GroupHostOptions options);
  ~GroupHost();
  GroupHost(const GroupHost&) = delete;
  GroupHost& operator=(const GroupHost&) = delete;

  // Connects, runs every step, reports; returns the process exit code (participant_host.hpp).
  int run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev::runtime
