#include "maglev/scenario/plan.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "internal.hpp"

namespace maglev::scenario {
namespace {

// successors[p] = participants that read p's outputs with direct feedthrough (sorted, unique).
std::vector<std::vector<std::size_t>> feedthrough_successors(
    const std::vector<ParticipantPlan>& participants) {
  std::map<std::string, std::vector<std::size_t>> producers;
  for (std::size_t p = 0; p < participants.size(); ++p) {
    for (const PortDecl& port : participants[p].outputs) producers[port.topic].push_back(p);
  }
  std::vector<std::vector<std::size_t>> successors(participants.size());
  for (std::size_t c = 0; c < participants.size(); ++c) {
    for (const PortDecl& port : participants[c].inputs) {
      if (port.feedthrough != Feedthrough::kDirect) continue;
      const auto found = producers.find(port.topic);
      if (found == producers.end()) continue;
      for (const std::size_t p : found->second) successors[p].push_back(c);
    }
  }
  for (auto& list : successors) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return successors;
}

std::string join_names(const std::vector<ParticipantPlan>& participants,
                       const std::vector<std::size_t>& indices, std::string_view separator) {
  std::string text;
  for (const std::size_t index : indices) {
    if (!text.empty()) text += separator;
    text += participants[index].name;
  }
  return text;
}

}  // namespace

std::size_t ScenarioPlan::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < participants.size(); ++i) {
    if (participants[i].name == name) return i;
  }
  return participants.size();
}

std::vector<std::string> ScenarioPlan::names() const {
  std::vector<std::string> out;
  for (const ParticipantPlan& plan : participants) out.push_back(plan.name);
  return out;
}

std::set<std::string> ScenarioPlan::observers() const {
  std::set<std::string> out;
  for (const ParticipantPlan& plan : participants)
    if (plan.observer) out.insert(plan.name);
  return out;
}

const ParticipantPlan& ScenarioPlan::participant(std::string_view name) const {
  const std::size_t index = index_of(name);
  if (index < participants.size()) return participants[index];
  std::string listed;
  for (const std::string& known : names()) listed += (listed.empty() ? "" : ", ") + known;
  throw ScenarioError(
      Diagnostic{file, 0, 0, "",
                 "unknown participant '" + std::string(name) + "' (scenario has: " + listed + ")"});
}

std::vector<std::size_t> find_feedthrough_cycle(const std::vector<ParticipantPlan>& participants) {
  const auto successors = feedthrough_successors(participants);
  enum class Mark { kUnvisited, kOnPath, kDone };
  std::vector<Mark> marks(participants.size(), Mark::kUnvisited);
  std::vector<std::size_t> path;

  // Depth-first search; an edge back onto the current path closes a cycle.
  std::function<std::vector<std::size_t>(std::size_t)> visit =
      [&](std::size_t node) -> std::vector<std::size_t> {
    marks[node] = Mark::kOnPath;
    path.push_back(node);
    for (const std::size_t next : successors[node]) {
      if (marks[next] == Mark::kOnPath) {
        const auto start = std::find(path.begin(), path.end(), next);
        return {start, path.end()};
      }
      if (marks[next] == Mark::kUnvisited) {
        auto cycle = visit(next);
        if (!cycle.empty()) return cycle;
      }
    }
    path.pop_back();
    marks[node] = Mark::kDone;
    return {};
  };
  for (std::size_t node = 0; node < participants.size(); ++node) {
    if (marks[node] != Mark::kUnvisited) continue;
    auto cycle = visit(node);
    if (!cycle.empty()) return cycle;
  }
  return {};
}

std::vector<std::size_t> topological_feedthrough_order(
    const std::vector<ParticipantPlan>& participants) {
  const auto successors = feedthrough_successors(participants);
  std::vector<std::size_t> in_degree(participants.size(), 0);
  for (const auto& list : successors) {
    for (const std::size_t next : list) ++in_degree[next];
  }
  // Kahn's algorithm, always taking the earliest ready participant: a deterministic order.
  std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
  for (std::size_t node = 0; node < participants.size(); ++node) {
    if (in_degree[node] == 0) ready.push(node);
  }
  std::vector<std::size_t> order;
  order.reserve(participants.size());
  while (!ready.empty()) {
    const std::size_t node = ready.top();
    ready.pop();
    order.push_back(node);
    for (const std::size_t next : successors[node]) {
      if (--in_degree[next] == 0) ready.push(next);
    }
  }
  if (order.size() != participants.size()) {
    throw std::invalid_argument(
        "direct-feedthrough cycle: " +
        join_names(participants, find_feedthrough_cycle(participants), " -> "));
  }
  return order;
}

std::int64_t to_ns(double seconds) {
  if (!std::isfinite(seconds) || std::fabs(seconds) > detail::kMaxTimeS) {
    throw std::invalid_argument("time out of range: " + detail::format_number(seconds) + " s");
  }
  return std::llround(seconds * 1e9);
}

std::int64_t to_steps(double seconds, std::int64_t base_step_ns) {
  if (base_step_ns <= 0) {
    throw std::invalid_argument("base step must be > 0 ns, got " + std::to_string(base_step_ns));
  }
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw std::invalid_argument("expected a finite time >= 0, got " +
                                detail::format_number(seconds) + " s");
  }
  // Whole ns first (absorbs the binary rounding of decimal seconds), then exact steps.
  const std::optional<std::int64_t> ns = detail::nearest_whole(seconds * 1e9);
  if (!ns || *ns % base_step_ns != 0) {
    throw std::invalid_argument(detail::format_number(seconds) +
                                " s is not a whole number of base steps (" +
                                std::to_string(base_step_ns) + " ns)");
  }
  return *ns / base_step_ns;
}

namespace detail {

ScenarioPlan build_plan(const Scenario& scenario, const SourceMap& locations,
                        const std::string& file) {
  DiagnosticSink sink(file, scenario, locations);
  ScenarioPlan plan;
  plan.file = file;
  plan.base_step_ns = to_ns(scenario.base_step_s());
  plan.total_steps = to_steps(scenario.duration_s(), plan.base_step_ns);

  // Each participant's declared ports, from its kind: no model is built here.
  for (int i = 0; i < scenario.participant_size(); ++i) {
    const Participant& participant = scenario.participant(i);
    ParticipantPlan entry;
    entry.name = participant.name();
    entry.period_steps = participant.period_steps();
    entry.kind = component_kind(participant);
    entry.executable = executable_for_kind(entry.kind);
    entry.observer = observer_kind(entry.kind);
    try {
      const PortList ports = ports_at(scenario, locations, file, static_cast<std::size_t>(i));
      entry.inputs = ports.inputs();
      entry.outputs = ports.outputs();
    } catch (const ScenarioError& error) {
      // Re-reported through the sink so that every problem is listed together.
      for (const Diagnostic& diagnostic : error.diagnostics()) sink.add(diagnostic);
    }
    plan.participants.push_back(std::move(entry));
  }
  sink.throw_if_errors();

  const auto line_of = [&](std::size_t index) {
    return std::to_string(sink.location(participant_key(index)).line);
  };

  std::map<std::string, std::size_t> producer_index;
  for (std::size_t p = 0; p < plan.participants.size(); ++p) {
    for (const PortDecl& port : plan.participants[p].outputs) {
      const auto [previous, inserted] = producer_index.emplace(port.topic, p);
      if (!inserted) {
        sink.error(participant_key(p),
                   "topic '" + port.topic + "' has two producers: participant '" +
                       plan.participants[previous->second].name + "' (line " +
                       line_of(previous->second) + ") and participant '" +
                       plan.participants[p].name + "' (line " + line_of(p) + ")");
        continue;
      }
      plan.producer_of_topic.emplace(port.topic, plan.participants[p].name);
    }
  }

  for (std::size_t c = 0; c < plan.participants.size(); ++c) {
    const ParticipantPlan& consumer = plan.participants[c];
    for (const PortDecl& port : consumer.inputs) {
      auto& consumers = plan.consumers_of_topic[port.topic];
      if (std::find(consumers.begin(), consumers.end(), consumer.name) == consumers.end()) {
        consumers.push_back(consumer.name);
      }
      const auto producer = producer_index.find(port.topic);
      if (producer == producer_index.end()) {
        const std::string kind = producer_kind_hint(port.topic);
        sink.error(participant_key(c),
                   "participant '" + consumer.name + "' input '" + port.topic +
                       "' has no producer in the scenario" +
                       (kind.empty() ? std::string() : " (expected a " + kind + ")"));
        continue;
      }
      const ParticipantPlan& source = plan.participants[producer->second];
      for (const PortDecl& output : source.outputs) {
        if (output.topic != port.topic || output.signal_type == port.signal_type) continue;
        sink.error(participant_key(c), "participant '" + consumer.name + "' input '" + port.topic +
                                           "' expects " +
                                           std::string(signal_name(port.signal_type)) +
                                           ", but participant '" + source.name + "' publishes " +
                                           std::string(signal_name(output.signal_type)) + " on it");
      }
    }
  }
  sink.throw_if_errors();

  // An algebraic loop has no order in which every participant sees its same-step inputs.
  const std::vector<std::size_t> cycle = find_feedthrough_cycle(plan.participants);
  if (!cycle.empty()) {
    std::vector<std::size_t> closed = cycle;
    closed.push_back(cycle.front());
    sink.error(participant_key(cycle.front()),
               "algebraic loop: the direct-feedthrough cycle " +
                   join_names(plan.participants, closed, " -> ") +
                   " has no causal order within a step (one participant in it must not feed "
                   "its input straight through, as a plant does)");
    sink.throw_if_errors();
  }
  plan.feedthrough_order = topological_feedthrough_order(plan.participants);
  return plan;
}

}  // namespace detail
ScenarioPlan with_recorder(ScenarioPlan plan, bool batched) {
  if (plan.index_of(kRecorderName) < plan.participants.size()) return plan;
  ParticipantPlan recorder;
  recorder.name = kRecorderName;
  recorder.period_steps = 1;
  recorder.kind = "recorder";
  recorder.executable = "maglev-recorder";
  for (const auto& participant : plan.participants)
    for (const auto& output : participant.outputs) {
      recorder.inputs.push_back({output.topic, output.signal_type, maglev::Feedthrough::kDirect});
      if (!batched) plan.consumers_of_topic[output.topic].push_back(kRecorderName);
    }
  plan.participants.push_back(std::move(recorder));
  // A sink: last in the order, it feeds nobody.
  plan.feedthrough_order.push_back(plan.participants.size() - 1);
  return plan;
}

ScenarioPlan with_batch_fed_observers(ScenarioPlan plan) {
  plan.batch_fed_observers = true;
  const std::set<std::string> observers = plan.observers();
  for (auto& [topic, consumers] : plan.consumers_of_topic)
    std::erase_if(consumers, [&](const std::string& name) { return observers.count(name) > 0; });
  return plan;
}

bool feeds_batch_fed_observer(const ScenarioPlan& plan, std::string_view participant) {
  if (!plan.batch_fed_observers) return false;
  for (const ParticipantPlan& observer : plan.participants) {
    if (!observer.observer) continue;
    for (const maglev::PortDecl& input : observer.inputs)
      if (const auto found = plan.producer_of_topic.find(input.topic);
          found != plan.producer_of_topic.end() && found->second == participant)
        return true;
  }
  return false;
}

std::uint64_t lookahead_steps(const ScenarioPlan& plan, const ParticipantPlan& participant) {
  std::uint64_t lookahead = std::numeric_limits<std::uint64_t>::max();
  for (const maglev::PortDecl& input : participant.inputs)
    if (const auto producer = plan.producer_of_topic.find(input.topic);
        producer != plan.producer_of_topic.end())
      if (const std::size_t i = plan.index_of(producer->second); i < plan.participants.size())
        lookahead = std::min<std::uint64_t>(lookahead, plan.participants[i].period_steps);
  return lookahead;
}

bool may_travel_in_blocks(const ScenarioPlan& plan, const std::string& topic) {
  const auto producer = plan.producer_of_topic.find(topic);
  if (producer == plan.producer_of_topic.end()) return false;
  const std::size_t w = plan.index_of(producer->second);
  if (w == plan.participants.size()) return false;
  const ParticipantPlan& writer = plan.participants[w];
  if (writer.kind == "rig_bridge" || writer.observer) return false;
  if (const auto readers = plan.consumers_of_topic.find(topic);
      readers != plan.consumers_of_topic.end())
    for (const std::string& name : readers->second) {
      const std::size_t r = plan.index_of(name);
      if (r == plan.participants.size()) continue;
      const std::string& kind = plan.participants[r].kind;
      if (kind == "rig_bridge" || kind == "recorder") return false;
    }
  return lookahead_steps(plan, writer) > writer.period_steps;
}

bool valid_participant_name(std::string_view name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace maglev::scenario
