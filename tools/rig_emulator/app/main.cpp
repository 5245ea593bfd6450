// maglev-rig-emulator: the Maggy rig behind a pseudo-terminal, in real time.
//
//   maglev-rig-emulator [--link PATH] [--params V2|V4] [--model fast|accurate] [--sensors 1|3]
//       [--noise-t T | --no-noise] [--no-magnet] [--seed N] [--initial-x-mm X] [--initial-y-mm Y]
//       [--initial-z-mm Z] [--timestamp-start-us N] [--watchdog-s S] [--release-at-s S]
//       [--drop-rate P] [--garbage-rate P] [--garbage-bytes N] [--stall-ms N --stall-every-s S]
//       [--stop-reading-at-s S] [--duration-s S] [--report FILE] [--truth-log FILE] [--rt-priority
//       N] [--log-level L]
//
// The first line on stdout is the slave's path (/dev/pts/N); --link PATH also makes PATH a
// symlink to it (a fixed name for a scenario's rig_bridge.device). Behind it the simulated
// rig (tools/rig_emulator/rig_emulator.hpp) runs one sample every 200 µs on absolute deadlines
// of the monotonic clock and speaks the firmware's protocol: a burst of 5 records every 1 ms,
// command packets applied at the next sample, malformed ones dropped, zeros after 1 s without
// a valid command. The impairment options inject what USB serial hardware does;
// --stop-reading-at-s S makes the rig stop draining its serial input at S s of emulated time
// (a hung firmware, a full USB buffer): the host's writes then fill the line and block. It runs
// until SIGINT/SIGTERM (or --duration-s of emulated time) and then writes the --report JSON:
// packets, watchdog trips, release and drop, the magnet's peak excursions while under control, how
// long after the last command the zeros came, and its own timing.
#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "maglev/maggy/maggy_parameters.hpp"
#include "maglev/rig/latency_histogram.hpp"
#include "maglev/rig_emulator/rig_emulator.hpp"
#include "maglev/rig_io/pseudo_terminal.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/runtime/process.hpp"

namespace {

using namespace maglev;
using SteadyClock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 4;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch())
      .count();
}

void sleep_until_ns(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// The --link symlink, removed when the emulator goes.
class Symlink {
 public:
  Symlink() = default;
  Symlink(std::filesystem::path link, const std::string& target) : link_(std::move(link)) {
    std::error_code error;
    if (std::filesystem::is_symlink(link_, error)) std::filesystem::remove(link_, error);
    std::filesystem::create_symlink(target, link_);
  }
  ~Symlink() {
    if (link_.empty()) return;
    std::error_code error;
    std::filesystem::remove(link_, error);
  }
  Symlink(const Symlink&) = delete;
  Symlink& operator=(const Symlink&) = delete;

 private:
  std::filesystem::path link_;
};

struct Settings {
  rig_emulator::EmulatorOptions emulator;
  rig_emulator::ImpairmentOptions impairments;
  std::optional<std::string> link;
  std::optional<std::string> report;
  std::optional<std::string> truth_log;
  std::optional<double> duration_s;
  std::optional<double> stop_reading_at_s;
  std::optional<int> rt_priority;
};

// The command line as given (add_options), every number range-checked while it is parsed.
struct Options {
  std::optional<std::string> link, params, model, report, truth_log, log_level, physics;
  std::optional<long long> sensors, seed, timestamp_start_us, garbage_bytes, rt_priority;
  std::optional<double> noise_t, initial_x_mm, initial_y_mm, initial_z_mm, watchdog_s, release_at_s,
      drop_rate, garbage_rate, stall_ms, stall_every_s, duration_s, stop_reading_at_s;
  bool no_noise = false;
  bool no_magnet = false;
};

void add_options(CLI::App& app, Options& o) {
  using runtime::add_integer;
  using runtime::add_number;
  // Offsets a magnet above the rig can have (the emulator holds it there until released).
  const runtime::NumberRange offset_mm{-100.0, 100.0, false, "mm"};
  // Times in s up to a day: beyond, the nanosecond clock would not matter (and could overflow).
  const runtime::NumberRange day_s{0.0, 86400.0, true, "s"};
  const runtime::NumberRange from_now_s{0.0, 86400.0, false, "s"};
  const runtime::NumberRange probability{0.0, 1.0, false, ""};
  app.add_option("--link", o.link, "also make PATH a symlink to the pseudo-terminal")
      ->type_name("PATH");
  app.add_option("--params", o.params, "the rig's parameter set (default V2)")
      ->type_name("V2|V4")
      ->check(runtime::check_with(
          [](const std::string& text) { maggy::maggy_parameters_by_name(text); }));
  app.add_option("--physics", o.physics,
                 "where the rig differs from the model: a JSON file of polarisation_t, "
                 "magnet_mass_kg, sensor_offset_t, sensor_gain, coil_resistance_ohm, "
                 "coil_inductance_h, solenoid_radius_factor")
      ->type_name("FILE");
  app.add_option("--model", o.model, "the magnets' field model (default fast)")
      ->type_name("fast|accurate")
      ->check(runtime::one_of({"fast", "accurate"}));
  add_integer(app, "--sensors", o.sensors, 1, 3, "field sensors the firmware sends (default 3)",
              "1|3")
      ->check(runtime::one_of({"1", "3"}));
  add_number(app, "--noise-t", o.noise_t, runtime::at_least(0.0, "T"),
             "the sensors' noise, standard deviation (default 1e-4)", "T");
  runtime::add_flag(app, "--no-noise", o.no_noise, "no sensor noise (wins over --noise-t)");
  runtime::add_flag(app, "--no-magnet", o.no_magnet,
                    "the magnet is off the rig: the sensors read the base and the coils alone "
                    "(a calibration run: scenarios/maggy_rig_emulated_no_magnet.pbtxt)");
  add_integer(app, "--seed", o.seed, 0, std::numeric_limits<long long>::max(),
              "noise and impairments seed (default 1)");
  add_number(app, "--initial-x-mm", o.initial_x_mm, offset_mm,
             "the magnet is held this far from the equilibrium in x until released (default 1)",
             "X");
  add_number(app, "--initial-y-mm", o.initial_y_mm, offset_mm, "the same in y (default 0)", "Y");
  add_number(app, "--initial-z-mm", o.initial_z_mm, offset_mm, "the same in z (default 0)", "Z");
  add_integer(app, "--timestamp-start-us", o.timestamp_start_us, 0, 0xFFFFFFFFLL,
              "the firmware's first timestamp (default 0)");
  add_number(app, "--watchdog-s", o.watchdog_s, day_s,
             "zeros after this long without a valid command (default 1)", "S");
  add_number(app, "--release-at-s", o.release_at_s, from_now_s,
             "release the magnet then (default: at the first non-zero command)", "S");
  add_number(app, "--drop-rate", o.drop_rate, probability, "probability a record is lost", "P");
  add_number(app, "--garbage-rate", o.garbage_rate, probability,
             "probability of garbage bytes after a record", "P");
  add_integer(app, "--garbage-bytes", o.garbage_bytes, 1, 4096,
              "at most this many garbage bytes (default 8)");
  add_number(app, "--stall-ms", o.stall_ms, runtime::NumberRange{0.0, 86400e3, false, "ms"},
             "stall the output this long (with --stall-every-s)", "MS");
  add_number(app, "--stall-every-s", o.stall_every_s, from_now_s, "every this many seconds", "S");
  add_number(app, "--stop-reading-at-s", o.stop_reading_at_s, from_now_s,
             "stop draining the serial input then (a hung firmware)", "S");
  add_number(app, "--duration-s", o.duration_s, day_s,
             "stop after this much emulated time (default: at SIGINT/SIGTERM)", "S");
  app.add_option("--report", o.report, "write the JSON report here at the end")->type_name("FILE");
  app.add_option("--truth-log", o.truth_log, "write the magnet's true state as CSV here")
      ->type_name("FILE");
  add_integer(app, "--rt-priority", o.rt_priority, 1, 99, "run SCHED_FIFO at this priority");
  app.add_option("--log-level", o.log_level,
                 "trace, debug, info, warn, error, critical or off (default: $MAGLEV_LOG, else "
                 "info)")
      ->type_name("LEVEL")
      ->check(runtime::log_level_check());
  app.callback([&o] {
    if ((o.stall_ms.value_or(0.0) > 0) != (o.stall_every_s.value_or(0.0) > 0))
      throw runtime::UsageError("--stall-ms and --stall-every-s go together");
  });
}

Settings parse(const Options& o) {
  Settings s;
  auto& e = s.emulator;
  e.parameter_set = o.params.value_or("V2");
  e.accurate_model = o.model.value_or("fast") == "accurate";
  e.sensor_count = static_cast<std::uint32_t>(o.sensors.value_or(3));
  e.noise_std_t = o.no_noise ? 0.0 : o.noise_t.value_or(1e-4);
  e.seed = static_cast<std::uint64_t>(o.seed.value_or(1));
  e.initial_offset[0] = o.initial_x_mm.value_or(1.0) * 1e-3;
  e.initial_offset[1] = o.initial_y_mm.value_or(0.0) * 1e-3;
  e.initial_offset[2] = o.initial_z_mm.value_or(0.0) * 1e-3;
  e.timestamp_start_us = static_cast<std::uint32_t>(o.timestamp_start_us.value_or(0));
  e.watchdog_ns = static_cast<std::int64_t>(o.watchdog_s.value_or(1.0) * 1e9);
  e.magnet_on_rig = !o.no_magnet;
  if (o.release_at_s) e.release_at_ns = static_cast<std::int64_t>(*o.release_at_s * 1e9);
  if (o.physics) {
    try {
      e.physics = rig_emulator::load_physics(*o.physics);
    } catch (const std::invalid_argument& error) {
      throw runtime::UsageError(std::string("--physics: ") + error.what());
    }
  }

  auto& i = s.impairments;
  i.drop_probability = o.drop_rate.value_or(0.0);
  i.garbage_probability = o.garbage_rate.value_or(0.0);
  i.garbage_max_bytes = static_cast<std::uint32_t>(o.garbage_bytes.value_or(8));
  i.stall_ns = static_cast<std::int64_t>(o.stall_ms.value_or(0.0) * 1e6);
  i.stall_every_ns = static_cast<std::int64_t>(o.stall_every_s.value_or(0.0) * 1e9);
  i.seed = derive_seed(e.seed, "rig-emulator-impairments", 0);

  s.link = o.link;
  s.report = o.report;
  s.truth_log = o.truth_log;
  s.duration_s = o.duration_s;
  s.stop_reading_at_s = o.stop_reading_at_s;
  if (o.rt_priority) s.rt_priority = static_cast<int>(*o.rt_priority);
  return s;
}

void try_real_time_priority(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &param) != 0)
    spdlog::warn("SCHED_FIFO priority {} refused ({}): running at normal priority", priority,
                 std::strerror(errno));
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    spdlog::warn("mlockall refused ({})", std::strerror(errno));
}

int run(int argc, char** argv) {
  Options options;
  CLI::App app(
      "The Maggy rig behind a pseudo-terminal, in real time: the simulated V2 rig speaking the\n"
      "firmware's bytes at 5 kHz. The first line on stdout is the pseudo-terminal's path. It runs\n"
      "until SIGINT/SIGTERM (or --duration-s) and then writes the --report JSON.",
      "maglev-rig-emulator");
  add_options(app, options);
  app.footer("Exit codes: 0 done, 1 failed, 4 bad usage.");
  if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
  runtime::setup_logging(options.log_level.value_or(""));
  runtime::install_stop_signals();
  const Settings settings = parse(options);
  rig_emulator::RigEmulator emulator(settings.emulator);
  rig_emulator::Impairments impairments(settings.impairments);
  if (settings.rt_priority) try_real_time_priority(*settings.rt_priority);

  const rig_io::PseudoTerminal pty = rig_io::open_pseudo_terminal();
  const Symlink link = settings.link ? Symlink(*settings.link, pty.slave_path) : Symlink();
  std::fputs((pty.slave_path + "\n").c_str(), stdout);
  std::fflush(stdout);
  spdlog::info(
      "Maggy {} rig emulator on {}{}: {} sensors, noise {:.2g} T, equilibrium z = {:.3f} mm, "
      "magnet held "
      "at x = {:.2f} mm until the first non-zero command",
      settings.emulator.parameter_set, pty.slave_path,
      settings.link ? " (" + *settings.link + ")" : "", settings.emulator.sensor_count,
      settings.emulator.noise_std_t, emulator.equilibrium_z_m() * 1e3,
      settings.emulator.initial_offset[0] * 1e3);

  std::ofstream truth_log;
  if (settings.truth_log) {
    truth_log.open(*settings.truth_log);
    if (!truth_log) throw std::runtime_error("cannot write " + *settings.truth_log);
    truth_log
        << "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,duty_px,duty_py,duty_mx,duty_my,released,dropped\n";
  }

  rig::LatencyHistogram lateness;
  std::uint64_t bytes_written = 0;
  std::uint64_t bytes_unsent = 0;  // the pty's buffer was full (nobody reading)
  const std::int64_t start_ns = steady_ns() + 1'000'000;
  std::int64_t next_status_ns = start_ns + 1'000'000'000;
  bool was_released = false;
  bool was_dropped = false;
  bool stopped_reading = false;
  std::array<std::uint8_t, 4096> input{};
  const auto limit_samples = settings.duration_s
                                 ? static_cast<std::uint64_t>(*settings.duration_s / 200e-6 + 0.5)
                                 : std::numeric_limits<std::uint64_t>::max();
  while (!runtime::stop_requested() && emulator.samples() < limit_samples) {
    const std::int64_t deadline = start_ns + emulator.time_ns();
    sleep_until_ns(deadline);
    const std::int64_t now = steady_ns();
    lateness.add(static_cast<double>(now - deadline) * 1e-3);
    const bool reading =
        !settings.stop_reading_at_s ||
        static_cast<double>(emulator.time_ns()) * 1e-9 < *settings.stop_reading_at_s;
    if (!reading && !stopped_reading) {
      stopped_reading = true;
      spdlog::warn("t = {:.3f} s: the rig stops reading its serial line (--stop-reading-at-s)",
                   static_cast<double>(emulator.time_ns()) * 1e-9);
    }
    for (; reading;) {  // every command byte that has come
      const ssize_t n = ::read(pty.master.get(), input.data(), input.size());
      if (n <= 0) break;
      emulator.receive({input.data(), static_cast<std::size_t>(n)}, now);
    }
    const std::vector<std::uint8_t> burst = emulator.step();
    if (truth_log.is_open()) {
      const auto& t = emulator.truth();
      truth_log << fmt::format("{:.4f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{},{},{},{}\n",
                               t.t_s, t.state[0], t.state[1], t.state[2], t.state[3], t.state[4],
                               t.model_duties[0], t.model_duties[1], t.model_duties[2],
                               t.model_duties[3], t.released ? 1 : 0, t.dropped ? 1 : 0);
    }
    if (!burst.empty()) {
      const std::vector<std::uint8_t> out = impairments.apply(burst, emulator.time_ns());
      std::size_t done = 0;
      while (done < out.size()) {
        const ssize_t n = ::write(pty.master.get(), out.data() + done, out.size() - done);
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
      }
      bytes_written += done;
      bytes_unsent += out.size() - done;
    }
    if (emulator.released() && !was_released) {
      was_released = true;
      spdlog::info("magnet released at t = {:.3f} s (first non-zero command)",
                   static_cast<double>(emulator.time_ns()) * 1e-9);
    }
    if (emulator.dropped() && !was_dropped) {
      was_dropped = true;
      spdlog::warn("magnet DROPPED at t = {:.3f} s",
                   static_cast<double>(emulator.time_ns()) * 1e-9);
    }
    if (now >= next_status_ns) {
      next_status_ns += 1'000'000'000;
      const auto& t = emulator.truth();
      spdlog::info(
          "t = {:.0f} s: magnet {} at x {:+.3f} y {:+.3f} mm, z − z0 {:+.3f} mm; packets {} valid, "
          "{} "
          "malformed; tick lateness p99 {:.0f} µs",
          static_cast<double>(emulator.time_ns()) * 1e-9,
          t.dropped    ? "dropped"
          : t.released ? "free"
                       : "held",
          t.state[0] * 1e3, t.state[1] * 1e3, (t.state[2] - emulator.equilibrium_z_m()) * 1e3,
          emulator.valid_packets(), emulator.malformed_packets(), lateness.quantile(0.99));
    }
  }

  nlohmann::json report = emulator.report();
  report["pty"] = pty.slave_path;
  report["impairments"] = impairments.report();
  report["bytes_written"] = bytes_written;
  report["bytes_unsent"] = bytes_unsent;
  report["tick_lateness"] = lateness.json(200.0);
  if (settings.report) {
    std::ofstream out(*settings.report);
    out << report.dump(2) << "\n";
    if (!out) spdlog::error("cannot write {}", *settings.report);
  }
  spdlog::info(
      "emulator stopped after {:.3f} s: {} valid / {} malformed packets, {} watchdog trips, magnet "
      "{}",
      static_cast<double>(emulator.time_ns()) * 1e-9, emulator.valid_packets(),
      emulator.malformed_packets(), report["watchdog_trips"].get<std::uint64_t>(),
      emulator.dropped()    ? "dropped"
      : emulator.released() ? "levitating"
                            : "never released");
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const runtime::UsageError& error) {
    std::fprintf(stderr, "maglev-rig-emulator: %s\n", error.what());
    return kExitUsage;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "maglev-rig-emulator: %s\n", error.what());
    return kExitFailed;
  }
}
