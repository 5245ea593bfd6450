// maglev-rig-bridge: the Maggy rig (or maglev-rig-emulator) on its USB serial line, as a
// lockstep participant of a real-time run.
//
//   maglev-rig-bridge --scenario FILE --participant NAME [--device PATH] [--baud N]
//                     [--sensors 1|3] [--command-timeout-ms T] [--duty-limit D]
//                     [--latch-safe-state] [run options: add_run_options]
//   maglev-rig-bridge --probe --device PATH [--sensors 1|3] [--baud N] [--seconds S]
//
// It publishes each record of the rig as FieldReadings on maggy/field — in TESLA: the firmware
// sends mT and the bridge converts at this edge, so the controller sees what the simulated
// sensors publish — and the duties the firmware reports applied on maggy/pwm_applied; it
// writes the controller's maggy/pwm_command as command packets, in the firmware's solenoid
// order. The rig's sample clock drives the run: its first record after the start is step 0,
// and each record's step is its elapsed time in base steps (timestamps wrap every 71.6 min).
//
// Safety: commands are clamped to ±duty_limit (flagged); after command_timeout (20 ms) with
// no command the rig gets zero duties (an EVENT in the log, kSafeState on maggy/pwm_applied,
// command_timeouts in the summary); the rig gets zeros when the run ends however it ends, on
// SIGINT/SIGTERM/SIGHUP/SIGQUIT, and on a crash signal (SIGSEGV, SIGABRT, …) from the signal
// handler itself. SIGKILL cannot be caught: the firmware's own 1 s watchdog is the last line.
// Loss of control: commands at ±duty_limit without a break for longer than
// saturation_timeout_s (0.25 s) — the magnet is gone — zeros for the rest of the run, and the
// run FAILED with the time; the same when the field readings leave the band around step 0's
// (field_band_t, 7.5 mT RMS over the sensors, for 50 records) or when 50 commands in a row come
// later than latency_tolerance_s (1.2 ms) after their records, with a warning (at most once a
// second) beyond 75 % of it (loss_detectors.hpp). Writes to the line are non-blocking, bounded by
// the command timeout: a rig that stops reading fails the run naming the device; nothing hangs.
//
// --probe opens the device, sends zeros, decodes --seconds (2) of records and prints what it
// saw (records per second, alignment, first readings in mT) as JSON: a first check of a rig.
//
// Exit codes: 0 done, 1 failed (the rig went away, a discontinuity, no records), 2 aborted,
// 3 timeout, 4 bad usage or scenario, 130 interrupted.
#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>

#include "maglev/maggy/model_configs.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/participant_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/rig/record_decoder.hpp"
#include "maglev/rig_io/serial_port.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/scenario/scenario.hpp"
#include "rig_bridge.hpp"

namespace {

using namespace maglev;

// The bridge's own options; the scenario's rig_bridge block gives what they leave out.
struct BridgeOptions {
  participant::ParticipantOptions participant;
  bool probe = false;
  std::optional<std::string> device;
  std::optional<long long> baud;
  std::optional<long long> sensors;
  std::optional<double> command_timeout_ms;
  std::optional<long long> duty_limit;
  bool latch_safe_state = false;
  std::optional<double> seconds;
};

void add_bridge_options(CLI::App& app, BridgeOptions& options) {
  participant::add_participant_options(app, options.participant, false);
  runtime::add_flag(app, "--probe", options.probe,
                    "send zeros, decode --seconds of records and print what came (JSON); no run");
  app.add_option("--device", options.device, "the rig's serial device (default: the scenario's)")
      ->type_name("PATH");
  // Every number checked before anything starts.
  runtime::add_integer(app, "--baud", options.baud, 1, 4'000'000, "line speed (default 115200)");
  runtime::add_integer(app, "--sensors", options.sensors, 1, 3,
                       "field sensors the firmware sends (1 or 3, default 3)", "1|3");
  runtime::add_number(app, "--command-timeout-ms", options.command_timeout_ms,
                      runtime::positive("ms"), "zeros to the rig after this long without a command",
                      "T");
  runtime::add_integer(app, "--duty-limit", options.duty_limit, 1, rig::kDutyFullScale,
                       "clamp every duty to ±D", "D");
  runtime::add_flag(app, "--latch-safe-state", options.latch_safe_state,
                    "after a command timeout, zeros for the rest of the run");
  runtime::add_number(app, "--seconds", options.seconds, runtime::positive("s"),
                      "--probe: how long to decode (default 2)", "S");
  app.callback([&options] {
    const auto& p = options.participant;
    if (options.probe && !options.device) throw runtime::UsageError("--probe needs --device PATH");
    if (!options.probe && (p.scenario.empty() || p.participant.empty()))
      throw runtime::UsageError(
          "give --scenario FILE --participant NAME, or --probe --device PATH");
  });
}

// ---------------------------------------------------------------- write order

// The gcd of the periods of maggy/field's readers (rig_bridge.hpp, BridgeSetup::lead_stride):
// 1 unless the bridge steps every sample and nobody reads the field in step order.
std::uint32_t lead_stride(const scenario::ScenarioPlan& plan,
                          const scenario::ParticipantPlan& bridge, const std::string& field_topic,
                          const participant::RunSettings& settings) {
  if (bridge.period_steps != 1) return 1;
  if (settings.record && !settings.record->batched)
    return 1;  // the recorder reads the topic in order
  const auto readers = plan.consumers_of_topic.find(field_topic);
  if (readers == plan.consumers_of_topic.end() || readers->second.empty()) return 1;
  std::uint32_t stride = 0;
  for (const auto& reader : readers->second)
    stride = std::gcd(stride, plan.participant(reader).period_steps);
  return std::max<std::uint32_t>(stride, 1);
}

// ---------------------------------------------------------------- zeros on every exit path

// The zero packet, for the signal handlers (async-signal-safe: a static buffer and write(2)).
constexpr rig::CommandPacket kZeroPacket = {rig::kCommandStart, 0, 0, 0, 0, 0, 0, 0, 0,
                                            rig::kCommandEnd};
std::atomic<int> g_rig_fd{-1};

void write_zeros_from_handler() {
  const int fd = g_rig_fd.load();
  if (fd >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(fd, kZeroPacket.data(), kZeroPacket.size());
  }
}

extern "C" void on_fatal_signal(int signal_number) {
  write_zeros_from_handler();
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

extern "C" void on_hangup_signal(int) {
  write_zeros_from_handler();
  ::kill(::getpid(), SIGTERM);  // then the clean shutdown SIGTERM gives
}

// Zeros when it goes (the normal and the exceptional end of main), and the handlers above.
class ZerosOnExit {
 public:
  explicit ZerosOnExit(const rig_io::SerialPort& port) : port_(port) {
    g_rig_fd = port_.fd();
    struct sigaction fatal {};
    fatal.sa_handler = on_fatal_signal;
    sigemptyset(&fatal.sa_mask);
    fatal.sa_flags = SA_RESETHAND;
    for (const int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
      sigaction(signal_number, &fatal, nullptr);
    struct sigaction hangup {};
    hangup.sa_handler = on_hangup_signal;
    sigemptyset(&hangup.sa_mask);
    for (const int signal_number : {SIGHUP, SIGQUIT}) sigaction(signal_number, &hangup, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
  }
  ~ZerosOnExit() {
    port_.write_noexcept(kZeroPacket);
    g_rig_fd = -1;
  }
  ZerosOnExit(const ZerosOnExit&) = delete;
  ZerosOnExit& operator=(const ZerosOnExit&) = delete;

 private:
  const rig_io::SerialPort& port_;
};

// ---------------------------------------------------------------- --probe

int probe(const BridgeOptions& args) {
  rig::RigBridgeConfig config;
  config.device = *args.device;
  config.baud = static_cast<std::uint32_t>(args.baud.value_or(115200));
  config.sensor_count = static_cast<std::uint32_t>(args.sensors.value_or(3));
  try {
    rig::validate(config);
  } catch (const std::invalid_argument& error) {
    throw runtime::UsageError(error.what());
  }
  const double seconds = args.seconds.value_or(2.0);
  const rig_io::SerialPort port(config.device, config.baud);
  const ZerosOnExit zeros(port);
  port.write_all(kZeroPacket, std::chrono::seconds(1));
  port.flush_input();
  rig::RecordDecoder decoder(rig::decoder_options(config));
  nlohmann::json first = nlohmann::json::array();
  std::uint64_t discontinuities = 0;
  const auto start = std::chrono::steady_clock::now();
  std::array<std::uint8_t, 8192> buffer{};
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
             seconds &&
         !runtime::stop_requested()) {
    pollfd fd{port.fd(), POLLIN, 0};
    if (::poll(&fd, 1, 50) <= 0) continue;
    const std::size_t n = port.read_some(buffer);
    decoder.feed({buffer.data(), n}, 0, [&](const rig::DecodedRecord& decoded) {
      discontinuities += decoded.discontinuity ? 1 : 0;
      if (first.size() >= 3) return;
      nlohmann::json record = {{"timestamp_us", decoded.record.timestamp_us},
                               {"duties_applied_firmware_order", decoded.record.duties}};
      for (std::size_t s = 0; s < decoded.record.sensor_count; ++s)
        record["field_mt"].push_back(decoded.record.field_mt[s]);
      first.push_back(record);
    });
  }
  const auto& stats = decoder.stats();
  const nlohmann::json out = {{"device", config.device},
                              {"sensor_count", config.sensor_count},
                              {"seconds", seconds},
                              {"bytes", stats.bytes},
                              {"records", stats.records},
                              {"records_per_s", static_cast<double>(stats.records) / seconds},
                              {"resyncs", stats.resyncs},
                              {"bytes_discarded", stats.bytes_discarded},
                              {"skipped_samples", stats.skipped_samples},
                              {"discontinuities", discontinuities},
                              {"aligned", decoder.aligned()},
                              {"first_records", first}};
  std::fputs((out.dump(2) + "\n").c_str(), stdout);
  if (stats.records == 0) {
    spdlog::error(
        "no record decoded from {} bytes: wrong device, or sensor count (try --sensors 1)",
        stats.bytes);
    return runtime::kExitFailed;
  }
  return runtime::kExitOk;
}

// ---------------------------------------------------------------- the participant

int bridge(const BridgeOptions& args) {
  const auto& baud = args.baud;
  const auto& sensors = args.sensors;
  const auto& timeout_ms = args.command_timeout_ms;
  const auto& limit = args.duty_limit;
  const auto loaded = scenario::load_scenario(args.participant.scenario);
  const std::string& name = args.participant.participant;
  const auto settings = participant::run_settings(args.participant.run, loaded);
  const auto plan = participant::effective_plan(loaded, settings);
  const auto& me = plan.participant(name);
  if (me.kind != "rig_bridge")
    throw runtime::UsageError(
        "participant '" + name + "' is a " + me.kind +
        ", which maglev-rig-bridge does not run (see maglev-run --print-commands)");
  const scenario::Participant* message = nullptr;
  for (const auto& p : loaded.scenario.participant())
    if (p.name() == name) message = &p;

  rig_bridge::BridgeSetup setup;
  setup.name = name;
  setup.settings = settings;
  setup.feeds_observer = scenario::feeds_batch_fed_observer(plan, name);
  setup.lockstep = scenario::effective_lockstep(loaded.scenario);
  setup.base_step_ns = plan.base_step_ns;
  setup.period_steps = me.period_steps;
  setup.final_step = plan.total_steps - 1;
  // Whose endpoints must match: processes, as the run groups participants.
  const auto layout = participant::process_layout(plan, settings);
  for (const auto& output : me.outputs)
    setup.expected_readers.push_back(layout.outside_readers(output.topic, name));
  for (const auto& input : me.inputs)
    setup.expected_writers.push_back(layout.writer_of(input.topic));
  // The plan's ports of this participant are RigBridgePorts' as the scenario bound them.
  PortList scratch;
  const auto ports = rig::RigBridgePorts::declare_ports(scratch);
  setup.topics = {me.outputs.at(ports.field.index).topic, me.outputs.at(ports.applied.index).topic,
                  me.inputs.at(ports.command.index).topic};
  setup.lead_stride = lead_stride(plan, me, setup.topics.field, settings);
  setup.config = rigs::maggy_rig::to_rig_bridge_config(message->rig_bridge());
  // The command line overrides the scenario (a lab's device path, a first cautious run).
  auto& config = setup.config;
  if (const auto& device = args.device) config.device = *device;
  if (baud) config.baud = static_cast<std::uint32_t>(*baud);
  if (sensors) config.sensor_count = static_cast<std::uint32_t>(*sensors);
  if (timeout_ms) config.command_timeout_ns = static_cast<std::int64_t>(*timeout_ms * 1e6);
  if (limit) config.duty_limit = static_cast<std::int16_t>(*limit);
  if (args.latch_safe_state) config.latch_safe_state = true;
  try {
    rig::validate(config);
  } catch (const std::invalid_argument& error) {
    throw runtime::UsageError(error.what());
  }

  const rig_io::SerialPort port(config.device, config.baud);
  const ZerosOnExit zeros(port);
  port.flush_input();  // records from before this run are stale
  spdlog::info("{}: rig on {} ({} sensors, {} baud); command timeout {:.0f} ms, duty limit ±{}",
               name, config.device, config.sensor_count, config.baud,
               static_cast<double>(config.command_timeout_ns) * 1e-6, config.duty_limit);
  spdlog::info(
      "{}: loss of control: saturation {:.3f} s, field band {:.1f} mT for {} records, latency "
      "tolerance {:.2f} ms for {} cycles (0: off)",
      name, static_cast<double>(config.saturation_timeout_ns) * 1e-9, config.field_band_t * 1e3,
      config.field_band_records, static_cast<double>(config.latency_tolerance_ns) * 1e-6,
      config.deadline_miss_cycles);
  rig_bridge::RigBridge participant(std::move(setup), port);
  return participant.run();
}

}  // namespace

int main(int argc, char** argv) {
  return participant::guarded_main("maglev-rig-bridge", [&]() -> int {
    BridgeOptions options;
    CLI::App app(
        "The Maggy rig (or maglev-rig-emulator) on its USB serial line, as a lockstep "
        "participant\nof a real-time run; --probe: a first check of a rig.",
        "maglev-rig-bridge");
    add_bridge_options(app, options);
    app.footer(
        "Exit codes: 0 done, 1 failed (the rig went away, a discontinuity, no records), 2 "
        "aborted,\n3 timeout, 4 bad usage or scenario, 130 interrupted.");
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    runtime::setup_logging(options.participant.run.log_level.value_or(""));
    runtime::install_stop_signals();
    participant::apply_scheduling(options.participant);  // before the bridge's threads start
    return options.probe ? probe(options) : bridge(options);
  });
}
