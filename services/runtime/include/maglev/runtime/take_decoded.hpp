#pragma once
// The inner loop of every data reader's listener: take each sample (or sample batch) the reader
// holds, skip the invalid ones (disposals), decode the rest with the topic's codec.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <utility>

#include "maglev/core/signal.hpp"
#include "maglev/runtime/signal_codec.hpp"
#include "maglev_common.h"

namespace maglev::runtime {

// Calls on_sample(stamp, value) for each valid sample, taken into `buffer` (the codec's
// make_sample(), one per reader: listeners of different readers run concurrently).
template <class OnSample>
void take_decoded(eprosima::fastdds::dds::DataReader* reader, void* buffer,
                  const SignalCodec& codec, OnSample&& on_sample) {
  eprosima::fastdds::dds::SampleInfo info;
  while (reader->take_next_sample(buffer, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    Signal value;
    const Stamp stamp = codec.decode(buffer, value);
    on_sample(stamp, std::move(value));
  }
}

// Calls on_batch(batch) for each valid SampleBatch the reader holds, taken into `batch` (one
// per reader, as above): the recorder's batches, a live feed's, a topic's blocks.
template <class OnBatch>
void take_batches(eprosima::fastdds::dds::DataReader* reader, control::SampleBatch& batch,
                  OnBatch&& on_batch) {
  eprosima::fastdds::dds::SampleInfo info;
  while (reader->take_next_sample(&batch, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    if (info.valid_data) on_batch(batch);
}

// A batched sample's value and stamp, decoded with its topic's codec through `buffer` (the
// codec's make_sample()).
inline Stamp decode_recorded(const SignalCodec& codec, const control::RecordedSample& recorded,
                             void* buffer, Signal& value) {
  codec.deserialize(recorded.cdr().data(), recorded.cdr().size(), buffer);
  return codec.decode(buffer, value);
}

}  // namespace maglev::runtime
