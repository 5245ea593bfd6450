// maglev-bench-lockstep: the cost of a lockstep step against the cost of a DDS hop, measured
// in one run on one machine (absolute times drift with load; the ratio is what to compare).
//
//   maglev-bench-lockstep [--pings N] [--duration S] [--windows 16,1] [--json FILE] [--smoke]
//                         [--no-recorder] [--group [NAME=]A,B,...] [--data-sharing]
//
// 1. DDS ping-pong between two processes, same QoS profile and a sample type of the loop's
//    size: one-way hop latency = half the round trip (median and p99).
// 2. The bogie loop (plant, sensors, controller, amplifier + clock: 5 processes) at a 1 ms
//    base step, every participant every step, for each lockstep window: steps/s.
//    Causal hops per step: plant -> sensors -> controller -> amplifier -> plant = 4.
// 3. The recorder's cost: the loop at the default window without and with the recorder.
// 4. With --group: the loop with those participants in one process against it apart.
// 5. The same scenario fused (one process, no DDS): steps/s.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "bench_support.hpp"
#include "maglev/core/percentile.hpp"
#include "maglev/launcher/child_process.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev_bogiePubSubTypes.h"

namespace {

using maglev::bench::replace_field;
using maglev::bench::run_scenario;

using namespace maglev;
using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using SteadyClock = std::chrono::steady_clock;

constexpr std::uint32_t kBenchRunId = 0xbe0c;
constexpr const char* kPingTopic = "bench/ping";
constexpr const char* kPongTopic = "bench/pong";

TypeSupport sample_type() {
  return TypeSupport(std::make_unique<bogie::CoilCurrentPubSubType>().release());
}

// Echo side: every ping is written back on the pong topic from the listener.
class Echo final : public DataReaderListener {
 public:
  explicit Echo(DataWriter* writer) : writer_(writer) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) writer_->write(&sample_);
  }

 private:
  DataWriter* writer_;
  bogie::CoilCurrent sample_;
};

// Ping side: each pong's listener callback takes the time and writes the next ping at once,
// as the loop's participants do (no thread hop), so the round trip is listener to listener.
class Pinger final : public DataReaderListener {
 public:
  Pinger(std::size_t warmup, std::size_t count) : warmup_(warmup), total_(warmup + count) {
    rtts_us_.reserve(count);
  }
  void start(DataWriter* writer) {
    writer_ = writer;
    send(0);
  }
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    bogie::CoilCurrent sample;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || sample.stamp().step() != next_ - 1) continue;
      const auto now = SteadyClock::now();
      if (next_ - 1 >= warmup_)
        rtts_us_.push_back(std::chrono::duration<double, std::micro>(now - sent_).count());
      if (next_ < total_) {
        send(next_);
      } else {
        const std::lock_guard lock(mutex_);
        done_ = true;
        cv_.notify_one();
      }
    }
  }
  bool wait_done(std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return done_; });
  }
  const std::vector<double>& rtts_us() const { return rtts_us_; }
  std::uint64_t answered() const { return next_; }

 private:
  void send(std::uint64_t sequence) {
    sample_.stamp().step(sequence);
    next_ = sequence + 1;
    sent_ = SteadyClock::now();
    writer_->write(&sample_);
  }
  std::size_t warmup_;
  std::size_t total_;
  DataWriter* writer_ = nullptr;
  bogie::CoilCurrent sample_;
  std::uint64_t next_ = 0;
  SteadyClock::time_point sent_;
  std::vector<double> rtts_us_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
};

// The ping-pong pair: the run's default (local) transport, the bench's own run id.
runtime::DdsSettings bench_dds(std::uint32_t domain, bool data_sharing) {
  runtime::DdsSettings settings;
  settings.domain_id = domain;
  settings.run_id = kBenchRunId;
  settings.qos_file = runtime::default_qos_file();
  settings.data_sharing = data_sharing;
  return settings;
}

template <class MatchedFn>
bool wait_matched(MatchedFn matched, double timeout_s) {
  const auto start = SteadyClock::now();
  while (!matched()) {
    if (std::chrono::duration<double>(SteadyClock::now() - start).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

int run_echo(std::uint32_t domain, double seconds, bool data_sharing) {
  runtime::DdsContext dds("bench-echo", bench_dds(domain, data_sharing));
  DataWriter* writer =
      dds.create_writer(dds.topic(kPongTopic, sample_type()), runtime::kDataWriterProfile);
  Echo echo(writer);
  dds.create_reader(dds.topic(kPingTopic, sample_type()), runtime::kDataReaderProfile, &echo,
                    StatusMask::data_available());
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  return 0;
}

struct PingResult {
  double median_rtt_us = 0;
  double p99_rtt_us = 0;
  double mean_rtt_us = 0;
  std::size_t count = 0;
};

PingResult run_ping(std::uint32_t domain, std::size_t pings, bool data_sharing) {
  const auto self = runtime::executable_dir() / "maglev-bench-lockstep";
  std::vector<std::string> echo_argv = {
      self.string(), "--role", "echo", "--domain", std::to_string(domain), "--echo-seconds", "120"};
  if (data_sharing) echo_argv.emplace_back("--data-sharing");
  launcher::ChildProcess echo("echo", echo_argv);
  runtime::DdsContext dds("bench-ping", bench_dds(domain, data_sharing));
  DataWriter* writer =
      dds.create_writer(dds.topic(kPingTopic, sample_type()), runtime::kDataWriterProfile);
  const std::size_t warmup = std::max<std::size_t>(10, pings / 20);
  Pinger pinger(warmup, pings);
  DataReader* reader =
      dds.create_reader(dds.topic(kPongTopic, sample_type()), runtime::kDataReaderProfile, &pinger,
                        StatusMask::data_available());
  const bool matched = wait_matched(
      [&] {
        PublicationMatchedStatus pub;
        SubscriptionMatchedStatus sub;
        writer->get_publication_matched_status(pub);
        reader->get_subscription_matched_status(sub);
        return pub.current_count >= 1 && sub.current_count >= 1;
      },
      20.0);
  if (!matched) throw std::runtime_error("ping-pong: the echo process never matched");
  // Both directions matched on this side; give the echo's side a moment to match too.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  pinger.start(writer);
  if (!pinger.wait_done(std::chrono::seconds(120)))
    throw std::runtime_error("ping-pong stalled after " + std::to_string(pinger.answered()) +
                             " pings");
  const std::vector<double>& rtts = pinger.rtts_us();
  echo.send_signal(SIGKILL);
  PingResult result;
  result.count = rtts.size();
  result.median_rtt_us = percentile(rtts, 0.5);
  result.p99_rtt_us = percentile(rtts, 0.99);
  result.mean_rtt_us =
      std::accumulate(rtts.begin(), rtts.end(), 0.0) / static_cast<double>(rtts.size());
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::optional<std::string> role, windows_text, json_path, scenario_option;
    std::optional<long long> domain_option, pings_option;
    std::optional<double> echo_seconds, duration_option;
    bool smoke = false;
    bool no_recorder = false;
    bool data_sharing = false;
    std::vector<std::string> groups;
    CLI::App app(
        "DDS ping-pong, then the lockstep loop's steps/s per window against the hops it needs,\n"
        "the recorder's cost and the fused runner (docs/benchmarks.md).",
        "maglev-bench-lockstep");
    app.add_option("--role", role, "echo: the ping-pong's other end (started by the bench)")
        ->type_name("echo")
        ->check(runtime::one_of({"echo"}));
    runtime::add_integer(app, "--domain", domain_option, 0, 228,
                         "DDS domain (default 77; the runs use the next four)");
    runtime::add_number(app, "--echo-seconds", echo_seconds, runtime::positive("s"),
                        "--role echo: how long to answer (default 60)", "S");
    runtime::add_integer(app, "--pings", pings_option, 1, 100'000'000,
                         "round trips (default 10000, --smoke 200)");
    runtime::add_number(app, "--duration", duration_option, runtime::positive("s"),
                        "simulated seconds per run (default 20, --smoke 0.2)", "S");
    app.add_option("--windows", windows_text, "lockstep windows to measure (default 16,1)")
        ->type_name("N,...")
        ->check(runtime::check_with([](const std::string& text) {
          std::stringstream list(text);
          for (std::string item; std::getline(list, item, ',');)
            if (!runtime::parse_integer(item, 1, 1 << 20))
              throw std::invalid_argument("expected window sizes 1..1048576, got '" + text + "'");
        }));
    app.add_option("--json", json_path, "write the figures here")->type_name("FILE");
    app.add_option("--scenario", scenario_option,
                   "the loop to run (default bench/scenarios/bogie_lockstep_1ms.pbtxt)")
        ->type_name("FILE");
    runtime::add_flag(app, "--smoke", smoke, "a short run (the test suite's)");
    runtime::add_flag(app, "--no-recorder", no_recorder, "skip the recorder's cost");
    runtime::add_flag(app, "--data-sharing", data_sharing,
                      "data-sharing delivery, for the ping-pong and every run (maglev-run "
                      "--data-sharing)");
    app.add_option("--group", groups,
                   "also run the loop at window 64 with these participants in one process, "
                   "against the same loop apart (repeatable)")
        ->type_name("[NAME=]A,B,...")
        ->allow_extra_args(false);
    app.footer("Exit codes: 0 done, 1 failed, 4 bad usage.");
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    const auto domain = static_cast<std::uint32_t>(domain_option.value_or(77));
    runtime::setup_logging("warn");
    if (role) return run_echo(domain, echo_seconds.value_or(60.0), data_sharing);
    const std::vector<std::string> shared =
        data_sharing ? std::vector<std::string>{"--data-sharing"} : std::vector<std::string>{};

    const auto pings = static_cast<std::size_t>(pings_option.value_or(smoke ? 200 : 10000));
    const double duration = duration_option.value_or(smoke ? 0.2 : 20.0);
    std::vector<int> windows;
    std::stringstream list(windows_text.value_or(smoke ? "16" : "16,1"));
    for (std::string item; std::getline(list, item, ',');) windows.push_back(std::stoi(item));
    const std::filesystem::path scenario_path = scenario_option.value_or(
        std::string(MAGLEV_SOURCE_DIR) + "/bench/scenarios/bogie_lockstep_1ms.pbtxt");
    std::ifstream scenario_in(scenario_path);
    if (!scenario_in) throw std::runtime_error("cannot read " + scenario_path.string());
    const std::string base_text((std::istreambuf_iterator<char>(scenario_in)), {});
    constexpr int kCausalHops = 4;

    std::printf("maglev-bench-lockstep on %s (%u cores)\n", scenario_path.filename().c_str(),
                std::thread::hardware_concurrency());
    const PingResult ping = run_ping(domain, pings, data_sharing);
    const double hop_us = ping.median_rtt_us / 2.0;
    std::printf(
        "DDS ping-pong, %zu round trips: median %.1f us, p99 %.1f us, mean %.1f us "
        "-> one-way hop %.1f us\n",
        ping.count, ping.median_rtt_us, ping.p99_rtt_us, ping.mean_rtt_us, hop_us);

    nlohmann::json report = {{"machine_cores", std::thread::hardware_concurrency()},
                             {"ping_pong",
                              {{"round_trips", ping.count},
                               {"median_rtt_us", ping.median_rtt_us},
                               {"p99_rtt_us", ping.p99_rtt_us},
                               {"mean_rtt_us", ping.mean_rtt_us},
                               {"hop_us", hop_us}}},
                             {"causal_hops_per_step", kCausalHops}};
    const std::string timed = replace_field(base_text, "duration_s", fmt::format("{}", duration));
    for (const int window : windows) {
      const std::string text = replace_field(timed, "window_steps", std::to_string(window));
      const auto result = run_scenario(text, fmt::format("w{}", window), false, domain + 1, shared);
      const double steps_per_s = result["steps_per_s"].get<double>();
      const double step_us = 1e6 / steps_per_s;
      const double ratio = step_us / (kCausalHops * hop_us);
      std::printf(
          "lockstep loop, window %3d: %.0f steps/s, %.1f us/step = %.2f x (%d hops x %.1f us)"
          "   [digest %s]\n",
          window, steps_per_s, step_us, ratio, kCausalHops, hop_us,
          result["digest"].get<std::string>().c_str());
      report["lockstep"].push_back({{"window_steps", window},
                                    {"steps", result["steps"]},
                                    {"steps_per_s", steps_per_s},
                                    {"step_us", step_us},
                                    {"ratio_to_hops", ratio},
                                    {"digest", result["digest"]}});
    }
    // The recorder's cost: the default window with and without it, back to back.
    if (!no_recorder) {
      const auto recording =
          std::filesystem::temp_directory_path() / fmt::format("maglev-bench-{}.mcap", getpid());
      const std::string text = replace_field(timed, "window_steps", "64");
      const auto without = run_scenario(text, "norec", false, domain + 3, shared);
      const double a = without["steps_per_s"].get<double>();
      for (const std::string transport : {"BATCHED", "PER_TOPIC"}) {
        const std::string recorded =
            text + "record { path: \"" + recording.string() + "\" transport: " + transport + " }\n";
        const auto with = run_scenario(recorded, "rec", false, domain + 4, shared);
        const double b = with["steps_per_s"].get<double>();
        const auto bytes = std::filesystem::file_size(recording);
        const double messages = with["metrics"]["recording"]["messages"].get<double>();
        std::printf(
            "recorder (%s), window 64: %.0f steps/s without, %.0f with = %.1f %% slower; %.0f "
            "messages, "
            "%.1f bytes/message on disk (zstd)   [digests %s %s]\n",
            transport.c_str(), a, b, 100.0 * (a - b) / a, messages,
            static_cast<double>(bytes) / messages, without["digest"].get<std::string>().c_str(),
            with["digest"].get<std::string>().c_str());
        report["recorder"][transport] = {{"window_steps", 64},    {"steps_per_s_without", a},
                                         {"steps_per_s_with", b}, {"cost_pct", 100.0 * (a - b) / a},
                                         {"messages", messages},  {"bytes", bytes}};
        std::filesystem::remove(recording);
      }
    }
    // Composed processes: the same loop with the groups, back to back with it apart.
    if (!groups.empty()) {
      std::vector<std::string> extra = shared;
      std::string label;
      for (const auto& group : groups) {
        extra.insert(extra.end(), {"--group", group});
        label += (label.empty() ? "" : " ") + group;
      }
      const std::string text = replace_field(timed, "window_steps", "64");
      const auto apart = run_scenario(text, "apart", false, domain + 1, shared);
      const auto grouped = run_scenario(text, "grouped", false, domain + 1, extra);
      const double a = apart["steps_per_s"].get<double>();
      const double b = grouped["steps_per_s"].get<double>();
      std::printf(
          "grouped (--group %s), window 64: %.0f steps/s = %.2f x real time, against %.0f "
          "apart = %.2f x real time: %.2f x faster   [digests %s %s]\n",
          label.c_str(), b, grouped["real_time_factor"].get<double>(), a,
          apart["real_time_factor"].get<double>(), b / a,
          grouped["digest"].get<std::string>().c_str(), apart["digest"].get<std::string>().c_str());
      report["groups"] = {{"groups", groups},
                          {"steps_per_s_grouped", b},
                          {"real_time_grouped", grouped["real_time_factor"]},
                          {"steps_per_s_apart", a},
                          {"real_time_apart", apart["real_time_factor"]},
                          {"speedup", b / a},
                          {"digest_grouped", grouped["digest"]},
                          {"digest_apart", apart["digest"]}};
      if (grouped["digest"] != apart["digest"])
        throw std::runtime_error("the grouped run's digest differs from the run apart");
    }
    const auto fused = run_scenario(timed, "fused", true, domain + 2);
    std::printf("fused runner: %.0f steps/s (%.2f us/step)   [digest %s]\n",
                fused["steps_per_s"].get<double>(), 1e6 / fused["steps_per_s"].get<double>(),
                fused["digest"].get<std::string>().c_str());
    report["fused"] = {{"steps_per_s", fused["steps_per_s"]}, {"digest", fused["digest"]}};
    if (json_path) std::ofstream(*json_path) << report.dump(2) << "\n";
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "maglev-bench-lockstep: %s\n", error.what());
    return 1;
  }
}
