#pragma once
// The inner loop of every data reader's listener: take each sample the reader holds, skip the
// invalid ones (disposals), decode the rest with the topic's codec.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <utility>

#include "maglev/core/signal.hpp"
#include "maglev/runtime/signal_codec.hpp"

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

}  // namespace maglev::runtime
