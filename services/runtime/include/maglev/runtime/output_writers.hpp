#pragma once
// The DDS side of a participant's outputs: one writer per output of its publisher, on the
// output's topic with its codec's type, named by topic (as describe_unmatched lists them).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "maglev/runtime/output_publisher.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
}  // namespace eprosima::fastdds::dds

namespace maglev::runtime {

class DdsContext;

using NamedWriter = std::pair<std::string, eprosima::fastdds::dds::DataWriter*>;

// In output order.
std::vector<NamedWriter> create_output_writers(DdsContext& dds, const OutputPublisher& outputs);
// Output `output`'s alone.
NamedWriter create_output_writer(DdsContext& dds, const OutputPublisher& outputs,
                                 std::size_t output);

// Whether output `output`'s sample of `step` goes on DDS, given the per-output strides
// (HostOptions::delivery_strides: missing or 1, every step).
inline bool delivered(const std::vector<std::uint32_t>& strides, std::size_t output,
                      std::uint64_t step) {
  return output >= strides.size() || strides[output] <= 1 || step % strides[output] == 0;
}

// Writes a sample the publisher returned; throws naming the topic and step when DDS refuses.
void write_output(const NamedWriter& writer, void* sample, std::int64_t step);

}  // namespace maglev::runtime
