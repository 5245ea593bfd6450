#include "maglev/live/recording_player.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "maglev/live/cdr_layout.hpp"
#include "maglev/live/live_run.hpp"
#include "maglev/recording/recording.hpp"

namespace maglev::live {

namespace {
using SteadyClock = std::chrono::steady_clock;
constexpr auto kTick = std::chrono::milliseconds(10);
constexpr auto kStateInterval = std::chrono::milliseconds(200);
constexpr double kMinRate = 0.01;
constexpr double kMaxRate = 1000.0;
// At most this many messages per tick (a seek far ahead, a high rate): the rest follow.
constexpr std::size_t kMaxMessagesPerTick = 20000;
}  // namespace

class RecordingPlayer::Impl {
 public:
  Impl(Hub& hub, const std::filesystem::path& file, PlaybackOptions options)
      : hub_(hub), file_(file), options_(options) {
    if (!(options_.rate >= kMinRate && options_.rate <= kMaxRate))
      throw std::invalid_argument("playback rate " + std::to_string(options_.rate) +
                                  ": expected 0.01..1000");
    const auto recording = recording::Recording::open(file);
    run_ = recording.run();
    if (const auto* end = recording.end()) end_ = *end;
    base_step_ns_ = recording.base_step_ns();
    total_steps_ = recording.total_steps();
    nlohmann::json topics = nlohmann::json::array();
    std::map<std::uint16_t, std::uint32_t> channel_of_mcap;
    std::set<std::string> producers;
    for (const auto& topic : recording.topics()) {
      const std::uint32_t id =
          hub_.add_channel({0, topic.topic, "cdr", topic.type_name, topic.schema_text, "omgidl"});
      channel_of_mcap[topic.channel_id] = id;
      if (!topic.producer.empty()) producers.insert(topic.producer);  // not the events channel
      nlohmann::json layout = nullptr;
      try {
        layout = layout_json(topic.schema_text, topic.type_name);
      } catch (const std::exception& error) {
        spdlog::warn("live: no layout for {} ({}): the page will not plot it", topic.topic,
                     error.what());
      }
      topics.push_back({{"topic", topic.topic},
                        {"type", topic.type_name},
                        {"producer", topic.producer},
                        {"period_steps", topic.period_steps},
                        {"channel", id},
                        {"layout", std::move(layout)}});
    }
    producers_.assign(producers.begin(), producers.end());
    recording.for_each([&](const recording::RecordedTopic& topic, const mcap::MessageView& m) {
      messages_.push_back(
          {m.log_time, channel_of_mcap.at(topic.channel_id), bytes_.size(), m.data.size()});
      bytes_.insert(bytes_.end(), m.data.begin(), m.data.end());
    });
    std::stable_sort(messages_.begin(), messages_.end(),
                     [](const Message& a, const Message& b) { return a.time_ns < b.time_ns; });
    if (!messages_.empty()) {
      start_ns_ = messages_.front().time_ns;
      end_ns_ = messages_.back().time_ns;
    }
    position_ns_ = static_cast<double>(start_ns_);
    run_channel_ = hub_.add_channel(
        {0, kRunStateTopic, "json", "maglev.live.RunState", run_state_schema(), "jsonschema"});
    hub_.set_description(
        {{"mode", "recording"},
         {"file", file.string()},
         {"scenario", run_.count("scenario_name") ? run_.at("scenario_name") : std::string()},
         {"run_id", recording.run_id()},
         {"base_step_ns", base_step_ns_},
         {"total_steps", total_steps_},
         {"run_channel", run_channel_},
         {"topics", std::move(topics)}});
    spdlog::info("live: {}: {} messages on {} topics, {:.3f} s of simulated time", file.string(),
                 messages_.size(), recording.topics().size(),
                 static_cast<double>(end_ns_ - start_ns_) * 1e-9);
  }

  ~Impl() { stop(); }

  void start() {
    thread_ = std::thread([this] { play(); });
  }
  void stop() {
    if (!thread_.joinable()) return;
    stop_ = true;
    wake_.notify_all();
    thread_.join();
  }

  std::vector<Parameter> get(const std::vector<std::string>& names) {
    const std::lock_guard lock(mutex_);
    std::vector<Parameter> all = {
        {"playback.paused", paused_locked(), ""},
        {"playback.rate", options_.rate, "float64"},
        {"playback.position_s", position_ns_ * 1e-9, "float64"},
        {"playback.loop", options_.loop, ""},
        {"playback.start_s", static_cast<double>(start_ns_) * 1e-9, "float64"},
        {"playback.end_s", static_cast<double>(end_ns_) * 1e-9, "float64"}};
    if (names.empty()) return all;
    std::vector<Parameter> chosen;
    for (const auto& p : all)
      if (std::find(names.begin(), names.end(), p.name) != names.end()) chosen.push_back(p);
    return chosen;
  }

  std::vector<Parameter> set(const std::vector<Parameter>& parameters) {
    std::vector<std::string> names;
    {
      const std::lock_guard lock(mutex_);
      // Check them all first: a request applies whole or not at all.
      for (const auto& p : parameters) {
        if (p.name == "playback.paused" || p.name == "playback.loop") {
          if (!p.value.is_boolean())
            throw ProtocolError("setParameters: " + p.name + ": expected a boolean, got " +
                                p.value.dump());
        } else if (p.name == "playback.rate" || p.name == "playback.position_s") {
          if (!p.value.is_number() || !std::isfinite(p.value.get<double>()))
            throw ProtocolError("setParameters: " + p.name + ": expected a number, got " +
                                p.value.dump());
          const double v = p.value.get<double>();
          if (p.name == "playback.rate" && !(v >= kMinRate && v <= kMaxRate))
            throw ProtocolError("setParameters: playback.rate: expected 0.01..1000, got " +
                                p.value.dump());
        } else if (p.name == "playback.start_s" || p.name == "playback.end_s") {
          throw ProtocolError("setParameters: " + p.name + " is read-only");
        } else {
          throw ProtocolError("setParameters: no parameter '" + p.name +
                              "' (playback.paused, playback.rate, playback.position_s, "
                              "playback.loop)");
        }
      }
      for (const auto& p : parameters) {
        names.push_back(p.name);
        if (p.name == "playback.paused") {
          paused_ = p.value.get<bool>();
          if (!paused_ && ended_) seek_locked(static_cast<double>(start_ns_));
          ended_ = false;
        } else if (p.name == "playback.loop") {
          options_.loop = p.value.get<bool>();
        } else if (p.name == "playback.rate") {
          options_.rate = p.value.get<double>();
        } else if (p.name == "playback.position_s") {
          const double target =
              std::clamp(p.value.get<double>() * 1e9, static_cast<double>(start_ns_),
                         static_cast<double>(end_ns_));
          seek_locked(target);
          ended_ = false;
        }
      }
      state_due_ = true;
    }
    wake_.notify_all();
    return get(names);
  }

 private:
  struct Message {
    std::uint64_t time_ns;
    std::uint32_t channel;
    std::size_t offset;
    std::size_t size;
  };

  bool paused_locked() const { return paused_ || options_.paused; }

  void seek_locked(double target_ns) {
    position_ns_ = target_ns;
    // Every message strictly before the target has been "played"; the next is at >= target.
    cursor_ =
        static_cast<std::size_t>(std::lower_bound(messages_.begin(), messages_.end(), target_ns,
                                                  [](const Message& m, double t) {
                                                    return static_cast<double>(m.time_ns) < t;
                                                  }) -
                                 messages_.begin());
    seeked_ = true;
  }

  void play() {
    {
      const std::lock_guard lock(mutex_);
      paused_ = options_.paused;
      options_.paused = false;
    }
    auto last = SteadyClock::now();
    auto next_state = last;
    std::vector<OutgoingSample> batch;
    while (!stop_) {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, kTick, [&] { return stop_.load() || state_due_; });
      const auto now = SteadyClock::now();
      const double elapsed_ns = std::chrono::duration<double, std::nano>(now - last).count();
      last = now;
      if (!paused_)
        position_ns_ =
            std::min(position_ns_ + elapsed_ns * options_.rate, static_cast<double>(end_ns_));
      batch.clear();
      // Paused, nothing goes (not even the samples at the playhead: they go on play).
      while (!paused_ && cursor_ < messages_.size() && batch.size() < kMaxMessagesPerTick &&
             static_cast<double>(messages_[cursor_].time_ns) <= position_ns_) {
        const Message& m = messages_[cursor_++];
        batch.push_back({m.channel, m.time_ns, std::span(bytes_).subspan(m.offset, m.size)});
      }
      const bool at_end =
          cursor_ >= messages_.size() && position_ns_ >= static_cast<double>(end_ns_);
      if (at_end && !paused_) {
        if (options_.loop) {
          seek_locked(static_cast<double>(start_ns_));
        } else {
          paused_ = true;
          ended_ = true;
          state_due_ = true;
        }
      }
      const auto time_ns = static_cast<std::uint64_t>(position_ns_);
      const bool publish_state = state_due_ || now >= next_state;
      state_due_ = false;
      lock.unlock();
      hub_.publish(batch);  // bytes_ never changes after loading: no lock needed
      hub_.publish_time(time_ns);
      if (publish_state) {
        next_state = now + kStateInterval;
        publish_run_state(time_ns);
      }
    }
  }

  void publish_run_state(std::uint64_t time_ns) {
    nlohmann::json state;
    {
      const std::lock_guard lock(mutex_);
      const double step_s = static_cast<double>(base_step_ns_) * 1e-9;
      const auto step = base_step_ns_ > 0 ? static_cast<std::int64_t>(time_ns) / base_step_ns_ : 0;
      state = {{"mode", "recording"},
               {"file", file_.string()},
               {"scenario", run_.count("scenario_name") ? run_.at("scenario_name") : ""},
               {"state", ended_ ? "ended" : (paused_ ? "paused" : "playing")},
               {"step", step},
               {"total_steps", total_steps_},
               {"sim_time_s", static_cast<double>(time_ns) * 1e-9},
               {"duration_s", static_cast<double>(total_steps_) * step_s},
               {"steps_per_s", paused_ ? 0.0 : options_.rate / step_s},
               {"real_time_factor", paused_ ? 0.0 : options_.rate},
               {"playback",
                {{"paused", paused_},
                 {"rate", options_.rate},
                 {"loop", options_.loop},
                 {"position_s", position_ns_ * 1e-9},
                 {"start_s", static_cast<double>(start_ns_) * 1e-9},
                 {"end_s", static_cast<double>(end_ns_) * 1e-9}}},
               {"slowest", nullptr},
               {"pacing", nullptr}};
      nlohmann::json participants = nlohmann::json::array();
      for (const auto& name : producers_)
        participants.push_back({{"name", name},
                                {"state", "recorded"},
                                {"completed_step", step},
                                {"lag_steps", 0},
                                {"detail", ""}});
      state["participants"] = std::move(participants);
      nlohmann::json events = nlohmann::json::array();
      if (!end_.empty()) {
        nlohmann::json end = end_;
        events.push_back(
            {{"wall_s", 0}, {"step", total_steps_}, {"what", "recording: " + end.dump()}});
      } else {
        events.push_back({{"wall_s", 0},
                          {"step", 0},
                          {"what", "recording has no end record (the recorder did not close it)"}});
      }
      state["events"] = std::move(events);
    }
    state["clients"] = hub_.client_stats();
    const std::string text = state.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    hub_.publish({run_channel_, time_ns,
                  std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size())});
  }

  Hub& hub_;
  std::filesystem::path file_;
  PlaybackOptions options_;
  std::map<std::string, std::string> run_;
  std::map<std::string, std::string> end_;
  std::vector<std::string> producers_;
  std::int64_t base_step_ns_ = 0;
  std::int64_t total_steps_ = 0;
  std::uint32_t run_channel_ = 0;
  std::vector<Message> messages_;
  std::vector<std::uint8_t> bytes_;
  std::uint64_t start_ns_ = 0;
  std::uint64_t end_ns_ = 0;

  std::mutex mutex_;
  std::condition_variable wake_;
  double position_ns_ = 0;
  std::size_t cursor_ = 0;
  bool paused_ = false;
  bool ended_ = false;
  bool seeked_ = false;
  bool state_due_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

RecordingPlayer::RecordingPlayer(Hub& hub, const std::filesystem::path& file,
                                 PlaybackOptions options)
    : impl_(std::make_unique<Impl>(hub, file, options)) {}
RecordingPlayer::~RecordingPlayer() = default;
void RecordingPlayer::start() {
  impl_->start();
}
void RecordingPlayer::stop() {
  impl_->stop();
}
std::vector<Parameter> RecordingPlayer::get(const std::vector<std::string>& names) {
  return impl_->get(names);
}
std::vector<Parameter> RecordingPlayer::set(const std::vector<Parameter>& parameters) {
  return impl_->set(parameters);
}

}  // namespace maglev::live
