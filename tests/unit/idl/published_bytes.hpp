#pragma once
// The bytes a sample becomes on the wire, for the decoder tests: what PubSubType::serialize
// puts in the payload that DDS sends (and a recorder stores), and the same written big-endian
// by Fast CDR (as a big-endian host would publish).

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace maglev::idl::test {

using Bytes = std::vector<std::uint8_t>;

template <class PubSubType, class Data>
Bytes publish(Data& data) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&data)());
  EXPECT_TRUE(type.serialize(&data, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

template <class Data>
Bytes publish_big_endian(const Data& data) {
  std::vector<char> buffer(64 * 1024);
  eprosima::fastcdr::FastBuffer fast_buffer(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast_buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  data.serialize(cdr);
  return Bytes(buffer.begin(),
               buffer.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength()));
}

}  // namespace maglev::idl::test
