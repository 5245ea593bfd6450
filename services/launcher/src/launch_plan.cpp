#include "maglev/launcher/launch_plan.hpp"

#include <algorithm>
#include <sstream>

#include "maglev/deployment/dds_settings.hpp"
#include "maglev/participant/participant_main.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::launcher {

namespace {

bool is_local_address(const std::string& address) {
  if (address == "127.0.0.1" || address == "0.0.0.0") return true;
  const auto here = deployment::host_interfaces();
  return std::any_of(here.begin(), here.end(),
                     [&](const deployment::HostInterface& i) { return i.address == address; });
}

Command discovery_server_command(const deployment::DiscoveryServerSettings& server) {
  // The binary, not the `fastdds discovery` Python wrapper: stopping the wrapper can leave the
  // server running (../shared/reference/fastdds_notes.md). It stops cleanly on SIGINT.
  return {kDiscoveryServerName,
          {"fast-discovery-server", "-i", std::to_string(server.id), "-l", server.endpoint.address,
           "-p", std::to_string(server.endpoint.port)}};
}

}  // namespace

std::set<std::string> parse_name_list(const std::vector<std::string>& values,
                                      const std::string& option) {
  std::set<std::string> names;
  for (const auto& value : values) {
    std::stringstream stream(value);
    for (std::string name; std::getline(stream, name, ',');) {
      if (name.empty()) throw runtime::UsageError("--" + option + " '" + value + "': empty name");
      names.insert(name);
    }
    if (value.empty() || value.back() == ',')
      throw runtime::UsageError("--" + option + " '" + value + "': empty name");
  }
  return names;
}

LaunchPlan make_launch_plan(const scenario::LoadedScenario& loaded,
                            const participant::RunSettings& settings,
                            const LaunchRequest& request) {
  const auto plan = participant::effective_plan(loaded, settings);
  const auto layout = participant::process_layout(plan, settings);
  LaunchPlan launch;
  launch.all_participants = layout.processes();
  const auto known = [&](const std::string& name) {
    return name == kClockName || name == kDiscoveryServerName ||
           std::find(launch.all_participants.begin(), launch.all_participants.end(), name) !=
               launch.all_participants.end();
  };
  const auto names_list = [&] {
    std::string text = std::string(kClockName) + ", " + kDiscoveryServerName;
    for (const auto& name : launch.all_participants) text += ", " + name;
    return text;
  };
  if (request.here)
    for (const auto& name : *request.here)
      if (!known(name))
        throw runtime::UsageError("--here: no process '" + name +
                                  "' in this run (it has: " + names_list() + ")");
  for (const auto& name : request.skip) {
    if (layout.group(name)) continue;
    plan.participant(name);  // must exist
    if (layout.process_of(name) != name)
      throw runtime::UsageError("--skip " + name + ": it runs in group '" +
                                layout.process_of(name) + "'; skip the group, or leave " + name +
                                " out of --group");
  }
  for (const auto& [name, options] : request.process_options)
    if (std::find(launch.all_participants.begin(), launch.all_participants.end(), name) ==
        launch.all_participants.end())
      throw runtime::UsageError("--" + options.front().substr(2) + " " + name +
                                "=...: no participant process '" + name + "' in this run");
  const auto runs_here = [&](const std::string& name) {
    return !request.here || request.here->count(name) > 0;
  };

  std::vector<std::string> common = {"--scenario", request.scenario.string()};
  const auto dds = participant::dds_arguments(settings.dds);
  common.insert(common.end(), dds.begin(), dds.end());
  if (!settings.log_level.empty()) common.insert(common.end(), {"--log-level", settings.log_level});
  // Every process must know the run is recorded: the writers wait for the recorder's readers.
  if (request.record) common.insert(common.end(), {"--record", *request.record});
  // And where each participant runs: the groups, as this launch resolved them.
  const auto groups = participant::group_arguments(settings.groups);
  common.insert(common.end(), groups.begin(), groups.end());

  if (runs_here(kClockName)) {
    Command clock{kClockName, {(request.bin_dir / "maglev-clock").string()}};
    clock.argv.insert(clock.argv.end(), common.begin(), common.end());
    if (request.ready_timeout)
      clock.argv.insert(clock.argv.end(), {"--ready-timeout", *request.ready_timeout});
    launch.clock = std::move(clock);
  }
  const bool real_time = scenario::effective_lockstep(loaded.scenario).real_time;
  for (const auto& name : layout.processes()) {
    if (!runs_here(name) || request.skip.count(name) > 0) continue;
    const std::string executable = layout.group(name) ? std::string(participant::kGroupProgram)
                                                      : plan.participant(name).executable;
    Command command{name, {(request.bin_dir / executable).string()}};
    command.observer = real_time && !layout.group(name) && plan.participant(name).observer;
    command.argv.insert(command.argv.end(), common.begin(), common.end());
    command.argv.insert(command.argv.end(), {"--participant", name});
    if (const auto own = request.process_options.find(name); own != request.process_options.end())
      command.argv.insert(command.argv.end(), own->second.begin(), own->second.end());
    launch.participants.push_back(std::move(command));
  }

  // Discovery servers: on the host that names them in --here, or that runs the clock.
  const bool named = request.here && request.here->count(kDiscoveryServerName) > 0;
  if (settings.dds.transport == deployment::TransportProfile::kDiscoveryServer &&
      (named || runs_here(kClockName))) {
    for (const auto& server : settings.servers_to_start) {
      if (is_local_address(server.endpoint.address)) {
        launch.services.push_back(discovery_server_command(server));
      } else if (named || !request.here) {
        throw runtime::UsageError(
            "discovery server " + server.endpoint.address + ":" +
            std::to_string(server.endpoint.port) +
            " is not on this host: start it there (maglev-run SCENARIO --here " +
            kDiscoveryServerName + " ...), or give it `start: false` and run it as a service");
      }
    }
    if (named && launch.services.empty())
      throw runtime::UsageError("--here " + std::string(kDiscoveryServerName) +
                                ": the scenario's deployment starts no discovery server");
  }
  return launch;
}

std::string shell_line(const Command& command) {
  const auto quote = [](const std::string& arg) {
    if (!arg.empty() &&
        arg.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:@,") ==
            std::string::npos)
      return arg;
    std::string quoted = "'";
    for (const char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
  };
  std::string line;
  for (const auto& arg : command.argv) line += (line.empty() ? "" : " ") + quote(arg);
  return line;
}

}  // namespace maglev::launcher
