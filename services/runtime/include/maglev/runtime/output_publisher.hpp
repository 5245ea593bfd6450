#pragma once
// The one publish path of a participant's output samples, shared by the participant host, the
// rig bridge and the fused runner: each sample is encoded with its signal's registered codec,
// serialised to CDR, folded into the participant's digest, observed for the run summary and
// handed to the recording. Writing it on DDS stays with the caller: the host writes at once,
// the rig bridge in its own order (rig_bridge.hpp), the fused runner not at all.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/digest.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/runtime/signal_codec.hpp"

namespace maglev::runtime {

// Where a published sample's CDR bytes go for the recording: the recorder's sample batch
// (sample_batch_writer.hpp), or in a fused run the recording itself.
class RecordedSampleSink {
 public:
  virtual ~RecordedSampleSink() = default;
  virtual void add(const std::string& topic, std::uint64_t step, std::int64_t sim_time_ns,
                   std::span<const std::uint8_t> cdr) = 0;
};

class OutputPublisher {
 public:
  // One output per port, in port order; samples are stamped with `run_id`.
  OutputPublisher(std::uint32_t run_id, const std::vector<PortDecl>& ports);

  // The recording's sink (nullptr: none); it must outlive the publisher's use.
  void record_to(RecordedSampleSink* sink) { sink_ = sink; }
  // Outputs whose samples the run summary does not see (another participant's observer owns
  // that section).
  void unobserved(std::size_t output) { outputs_.at(output).observed = false; }

  // Publishes `value` as output `output`'s sample of `step`, encoded into the IDL sample
  // `slot` (a caller that writes several samples later keeps one slot per sample in flight),
  // and returns that sample, to write on DDS.
  void* publish(std::size_t output, std::uint64_t step, std::int64_t time_ns,
                std::int64_t period_ns, const Signal& value, std::size_t slot = 0);
  void* publish(std::size_t output, const StepContext& ctx, const Signal& value) {
    return publish(output, ctx.step, ctx.time_ns, ctx.period_ns, value);
  }

  // The CDR bytes of output `output`'s latest sample (as the recording gets them).
  std::span<const std::uint8_t> bytes(std::size_t output) const {
    return outputs_.at(output).bytes;
  }
  std::size_t size() const { return outputs_.size(); }
  const std::string& topic(std::size_t output) const { return outputs_.at(output).topic; }
  const SignalCodec& codec(std::size_t output) const { return *outputs_.at(output).codec; }
  std::uint64_t digest() const { return digest_.value(); }
  std::uint64_t samples_published() const { return samples_published_; }
  const RunObserver& observer() const { return observer_; }

 private:
  struct Output {
    std::string topic;
    const SignalCodec* codec = nullptr;
    std::vector<std::shared_ptr<void>> samples;  // IDL samples, one per slot, reused
    std::vector<std::uint8_t> bytes;
    bool observed = true;
  };

  std::uint32_t run_id_;
  std::vector<Output> outputs_;
  Digest digest_;
  std::uint64_t samples_published_ = 0;
  RunObserver observer_ = registry::registry().make_run_observer();
  RecordedSampleSink* sink_ = nullptr;
};

}  // namespace maglev::runtime
