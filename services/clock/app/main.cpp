// maglev-clock: owns simulated time for one run of a scenario.
//
//   maglev-clock --scenario FILE [--domain N] [--run-id N] [--qos FILE] [--log-level LEVEL]
//                [--ready-timeout S] [--result-json FILE] [--machine-progress]
//
// Exit codes: 0 run complete, 1 a participant failed, 3 timeout (who is missing is named),
// 4 bad usage or scenario, 130 interrupted.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>

#include "maglev/clock/lockstep_clock.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/scenario/scenario.hpp"

int main(int argc, char** argv) {
  using namespace maglev;
  return participant::guarded_main("maglev-clock", [&]() -> int {
    const auto args = participant::run_command_line(
        argc, argv,
        {"scenario", "ready-timeout", "stall-timeout", "result-json", "progress-interval"},
        {"machine-progress"});
    // Every number checked before anything starts.
    const auto ready_timeout = args.number("ready-timeout", runtime::positive("s"));
    const auto stall_timeout = args.number("stall-timeout", runtime::positive("s"));
    const auto progress_interval = args.number("progress-interval", runtime::positive("s"));
    runtime::setup_logging(args.value("log-level").value_or(""));
    runtime::install_stop_signals();
    const auto loaded = scenario::load_scenario(args.required("scenario"));
    const auto settings = participant::run_settings(args, loaded);
    const auto lockstep = scenario::effective_lockstep(loaded.scenario);

    clock::ClockOptions clock;
    clock.dds = settings.dds;
    for (const auto& p : participant::effective_plan(loaded, settings).participants) {
      clock.participants.push_back(p.name);
      if (p.kind == "rig_bridge") clock.rig_drives_steps = true;
    }
    clock.base_step_ns = loaded.plan.base_step_ns;
    clock.final_step = loaded.plan.total_steps - 1;
    clock.window_steps = lockstep.window_steps;
    clock.ready_timeout_s = ready_timeout.value_or(lockstep.ready_timeout_s);
    clock.stall_timeout_s = stall_timeout.value_or(lockstep.stall_timeout_s);
    clock.liveliness_timeout_s = lockstep.liveliness_timeout_s;
    clock.progress_interval_s = progress_interval.value_or(1.0);
    clock.scenario_name = loaded.scenario.name();
    clock.real_time = lockstep.real_time;
    if (args.flag("machine-progress")) {
      // The launcher reads these lines from our stdout and draws the progress line.
      clock.on_progress = [](const nlohmann::json& progress) {
        std::fputs(("@progress " + progress.dump() + "\n").c_str(), stdout);
        std::fflush(stdout);
      };
    }
    nlohmann::json result;
    const int code = clock::run_clock(clock, result);
    result["exit_code"] = code;
    if (const auto path = args.value("result-json")) {
      std::ofstream out(*path);
      out << result.dump(2) << "\n";
      if (!out) spdlog::error("cannot write {}", *path);
    }
    return code;
  });
}
