#pragma once
// Hosts one pure component as a lockstep DDS participant: one writer per output port, one
// reader per input port, the status writer and the grant reader. Samples drive a StepEngine
// from the readers' listener threads, so a step runs the moment its inputs arrive (no extra
// thread hop), and publishes from there.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/step_engine.hpp"
#include "maglev/deployment/dds_settings.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace maglev::runtime {

struct HostOptions {
  std::string name;
  deployment::DdsSettings dds;
  StepEngineConfig engine;
  // Per output port, the participants the scenario has read it; per input port, the one that
  // writes it. The run starts only once exactly these are matched (by name).
  std::vector<std::vector<std::string>> expected_readers;
  std::vector<std::string> expected_writers;
  // Per output port, which steps' samples go on DDS: those of every n-th step, the only ones
  // its readers read (ProcessLayout::delivery_stride). Missing or 1: every sample. Each sample
  // is digested and batched whatever its stride.
  std::vector<std::uint32_t> delivery_strides;
  // Per output and input port, whether its topic travels in blocks, several steps per message
  // on its block topic (ProcessLayout::delivered_in_blocks; missing: no). A host sends its
  // blocks each time its engine stops, so a sample waits only for the steps computed with it.
  std::vector<bool> block_outputs;
  std::vector<bool> block_inputs;
  std::uint32_t window_steps = 64;  // the clock's window; progress is reported twice per window
  double ready_timeout_s = 30.0;
  double stall_timeout_s = 10.0;
  double liveliness_timeout_s = 0.5;  // silence after which the clock counts as lost
  // The run is recorded with batches: hand every published sample to the recorder.
  bool record_batches = false;
  // Publish the batches for readers nobody waits for too: a live viewer (maglev-run --live),
  // an observer beside a real-time run that reads this participant's outputs.
  bool unwaited_batches = false;
  bool real_time = false;  // steps paced by the wall clock; missing samples skipped, counted
  // Beside a real-time run (a shadow plant): its inputs are taken from their writers' sample
  // batches (expected_writers), read best effort: the loop's writers gain no reader, repair
  // nothing and wait for nothing for it; a batch it misses is steps it skips.
  bool inputs_from_batches = false;
};

// Exit codes of participant processes (and of the clock).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,   // this process met an error (model, protocol, DDS)
  kExitAborted = 2,  // the run was aborted (another participant failed, or the clock)
  kExitTimeout = 3,  // nobody started the run, or it stalled
  kExitUsage = 4,    // bad command line or scenario
  kExitInterrupted = 130,
};

class DdsContext;

// What of `writers` (each with the participants that must read it) and `readers` (each with
// the participant that must write it, "" for anyone) is not matched yet, e.g.
// "readers of bogie/truth 0/1 (sensors); writer of bogie/coil_current (amplifier)". Only the
// named participants count: a monitor reading a topic is not its consumer.
std::string describe_unmatched(
    const DdsContext& dds,
    const std::vector<std::pair<std::string, eprosima::fastdds::dds::DataWriter*>>& writers,
    const std::vector<std::vector<std::string>>& expected_readers,
    const std::vector<std::pair<std::string, eprosima::fastdds::dds::DataReader*>>& readers,
    const std::vector<std::string>& expected_writers);
// The same, with the recorder's batch writer (when there is one) expecting the recorder.
std::string describe_unmatched(
    const DdsContext& dds,
    std::vector<std::pair<std::string, eprosima::fastdds::dds::DataWriter*>> writers,
    std::vector<std::vector<std::string>> expected_readers,
    const std::vector<std::pair<std::string, eprosima::fastdds::dds::DataReader*>>& readers,
    const std::vector<std::string>& expected_writers,
    eprosima::fastdds::dds::DataWriter* batch_writer);

class ParticipantHost {
 public:
  ParticipantHost(Component& component, HostOptions options);
  ~ParticipantHost();
  ParticipantHost(const ParticipantHost&) = delete;
  ParticipantHost& operator=(const ParticipantHost&) = delete;

  // Connects, runs every step, reports; returns the process exit code.
  int run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maglev::runtime
