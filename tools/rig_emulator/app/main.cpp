// maglev-rig-emulator: the Maggy rig behind a pseudo-terminal, in real time.
//
//   maglev-rig-emulator [--link PATH] [--params V2|V4] [--model fast|accurate] [--sensors 1|3]
//       [--noise-t T | --no-noise] [--seed N] [--initial-x-mm X] [--initial-y-mm Y]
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

Settings parse(const runtime::CommandLine& args) {
  Settings s;
  auto& e = s.emulator;
  e.parameter_set = args.value("params").value_or("V2");
  const std::string model = args.value("model").value_or("fast");
  if (model != "fast" && model != "accurate")
    throw runtime::UsageError("--model: expected fast or accurate");
  e.accurate_model = model == "accurate";
  const long long sensors = args.integer("sensors", 1, 3).value_or(3);
  if (sensors != 1 && sensors != 3) throw runtime::UsageError("--sensors: expected 1 or 3");
  e.sensor_count = static_cast<std::uint32_t>(sensors);
  e.noise_std_t = args.flag("no-noise")
                      ? 0.0
                      : args.number("noise-t", runtime::at_least(0.0, "T")).value_or(1e-4);
  e.seed = static_cast<std::uint64_t>(
      args.integer("seed", 0, std::numeric_limits<long long>::max()).value_or(1));
  // Offsets a magnet above the rig can have (the emulator holds it there until released).
  const runtime::NumberRange offset_mm{-100.0, 100.0, false, "mm"};
  e.initial_offset[0] = args.number("initial-x-mm", offset_mm).value_or(1.0) * 1e-3;
  e.initial_offset[1] = args.number("initial-y-mm", offset_mm).value_or(0.0) * 1e-3;
  e.initial_offset[2] = args.number("initial-z-mm", offset_mm).value_or(0.0) * 1e-3;
  const long long start = args.integer("timestamp-start-us", 0, 0xFFFFFFFFLL).value_or(0);
  e.timestamp_start_us = static_cast<std::uint32_t>(start);
  // Times in s up to a day: beyond, the nanosecond clock would not matter (and could overflow).
  const runtime::NumberRange day_s{0.0, 86400.0, true, "s"};
  const runtime::NumberRange from_now_s{0.0, 86400.0, false, "s"};
  const double watchdog_s = args.number("watchdog-s", day_s).value_or(1.0);
  e.watchdog_ns = static_cast<std::int64_t>(watchdog_s * 1e9);
  if (const auto release = args.number("release-at-s", from_now_s))
    e.release_at_ns = static_cast<std::int64_t>(*release * 1e9);

  auto& i = s.impairments;
  const runtime::NumberRange probability{0.0, 1.0, false, ""};
  i.drop_probability = args.number("drop-rate", probability).value_or(0.0);
  i.garbage_probability = args.number("garbage-rate", probability).value_or(0.0);
  i.garbage_max_bytes =
      static_cast<std::uint32_t>(args.integer("garbage-bytes", 1, 4096).value_or(8));
  i.stall_ns = static_cast<std::int64_t>(
      args.number("stall-ms", runtime::NumberRange{0.0, 86400e3, false, "ms"}).value_or(0.0) * 1e6);
  i.stall_every_ns =
      static_cast<std::int64_t>(args.number("stall-every-s", from_now_s).value_or(0.0) * 1e9);
  if ((i.stall_ns > 0) != (i.stall_every_ns > 0))
    throw runtime::UsageError("--stall-ms and --stall-every-s go together");
  i.seed = derive_seed(e.seed, "rig-emulator-impairments", 0);

  s.link = args.value("link");
  s.report = args.value("report");
  s.truth_log = args.value("truth-log");
  s.duration_s = args.number("duration-s", day_s);
  s.stop_reading_at_s = args.number("stop-reading-at-s", from_now_s);
  if (const auto priority = args.integer("rt-priority", 1, 99))
    s.rt_priority = static_cast<int>(*priority);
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
  const runtime::CommandLine args(argc, argv,
                                  {"link",
                                   "params",
                                   "model",
                                   "sensors",
                                   "noise-t",
                                   "seed",
                                   "initial-x-mm",
                                   "initial-y-mm",
                                   "initial-z-mm",
                                   "timestamp-start-us",
                                   "watchdog-s",
                                   "release-at-s",
                                   "drop-rate",
                                   "garbage-rate",
                                   "garbage-bytes",
                                   "stall-ms",
                                   "stall-every-s",
                                   "duration-s",
                                   "report",
                                   "truth-log",
                                   "rt-priority",
                                   "log-level",
                                   "stop-reading-at-s"},
                                  {"no-noise", "help"});
  if (args.flag("help")) {
    std::fputs(
        "usage: maglev-rig-emulator [--link PATH] [--report FILE] [options]  (see the source "
        "header)\n",
        stdout);
    return kExitOk;
  }
  runtime::setup_logging(args.value("log-level").value_or(""));
  runtime::install_stop_signals();
  const Settings settings = parse(args);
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
