// maglev-clock: owns simulated time for one run of a scenario.
//
//   maglev-clock --scenario FILE [--ready-timeout S] [--stall-timeout S] [--result-json FILE]
//                [--progress-interval S] [--machine-progress] [run options: add_run_options]
//
// Exit codes: 0 run complete, 1 a participant failed, 3 timeout (who is missing is named),
// 4 bad usage or scenario, 130 interrupted.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include "maglev/clock/lockstep_clock.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/scenario/scenario.hpp"

int main(int argc, char** argv) {
  using namespace maglev;
  return participant::guarded_main("maglev-clock", [&]() -> int {
    std::string scenario_file;
    std::optional<double> ready_timeout;
    std::optional<double> stall_timeout;
    std::optional<double> progress_interval;
    std::optional<std::string> result_json;
    bool machine_progress = false;
    participant::RunOptions run;
    CLI::App app(
        "Owns simulated time for one run of a scenario: grants the lockstep's steps once every\n"
        "participant is ready, ends or aborts the run.",
        "maglev-clock");
    app.add_option("--scenario", scenario_file, "the scenario (Protobuf text format)")
        ->type_name("FILE")
        ->required();
    // Every number checked before anything starts.
    runtime::add_number(app, "--ready-timeout", ready_timeout, runtime::positive("s"),
                        "how long to wait for every participant (default: the scenario's)", "S");
    runtime::add_number(app, "--stall-timeout", stall_timeout, runtime::positive("s"),
                        "how long a step may take (default: the scenario's)", "S");
    runtime::add_number(app, "--progress-interval", progress_interval, runtime::positive("s"),
                        "seconds between progress reports (default 1)", "S");
    app.add_option("--result-json", result_json, "write the run's result here")->type_name("FILE");
    runtime::add_flag(app, "--machine-progress", machine_progress,
                      "progress as @progress JSON lines on stdout (for maglev-run)");
    participant::add_run_options(app, run);
    app.footer(
        "Exit codes: 0 run complete, 1 a participant failed, 3 timeout (who is missing is "
        "named),\n4 bad usage or scenario, 130 interrupted.");
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    runtime::setup_logging(run.log_level.value_or(""));
    runtime::install_stop_signals();
    const auto loaded = scenario::load_scenario(scenario_file);
    const auto settings = participant::run_settings(run, loaded);
    const auto lockstep = scenario::effective_lockstep(loaded.scenario);

    clock::ClockOptions clock;
    clock.dds = settings.dds;
    const auto plan = participant::effective_plan(loaded, settings);
    for (const auto& p : plan.participants)
      if (p.kind == "rig_bridge") clock.rig_drives_steps = true;
    // One status per process: a group reports for its members (process_layout.hpp).
    clock.participants = participant::process_layout(plan, settings).processes();
    clock.observers = plan.observers();
    clock.base_step_ns = loaded.plan.base_step_ns;
    clock.final_step = loaded.plan.total_steps - 1;
    clock.window_steps = lockstep.window_steps;
    clock.ready_timeout_s = ready_timeout.value_or(lockstep.ready_timeout_s);
    clock.stall_timeout_s = stall_timeout.value_or(lockstep.stall_timeout_s);
    clock.liveliness_timeout_s = lockstep.liveliness_timeout_s;
    clock.progress_interval_s = progress_interval.value_or(1.0);
    clock.scenario_name = loaded.scenario.name();
    clock.real_time = lockstep.real_time;
    if (machine_progress) {
      // The launcher reads these lines from our stdout and draws the progress line.
      clock.on_progress = [](const nlohmann::json& progress) {
        std::fputs(("@progress " + progress.dump() + "\n").c_str(), stdout);
        std::fflush(stdout);
      };
    }
    if (result_json) {
      clock.on_result = [&file = *result_json](const nlohmann::json& result) {
        std::ofstream out(file);
        out << result.dump(2) << "\n";
        if (!out) spdlog::error("cannot write {}", file);
      };
    }
    nlohmann::json result;
    return clock::run_clock(clock, result);
  });
}
