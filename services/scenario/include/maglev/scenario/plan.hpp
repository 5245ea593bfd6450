#pragma once
// The derived plan of a scenario: who runs, at which period, with which ports, and in which
// order participants must compute their outputs within a step. Every process and the fused
// runner derive it with this same code, so they agree on the wiring.

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/topics.hpp"
#include "maglev/registry/config_check.hpp"

namespace maglev::scenario {

struct ParticipantPlan {
  std::string name;
  std::uint32_t period_steps = 1;
  std::string kind;        // the component field: bogie_plant, gap_sensors, ...
  std::string executable;  // maglev-plant | maglev-sensors | maglev-amplifier | maglev-controller
  bool observer = false;   // beside the run (a shadow plant): not in the run's digest
  std::vector<maglev::PortDecl> inputs;
  std::vector<maglev::PortDecl> outputs;
};

struct ScenarioPlan {
  std::string file;  // the scenario file, for error messages
  std::int64_t base_step_ns = 0;
  std::int64_t total_steps = 0;
  std::vector<ParticipantPlan> participants;  // scenario order
  // A topological order of participant indices by direct-feedthrough edges (ties in scenario
  // order): computing outputs in this order within a step sees every same-step input.
  std::vector<std::size_t> feedthrough_order;
  std::map<std::string, std::string> producer_of_topic;
  std::map<std::string, std::vector<std::string>> consumers_of_topic;
  // Set by with_batch_fed_observers(): the observers read their inputs from sample batches.
  bool batch_fed_observers = false;

  // Throws ScenarioError "unknown participant 'x' (scenario has: a, b, c)".
  const ParticipantPlan& participant(std::string_view name) const;
  // Index in `participants`, or participants.size() when there is none.
  std::size_t index_of(std::string_view name) const;
  // Every participant's name, in scenario order.
  std::vector<std::string> names() const;
  // The observers' names: participants whose digests the run's leaves out.
  std::set<std::string> observers() const;
};

// A participant's (or a process group's) name: non-empty, letters, digits, '_' and '-' only.
bool valid_participant_name(std::string_view name);

// The recorder's reserved participant name; it subscribes to every topic of the run.
inline constexpr const char* kRecorderName = topics::kRecorderParticipant;

// The plan with the recorder added: it records every topic and runs every base step.
// Per-topic recording: it also consumes every topic (so every writer waits for its reader
// before step 0). Batched recording: it reads the participants' sample batches instead, and
// the data writers do not wait for it. Idempotent.
ScenarioPlan with_recorder(ScenarioPlan plan, bool batched = true);

// Beside a real-time run an observer (a shadow plant) reads its inputs from their writers'
// sample batches, one DDS delivery per half window, instead of from their topics: the loop's
// writers then gain no reader for it, wait for none, and keep their write order
// (docs/benchmarks.md "A shadow fed from batches"). The plan with the observers taken out of
// the topics' consumers. Idempotent.
ScenarioPlan with_batch_fed_observers(ScenarioPlan plan);

// Whether a batch-fed observer reads an output of `participant`, which then publishes its
// sample batches whether or not the run is recorded.
bool feeds_batch_fed_observer(const ScenarioPlan& plan, std::string_view participant);

// How many base steps of its inputs a participant knows at once: the shortest period among
// the writers of its inputs (an amplifier at 0.1 ms under a 1 ms command knows ten steps'
// command at once); unbounded without inputs (a replay).
std::uint64_t lookahead_steps(const ScenarioPlan& plan, const ParticipantPlan& participant);

// Whether `topic` may travel in blocks, several steps per message on topics::block_topic
// (participant/process_layout.hpp decides per run): its writer knows more than one of its
// samples at once, and neither it nor any reader is a rig bridge, an observer (as the
// writer) or the recorder.
bool may_travel_in_blocks(const ScenarioPlan& plan, const std::string& topic);

// Direct-feedthrough graph: an edge p -> c when c reads, with Feedthrough::kDirect, a topic p
// publishes. Returns the participant indices of one cycle in edge order (the first repeated
// only implicitly), or an empty vector when the graph is acyclic.
std::vector<std::size_t> find_feedthrough_cycle(const std::vector<ParticipantPlan>& participants);

// A topological order of the direct-feedthrough graph, ties broken by scenario order.
// Throws std::invalid_argument when the graph has a cycle.
std::vector<std::size_t> topological_feedthrough_order(
    const std::vector<ParticipantPlan>& participants);

// ---------------------------------------------------------------- time helpers

// Tolerance for "a whole number of ns" (services/registry/config_check.hpp).
using registry::kWholeTolerance;

// Seconds to integer nanoseconds, rounded to nearest (disturbance edges, timeouts).
// Throws std::invalid_argument for a non-finite value or one beyond ±1e9 s.
std::int64_t to_ns(double seconds);

// A time as a whole number of base steps: seconds must be a whole number of ns (within the
// tolerance above, which absorbs the binary rounding of decimal seconds) and that a multiple
// of base_step_ns. Throws std::invalid_argument otherwise, or when base_step_ns <= 0 or seconds
// is negative or not finite.
std::int64_t to_steps(double seconds, std::int64_t base_step_ns);

}  // namespace maglev::scenario
