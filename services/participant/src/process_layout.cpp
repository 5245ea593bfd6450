#include "maglev/participant/process_layout.hpp"

#include <algorithm>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace maglev::participant {

ProcessGroup parse_group(const std::string& text) {
  ProcessGroup group;
  std::string list = text;
  if (const auto equals = text.find('='); equals != std::string::npos) {
    group.name = text.substr(0, equals);
    list = text.substr(equals + 1);
    if (group.name.empty()) throw std::invalid_argument("expected a group name before '='");
  }
  std::stringstream stream(list);
  for (std::string member; std::getline(stream, member, ',');) {
    if (member.empty()) throw std::invalid_argument("empty participant name");
    group.members.push_back(member);
  }
  if (list.empty() || list.back() == ',') throw std::invalid_argument("empty participant name");
  if (group.name.empty()) group.name = default_group_name(group.members);
  return group;
}

std::string default_group_name(const std::vector<std::string>& members) {
  std::string name = "group";
  for (const auto& member : members) name += "_" + member;
  return name;
}

std::vector<ProcessGroup> check_groups(const scenario::ScenarioPlan& plan,
                                       std::vector<ProcessGroup> groups) {
  std::map<std::string, std::string> group_of;
  std::set<std::string> names;
  for (auto& group : groups) {
    const std::string which = "group '" + group.name + "'";
    if (!scenario::valid_participant_name(group.name))
      throw std::invalid_argument(which + ": a name may contain only letters, digits, '_' and '-'");
    if (plan.index_of(group.name) < plan.participants.size() || group.name == "clock" ||
        group.name == scenario::kRecorderName || group.name == "discovery-server")
      throw std::invalid_argument(which + ": the name is already a process of the run");
    if (!names.insert(group.name).second)
      throw std::invalid_argument(which + ": two groups have this name");
    if (group.members.size() < 2)
      throw std::invalid_argument(which + ": expected at least two participants");
    for (const auto& member : group.members) {
      if (member == scenario::kRecorderName)
        throw std::invalid_argument(which + ": the recorder is a process of its own");
      if (plan.index_of(member) == plan.participants.size()) {
        std::string known;
        for (const auto& name : plan.names()) known += (known.empty() ? "" : ", ") + name;
        throw std::invalid_argument(which + ": unknown participant '" + member +
                                    "' (the scenario has: " + known + ")");
      }
      const auto& p = plan.participant(member);
      if (p.kind == "rig_bridge")
        throw std::invalid_argument(which + ": " + member +
                                    " is a rig bridge, whose serial and safety threads run in "
                                    "a process of their own");
      if (p.observer && plan.batch_fed_observers)
        throw std::invalid_argument(which + ": " + member +
                                    " is an observer beside a real-time run, which reads sample "
                                    "batches in a process of its own");
      const auto [previous, inserted] = group_of.emplace(member, group.name);
      if (!inserted)
        throw std::invalid_argument(which + ": " + member + " is already in group '" +
                                    previous->second + "'");
    }
    std::sort(group.members.begin(), group.members.end(),
              [&](const std::string& a, const std::string& b) {
                return plan.index_of(a) < plan.index_of(b);
              });
  }
  return groups;
}

ProcessLayout::ProcessLayout(const scenario::ScenarioPlan& plan, std::vector<ProcessGroup> groups)
    : groups_(std::move(groups)),
      producer_of_topic_(plan.producer_of_topic),
      consumers_of_topic_(plan.consumers_of_topic) {
  for (const auto& group : groups_)
    for (const auto& member : group.members) process_of_[member] = group.name;
  for (const auto& p : plan.participants) {
    period_of_[p.name] = p.period_steps;
    const std::string process = process_of(p.name);
    if (std::find(processes_.begin(), processes_.end(), process) == processes_.end())
      processes_.push_back(process);
  }
  for (const auto& p : plan.participants) {
    lookahead_of_[p.name] = scenario::lookahead_steps(plan, p);
    for (const auto& output : p.outputs)
      if (scenario::may_travel_in_blocks(plan, output.topic)) may_block_.insert(output.topic);
  }
}

std::string ProcessLayout::process_of(const std::string& participant) const {
  const auto found = process_of_.find(participant);
  return found == process_of_.end() ? participant : found->second;
}

std::vector<std::string> ProcessLayout::processes_of(
    const std::vector<std::string>& participants) const {
  std::vector<std::string> out;
  for (const auto& participant : participants) {
    const std::string process = process_of(participant);
    if (std::find(out.begin(), out.end(), process) == out.end()) out.push_back(process);
  }
  return out;
}

std::vector<std::string> ProcessLayout::outside_readers(const std::string& topic,
                                                        const std::string& process) const {
  const auto consumers = consumers_of_topic_.find(topic);
  if (consumers == consumers_of_topic_.end()) return {};
  auto processes = processes_of(consumers->second);
  std::erase(processes, process);
  return processes;
}

bool ProcessLayout::delivered_in_blocks(const std::string& topic) const {
  if (!may_block_.count(topic)) return false;
  const std::string& name = producer_of_topic_.at(topic);
  const std::string process = process_of(name);
  const auto consumers = consumers_of_topic_.find(topic);
  if (consumers == consumers_of_topic_.end()) return false;
  const auto& readers = consumers->second;
  if (std::none_of(readers.begin(), readers.end(),
                   [&](const std::string& reader) { return process_of(reader) != process; }))
    return false;
  const std::uint32_t period = period_of_.at(name);
  return lookahead_of_.at(name) > std::max(delivery_stride(topic, process, period), period);
}

std::uint32_t ProcessLayout::delivery_stride(const std::string& topic, const std::string& process,
                                             std::uint32_t writer_period) const {
  const auto consumers = consumers_of_topic_.find(topic);
  if (consumers == consumers_of_topic_.end()) return 1;
  std::uint32_t stride = 0;
  for (const auto& reader : consumers->second)
    if (const auto period = period_of_.find(reader);
        period != period_of_.end() && process_of(reader) != process)
      stride = std::gcd(stride, period->second);
  return stride != 0 && writer_period != 0 && stride % writer_period == 0 ? stride : 1;
}

std::string ProcessLayout::writer_of(const std::string& topic) const {
  return process_of(producer_of_topic_.at(topic));
}

const ProcessGroup* ProcessLayout::group(const std::string& process) const {
  const auto found = std::find_if(groups_.begin(), groups_.end(),
                                  [&](const ProcessGroup& g) { return g.name == process; });
  return found == groups_.end() ? nullptr : &*found;
}

}  // namespace maglev::participant
