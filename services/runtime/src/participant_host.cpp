#include "maglev/runtime/participant_host.hpp"

#include <chrono>
#include <condition_variable>
#include <mutex>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "maglev/core/digest.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/runtime/signal_codec.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

class ParticipantHost::Impl {
 public:
  Impl(Component& component, HostOptions options);
  ~Impl() { dds_.reset(); }  // entities (and their listener threads) go before the listeners
  int run();

 private:
  struct OutputChannel {
    std::string topic;
    const SignalCodec* codec = nullptr;
    DataWriter* writer = nullptr;
    std::shared_ptr<void> sample;
    std::vector<std::uint8_t> bytes;
    std::size_t expected_readers = 0;
  };

  class InputListener final : public DataReaderListener {
   public:
    InputListener(Impl& host, std::size_t index, const SignalCodec& codec)
        : host_(host), index_(index), codec_(codec), sample_(codec.make_sample()) {}
    void on_data_available(DataReader* reader) override {
      SampleInfo info;
      while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        Signal value;
        const Stamp stamp = codec_.decode(sample_.get(), value);
        host_.on_input(index_, stamp, std::move(value));
      }
    }
    DataReader* data_reader = nullptr;

   private:
    Impl& host_;
    std::size_t index_;
    const SignalCodec& codec_;
    std::shared_ptr<void> sample_;  // one buffer per reader: readers' callbacks run concurrently
  };

  class GrantListener final : public DataReaderListener {
   public:
    explicit GrantListener(Impl& host) : host_(host) {}
    void on_data_available(DataReader* reader) override {
      control::StepGrant grant;
      SampleInfo info;
      while (reader->take_next_sample(&grant, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) host_.on_grant(grant);
    }

   private:
    Impl& host_;
  };

  void on_input(std::size_t index, const Stamp& stamp, Signal value);
  void on_grant(const control::StepGrant& grant);
  void publish(std::size_t output_index, const StepContext& ctx, const Signal& value);
  void run_engine_locked();
  void report_locked(control::ParticipantState state, const std::string& detail);
  void fail_locked(const std::string& message);
  std::string unmatched_connections();
  void wait_for_status_delivery();

  Component& component_;
  HostOptions options_;
  StepEngine engine_;
  Digest digest_;
  std::uint64_t samples_published_ = 0;
  RunObserver observer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::string failure_;
  std::string abort_reason_;
  bool aborted_ = false;
  bool run_complete_ = false;
  bool done_reported_ = false;
  std::int64_t last_reported_ = -2;
  std::int64_t next_report_at_ = 0;
  std::int64_t report_interval_ = 1;
  Clock::time_point last_activity_ = Clock::now();
  std::vector<OutputChannel> outputs_;
  std::vector<std::unique_ptr<InputListener>> inputs_;
  GrantListener grant_listener_{*this};
  std::unique_ptr<DdsContext> dds_;
  DataWriter* status_writer_ = nullptr;
  DataReader* grant_reader_ = nullptr;
};

ParticipantHost::Impl::Impl(Component& component, HostOptions options)
    : component_(component),
      options_(std::move(options)),
      engine_(component, options_.engine,
              [this](std::size_t i, const StepContext& ctx, const Signal& v) { publish(i, ctx, v); }),
      report_interval_(std::max<std::int64_t>(1, options_.window_steps / 2)) {
  next_report_at_ = report_interval_ - 1;
  dds_ = std::make_unique<DdsContext>(options_.name, options_.domain_id, options_.run_id,
                                      options_.qos_file);
  const auto& outputs = component_.outputs();
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const SignalCodec& codec = codec_for(outputs[i].signal_index);
    OutputChannel channel;
    channel.topic = outputs[i].topic;
    channel.codec = &codec;
    channel.sample = codec.make_sample();
    channel.expected_readers = i < options_.expected_readers.size() ? options_.expected_readers[i] : 0;
    channel.writer = dds_->create_writer(dds_->topic(outputs[i].topic, codec.make_type_support()),
                                         kDataWriterProfile);
    outputs_.push_back(std::move(channel));
  }
  const auto& inputs = component_.inputs();
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const SignalCodec& codec = codec_for(inputs[j].signal_index);
    auto listener = std::make_unique<InputListener>(*this, j, codec);
    listener->data_reader = dds_->create_reader(dds_->topic(inputs[j].topic, codec.make_type_support()),
                                           kDataReaderProfile, listener.get(),
                                           StatusMask::data_available());
    inputs_.push_back(std::move(listener));
  }
  status_writer_ = dds_->create_writer(
      dds_->topic(kStatusTopic, TypeSupport(std::make_unique<control::ParticipantStatusPubSubType>().release())),
      kControlWriterProfile);
  grant_reader_ = dds_->create_reader(
      dds_->topic(kGrantTopic, TypeSupport(std::make_unique<control::StepGrantPubSubType>().release())),
      kControlReaderProfile, &grant_listener_, StatusMask::data_available());
}

void ParticipantHost::Impl::publish(std::size_t output_index, const StepContext& ctx,
                                    const Signal& value) {
  OutputChannel& channel = outputs_[output_index];
  const Stamp stamp{options_.run_id, ctx.step, ctx.time_ns};
  channel.codec->encode(stamp, value, channel.sample.get());
  channel.codec->serialize(channel.sample.get(), channel.bytes);
  digest_.add(channel.bytes);
  ++samples_published_;
  observer_.observe(ctx.time_ns, ctx.period_ns, value);
  if (!channel.writer->write(channel.sample.get()))
    throw std::runtime_error("DDS write failed on topic " + channel.topic + " at step " +
                             std::to_string(ctx.step));
}

void ParticipantHost::Impl::on_input(std::size_t index, const Stamp& stamp, Signal value) {
  const std::lock_guard lock(mutex_);
  if (!failure_.empty() || aborted_) return;
  if (stamp.run_id != options_.run_id) {
    fail_locked("input '" + component_.inputs()[index].topic + "' carries run id " +
                std::to_string(stamp.run_id) + ", expected " + std::to_string(options_.run_id));
    return;
  }
  try {
    engine_.push_input(index, stamp.step, std::move(value));
  } catch (const std::exception& error) {
    fail_locked(error.what());
    return;
  }
  run_engine_locked();
}

void ParticipantHost::Impl::on_grant(const control::StepGrant& grant) {
  const std::lock_guard lock(mutex_);
  if (grant.run_id() != options_.run_id) return;
  if (grant.abort()) {
    aborted_ = true;
    abort_reason_ = grant.reason();
    changed_.notify_all();
    return;
  }
  if (grant.complete()) {
    run_complete_ = true;
    changed_.notify_all();
    return;
  }
  if (!failure_.empty()) return;
  engine_.grant_through(grant.through_step());
  run_engine_locked();
}

void ParticipantHost::Impl::run_engine_locked() {
  std::size_t phases = 0;
  try {
    phases = engine_.run();
  } catch (const std::exception& error) {
    fail_locked(error.what());
    return;
  }
  if (phases > 0) last_activity_ = Clock::now();
  const std::int64_t completed = engine_.completed_step();
  if (engine_.finished()) {
    if (!done_reported_) {
      done_reported_ = true;
      report_locked(control::DONE, "finished");
      changed_.notify_all();
    }
    return;
  }
  // Report twice per window, and whenever blocked on the grant, so the clock can always
  // extend the window (no deadlock) while sending few status messages.
  if (completed > last_reported_ &&
      (completed >= next_report_at_ || engine_.blocked_on_grant())) {
    report_locked(control::RUNNING, "");
    next_report_at_ = completed + report_interval_;
  }
}

void ParticipantHost::Impl::report_locked(control::ParticipantState state,
                                          const std::string& detail) {
  control::ParticipantStatus status;
  status.name(options_.name);
  status.run_id(options_.run_id);
  status.state(state);
  status.completed_step(engine_.completed_step());
  status.digest(digest_.value());
  status.samples_published(samples_published_);
  status.detail(detail);
  if (state == control::DONE) status.summary_json(observer_.partial().dump());
  last_reported_ = engine_.completed_step();
  if (!status_writer_->write(&status))
    spdlog::error("{}: could not publish its status", options_.name);
}

void ParticipantHost::Impl::fail_locked(const std::string& message) {
  if (!failure_.empty()) return;
  failure_ = message;
  spdlog::error("{} failed at step {}: {}", options_.name, engine_.completed_step() + 1, message);
  report_locked(control::FAILED, message);
  changed_.notify_all();
}

std::string ParticipantHost::Impl::unmatched_connections() {
  std::string missing;
  const auto add = [&](const std::string& what) {
    if (!missing.empty()) missing += "; ";
    missing += what;
  };
  for (const auto& channel : outputs_) {
    PublicationMatchedStatus status;
    channel.writer->get_publication_matched_status(status);
    if (static_cast<std::size_t>(status.current_count) < channel.expected_readers)
      add("readers of " + channel.topic + " " + std::to_string(status.current_count) + "/" +
          std::to_string(channel.expected_readers));
  }
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    SubscriptionMatchedStatus status;
    inputs_[j]->data_reader->get_subscription_matched_status(status);
    if (status.current_count < 1) add("writer of " + component_.inputs()[j].topic);
  }
  SubscriptionMatchedStatus grant_status;
  grant_reader_->get_subscription_matched_status(grant_status);
  if (grant_status.current_count < 1) add("the clock");
  return missing;
}

void ParticipantHost::Impl::wait_for_status_delivery() {
  status_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
}

int ParticipantHost::Impl::run() {
  const auto started = Clock::now();
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  // Connect: every data reader and writer the scenario implies, and the clock.
  std::string reported_missing = "?";
  for (;;) {
    const std::string missing = unmatched_connections();
    if (missing.empty()) break;
    if (missing != reported_missing) {
      const std::lock_guard lock(mutex_);
      report_locked(control::STARTING, "waiting for " + missing);
      reported_missing = missing;
      spdlog::debug("{}: waiting for {}", options_.name, missing);
    }
    if (stop_requested()) return kExitInterrupted;
    {
      const std::lock_guard lock(mutex_);
      if (aborted_) {
        spdlog::warn("{}: run aborted before the start: {}", options_.name, abort_reason_);
        return kExitAborted;
      }
    }
    if (seconds_since(started) > options_.ready_timeout_s + 10.0) {
      spdlog::error("{}: gave up after {:.0f} s waiting for {}", options_.name,
                    seconds_since(started), missing);
      return kExitTimeout;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  {
    const std::lock_guard lock(mutex_);
    report_locked(control::READY, "");
    last_activity_ = Clock::now();
  }
  spdlog::debug("{}: ready after {:.3f} s", options_.name, seconds_since(started));

  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait_for(lock, std::chrono::milliseconds(50));
    if (!failure_.empty()) {
      lock.unlock();
      wait_for_status_delivery();
      return kExitFailed;
    }
    if (aborted_) {
      spdlog::warn("{}: run aborted: {}", options_.name, abort_reason_);
      return kExitAborted;
    }
    if (run_complete_ && engine_.finished()) break;
    if (stop_requested()) {
      report_locked(control::FAILED, "stopped by signal " + std::to_string(stop_signal()));
      lock.unlock();
      wait_for_status_delivery();
      return kExitInterrupted;
    }
    const double idle_s = seconds_since(last_activity_);
    const double limit_s = engine_.finished() ? 10.0 : options_.stall_timeout_s + 5.0;
    if (idle_s > limit_s) {
      const std::string waiting = engine_.finished() ? "the clock to end the run" : engine_.waiting_for();
      fail_locked("no progress for " + std::to_string(static_cast<int>(idle_s)) +
                  " s, waiting for " + waiting);
      lock.unlock();
      wait_for_status_delivery();
      return kExitTimeout;
    }
  }
  lock.unlock();
  spdlog::debug("{}: done, {} samples, digest {}", options_.name, samples_published_,
                digest_hex(digest_.value()));
  return kExitOk;
}

ParticipantHost::ParticipantHost(Component& component, HostOptions options)
    : impl_(std::make_unique<Impl>(component, std::move(options))) {}
ParticipantHost::~ParticipantHost() = default;
int ParticipantHost::run() { return impl_->run(); }

}  // namespace maglev::runtime
