#include "maglev/live/live_run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "maglev/core/topics.hpp"
#include "maglev/live/cdr_layout.hpp"
#include "maglev/live/run_view.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/embedded_idl.hpp"
#include "maglev/runtime/raw_cdr_type.hpp"
#include "maglev/runtime/run_monitor.hpp"
#include "maglev/runtime/sample_batch_writer.hpp"
#include "maglev/runtime/take_decoded.hpp"
#include "maglev/security/access_policy.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::live {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using SteadyClock = std::chrono::steady_clock;

const std::string& run_state_schema() {
  static const std::string schema = nlohmann::json{
      {"$schema", "http://json-schema.org/draft-07/schema#"},
      {"title", "maglev run state"},
      {"type", "object"},
      {"properties",
       {{"mode", {{"type", "string"}}},
        {"state", {{"type", "string"}}},
        {"step", {{"type", "integer"}}},
        {"total_steps", {{"type", "integer"}}},
        {"sim_time_s", {{"type", "number"}}},
        {"steps_per_s", {{"type", "number"}}},
        {"real_time_factor", {{"type", "number"}}},
        {"slowest", {{"type", {"string", "null"}}}},
        {"participants",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"properties",
             {{"name", {{"type", "string"}}},
              {"state", {{"type", "string"}}},
              {"completed_step", {{"type", "integer"}}},
              {"lag_steps", {{"type", "integer"}}},
              {"detail", {{"type", "string"}}}}}}}}},
        {"pacing", {{"type", {"object", "null"}}}},
        {"events", {{"type", "array"}}},
        {"feed", {{"type", "object"}}},
        {"clients",
         {{"type", "array"}}}}}}.dump();
  return schema;
}

class LiveRun::Impl {
 public:
  Impl(Hub& hub, LiveRunOptions options)
      : hub_(hub),
        options_(std::move(options)),
        view_(options_.participants, options_.total_steps, options_.base_step_ns),
        started_(SteadyClock::now()) {
    nlohmann::json topics = nlohmann::json::array();
    for (const auto& topic : options_.topics) {
      const std::string schema = runtime::self_contained_idl(topic.idl_file);
      const std::uint32_t id =
          hub_.add_channel({0, topic.topic, "cdr", topic.type_name, schema, "omgidl"});
      channel_of_topic_[topic.topic] = id;
      const auto process = options_.producer_process.find(topic.producer);
      producer_topics_[process == options_.producer_process.end() ? topic.producer
                                                                  : process->second]
          .push_back(topic.topic);
      topics.push_back({{"topic", topic.topic},
                        {"type", topic.type_name},
                        {"producer", topic.producer},
                        {"period_steps", topic.period_steps},
                        {"channel", id},
                        {"layout", layout_json(schema, topic.type_name)}});
    }
    run_channel_ = hub_.add_channel(
        {0, kRunStateTopic, "json", "maglev.live.RunState", run_state_schema(), "jsonschema"});
    hub_.set_description({{"mode", "live"},
                          {"scenario", options_.scenario_name},
                          {"run_id", options_.dds.run_id},
                          {"session", options_.dds.session},
                          {"base_step_ns", options_.base_step_ns},
                          {"total_steps", options_.total_steps},
                          {"run_channel", run_channel_},
                          {"topics", std::move(topics)}});

    runtime::MonitorCallbacks callbacks;
    callbacks.on_status = [this](const runtime::MonitoredStatus& status) {
      const std::lock_guard lock(view_mutex_);
      view_.on_status(status, wall_s());
    };
    callbacks.on_grant = [this](const runtime::MonitoredGrant& grant) {
      const std::lock_guard lock(view_mutex_);
      view_.on_grant(grant, wall_s());
    };
    monitor_ = std::make_unique<runtime::RunMonitor>(
        options_.dds, options_.participants, std::move(callbacks), kObserverControlReaderProfile);
  }

  ~Impl() {
    dds_.reset();  // its listeners' threads end before the listeners go
    monitor_.reset();
  }

  void tick() {
    // The readers join at once, before the run starts: their discovery then costs the run
    // nothing (a foreign reader does not count towards anyone's readiness), and they see the
    // run from step 0.
    if (dds_ == nullptr) connect_readers();
    bool ready = false;
    {
      const std::lock_guard lock(view_mutex_);
      ready = view_.all_ready();
    }
    if (ready && !ready_seen_at_) ready_seen_at_ = SteadyClock::now();
    // Producers hand over a batch every half window from step 0, which follows READY within
    // milliseconds: one silent for 0.5 s after READY has none to give (a run without --live
    // or --record). A late batch after that changes nothing: that producer is read by topic.
    if (options_.feed == Feed::kAuto && !fallback_checked_ && ready_seen_at_ &&
        SteadyClock::now() - *ready_seen_at_ > std::chrono::milliseconds(500))
      fall_back_to_topics();
    if (SteadyClock::now() >= next_state_) {
      next_state_ = SteadyClock::now() + std::chrono::milliseconds(200);
      publish_state();
    }
  }

  nlohmann::json feed_stats() const {
    const std::lock_guard lock(feed_mutex_);
    return {{"connected", dds_ != nullptr},
            {"batches", batches_},
            {"samples", samples_},
            {"samples_per_topic", samples_per_topic_},
            {"topic_readers", topic_producers_},
            {"foreign_run_id", foreign_},
            {"unknown_topic", unknown_topic_}};
  }

 private:
  class BatchListener final : public DataReaderListener {
   public:
    explicit BatchListener(Impl& owner) : owner_(owner) {}
    void on_data_available(DataReader* reader) override {
      SampleInfo info;
      while (reader->take_next_sample(&batch_, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) owner_.on_batch(batch_, scratch_);
    }

   private:
    Impl& owner_;
    control::SampleBatch batch_;
    std::vector<OutgoingSample> scratch_;
  };

  class TopicListener final : public DataReaderListener {
   public:
    TopicListener(Impl& owner, std::string topic, std::uint32_t channel)
        : owner_(owner), topic_(std::move(topic)), channel_(channel) {}
    void on_data_available(DataReader* reader) override {
      runtime::RawSample sample;
      SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) owner_.on_sample(topic_, channel_, sample.bytes);
    }

   private:
    Impl& owner_;
    std::string topic_;
    std::uint32_t channel_;
  };

  // A topic the run sends in blocks: each sample of a block as if it came on its topic.
  class BlockListener final : public DataReaderListener {
   public:
    BlockListener(Impl& owner, std::string topic, std::uint32_t channel)
        : owner_(owner), topic_(std::move(topic)), channel_(channel) {}
    void on_data_available(DataReader* reader) override {
      runtime::take_batches(reader, block_, [&](const control::SampleBatch& block) {
        for (const auto& sample : block.samples())
          if (sample.topic() == topic_) owner_.on_sample(topic_, channel_, sample.cdr());
      });
    }

   private:
    Impl& owner_;
    std::string topic_;
    std::uint32_t channel_;
    control::SampleBatch block_;
  };

  double wall_s() const {
    return std::chrono::duration<double>(SteadyClock::now() - started_).count();
  }

  void connect_readers() {
    // A SUPER_CLIENT of a discovery server: it must learn every topic of the run.
    dds_ = std::make_unique<runtime::DdsContext>(
        "live", options_.dds, runtime::DiscoveryRole::kSuperClient, security::kObserverIdentity);
    if (options_.feed == Feed::kTopics) {
      for (const auto& [producer, topics] : producer_topics_) read_topics_of(producer);
    } else {
      dds_->create_reader(runtime::sample_batch_topic(*dds_), kObserverReaderProfile,
                          &batch_listener_, StatusMask::data_available());
    }
    spdlog::info("live: reading the run's samples ({})",
                 options_.feed == Feed::kTopics ? "one reader per topic" : "sample batches");
  }

  void read_topics_of(const std::string& producer) {
    const auto found = producer_topics_.find(producer);
    if (found == producer_topics_.end()) return;
    {
      const std::lock_guard lock(feed_mutex_);
      topic_producers_.insert(producer);
    }
    for (const auto& topic : found->second) {
      const auto info = std::find_if(options_.topics.begin(), options_.topics.end(),
                                     [&](const auto& t) { return t.topic == topic; });
      if (options_.block_topics.count(topic) > 0) {
        block_listeners_.push_back(
            std::make_unique<BlockListener>(*this, topic, channel_of_topic_.at(topic)));
        dds_->create_reader(runtime::block_topic(*dds_, topic), kObserverReaderProfile,
                            block_listeners_.back().get(), StatusMask::data_available());
        continue;
      }
      topic_listeners_.push_back(
          std::make_unique<TopicListener>(*this, topic, channel_of_topic_.at(topic)));
      dds_->create_reader(dds_->topic(topic, runtime::raw_type_support(info->type_name)),
                          kObserverReaderProfile, topic_listeners_.back().get(),
                          StatusMask::data_available());
    }
  }

  void fall_back_to_topics() {
    fallback_checked_ = true;
    std::vector<std::string> silent;
    {
      const std::lock_guard lock(feed_mutex_);
      for (const auto& [producer, topics] : producer_topics_)
        if (batch_producers_.count(producer) == 0) silent.push_back(producer);
    }
    for (const auto& producer : silent) {
      spdlog::info(
          "live: no sample batches from '{}' (a run started without --live or "
          "--record): reading its topics one by one",
          producer);
      read_topics_of(producer);
    }
  }

  void on_batch(control::SampleBatch& batch, std::vector<OutgoingSample>& scratch) {
    scratch.clear();
    {
      const std::lock_guard lock(feed_mutex_);
      if (batch.run_id() != options_.dds.run_id) {
        ++foreign_;
        return;
      }
      ++batches_;
      // A producer already read topic by topic: its samples come that way.
      if (topic_producers_.count(batch.participant()) > 0) return;
      batch_producers_.insert(batch.participant());
      for (auto& sample : batch.samples()) {
        const auto channel = channel_of_topic_.find(sample.topic());
        if (channel == channel_of_topic_.end()) {
          ++unknown_topic_;
          continue;
        }
        ++samples_;
        ++samples_per_topic_[sample.topic()];
        scratch.push_back(
            {channel->second, static_cast<std::uint64_t>(sample.sim_time_ns()), sample.cdr()});
      }
    }
    hub_.publish(scratch);
    advance_time(batch.participant(),
                 (batch.through_step() + 1) * options_.base_step_ns - options_.base_step_ns);
  }

  void on_sample(const std::string& topic, std::uint32_t channel,
                 const std::vector<std::uint8_t>& bytes) {
    runtime::Stamp stamp;
    try {
      stamp = runtime::read_stamp(bytes);
    } catch (const std::exception&) {
      return;
    }
    {
      const std::lock_guard lock(feed_mutex_);
      if (stamp.run_id != options_.dds.run_id) {
        ++foreign_;
        return;
      }
      ++samples_;
      ++samples_per_topic_[topic];
    }
    hub_.publish({channel, static_cast<std::uint64_t>(stamp.sim_time_ns), bytes});
    advance_time("topic " + topic, stamp.sim_time_ns);
  }

  // Simulated time as far as every source has delivered, sent as the time frame.
  void advance_time(const std::string& source, std::int64_t time_ns) {
    std::optional<std::uint64_t> publish;
    {
      const std::lock_guard lock(feed_mutex_);
      auto& latest = latest_time_of_source_[source];
      latest = std::max(latest, time_ns);
      std::int64_t minimum = latest;
      for (const auto& [name, t] : latest_time_of_source_) minimum = std::min(minimum, t);
      if (minimum > published_time_) {
        published_time_ = minimum;
        publish = static_cast<std::uint64_t>(minimum);
      }
    }
    if (publish) hub_.publish_time(*publish);
  }

  void publish_state() {
    nlohmann::json state;
    {
      const std::lock_guard lock(view_mutex_);
      state = view_.snapshot(wall_s());
    }
    state["mode"] = "live";
    state["scenario"] = options_.scenario_name;
    state["feed"] = feed_stats();
    state["clients"] = hub_.client_stats();
    const std::string text = state.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    const std::int64_t time_ns = std::max<std::int64_t>(
        0, state["sim_time_s"].get<double>() > 0
               ? static_cast<std::int64_t>(state["sim_time_s"].get<double>() * 1e9)
               : 0);
    const std::span<const std::uint8_t> payload(reinterpret_cast<const std::uint8_t*>(text.data()),
                                                text.size());
    hub_.publish({run_channel_, static_cast<std::uint64_t>(time_ns), payload});
  }

  Hub& hub_;
  LiveRunOptions options_;
  std::map<std::string, std::uint32_t> channel_of_topic_;
  std::map<std::string, std::vector<std::string>> producer_topics_;
  std::uint32_t run_channel_ = 0;

  mutable std::mutex view_mutex_;
  RunView view_;
  SteadyClock::time_point started_;
  SteadyClock::time_point next_state_{};

  mutable std::mutex feed_mutex_;
  std::uint64_t batches_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t foreign_ = 0;
  std::uint64_t unknown_topic_ = 0;
  std::map<std::string, std::uint64_t> samples_per_topic_;
  std::set<std::string> batch_producers_;
  std::set<std::string> topic_producers_;
  std::map<std::string, std::int64_t> latest_time_of_source_;
  std::int64_t published_time_ = -1;

  BatchListener batch_listener_{*this};
  std::vector<std::unique_ptr<TopicListener>> topic_listeners_;
  std::vector<std::unique_ptr<BlockListener>> block_listeners_;
  std::optional<SteadyClock::time_point> ready_seen_at_;  // when every participant was READY
  bool fallback_checked_ = false;
  std::unique_ptr<runtime::RunMonitor> monitor_;
  std::unique_ptr<runtime::DdsContext> dds_;
};

LiveRun::LiveRun(Hub& hub, LiveRunOptions options)
    : impl_(std::make_unique<Impl>(hub, std::move(options))) {}
LiveRun::~LiveRun() = default;
void LiveRun::tick() {
  impl_->tick();
}
nlohmann::json LiveRun::feed_stats() const {
  return impl_->feed_stats();
}

}  // namespace maglev::live
