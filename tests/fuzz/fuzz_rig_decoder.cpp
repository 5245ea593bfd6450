// The rig's record decoder on an arbitrary byte stream cut into arbitrary chunks: every record
// it emits is plausible and, unless marked resynchronised, linked to the one before; its
// statistics add up; and without trust in transfer boundaries the chunking changes nothing.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <vector>

#include "fuzz_check.hpp"
#include "maglev/rig/protocol.hpp"
#include "maglev/rig/record_decoder.hpp"

namespace {

using maglev::rig::DecodedRecord;
using maglev::rig::RecordDecoder;

std::vector<DecodedRecord> decode_in_chunks(const maglev::rig::DecoderOptions& options,
                                            const std::vector<std::uint8_t>& stream,
                                            const std::vector<std::size_t>& cuts) {
  RecordDecoder decoder(options);
  std::vector<DecodedRecord> out;
  std::vector<std::uint8_t> record_bytes;
  std::size_t start = 0;
  std::int64_t arrival = 0;
  for (std::size_t i = 0; i <= cuts.size(); ++i) {
    const std::size_t end = i < cuts.size() ? cuts[i] : stream.size();
    decoder.feed({stream.data() + start, end - start}, ++arrival, [&](const DecodedRecord& record) {
      if (!out.empty() && !record.resynchronised) {
        MAGLEV_FUZZ_CHECK(
            decoder.linked(out.back().record.timestamp_us, record.record.timestamp_us),
            "an emitted record is not chained to the one before");
      }
      record_bytes.clear();
      maglev::rig::append_record(record.record, record_bytes);
      MAGLEV_FUZZ_CHECK(decoder.plausible(record_bytes.data()),
                        "an emitted record is not plausible");
      MAGLEV_FUZZ_CHECK(record.arrival >= 1 && record.arrival <= arrival,
                        "an emitted record arrived at a time never given");
      out.push_back(record);
    });
    start = end;
  }
  const auto& stats = decoder.stats();
  MAGLEV_FUZZ_CHECK(stats.records == out.size(), "stats.records != records emitted");
  MAGLEV_FUZZ_CHECK(stats.bytes == stream.size(), "stats.bytes != bytes fed");
  MAGLEV_FUZZ_CHECK(stats.bytes_discarded + stats.records * decoder.record_bytes() <= stream.size(),
                    "more bytes used and discarded than fed");
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider input(data, size);
  maglev::rig::DecoderOptions options;
  options.sensor_count = input.ConsumeIntegralInRange<std::size_t>(1, 3);
  options.confirm_records = input.ConsumeIntegralInRange<std::size_t>(2, 4);
  options.max_skipped_samples = input.ConsumeIntegralInRange<std::uint32_t>(0, 8);
  options.trust_transfer_boundaries = input.ConsumeBool();
  const std::size_t chunks = input.ConsumeIntegralInRange<std::size_t>(0, 64);
  std::vector<std::size_t> cut_points;
  for (std::size_t i = 0; i < chunks; ++i)
    cut_points.push_back(input.ConsumeIntegral<std::uint16_t>());
  const std::vector<std::uint8_t> stream = input.ConsumeRemainingBytes<std::uint8_t>();
  std::vector<std::size_t> cuts;
  for (const std::size_t cut : cut_points)
    cuts.push_back(stream.empty() ? 0 : cut % (stream.size() + 1));
  std::sort(cuts.begin(), cuts.end());

  const auto chunked = decode_in_chunks(options, stream, cuts);
  if (!options.trust_transfer_boundaries) {
    const auto whole = decode_in_chunks(options, stream, {});
    MAGLEV_FUZZ_CHECK(whole.size() == chunked.size(), "chunking changed the records emitted");
    for (std::size_t i = 0; i < whole.size(); ++i) {
      MAGLEV_FUZZ_CHECK(whole[i].record == chunked[i].record &&
                            whole[i].resynchronised == chunked[i].resynchronised,
                        "chunking changed a record");
    }
  }
  return 0;
}
