#pragma once
// One participant's sample batches on the SampleBatch topic: every sample it publishes, for
// the recorder (a batch-recorded run) and a live viewer (maglev-run --live), sent once per
// progress report (LockstepTask::before_report) instead of one DDS delivery per sample.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "maglev/runtime/output_publisher.hpp"
#include "maglev_common.h"

namespace eprosima::fastdds::dds {
class DataWriter;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace maglev::runtime {

class DdsContext;

// The SampleBatch topic (topics::kRecordBatch) in `dds`: its writers here, its readers in the
// recorder and the live server.
eprosima::fastdds::dds::Topic* sample_batch_topic(DdsContext& dds);

// topics::block_topic(topic) in `dds`: a topic's samples several steps per message, as
// SampleBatch messages (ProcessLayout::delivered_in_blocks).
eprosima::fastdds::dds::Topic* block_topic(DdsContext& dds, const std::string& topic);

class SampleBatchWriter final : public RecordedSampleSink {
 public:
  // `recorder_reads`: the recorder records the batches, so the run waits for it to match.
  SampleBatchWriter(DdsContext& dds, const std::string& participant, std::uint32_t run_id,
                    bool recorder_reads);
  // On another topic (a block topic): for its readers, whom the caller's matching waits for.
  SampleBatchWriter(DdsContext& dds, eprosima::fastdds::dds::Topic* topic,
                    const std::string& participant, std::uint32_t run_id);

  void add(const std::string& topic, std::uint64_t step, std::int64_t sim_time_ns,
           std::span<const std::uint8_t> cdr) override;
  // Sends the samples added since the last flush as complete through `step`, even none (the
  // recorder learns how far the participant got), and starts the next batch.
  void flush(std::int64_t through_step);
  bool empty() const { return batch_.samples().empty(); }
  eprosima::fastdds::dds::DataWriter* data_writer() const { return writer_; }

  // The writer the recorder must have matched before the run starts (describe_unmatched);
  // nullptr when only a live viewer reads the batches, which nobody waits for.
  eprosima::fastdds::dds::DataWriter* expected_writer() const {
    return recorder_reads_ ? writer_ : nullptr;
  }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  control::SampleBatch batch_;
  bool recorder_reads_;
};

// The batch writer of a participant with outputs: one when the run is recorded with batches
// or its batches have readers nobody waits for (a live viewer, a batch-fed observer), else none.
std::unique_ptr<SampleBatchWriter> make_sample_batch_writer(DdsContext& dds,
                                                            const std::string& participant,
                                                            std::uint32_t run_id,
                                                            bool recorded_batches,
                                                            bool unwaited_batches);

}  // namespace maglev::runtime
