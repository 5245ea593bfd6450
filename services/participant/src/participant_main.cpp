#include "maglev/participant/participant_main.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/runtime/group_host.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/runtime/scheduling.hpp"
#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/engine_config.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::participant {

void add_participant_options(CLI::App& app, ParticipantOptions& options, bool required) {
  app.add_option("--scenario", options.scenario, "the scenario (Protobuf text format)")
      ->type_name("FILE")
      ->required(required);
  app.add_option("--participant", options.participant, "which of its participants this process is")
      ->type_name("NAME")
      ->required(required);
  app.add_option("--cpus", options.cpus,
                 "run this process's threads on these CPUs only (0,2-3; a rig PC's spare cores)")
      ->type_name("LIST")
      ->check(runtime::check_with([](const std::string& text) { runtime::parse_cpu_list(text); }));
  runtime::add_integer(app, "--rt-priority", options.rt_priority, 1, 99,
                       "run this process SCHED_FIFO at this priority (needs CAP_SYS_NICE)", "P");
  add_run_options(app, options.run);
}

void apply_scheduling(const ParticipantOptions& options) {
  runtime::Scheduling scheduling;
  if (options.cpus) scheduling.cpus = runtime::parse_cpu_list(*options.cpus);
  if (options.rt_priority) scheduling.rt_priority = static_cast<int>(*options.rt_priority);
  try {
    runtime::apply_scheduling(scheduling);
  } catch (const std::exception& error) {
    throw runtime::UsageError(error.what());
  }
}

namespace {

// What a single participant's host and a group's share: the scenario's lockstep settings and
// whether samples go to the recorder or a live viewer in batches.
template <class HostOptions>
void set_lockstep(HostOptions& host, const scenario::LockstepSettings& lockstep,
                  const RunSettings& settings) {
  host.window_steps = lockstep.window_steps;
  host.ready_timeout_s = lockstep.ready_timeout_s;
  host.stall_timeout_s = lockstep.stall_timeout_s;
  host.liveliness_timeout_s = lockstep.liveliness_timeout_s;
  host.record_batches = settings.record && settings.record->batched;
  host.unwaited_batches = settings.live_feed;
  host.real_time = lockstep.real_time;
}

int run_group(const scenario::LoadedScenario& loaded, const RunSettings& settings,
              const scenario::ScenarioPlan& plan, const ProcessLayout& layout,
              const ProcessGroup& group) {
  const auto lockstep = scenario::effective_lockstep(loaded.scenario);
  runtime::GroupHostOptions host;
  host.name = group.name;
  host.dds = settings.dds;
  set_lockstep(host, lockstep, settings);
  host.unwaited_batches =
      host.unwaited_batches ||
      std::any_of(group.members.begin(), group.members.end(), [&](const std::string& member) {
        return scenario::feeds_batch_fed_observer(plan, member);
      });
  // Members step in the plan's feedthrough order, as in the fused runner.
  std::vector<std::unique_ptr<Component>> components;
  for (const std::size_t index : plan.feedthrough_order) {
    const auto& me = plan.participants[index];
    if (layout.process_of(me.name) != group.name) continue;
    components.push_back(scenario::make_component(loaded, me.name, scenario::Hosting::kOwnProcess));
    runtime::GroupMember member;
    member.name = me.name;
    member.component = components.back().get();
    member.engine = scenario::step_engine_config(plan, me);
    member.engine.skip_missing_steps = lockstep.real_time;
    for (const auto& output : me.outputs) {
      member.outside_readers.push_back(layout.outside_readers(output.topic, group.name));
      member.delivery_strides.push_back(
          layout.delivery_stride(output.topic, group.name, me.period_steps));
      member.block_outputs.push_back(layout.delivered_in_blocks(output.topic));
    }
    for (const auto& input : me.inputs)
      if (const auto writer = layout.writer_of(input.topic); writer != group.name) {
        host.outside_producers[input.topic] = writer;
        if (layout.delivered_in_blocks(input.topic)) host.block_inputs.insert(input.topic);
      }
    host.members.push_back(std::move(member));
  }
  spdlog::debug("{} (a group of {}) on domain {}, run {}", group.name, host.members.size(),
                settings.dds.domain_id, settings.dds.run_id);
  runtime::GroupHost process(std::move(host));
  return process.run();
}

}  // namespace

int run_participant(const ParticipantOptions& options, std::string_view program) {
  runtime::setup_logging(options.run.log_level.value_or(""));
  runtime::install_stop_signals();
  apply_scheduling(options);
  const auto loaded = scenario::load_scenario(options.scenario);
  const std::string& name = options.participant;
  const RunSettings settings = run_settings(options.run, loaded);
  const auto plan = effective_plan(loaded, settings);
  const auto layout = process_layout(plan, settings);
  if (const ProcessGroup* group = layout.group(name)) {
    if (program != kGroupProgram)
      throw runtime::UsageError("'" + name + "' is a group of participants, which " +
                                std::string(kGroupProgram) + " runs");
    return run_group(loaded, settings, plan, layout, *group);
  }
  if (program == kGroupProgram)
    throw runtime::UsageError("'" + name + "' is not a group of this run (" +
                              (layout.groups().empty() ? std::string("it has none: see --group")
                                                       : "see maglev-run --print-commands") +
                              ")");
  if (layout.process_of(name) != name)
    throw runtime::UsageError("participant '" + name + "' runs in group '" +
                              layout.process_of(name) + "' (maglev-group)");
  const auto& me = plan.participant(name);
  // Every kind a rig registered with this executable (services/registry).
  if (me.executable != program)
    throw runtime::UsageError("participant '" + name + "' is a " + me.kind + ", which " +
                              std::string(program) +
                              " does not run (see maglev-run --print-commands)");
  const auto lockstep = scenario::effective_lockstep(loaded.scenario);
  // An observer (a shadow plant) beside a real-time run must not take the loop's CPU: it runs
  // at nice 19, before its DDS threads exist (they inherit it), and skips the steps it falls
  // too far behind on. In lockstep every participant paces the run: it keeps its priority.
  if (me.observer && lockstep.real_time) runtime::run_in_background();

  runtime::HostOptions host;
  host.name = name;
  host.dds = settings.dds;
  host.engine = scenario::step_engine_config(plan, me);
  for (const auto& input : me.inputs)
    host.expected_writers.push_back(layout.writer_of(input.topic));
  for (const auto& output : me.outputs) {
    host.expected_readers.push_back(layout.outside_readers(output.topic, name));
    host.delivery_strides.push_back(layout.delivery_stride(output.topic, name, me.period_steps));
    host.block_outputs.push_back(layout.delivered_in_blocks(output.topic));
  }
  for (const auto& input : me.inputs)
    host.block_inputs.push_back(layout.delivered_in_blocks(input.topic));
  set_lockstep(host, lockstep, settings);
  host.engine.skip_missing_steps = lockstep.real_time;
  host.inputs_from_batches = me.observer && plan.batch_fed_observers;
  host.unwaited_batches = host.unwaited_batches || scenario::feeds_batch_fed_observer(plan, name);

  auto component = scenario::make_component(loaded, name, scenario::Hosting::kOwnProcess);
  spdlog::debug("{} ({}) on domain {}, run {}, period {} steps", name, me.kind,
                settings.dds.domain_id, settings.dds.run_id, me.period_steps);
  runtime::ParticipantHost participant(*component, host);
  return participant.run();
}

std::string participant_description(std::string_view program) {
  if (program == kGroupProgram)
    return "Hosts a group of a scenario's participants (maglev-run --group) in one process: they "
           "step together with no DDS between them, and talk DDS to the others as one "
           "participant named after the group.";
  std::vector<std::string> kinds;
  for (const auto& kind : registry::registry().kinds())
    if (kind.executable == program) kinds.push_back(kind.name);
  std::string text = "Hosts one participant of a scenario on DDS";
  for (std::size_t i = 0; i < kinds.size(); ++i)
    text += (i == 0 ? ": a " : i + 1 == kinds.size() ? " or " : ", ") + kinds[i];
  return text + ".";
}

int participant_main(int argc, char** argv, std::string_view program) {
  return guarded_main(program, [&]() -> int {
    ParticipantOptions options;
    CLI::App app(participant_description(program), std::string(program));
    add_participant_options(app, options);
    app.footer(kParticipantExitCodes);
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    return run_participant(options, program);
  });
}

}  // namespace maglev::participant
