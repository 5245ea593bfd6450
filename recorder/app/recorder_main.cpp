// maglev-recorder: the lockstep participant that records a run to MCAP.
//
//   maglev-recorder --scenario FILE [--participant recorder] [run options: add_run_options,
//                   --record FILE among them]
//
// It subscribes to every topic of the scenario with a raw CDR type (the bytes exactly as each
// writer serialised them) and acknowledges step k to the clock only once every step-k sample
// is in the writer, so nothing is dropped at any speed. It closes the file cleanly however the
// run ends (complete, aborted, interrupted); after a SIGKILL every chunk written before it is
// readable and `maglev-rec recover` rebuilds the index.
#include <spdlog/spdlog.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "maglev/core/topics.hpp"
#include "maglev/launcher/recording_setup.hpp"
#include "maglev/participant/guarded_main.hpp"
#include "maglev/participant/participant_main.hpp"
#include "maglev/participant/run_settings.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/recording/step_order.hpp"
#include "maglev/runtime/lockstep_session.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev/runtime/raw_cdr_type.hpp"
#include "maglev/runtime/sample_batch_writer.hpp"
#include "maglev/scenario/scenario.hpp"
#include "maglev_commonPubSubTypes.h"

namespace {

using namespace maglev;
using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using runtime::ExitCode;

class RecorderTask final : public runtime::LockstepTask {
 public:
  RecorderTask(const scenario::LoadedScenario& loaded, const scenario::ScenarioPlan& plan,
               const participant::RunSettings& settings)
      : info_(launcher::recording_info(loaded, plan, settings, "distributed")),
        run_id_(settings.dds.run_id),
        order_(periods(info_), plan.total_steps - 1),
        writer_(launcher::record_options(*settings.record), info_) {
    // A SUPER_CLIENT of a discovery server: it must learn every topic of the run.
    dds_ = std::make_unique<runtime::DdsContext>(scenario::kRecorderName, settings.dds,
                                                 runtime::DiscoveryRole::kSuperClient);
    for (std::size_t t = 0; t < info_.topics.size(); ++t) topic_index_[info_.topics[t].topic] = t;
    // Groups write as one DDS participant (process_layout.hpp).
    const auto layout = participant::process_layout(plan, settings);
    if (settings.record->batched) {
      // Every producer hands over what it published, one message per half window.
      readers_.emplace_back(
          topics::kRecordBatch,
          dds_->create_reader(runtime::sample_batch_topic(*dds_), runtime::kDataReaderProfile,
                              &batch_listener_, StatusMask::data_available()));
      for (const auto& participant : plan.participants)
        if (!participant.outputs.empty()) producers_.insert(layout.process_of(participant.name));
      expected_writers_.push_back("");  // the batches: counted by producer below
    } else {
      for (std::size_t t = 0; t < info_.topics.size(); ++t) {
        listeners_.push_back(std::make_unique<Listener>(*this, t));
        const auto& topic = info_.topics[t];
        expected_writers_.push_back(layout.process_of(plan.producer_of_topic.at(topic.topic)));
        readers_.emplace_back(
            topic.topic, dds_->create_reader(
                             dds_->topic(topic.topic, runtime::raw_type_support(topic.type_name)),
                             runtime::kDataReaderProfile, listeners_.back().get(),
                             StatusMask::data_available()));
      }
    }
    const auto lockstep = scenario::effective_lockstep(loaded.scenario);
    // Beside a real-time run an observer's samples are recorded as they come: it may fall
    // behind or leave the run, and the run's recording must not wait for it.
    if (lockstep.real_time)
      for (std::size_t t = 0; t < info_.topics.size(); ++t)
        if (plan.participant(plan.producer_of_topic.at(info_.topics[t].topic)).observer)
          order_.follow_only(t);
    session_ = std::make_unique<runtime::LockstepSession>(
        *dds_,
        runtime::SessionOptions{scenario::kRecorderName, settings.dds.run_id, lockstep.window_steps,
                                lockstep.ready_timeout_s, lockstep.stall_timeout_s, false, 0,
                                lockstep.liveliness_timeout_s},
        *this);
  }
  ~RecorderTask() override { dds_.reset(); }

  int run() { return session_->run(); }

  std::string unmatched_connections() override {
    std::string missing = runtime::describe_unmatched(*dds_, {}, {}, readers_, expected_writers_);
    if (!producers_.empty()) {
      // The batch writer of every producer must have matched.
      const auto matched = dds_->matched_writer_participants(readers_.front().second);
      std::string waiting;
      std::size_t found = 0;
      for (const auto& name : producers_) {
        if (std::find(matched.begin(), matched.end(), name) != matched.end())
          ++found;
        else
          waiting += (waiting.empty() ? "" : ", ") + name;
      }
      if (!waiting.empty())
        missing += (missing.empty() ? "" : "; ") + std::string("sample batches ") +
                   std::to_string(found) + "/" + std::to_string(producers_.size()) + " (" +
                   waiting + ")";
    }
    return missing;
  }
  void grant_through(std::int64_t) override {}  // a sink: it never waits for the clock
  std::int64_t completed_step() const override { return order_.complete_through(); }
  bool finished() const override { return order_.complete_through() >= order_.final_step(); }
  bool blocked_on_grant() const override { return false; }
  std::string waiting_for() const override {
    return "samples of step " + std::to_string(order_.complete_through() + 1);
  }
  std::string summary_json() const override {
    return nlohmann::json{{"recording",
                           {{"path", writer_.path().string()},
                            {"messages", writer_.messages()},
                            {"missed", order_.missed()},
                            {"bytes", writer_.bytes_written()}}}}
        .dump();
  }
  void on_end(runtime::RunEnd how, const std::string& why) override {
    const std::string reason = how == runtime::RunEnd::kComplete ? "complete" : why;
    writer_.close(reason, order_.complete_through(), order_.latest_step());
    spdlog::info("recorded {} messages to {} ({}){}", writer_.messages(), writer_.path().string(),
                 reason,
                 order_.missed() > 0 ? "; MISSED " + std::to_string(order_.missed()) + " samples"
                                     : std::string());
  }

 private:
  class Listener final : public DataReaderListener {
   public:
    Listener(RecorderTask& task, std::size_t topic) : task_(task), topic_(topic) {}
    void on_data_available(DataReader* reader) override {
      // An exception must not leave a DDS thread (std::terminate): it fails the recorder.
      try {
        runtime::RawSample sample;
        SampleInfo info;
        while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data) task_.on_sample(topic_, std::move(sample.bytes));
      } catch (const std::exception& error) {
        task_.session_->fail(error.what());
      }
    }

   private:
    RecorderTask& task_;
    std::size_t topic_;
  };

  class BatchListener final : public DataReaderListener {
   public:
    explicit BatchListener(RecorderTask& task) : task_(task) {}
    void on_data_available(DataReader* reader) override {
      try {
        control::SampleBatch batch;
        SampleInfo info;
        while (reader->take_next_sample(&batch, &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data) task_.on_batch(batch);
      } catch (const std::exception& error) {
        task_.session_->fail(error.what());
      }
    }

   private:
    RecorderTask& task_;
  };

  void on_batch(control::SampleBatch& batch) {
    const std::uint64_t received = recording::wall_clock_ns();
    session_->update([&] {
      if (batch.run_id() != run_id_)
        throw std::runtime_error("sample batch from " + batch.participant() + " carries run id " +
                                 std::to_string(batch.run_id()) + ", expected " +
                                 std::to_string(run_id_));
      for (auto& sample : batch.samples()) {
        const auto topic = topic_index_.find(sample.topic());
        if (topic == topic_index_.end())
          throw std::runtime_error(batch.participant() + " published on topic " + sample.topic() +
                                   ", which the scenario does not record");
        order_.push(topic->second, sample.step(), sample.sim_time_ns(), std::move(sample.cdr()),
                    received);
      }
      write_complete_steps();
    });
  }

  void write_complete_steps() {
    order_.drain([&](std::size_t t, std::uint64_t step, std::int64_t time_ns,
                     std::span<const std::uint8_t> cdr, std::uint64_t publish_ns) {
      writer_.write(t, step, time_ns, cdr, publish_ns);
    });
    writer_.flush_if_due();
  }

  static std::vector<std::uint32_t> periods(const recording::RecordingInfo& info) {
    std::vector<std::uint32_t> out;
    for (const auto& topic : info.topics) out.push_back(topic.period_steps);
    return out;
  }
  void on_sample(std::size_t topic, std::vector<std::uint8_t> bytes) {
    const std::uint64_t received = recording::wall_clock_ns();
    session_->update([&] {
      const runtime::Stamp stamp = runtime::read_stamp(bytes);
      if (stamp.run_id != run_id_)
        throw std::runtime_error("topic " + info_.topics[topic].topic + " carries run id " +
                                 std::to_string(stamp.run_id) + ", expected " +
                                 std::to_string(run_id_));
      order_.push(topic, stamp.step, stamp.sim_time_ns, std::move(bytes), received);
      write_complete_steps();
    });
  }

  recording::RecordingInfo info_;
  std::uint32_t run_id_;
  recording::StepOrder order_;
  recording::RecordingWriter writer_;
  std::vector<std::unique_ptr<Listener>> listeners_;
  BatchListener batch_listener_{*this};
  std::map<std::string, std::size_t> topic_index_;
  std::set<std::string> producers_;
  std::vector<std::string> expected_writers_;  // per reader: its producer ("" for the batches)
  std::vector<std::pair<std::string, DataReader*>> readers_;
  std::unique_ptr<runtime::DdsContext> dds_;
  std::unique_ptr<runtime::LockstepSession> session_;
};

}  // namespace

int main(int argc, char** argv) {
  return participant::guarded_main("maglev-recorder", [&]() -> int {
    participant::ParticipantOptions options;
    CLI::App app(
        "Records a run to MCAP as a lockstep participant: step k is acknowledged once every "
        "sample\nof it is in the file (the run's recorder, which maglev-run starts for --record).",
        "maglev-recorder");
    participant::add_participant_options(app, options, false);
    app.get_option("--scenario")->required();
    app.get_option("--participant")->description("the recorder's name (only 'recorder')");
    app.footer(participant::kParticipantExitCodes);
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    runtime::setup_logging(options.run.log_level.value_or(""));
    runtime::install_stop_signals();
    const auto loaded = scenario::load_scenario(options.scenario);
    const auto settings = participant::run_settings(options.run, loaded);
    if (!settings.record)
      throw runtime::UsageError(
          "nothing to record: give --record FILE or a `record` block in the scenario");
    const auto plan = participant::effective_plan(loaded, settings);
    RecorderTask recorder(loaded, plan, settings);
    return recorder.run();
  });
}
