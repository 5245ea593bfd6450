#pragma once
// A DDS type that carries a sample as its serialized CDR bytes (with the encapsulation header),
// under the name of a real IDL type. The recorder reads with it — the bytes exactly as the
// writer serialized them — and replay writes with it — the exact recorded bytes. Readers and
// writers of the real type match it by name.

#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>
#include <vector>

#include "maglev/runtime/signal_codec.hpp"

namespace maglev::runtime {

struct RawSample {
  std::vector<std::uint8_t> bytes;
};

class RawCdrType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawCdrType(const std::string& type_name, std::uint32_t max_serialized_size);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// The raw type standing in for the IDL type `type_name` (one of the project's data types).
eprosima::fastdds::dds::TypeSupport raw_type_support(const std::string& type_name);

// The stamp every data sample begins with, read from its CDR bytes (little- or big-endian).
Stamp read_stamp(const std::vector<std::uint8_t>& cdr);

}  // namespace maglev::runtime
