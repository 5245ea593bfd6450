// maglev-live: a run or a recording, live in Foxglove, Lichtblick or the built-in page.
//
//   maglev-live --scenario FILE [--address ADDR:PORT] [--port-file FILE]
//               [--feed auto|batches|topics] [--max-rate HZ] [--allow-client-publish]
//               [--web-root DIR]
//               [--session S] [--domain N] [--run-id N] [--transport ...] [DDS options]
//   maglev-live RECORDING.mcap [--address ADDR:PORT] [--port-file FILE] [--rate R] [--paused]
//               [--loop] [--max-rate HZ] [--allow-client-publish] [--web-root DIR]
//
// One port (default 127.0.0.1:8765: loopback unless told otherwise) speaks the Foxglove
// WebSocket protocol (subprotocol foxglove.websocket.v1) and serves the built-in page over
// HTTP. A live run is observed from outside the lockstep and never steered; a recording plays
// at its simulated times, with play/pause/seek/rate as protocol parameters. Clients cannot
// publish unless --allow-client-publish (and then only to each other, never to the run).
// --max-rate HZ: at most HZ samples per second of each topic to each client (default 200;
// 0 sends every sample).
// `maglev-run SCENARIO --live` starts it for a run; started by hand, give the run's --session
// (and whatever else maglev-run --print-commands shows). It serves until SIGINT/SIGTERM.
//
// Exit codes: 0 stopped by a signal; 1 failed; 4 bad usage, scenario, recording or address.

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "maglev/launcher/recording_setup.hpp"
#include "maglev/live/live_run.hpp"
#include "maglev/live/recording_player.hpp"
#include "maglev/live/server.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/participant_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/recording/recording.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/scenario/scenario.hpp"

namespace {

using namespace maglev;
using runtime::ExitCode;

struct LiveOptions {
  std::optional<std::string> recording;
  participant::ParticipantOptions run;  // --scenario and the run options (no --participant)
  std::optional<std::string> address;
  std::optional<std::string> port_file;
  std::optional<std::string> feed;
  std::optional<double> max_rate;
  std::optional<std::string> web_root;
  std::optional<double> rate;
  bool paused = false;
  bool loop = false;
  bool allow_client_publish = false;
};

void add_live_options(CLI::App& app, LiveOptions& options) {
  app.add_option("RECORDING", options.recording, "a recording to serve (instead of --scenario)")
      ->type_name("");
  app.add_option("--scenario", options.run.scenario, "the scenario of a live run to serve")
      ->type_name("FILE");
  app.add_option("--address", options.address, "where to listen (default 127.0.0.1:8765)")
      ->type_name("ADDR:PORT")
      ->check(runtime::check_with([](const std::string& text) {
        try {
          live::parse_listen_address(text);
        } catch (const live::ServerError& error) {
          throw std::invalid_argument(error.what());
        }
      }));
  app.add_option("--port-file", options.port_file, "write the port listened on here")
      ->type_name("FILE");
  app.add_option("--feed", options.feed,
                 "a live run's samples: the producers' batches, each topic, or auto")
      ->type_name("auto|batches|topics")
      ->check(runtime::one_of({"auto", "batches", "topics"}));
  runtime::add_number(app, "--max-rate", options.max_rate, runtime::at_least(0.0, "samples/s"),
                      "at most this many samples per second and topic to each client (default "
                      "200, 0: all)",
                      "HZ");
  runtime::add_flag(app, "--allow-client-publish", options.allow_client_publish,
                    "clients may publish, to each other only (never to the run)");
  app.add_option("--web-root", options.web_root, "the built-in page's files")->type_name("DIR");
  runtime::add_number(app, "--rate", options.rate, runtime::NumberRange{0.01, 1000.0, false, ""},
                      "a recording's playback speed (default 1)", "R");
  runtime::add_flag(app, "--paused", options.paused, "a recording: start paused");
  runtime::add_flag(app, "--loop", options.loop, "a recording: start again at the end");
  participant::add_run_options(app, options.run.run);
  app.callback([&options] {
    if (options.recording.has_value() == !options.run.scenario.empty())
      throw runtime::UsageError("give --scenario FILE (a live run) or one recording");
  });
}

std::filesystem::path default_web_root() {
  const auto installed = runtime::executable_dir() / ".." / "share" / "maglev" / "web";
  if (std::filesystem::exists(installed / "index.html"))
    return std::filesystem::weakly_canonical(installed);
  return MAGLEV_SOURCE_WEB_DIR;
}

live::Feed parse_feed(const std::string& text) {
  if (text == "batches") return live::Feed::kBatches;
  if (text == "topics") return live::Feed::kTopics;
  return live::Feed::kAuto;  // the only other value --feed takes
}

void write_port_file(const std::filesystem::path& path, std::uint16_t port) {
  // Written whole under another name, then renamed: a reader never sees half a number.
  const auto partial = path.string() + ".partial";
  {
    std::ofstream out(partial);
    out << port << "\n";
    if (!out) throw std::runtime_error("cannot write " + partial);
  }
  std::filesystem::rename(partial, path);
}

int serve(const LiveOptions& args) {
  const bool recording_mode = args.recording.has_value();
  live::ListenAddress address{"127.0.0.1", 8765};
  if (const auto& text = args.address) address = live::parse_listen_address(*text);
  live::ServerOptions server_options;
  server_options.address = address.address;
  server_options.port = address.port;
  server_options.web_root = args.web_root.value_or(default_web_root().string());
  if (const auto& rate = args.max_rate) server_options.max_rate_hz = *rate;
  if (!std::filesystem::exists(server_options.web_root / "index.html"))
    throw runtime::UsageError("--web-root " + server_options.web_root.string() +
                              ": no index.html there");

  live::Hub::Identity identity;
  identity.name = std::string("maglev-live ") + runtime::software_version();
  identity.allow_client_publish = args.allow_client_publish;

  std::unique_ptr<live::Hub> hub;
  std::unique_ptr<live::RecordingPlayer> player;
  std::unique_ptr<live::LiveRun> run;
  if (recording_mode) {
    const std::filesystem::path file = *args.recording;
    identity.metadata = {{"mode", "recording"}, {"file", file.string()}};
    hub = std::make_unique<live::Hub>(identity);
    live::PlaybackOptions playback;
    playback.rate = args.rate.value_or(1.0);
    playback.paused = args.paused;
    playback.loop = args.loop;
    try {
      player = std::make_unique<live::RecordingPlayer>(*hub, file, playback);
    } catch (const std::exception& error) {
      throw runtime::UsageError(file.string() + ": " + error.what());
    }
    hub->set_parameter_provider(player.get());
  } else {
    const auto loaded = scenario::load_scenario(args.run.scenario);
    const auto settings = participant::run_settings(args.run.run, loaded);
    // The topics as the recorder would see them (with their producers, periods and types).
    const auto plan = participant::effective_plan(loaded, settings);
    const auto recorded = scenario::with_recorder(plan);
    const auto info = launcher::recording_info(loaded, recorded, settings, "live");
    live::LiveRunOptions options;
    options.dds = settings.dds;
    options.scenario_name = loaded.scenario.name();
    const auto layout = participant::process_layout(plan, settings);
    options.participants = layout.processes();
    for (const auto& p : plan.participants)
      if (layout.process_of(p.name) != p.name)
        options.producer_process[p.name] = layout.process_of(p.name);
    options.topics = info.topics;
    for (const auto& topic : info.topics)
      if (layout.delivered_in_blocks(topic.topic)) options.block_topics.insert(topic.topic);
    options.total_steps = plan.total_steps;
    options.base_step_ns = plan.base_step_ns;
    options.feed = parse_feed(args.feed.value_or("auto"));
    identity.metadata = {{"mode", "live"},
                         {"scenario", loaded.scenario.name()},
                         {"run_id", std::to_string(settings.dds.run_id)},
                         {"session", settings.dds.session}};
    hub = std::make_unique<live::Hub>(identity);
    run = std::make_unique<live::LiveRun>(*hub, options);
  }

  std::unique_ptr<live::LiveServer> server;
  try {
    server = std::make_unique<live::LiveServer>(server_options, *hub);
  } catch (const live::ServerError& error) {
    throw runtime::UsageError(error.what());
  }
  if (const auto& file = args.port_file) write_port_file(*file, server->port());
  server->start();
  if (player) player->start();
  spdlog::info(
      "live: serving {} — Foxglove/Lichtblick: open connection, Foxglove WebSocket, "
      "ws://{}:{}",
      server->url(), address.address, server->port());
  if (identity.allow_client_publish)
    spdlog::warn("live: clients may publish (to each other only; nothing reaches the run)");

  while (!runtime::stop_requested()) {
    if (run) run->tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  spdlog::info("live: stopping (signal {}), {} clients connected", runtime::stop_signal(),
               hub->client_count());
  if (player) player->stop();
  server->stop();
  run.reset();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  // What serving cost this host (the bench reads it).
  spdlog::info("live: CPU time used: {:.3f} s user, {:.3f} s system", seconds(usage.ru_utime),
               seconds(usage.ru_stime));
  return ExitCode::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return participant::guarded_main("maglev-live", [&]() -> int {
    LiveOptions options;
    CLI::App app(
        "A run or a recording, live in Foxglove, Lichtblick or the built-in page: one port "
        "speaks\nthe Foxglove WebSocket protocol and serves the page. It observes a run, never "
        "steers it.\nServes until SIGINT/SIGTERM.",
        "maglev-live");
    add_live_options(app, options);
    app.footer(
        "Exit codes: 0 stopped by a signal; 1 failed; 4 bad usage, scenario, recording or "
        "address.");
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    runtime::setup_logging(options.run.run.log_level.value_or(""));
    runtime::install_stop_signals();
    return serve(options);
  });
}
