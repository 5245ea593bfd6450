#include "maglev/runtime/sample_batch_writer.hpp"

#include <stdexcept>

#include "maglev/core/topics.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;

Topic* sample_batch_topic(DdsContext& dds) {
  return dds.topic(topics::kRecordBatch,
                   TypeSupport(std::make_unique<control::SampleBatchPubSubType>().release()));
}

Topic* block_topic(DdsContext& dds, const std::string& topic) {
  return dds.topic(topics::block_topic(topic),
                   TypeSupport(std::make_unique<control::SampleBatchPubSubType>().release()));
}

SampleBatchWriter::SampleBatchWriter(DdsContext& dds, const std::string& participant,
                                     std::uint32_t run_id, bool recorder_reads)
    : SampleBatchWriter(dds, sample_batch_topic(dds), participant, run_id) {
  recorder_reads_ = recorder_reads;
}

SampleBatchWriter::SampleBatchWriter(DdsContext& dds, Topic* topic, const std::string& participant,
                                     std::uint32_t run_id)
    : recorder_reads_(false) {
  batch_.participant(participant);
  batch_.run_id(run_id);
  writer_ = dds.create_writer(topic, kDataWriterProfile);
}

void SampleBatchWriter::add(const std::string& topic, std::uint64_t step, std::int64_t sim_time_ns,
                            std::span<const std::uint8_t> cdr) {
  control::RecordedSample recorded;
  recorded.topic(topic);
  recorded.step(step);
  recorded.sim_time_ns(sim_time_ns);
  recorded.cdr(std::vector<std::uint8_t>(cdr.begin(), cdr.end()));
  batch_.samples().push_back(std::move(recorded));
}

void SampleBatchWriter::flush(std::int64_t through_step) {
  batch_.through_step(through_step);
  if (!writer_->write(&batch_))
    throw std::runtime_error("DDS write of a sample batch failed (" + batch_.participant() +
                             ", through step " + std::to_string(through_step) + ")");
  batch_.samples().clear();
}

std::unique_ptr<SampleBatchWriter> make_sample_batch_writer(DdsContext& dds,
                                                            const std::string& participant,
                                                            std::uint32_t run_id,
                                                            bool recorded_batches,
                                                            bool unwaited_batches) {
  if (!recorded_batches && !unwaited_batches) return nullptr;
  return std::make_unique<SampleBatchWriter>(dds, participant, run_id, recorded_batches);
}

}  // namespace maglev::runtime
