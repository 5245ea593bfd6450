#pragma once
// Maps model signals (maglev::Signal) to their generated IDL types and CDR bytes. The only
// place where model structs meet DDS types.

#include <cstdint>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>
#include <string_view>
#include <vector>

#include "maglev/core/signals.hpp"

namespace maglev::runtime {

struct Stamp {
  std::uint32_t run_id = 0;
  std::uint64_t step = 0;
  std::int64_t sim_time_ns = 0;
};

class SignalCodec {
 public:
  virtual ~SignalCodec() = default;
  virtual std::size_t signal_index() const = 0;
  virtual std::string_view idl_type_name() const = 0;  // e.g. "maglev::bogie::GapMeasurement"
  virtual std::string_view idl_file() const = 0;       // e.g. "maglev_bogie.idl"
  virtual eprosima::fastdds::dds::TypeSupport make_type_support() const = 0;
  // A default-constructed sample of the IDL type.
  virtual std::shared_ptr<void> make_sample() const = 0;
  virtual void encode(const Stamp& stamp, const Signal& value, void* sample) const = 0;
  virtual Stamp decode(const void* sample, Signal& value) const = 0;
  // CDR bytes with the 4-byte encapsulation header, exactly as the DataWriter sends them.
  virtual void serialize(const void* sample, std::vector<std::uint8_t>& bytes) const = 0;
  // The inverse, for samples read back from bytes (recordings, replay).
  virtual void deserialize(const std::uint8_t* bytes, std::size_t size, void* sample) const = 0;
};

const SignalCodec& codec_for(std::size_t signal_index);

template <class T>
const SignalCodec& codec_for() {
  return codec_for(kSignalIndex<T>);
}

}  // namespace maglev::runtime
