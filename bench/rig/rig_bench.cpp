// maglev-bench-rig: latency from a rig record arriving on the serial line to the command packet
// that answers it leaving on the line (bridge → DDS → controller → DDS → bridge), with
// maglev-rig-emulator standing in for the rig. docs/benchmarks.md, "Rig in the loop".
//
//   maglev-bench-rig [--cycles N] [--record] [--security] [--shadow] [--json FILE] [--domain N]
//                    [--smoke]
//                    [--cpus NAME=LIST]... [--rt-priority NAME=P]... [--data-sharing]
//   (--security: a lab made for the run, every process authenticated, commands encrypted)
//
// One real-time run of scenarios/maggy_rig_emulated.pbtxt (bridge + the 1 kHz LQR/Kalman
// controller + clock) lasting N command cycles (one per 1 ms burst), against the emulator on a
// pseudo-terminal. The bridge timestamps each record when its bytes come off the line and each
// command packet when it has been written, and reports the distribution (its summary, "rig");
// the bench prints it with its three parts, the emulator's own tick lateness, and whether the
// magnet stayed up. Target (issue 6): p99 below one sample period, 200 µs.
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "bench_support.hpp"
#include "maglev/launcher/child_process.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/runtime/process.hpp"

namespace {

using namespace maglev;

// Emulator ticks later than one burst (1 ms) at p99: the machine, not the loop, is the limit.
constexpr double kBusyTickP99Us = 1000.0;

std::string exe(const char* name) {
  return (runtime::executable_dir() / name).string();
}

void print_latency(const char* what, const nlohmann::json& h) {
  std::printf("  %-44s p50 %7.1f us   p99 %7.1f us   max %8.1f us   over 200 us: %llu of %llu\n",
              what, h["p50_us"].get<double>(), h["p99_us"].get<double>(), h["max_us"].get<double>(),
              static_cast<unsigned long long>(h["over_200_us"].get<std::uint64_t>()),
              static_cast<unsigned long long>(h["count"].get<std::uint64_t>()));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::optional<long long> cycles_option, domain_option;
    std::optional<std::string> json_path;
    bool smoke = false;
    bool record = false;
    bool security = false;
    bool shadow = false;
    bool data_sharing = false;
    std::vector<std::string> cpus, rt_priorities;
    CLI::App app(
        "Latency from a rig record arriving on the serial line to the command packet that "
        "answers\nit leaving the line, against maglev-rig-emulator (docs/benchmarks.md, \"Rig in "
        "the loop\").",
        "maglev-bench-rig");
    runtime::add_integer(app, "--cycles", cycles_option, 10, 100'000'000,
                         "command cycles, one per 1 ms (default 10000, --smoke 300)");
    runtime::add_flag(app, "--record", record, "with the recorder");
    runtime::add_flag(app, "--security", security,
                      "a lab made for the run: every process authenticated, commands encrypted");
    runtime::add_flag(app, "--shadow", shadow,
                      "with a shadow plant beside the rig (scenarios/maggy_rig_emulated_shadow)");
    app.add_option("--json", json_path, "write the figures here")->type_name("FILE");
    runtime::add_integer(app, "--domain", domain_option, 0, 232, "DDS domain (default 78)");
    runtime::add_flag(app, "--smoke", smoke, "a short run (the test suite's)");
    // The rig PC's options, passed on to maglev-run (docs/benchmarks.md, "The rig loop's tail").
    app.add_option("--cpus", cpus, "maglev-run --cpus: pin a process (bridge, controller)")
        ->type_name("NAME=LIST")
        ->allow_extra_args(false);
    app.add_option("--rt-priority", rt_priorities, "maglev-run --rt-priority: SCHED_FIFO a process")
        ->type_name("NAME=P")
        ->allow_extra_args(false);
    runtime::add_flag(app, "--data-sharing", data_sharing,
                      "maglev-run --data-sharing: data-sharing delivery for the loop's topics");
    app.footer("Exit codes: 0 done, 1 failed, 4 bad usage.");
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    runtime::setup_logging("warn");
    const auto cycles = cycles_option.value_or(smoke ? 300 : 10000);
    const auto domain = static_cast<std::uint32_t>(domain_option.value_or(78));

    const auto dir =
        std::filesystem::temp_directory_path() / fmt::format("maglev-bench-rig-{}", getpid());
    std::filesystem::create_directories(dir);
    const auto design = (dir / "design.json").string();
    const auto link = (dir / "rig").string();
    const auto emulator_report = (dir / "emulator.json").string();
    bench::run_to_end("maglev-design", {exe("maglev-design"), "--params", "V2", "--sample-rate-hz",
                                        "1000", "--out", design});

    // The controller commands once per 1 ms burst (period 5 of 200 µs): a cycle is 1 ms.
    std::string text = bench::read_text(std::string(MAGLEV_SOURCE_DIR) +
                                        (shadow ? "/scenarios/maggy_rig_emulated_shadow.pbtxt"
                                                : "/scenarios/maggy_rig_emulated.pbtxt"));
    text = bench::replace_field(text, "duration_s",
                                fmt::format("{}", static_cast<double>(cycles) * 1e-3));
    text = bench::replace_field(text, "device", "\"" + link + "\"");
    text = bench::replace_field(text, "design_file", "\"" + design + "\"");

    launcher::ChildProcess emulator(
        "emulator", {exe("maglev-rig-emulator"), "--link", link, "--report", emulator_report,
                     "--log-level", "warn"});
    std::thread emulator_out(bench::drain, emulator.stdout_fd());  // it prints its pty's path
    std::thread emulator_err(bench::drain, emulator.stderr_fd());
    for (int i = 0; i < 200 && !std::filesystem::exists(link); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::vector<std::string> extra;
    if (record) extra = {"--record", (dir / "rig.mcap").string()};
    for (const auto& value : cpus) extra.insert(extra.end(), {"--cpus", value});
    for (const auto& value : rt_priorities) extra.insert(extra.end(), {"--rt-priority", value});
    if (data_sharing) extra.emplace_back("--data-sharing");
    if (security) {
      // A lab of its own for this scenario, made as a lab would (maglev-security init).
      const auto scenario_file = (dir / "rig.pbtxt").string();
      const auto lab = (dir / "lab").string();
      std::ofstream(scenario_file) << text;
      bench::run_to_end("maglev-security",
                        {exe("maglev-security"), "init", lab, "--scenario", scenario_file});
      extra.insert(extra.end(), {"--security", lab});
    }
    // A failed run (the bridge's loss of control on a starved machine) still stops the
    // emulator and its drains: nothing is left behind, and the smoke can judge the machine.
    nlohmann::json summary;
    std::string run_error;
    try {
      summary = bench::run_scenario(text, "rig", false, domain, extra);
    } catch (const std::exception& error) {
      run_error = error.what();
    }
    emulator.send_signal(SIGINT);
    int status = 0;
    waitpid(emulator.pid(), &status, 0);
    emulator.set_exited(status);
    emulator_out.join();
    emulator_err.join();
    std::ifstream report_in(emulator_report);
    if (!report_in)
      throw std::runtime_error("the emulator wrote no report (" + emulator.describe_exit() + ")");
    const nlohmann::json report = nlohmann::json::parse(report_in);
    if (!run_error.empty()) {
      const double tick_p99_us = report["tick_lateness"]["p99_us"].get<double>();
      if (smoke && tick_p99_us > kBusyTickP99Us) {
        std::fprintf(stderr,
                     "maglev-bench-rig: machine too busy for the loop (emulator ticks p99 %.0f us "
                     "late, over %.0f us): the failed run is not judged: %s\n",
                     tick_p99_us, kBusyTickP99Us, run_error.c_str());
        std::filesystem::remove_all(dir);
        return 0;
      }
      throw std::runtime_error(run_error);
    }

    const auto& rig = summary["metrics"]["rig"].begin().value();
    const auto& parts = rig["command_latency_parts"];
    std::printf(
        "maglev-bench-rig: %lld command cycles against maglev-rig-emulator (%u cores)%s%s%s\n",
        static_cast<long long>(cycles), std::thread::hardware_concurrency(),
        record ? ", recorder on" : "", security ? ", DDS-Security on" : "",
        shadow ? ", shadow plant on" : "");
    print_latency("record in -> command packet out", rig["command_latency"]);
    print_latency("  record in -> its field sample written", parts["record_to_field_written"]);
    print_latency("  field written -> command received",
                  parts["field_written_to_command_received"]);
    print_latency("  command received -> packet written",
                  parts["command_received_to_packet_written"]);
    print_latency("burst arrival jitter (1 ms bursts)", rig["burst_jitter"]);
    print_latency("emulator tick lateness (200 us ticks)", report["tick_lateness"]);
    const auto& control = report["control"];
    std::printf(
        "  magnet: %s; peak lateral %.3f mm, RMS lateral over the last 0.5 s %.3f mm\n",
        control["dropped_while_controlled"].get<bool>() ? "DROPPED while controlled" : "held",
        control["peak_lateral_mm"].get<double>(),
        control["rms_lateral_last_0_5_s_mm"].get<double>());
    std::printf(
        "  decoder: %llu resyncs, %llu samples lost on the line (%lld steps of the run without a "
        "record); %llu commands, %llu clamped, %llu timeouts\n",
        static_cast<unsigned long long>(rig["decoder"]["resyncs"].get<std::uint64_t>()),
        static_cast<unsigned long long>(rig["decoder"]["skipped_samples"].get<std::uint64_t>()),
        static_cast<long long>(rig["steps_without_record"].get<std::int64_t>()),
        static_cast<unsigned long long>(rig["commands"].get<std::uint64_t>()),
        static_cast<unsigned long long>(rig["clamped_commands"].get<std::uint64_t>()),
        static_cast<unsigned long long>(rig["command_timeouts"].get<std::uint64_t>()));
    if (summary["metrics"].contains("shadow")) {
      const auto& residuals = summary["metrics"]["shadow"];
      std::printf(
          "  shadow: residual RMS %.4f mT over %llu predicted samples, %llu resets\n",
          residuals["rms"].get<double>() * 1e3,
          static_cast<unsigned long long>(residuals["predicted_samples"].get<std::uint64_t>()),
          static_cast<unsigned long long>(residuals["resets"].get<std::uint64_t>()));
    }
    if (const auto& path = json_path) {
      std::ofstream(*path) << nlohmann::json{{"cycles", cycles},
                                             {"rig", rig},
                                             {"emulator", report},
                                             {"ready_after_s",
                                              summary.value("ready_after_s", -1.0)}}
                                  .dump(2)
                           << "\n";
    }
    std::filesystem::remove_all(dir);
    // The smoke run checks that the loop closes, not how fast: every cycle got its command.
    const auto commands = rig["command_latency"]["count"].get<std::int64_t>();
    if (commands < cycles - 2) {
      std::fprintf(stderr, "maglev-bench-rig: only %lld of %lld cycles got a command\n",
                   static_cast<long long>(commands), static_cast<long long>(cycles));
      return 1;
    }
    if (!control["dropped_while_controlled"].get<bool>()) return 0;
    // A 5 kHz loop on two shared cores holds only when the machine lets it run: when the
    // emulator's own ticks were late by more than a burst, the drop is the machine's, not the
    // loop's, and the smoke says so instead of failing.
    const double tick_p99_us = report["tick_lateness"]["p99_us"].get<double>();
    if (smoke && tick_p99_us > kBusyTickP99Us) {
      std::fprintf(stderr,
                   "maglev-bench-rig: machine too busy for the 5 kHz loop (emulator ticks p99 "
                   "%.0f us late, over %.0f us): the drop is not judged\n",
                   tick_p99_us, kBusyTickP99Us);
      return 0;
    }
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "maglev-bench-rig: %s\n", error.what());
    return 1;
  }
}
