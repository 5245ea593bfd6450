#include "maglev/launcher/fused_runner.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <span>

#include "maglev/core/digest.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/core/step_engine.hpp"
#include "maglev/launcher/recording_setup.hpp"
#include "maglev/recording/step_order.hpp"
#include "maglev/runtime/output_publisher.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/engine_config.hpp"

namespace maglev::launcher {

namespace {

using SteadyClock = std::chrono::steady_clock;

struct Route {
  std::size_t consumer;
  std::size_t input;
};

// Per topic, the consumers' input ports it feeds.
using Routes = std::map<std::string, std::vector<Route>>;

Routes input_routes(const scenario::ScenarioPlan& plan) {
  Routes routes;
  for (std::size_t c = 0; c < plan.participants.size(); ++c) {
    const auto& inputs = plan.participants[c].inputs;
    for (std::size_t j = 0; j < inputs.size(); ++j) routes[inputs[j].topic].push_back({c, j});
  }
  return routes;
}

// The recorder's topics, order and writer, fed from memory instead of DDS: the same file the
// recorder process writes.
class FusedRecording final : public runtime::RecordedSampleSink {
 public:
  FusedRecording(const scenario::LoadedScenario& loaded, const participant::RunSettings& settings,
                 std::int64_t final_step) {
    const auto recorded_plan = scenario::with_recorder(loaded.plan);
    const auto info = recording_info(loaded, recorded_plan, settings, "fused");
    std::vector<std::uint32_t> periods;
    for (std::size_t t = 0; t < info.topics.size(); ++t) {
      recorded_topic_[info.topics[t].topic] = t;
      periods.push_back(info.topics[t].period_steps);
    }
    order_ = std::make_unique<recording::StepOrder>(periods, final_step);
    writer_ = std::make_unique<recording::RecordingWriter>(record_options(*settings.record), info);
  }

  void add(const std::string& topic, std::uint64_t step, std::int64_t sim_time_ns,
           std::span<const std::uint8_t> cdr) override {
    order_->push(recorded_topic_.at(topic), step, sim_time_ns, {cdr.begin(), cdr.end()},
                 recording::wall_clock_ns());
    order_->drain([&](std::size_t t, std::uint64_t s, std::int64_t time_ns,
                      std::span<const std::uint8_t> bytes, std::uint64_t publish_ns) {
      writer_->write(t, s, time_ns, bytes, publish_ns);
    });
  }
  // A run that did not complete: the recording keeps every complete step and says why.
  void close_early(const std::string& message) {
    writer_->close(message, order_->complete_through(), order_->latest_step());
  }
  nlohmann::json close_complete(std::int64_t final_step) {
    writer_->close("complete", final_step);
    return {{"path", writer_->path().string()},
            {"messages", writer_->messages()},
            {"missed", order_->missed()},
            {"bytes", writer_->bytes_written()}};
  }

 private:
  std::map<std::string, std::size_t> recorded_topic_;
  std::unique_ptr<recording::StepOrder> order_;
  std::unique_ptr<recording::RecordingWriter> writer_;
};

// One participant: its component, the engine stepping it, and its publish path.
struct Member {
  std::unique_ptr<Component> component;
  std::unique_ptr<runtime::OutputPublisher> publisher;
  std::unique_ptr<StepEngine> engine;
};

// Every participant of the scenario in this process, stepped window by window in
// feedthrough order with the clock's flow control.
class FusedRun {
 public:
  FusedRun(const scenario::LoadedScenario& loaded, const FusedOptions& options);
  FusedRun(const FusedRun&) = delete;
  FusedRun& operator=(const FusedRun&) = delete;

  nlohmann::json run();

 private:
  void add_member(std::size_t p);
  void publish(std::size_t p, std::size_t output, const StepContext& ctx, const Signal& value);
  std::int64_t completed_step() const;
  bool all_finished() const;
  // Grants the next window and runs every participant; a result when the run ended early.
  std::optional<nlohmann::json> run_window(std::int64_t completed);
  [[noreturn]] void throw_deadlock(std::int64_t completed) const;
  void report_progress(std::int64_t completed) const;
  double wall_s() const;
  nlohmann::json ended_early(const std::string& status, const std::string& message,
                             const nlohmann::json& extra);
  nlohmann::json completed_result();

  const scenario::LoadedScenario& loaded_;
  const scenario::ScenarioPlan& plan_;
  const FusedOptions& options_;
  const std::int64_t final_step_;
  const std::int64_t window_;
  const Routes routes_;
  std::unique_ptr<FusedRecording> recording_;
  std::vector<Member> members_;
  SteadyClock::time_point started_;
};

FusedRun::FusedRun(const scenario::LoadedScenario& loaded, const FusedOptions& options)
    : loaded_(loaded),
      plan_(loaded.plan),
      options_(options),
      final_step_(plan_.total_steps - 1),
      window_(
          static_cast<std::int64_t>(scenario::effective_lockstep(loaded.scenario).window_steps)),
      routes_(input_routes(plan_)),
      members_(plan_.participants.size()) {
  if (options_.record_settings && options_.record_settings->record)
    recording_ = std::make_unique<FusedRecording>(loaded_, *options_.record_settings, final_step_);
  for (std::size_t p = 0; p < members_.size(); ++p) add_member(p);
}

void FusedRun::add_member(std::size_t p) {
  const auto& me = plan_.participants[p];
  Member& member = members_[p];
  member.component = scenario::make_component(loaded_, me.name);
  member.publisher =
      std::make_unique<runtime::OutputPublisher>(options_.run_id, member.component->outputs());
  member.publisher->record_to(recording_.get());
  member.engine =
      std::make_unique<StepEngine>(*member.component, scenario::step_engine_config(plan_, me),
                                   [this, p](std::size_t i, const StepContext& ctx,
                                             const Signal& value) { publish(p, i, ctx, value); });
}

void FusedRun::publish(std::size_t p, std::size_t output, const StepContext& ctx,
                       const Signal& value) {
  runtime::OutputPublisher& publisher = *members_[p].publisher;
  publisher.publish(output, ctx, value);
  if (const auto found = routes_.find(publisher.topic(output)); found != routes_.end())
    for (const Route& route : found->second)
      members_[route.consumer].engine->push_input(route.input, ctx.step, value);
}

std::int64_t FusedRun::completed_step() const {
  std::int64_t completed = final_step_;
  for (const auto& member : members_)
    completed = std::min(completed, member.engine->completed_step());
  return completed;
}

bool FusedRun::all_finished() const {
  return std::all_of(members_.begin(), members_.end(),
                     [](const Member& m) { return m.engine->finished(); });
}

nlohmann::json FusedRun::run() {
  started_ = SteadyClock::now();
  auto last_progress = started_;
  for (;;) {
    const std::int64_t completed = completed_step();
    if (runtime::stop_requested())
      return ended_early("interrupted",
                         "interrupted by signal " + std::to_string(runtime::stop_signal()) +
                             " at step " + std::to_string(completed + 1),
                         {{"completed_step", completed}});
    if (all_finished()) break;
    if (auto ended = run_window(completed)) return std::move(*ended);
    if (std::chrono::duration<double>(SteadyClock::now() - last_progress).count() >=
        options_.progress_interval_s) {
      report_progress(completed);
      last_progress = SteadyClock::now();
    }
  }
  return completed_result();
}

std::optional<nlohmann::json> FusedRun::run_window(std::int64_t completed) {
  // The same flow control as the clock's, so memory stays bounded.
  const std::int64_t grant = std::min(completed + window_, final_step_);
  std::size_t phases = 0;
  for (const std::size_t p : plan_.feedthrough_order) {
    members_[p].engine->grant_through(grant);
    try {
      phases += members_[p].engine->run();
    } catch (const std::exception& error) {
      // As in a distributed run: the recording keeps every complete step and says why it
      // ended; the result names the participant.
      return ended_early("failed",
                         "participant '" + plan_.participants[p].name + "' failed: " + error.what(),
                         {{"failed_participant", plan_.participants[p].name},
                          {"failed_at_step", members_[p].engine->completed_step() + 1}});
    }
  }
  if (phases == 0) throw_deadlock(completed);
  return std::nullopt;
}

void FusedRun::throw_deadlock(std::int64_t completed) const {
  std::string waiting;
  for (std::size_t p = 0; p < members_.size(); ++p)
    waiting +=
        "; " + plan_.participants[p].name + " waits for " + members_[p].engine->waiting_for();
  throw std::logic_error("fused run deadlocked at step " + std::to_string(completed + 1) + waiting);
}

double FusedRun::wall_s() const {
  return std::chrono::duration<double>(SteadyClock::now() - started_).count();
}

void FusedRun::report_progress(std::int64_t completed) const {
  if (!options_.on_progress) return;
  const double wall = wall_s();
  const double sim_s =
      static_cast<double>(completed + 1) * static_cast<double>(plan_.base_step_ns) * 1e-9;
  options_.on_progress({{"step", completed + 1},
                        {"total", final_step_ + 1},
                        {"sim_time_s", sim_s},
                        {"wall_time_s", wall},
                        {"steps_per_s", wall > 0 ? static_cast<double>(completed + 1) / wall : 0.0},
                        {"real_time_factor", wall > 0 ? sim_s / wall : 0.0}});
}

// How a run that did not complete ended: the result says how far it got.
nlohmann::json FusedRun::ended_early(const std::string& status, const std::string& message,
                                     const nlohmann::json& extra) {
  if (recording_) recording_->close_early(message);
  nlohmann::json result = {{"status", status},
                           {"mode", "fused"},
                           {"scenario", loaded_.scenario.name()},
                           {"run_id", options_.run_id},
                           {"steps", plan_.total_steps},
                           {"message", message}};
  result.update(extra);
  return result;
}

nlohmann::json FusedRun::completed_result() {
  const double wall = wall_s();
  report_progress(final_step_);
  std::map<std::string, std::uint64_t> digests;
  std::vector<std::pair<std::string, nlohmann::json>> partials;
  if (recording_)
    partials.emplace_back("recorder",
                          nlohmann::json{{"recording", recording_->close_complete(final_step_)}});
  nlohmann::json participants = nlohmann::json::object();
  for (std::size_t p = 0; p < members_.size(); ++p) {
    const auto& name = plan_.participants[p].name;
    const runtime::OutputPublisher& publisher = *members_[p].publisher;
    // The run's digest is the clock's rule: what the run produced, observers left out.
    if (publisher.samples_published() > 0 && !plan_.participants[p].observer)
      digests[name] = publisher.digest();
    participants[name] = {{"digest", digest_hex(publisher.digest())},
                          {"samples", publisher.samples_published()}};
    partials.emplace_back(name, publisher.observer().partial());
  }
  const double sim_s =
      static_cast<double>(plan_.total_steps) * static_cast<double>(plan_.base_step_ns) * 1e-9;
  return {{"status", "ok"},
          {"mode", "fused"},
          {"scenario", loaded_.scenario.name()},
          {"run_id", options_.run_id},
          {"steps", plan_.total_steps},
          {"sim_time_s", sim_s},
          {"wall_time_s", wall},
          {"steps_per_s", static_cast<double>(plan_.total_steps) / wall},
          {"real_time_factor", sim_s / wall},
          {"digest", digest_hex(combine_run_digest(digests))},
          {"participants", participants},
          {"metrics", merge_partial_metrics(partials)}};
}

}  // namespace

nlohmann::json run_fused(const scenario::LoadedScenario& loaded, const FusedOptions& options) {
  FusedRun run(loaded, options);
  return run.run();
}

}  // namespace maglev::launcher
