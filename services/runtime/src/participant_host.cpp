#include "maglev/runtime/participant_host.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <map>

#include "maglev/core/digest.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/core/topics.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/lockstep_session.hpp"
#include "maglev/runtime/output_publisher.hpp"
#include "maglev/runtime/output_writers.hpp"
#include "maglev/runtime/sample_batch_writer.hpp"
#include "maglev/runtime/signal_codec.hpp"
#include "maglev/runtime/take_decoded.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;

std::string describe_unmatched(const DdsContext& dds,
                               const std::vector<std::pair<std::string, DataWriter*>>& writers,
                               const std::vector<std::vector<std::string>>& expected_readers,
                               const std::vector<std::pair<std::string, DataReader*>>& readers,
                               const std::vector<std::string>& expected_writers) {
  std::string missing;
  const auto add = [&](const std::string& what) {
    missing += (missing.empty() ? "" : "; ") + what;
  };
  const auto has = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (std::size_t i = 0; i < writers.size(); ++i) {
    if (i >= expected_readers.size() || expected_readers[i].empty()) continue;
    const auto matched = dds.matched_reader_participants(writers[i].second);
    std::string waiting;
    std::size_t found = 0;
    for (const auto& name : expected_readers[i]) {
      if (has(matched, name))
        ++found;
      else
        waiting += (waiting.empty() ? "" : ", ") + name;
    }
    if (!waiting.empty())
      add("readers of " + writers[i].first + " " + std::to_string(found) + "/" +
          std::to_string(expected_readers[i].size()) + " (" + waiting + ")");
  }
  for (std::size_t j = 0; j < readers.size(); ++j) {
    const auto matched = dds.matched_writer_participants(readers[j].second);
    const std::string producer = j < expected_writers.size() ? expected_writers[j] : "";
    if (producer.empty() ? matched.empty() : !has(matched, producer))
      add("writer of " + readers[j].first + (producer.empty() ? "" : " (" + producer + ")"));
  }
  return missing;
}

std::string describe_unmatched(const DdsContext& dds,
                               std::vector<std::pair<std::string, DataWriter*>> writers,
                               std::vector<std::vector<std::string>> expected_readers,
                               const std::vector<std::pair<std::string, DataReader*>>& readers,
                               const std::vector<std::string>& expected_writers,
                               DataWriter* batch_writer) {
  expected_readers.resize(writers.size());
  if (batch_writer != nullptr) {
    writers.emplace_back(topics::kRecordBatch, batch_writer);
    expected_readers.push_back({topics::kRecorderParticipant});
  }
  return describe_unmatched(dds, writers, expected_readers, readers, expected_writers);
}

// A component driven by a StepEngine, as a lockstep task: samples in from the readers'
// listeners, samples out through the writers, every one folded into the digest.
class ParticipantHost::Impl final : public LockstepTask {
 public:
  Impl(Component& component, HostOptions options);
  ~Impl() override {
    dds_.reset();  // entities (and their listener threads) go before the session and listeners
  }
  int run() { return session_->run(); }

  std::string unmatched_connections() override {
    return describe_unmatched(*dds_, writers_, options_.expected_readers, readers_, reader_writers_,
                              batches_ ? batches_->expected_writer() : nullptr);
  }
  void grant_through(std::int64_t step) override {
    engine_.grant_through(step);
    run_engine();
  }
  std::int64_t completed_step() const override { return engine_.completed_step(); }
  bool finished() const override { return engine_.finished(); }
  bool blocked_on_grant() const override { return engine_.blocked_on_grant(); }
  std::string waiting_for() const override { return engine_.waiting_for(); }
  std::uint64_t digest() const override { return publisher_.digest(); }
  std::uint64_t samples_published() const override { return publisher_.samples_published(); }
  void before_report() override {
    if (batches_) batches_->flush(engine_.completed_step());
  }
  std::string summary_json() const override {
    nlohmann::json summary = publisher_.observer().partial();
    if (engine_.skipped_steps() > 0)
      summary["skipped_steps"][options_.name] = engine_.skipped_steps();
    return summary.dump();
  }
  void on_end(RunEnd how, const std::string&) override {
    if (how == RunEnd::kComplete)
      spdlog::debug("{}: done, {} samples, digest {}", options_.name,
                    publisher_.samples_published(), digest_hex(publisher_.digest()));
  }

 private:
  class InputListener final : public DataReaderListener {
   public:
    InputListener(Impl& host, std::size_t index, const SignalCodec& codec)
        : host_(host), index_(index), codec_(codec), sample_(codec.make_sample()) {}
    void on_data_available(DataReader* reader) override {
      // An exception must not leave a DDS thread (std::terminate): it fails the participant.
      try {
        take_decoded(reader, sample_.get(), codec_, [&](const Stamp& stamp, Signal value) {
          host_.on_input(index_, stamp, std::move(value));
        });
      } catch (const std::exception& error) {
        host_.session_->fail("input '" + host_.component_.inputs()[index_].topic +
                             "': " + error.what());
      }
    }

   private:
    Impl& host_;
    std::size_t index_;
    const SignalCodec& codec_;
    std::shared_ptr<void> sample_;  // one buffer per reader: readers' callbacks run concurrently
  };

  // Sample batches: beside a real-time run every input's (HostOptions::inputs_from_batches),
  // or one input's blocks (HostOptions::block_inputs). One per reader: its own buffer.
  class BatchListener final : public DataReaderListener {
   public:
    explicit BatchListener(Impl& host) : host_(host) {}
    void on_data_available(DataReader* reader) override {
      try {
        take_batches(reader, batch_, [&](const control::SampleBatch& b) { host_.on_batch(b); });
      } catch (const std::exception& error) {
        host_.session_->fail(std::string("sample batches: ") + error.what());
      }
    }

   private:
    Impl& host_;
    control::SampleBatch batch_;
  };

  void on_input(std::size_t index, const Stamp& stamp, Signal value) {
    session_->update([&] {
      if (stamp.run_id != options_.dds.run_id)
        throw ProtocolError("input '" + component_.inputs()[index].topic + "' carries run id " +
                            std::to_string(stamp.run_id) + ", expected " +
                            std::to_string(options_.dds.run_id));
      engine_.push_input(index, stamp.step, std::move(value));
      run_engine();
    });
  }
  // The batch's samples of this participant's inputs, as if each had come on its topic.
  void on_batch(const control::SampleBatch& batch) {
    const std::string& writer = batch.participant();
    if (std::find(reader_writers_.begin(), reader_writers_.end(), writer) == reader_writers_.end())
      return;  // nothing of ours: a controller's batches, this participant's own
    session_->update([&] {
      const auto& inputs = component_.inputs();
      for (const control::RecordedSample& recorded : batch.samples()) {
        const auto input = batch_input_of_.find(recorded.topic());
        if (input == batch_input_of_.end()) continue;
        const std::size_t j = input->second;
        if (options_.expected_writers[j] != writer) continue;
        Signal value;
        const Stamp stamp =
            decode_recorded(*input_codecs_[j], recorded, batch_samples_[j].get(), value);
        if (stamp.run_id != options_.dds.run_id)
          throw ProtocolError("input '" + inputs[j].topic + "' (in " + writer +
                              "'s sample batch) carries run id " + std::to_string(stamp.run_id) +
                              ", expected " + std::to_string(options_.dds.run_id));
        engine_.push_input(j, stamp.step, std::move(value));
      }
      run_engine();
    });
  }
  // The engine as far as it goes; then what it published in blocks goes out, before it waits.
  void run_engine() {
    engine_.run();
    for (const auto& block : blocks_)
      if (block && !block->empty()) block->flush(engine_.completed_step());
  }
  void publish(std::size_t output_index, const StepContext& ctx, const Signal& value) {
    void* sample = publisher_.publish(output_index, ctx, value);
    if (!delivered(options_.delivery_strides, output_index, ctx.step)) return;
    if (const auto& block = blocks_[output_index])
      block->add(publisher_.topic(output_index), ctx.step, ctx.time_ns,
                 publisher_.bytes(output_index));
    else
      write_output(writers_[output_index], sample, static_cast<std::int64_t>(ctx.step));
  }

  Component& component_;
  HostOptions options_;
  StepEngine engine_;
  OutputPublisher publisher_;
  std::vector<std::unique_ptr<InputListener>> listeners_;
  std::vector<std::unique_ptr<BatchListener>> batch_listeners_;
  std::vector<std::unique_ptr<SampleBatchWriter>> blocks_;  // per output: its block writer, or none
  std::map<std::string, std::size_t> batch_input_of_;       // input topic -> port
  std::vector<std::shared_ptr<void>> batch_samples_;        // per port, a decoding buffer
  std::vector<const SignalCodec*> input_codecs_;            // per port
  std::vector<std::string> reader_writers_;                 // per reader, the writer it expects
  std::vector<NamedWriter> writers_;
  std::vector<std::pair<std::string, DataReader*>> readers_;
  std::unique_ptr<DdsContext> dds_;
  std::unique_ptr<LockstepSession> session_;
  std::unique_ptr<SampleBatchWriter> batches_;
};

ParticipantHost::Impl::Impl(Component& component, HostOptions options)
    : component_(component),
      options_(std::move(options)),
      engine_(
          component, options_.engine,
          [this](std::size_t i, const StepContext& ctx, const Signal& v) { publish(i, ctx, v); }),
      publisher_(options_.dds.run_id, component.outputs()) {
  dds_ = std::make_unique<DdsContext>(options_.name, options_.dds);
  const auto blocked = [](const std::vector<bool>& flags, std::size_t i) {
    return i < flags.size() && flags[i];
  };
  for (std::size_t i = 0; i < publisher_.size(); ++i) {
    if (blocked(options_.block_outputs, i)) {
      const std::string& topic = publisher_.topic(i);
      blocks_.push_back(std::make_unique<SampleBatchWriter>(*dds_, block_topic(*dds_, topic),
                                                            options_.name, options_.dds.run_id));
      writers_.emplace_back(topics::block_topic(topic), blocks_.back()->data_writer());
    } else {
      blocks_.emplace_back();
      writers_.push_back(create_output_writer(*dds_, publisher_, i));
    }
  }
  const auto& inputs = component_.inputs();
  for (const auto& input : inputs) {
    input_codecs_.push_back(&codec_for(input.signal_type));
    batch_samples_.push_back(input_codecs_.back()->make_sample());
  }
  if (options_.inputs_from_batches && !inputs.empty()) {
    // One reader of every batch; it expects each writer of an input (their batch writers).
    batch_listeners_.push_back(std::make_unique<BatchListener>(*this));
    DataReader* reader =
        dds_->create_reader(sample_batch_topic(*dds_), kObserverReaderProfile,
                            batch_listeners_.back().get(), StatusMask::data_available());
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      batch_input_of_.emplace(inputs[j].topic, j);
      const std::string& writer = options_.expected_writers.at(j);
      if (std::find(reader_writers_.begin(), reader_writers_.end(), writer) ==
          reader_writers_.end()) {
        reader_writers_.push_back(writer);
        readers_.emplace_back(topics::kRecordBatch, reader);
      }
    }
  } else {
    reader_writers_ = options_.expected_writers;
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      const SignalCodec& codec = *input_codecs_[j];
      if (blocked(options_.block_inputs, j)) {
        // Its writer's blocks: a reader of their own, each sample to this port (on_batch).
        batch_input_of_.emplace(inputs[j].topic, j);
        batch_listeners_.push_back(std::make_unique<BatchListener>(*this));
        readers_.emplace_back(
            topics::block_topic(inputs[j].topic),
            dds_->create_reader(block_topic(*dds_, inputs[j].topic), kDataReaderProfile,
                                batch_listeners_.back().get(), StatusMask::data_available()));
        continue;
      }
      listeners_.push_back(std::make_unique<InputListener>(*this, j, codec));
      readers_.emplace_back(
          inputs[j].topic,
          dds_->create_reader(dds_->topic(inputs[j].topic, codec.make_type_support()),
                              kDataReaderProfile, listeners_.back().get(),
                              StatusMask::data_available()));
    }
  }
  if (!component_.outputs().empty()) {
    batches_ = make_sample_batch_writer(*dds_, options_.name, options_.dds.run_id,
                                        options_.record_batches, options_.unwaited_batches);
    publisher_.record_to(batches_.get());
  }
  session_ = std::make_unique<LockstepSession>(
      *dds_,
      SessionOptions{options_.name, options_.dds.run_id, options_.window_steps,
                     options_.ready_timeout_s, options_.stall_timeout_s, options_.real_time,
                     options_.engine.base_step_ns, options_.liveliness_timeout_s},
      *this);
}

ParticipantHost::ParticipantHost(Component& component, HostOptions options)
    : impl_(std::make_unique<Impl>(component, std::move(options))) {}
ParticipantHost::~ParticipantHost() = default;
int ParticipantHost::run() {
  return impl_->run();
}

}  // namespace maglev::runtime
