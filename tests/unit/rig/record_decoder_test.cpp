// The stream decoder against injected corruption: every emitted record must be one the rig
// sent, in order, and alignment must come back within a bounded number of records.
#include "maglev/rig/record_decoder.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "maglev/core/rng.hpp"
#include "rig_stream.hpp"

namespace maglev::rig {
namespace {

using testing::bytes_of;
using testing::make_records;

constexpr std::uint32_t kNearWrap = 0xFFFFFFFFu - 50 * kSamplePeriodUs;  // wraps 50 records in

DecoderOptions options_for(std::size_t sensors) {
  DecoderOptions options;
  options.sensor_count = sensors;
  return options;
}

// Feeds `stream` in bursts of 5 records (as USB delivers them) or in chunks of `chunk` bytes.
std::vector<DecodedRecord> decode(RecordDecoder& decoder, const std::vector<std::uint8_t>& stream,
                                  std::size_t chunk) {
  std::vector<DecodedRecord> out;
  std::int64_t t = 0;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - at);
    for (auto& r : decoder.feed({&stream[at], n}, ++t)) out.push_back(r);
  }
  return out;
}

TEST(RecordDecoder, CleanStreamOneAndThreeSensorsAcrossTheWrap) {
  for (const std::size_t sensors : {1U, 3U}) {
    const auto records = make_records(400, sensors, kNearWrap);
    const auto stream = bytes_of(records, 0, records.size());
    RecordDecoder decoder(options_for(sensors));
    const auto out = decode(decoder, stream, 5 * record_size(sensors));
    // The first record only proves where the second starts.
    ASSERT_EQ(out.size(), records.size() - 1) << sensors;
    for (std::size_t i = 0; i < out.size(); ++i) {
      ASSERT_EQ(out[i].record, records[i + 1]) << i;
      EXPECT_FALSE(out[i].discontinuity);
      EXPECT_EQ(out[i].resynchronised, i == 0);
      if (i > 0) {
        EXPECT_EQ(out[i].gap_us, kSamplePeriodUs);
      }
    }
    EXPECT_EQ(decoder.stats().resyncs, 0U);
    EXPECT_EQ(decoder.stats().bytes_discarded, record_size(sensors));
    EXPECT_TRUE(decoder.aligned());
  }
}

TEST(RecordDecoder, TheLastRecordOfABurstIsEmittedWithoutWaitingForTheNextBurst) {
  const auto records = make_records(10, 3, 1000);
  RecordDecoder decoder(options_for(3));
  EXPECT_EQ(decoder.feed(bytes_of(records, 0, 5), 1).size(), 4U);  // chain of 3, then the boundary
  EXPECT_EQ(decoder.feed(bytes_of(records, 5, 10), 2).size(), 5U);
}

TEST(RecordDecoder, StartingMidRecordItFindsTheFirstWholeRecordAndNothingBefore) {
  const auto records = make_records(30, 3, 5000);
  const auto stream = bytes_of(records, 0, records.size());
  for (std::size_t skip = 1; skip < record_size(3); ++skip) {
    RecordDecoder decoder(options_for(3));
    const std::vector<std::uint8_t> tail(stream.begin() + static_cast<std::ptrdiff_t>(skip),
                                         stream.end());
    const auto out = decode(decoder, tail, 240);
    ASSERT_EQ(out.size(), records.size() - 2) << skip;
    EXPECT_EQ(out.front().record, records[2]) << skip;
    EXPECT_EQ(decoder.stats().bytes_discarded, 2 * record_size(3) - skip);
  }
}

TEST(RecordDecoder, WithoutTrustedBoundariesEveryRecordWaitsForItsSuccessor) {
  DecoderOptions options = options_for(3);
  options.trust_transfer_boundaries = false;
  const auto records = make_records(10, 3, 1000);
  RecordDecoder decoder(options);
  EXPECT_EQ(decoder.feed(bytes_of(records, 0, 5), 1).size(), 3U);  // records 1–3; 4 waits
  EXPECT_EQ(decoder.feed(bytes_of(records, 5, 10), 2).size(), 5U);
}

TEST(RecordDecoder, ArrivalIsTheTimeOfTheBytesThatCompletedTheRecord) {
  const auto records = make_records(6, 1, 0);
  const auto stream = bytes_of(records, 0, 6);
  RecordDecoder decoder(options_for(1));
  // 3.5 records at t = 10, the rest at t = 20.
  auto first = decoder.feed({stream.data(), 84}, 10);
  auto second = decoder.feed({stream.data() + 84, stream.size() - 84}, 20);
  ASSERT_EQ(first.size() + second.size(), 5U);  // records 1–5
  std::vector<DecodedRecord> all = first;
  all.insert(all.end(), second.begin(), second.end());
  EXPECT_EQ(all[0].arrival, 10);
  EXPECT_EQ(all[1].arrival, 10);
  EXPECT_EQ(all[2].arrival, 20);  // record 3: its last byte came at 20
  EXPECT_EQ(all[4].arrival, 20);
}

TEST(RecordDecoder, SkippedSamplesStallsAndRestarts) {
  auto records = make_records(60, 3, 777);
  // The firmware skipped two samples (Δ = 600 µs): still linked, counted.
  for (std::size_t i = 20; i < records.size(); ++i) records[i].timestamp_us += 2 * kSamplePeriodUs;
  // A 50 ms stall (records lost while the host did not poll): resynchronised, not an error.
  for (std::size_t i = 40; i < records.size(); ++i) records[i].timestamp_us += 50'000;
  RecordDecoder decoder(options_for(3));
  const auto out = decode(decoder, bytes_of(records, 0, records.size()), 240);
  ASSERT_EQ(out.size(), records.size() - 1);  // out[i] is record i + 1
  EXPECT_EQ(out[19].gap_us, 3 * kSamplePeriodUs);
  EXPECT_FALSE(out[19].resynchronised);
  // After the stall nothing was skipped on the line: the first record is kept.
  EXPECT_TRUE(out[39].resynchronised);
  EXPECT_FALSE(out[39].discontinuity);
  EXPECT_EQ(out[39].gap_us, 50'200U);
  EXPECT_EQ(decoder.stats().resyncs, 1U);
  EXPECT_EQ(decoder.stats().skipped_samples, 2U + 250U);
  // The firmware restarted: its clock is back near 0. Aligned again, but flagged.
  auto restarted = make_records(10, 3, 100);
  const auto out2 = decode(decoder, bytes_of(restarted, 0, 10), 240);
  ASSERT_EQ(out2.size(), 10U);
  EXPECT_TRUE(out2[0].discontinuity);
}

// ---------------------------------------------------------------- injected corruption

enum class Kind { kDrop, kGarbage, kFlipTimestamp, kFlipField, kFlipDuty };

struct Corruption {
  std::size_t record;  // the record it hits (garbage: inserted before this record's byte `at`)
  Kind kind;
};

// A stream with one corruption every `spacing` records (never closer), each a byte drop
// (1–3 bytes), inserted garbage (1–8 bytes), or one detectable bit flip: a timestamp bit >= 5
// (>= 32 µs off the 200 µs grid ± 20), a float's exponent MSB (out of ±200 mT or below 1e-6),
// a duty's bit 14 (beyond ±4096).
std::vector<std::uint8_t> corrupted_stream(const std::vector<RigRecord>& records,
                                           std::size_t sensors, std::size_t spacing,
                                           std::uint64_t seed, std::vector<Corruption>& events,
                                           std::vector<std::size_t>& burst_ends) {
  Random random(seed);
  const std::size_t size = record_size(sensors);
  std::vector<std::uint8_t> out;
  std::size_t next_event =
      10 + static_cast<std::size_t>(random.uniform() * static_cast<double>(spacing));
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::vector<std::uint8_t> bytes;
    append_record(records[i], bytes);
    if (i == next_event) {
      const auto kind = static_cast<Kind>(static_cast<int>(random.uniform() * 5.0));
      events.push_back({i, kind});
      const auto pick = [&](std::size_t n) {
        return static_cast<std::size_t>(random.uniform() * static_cast<double>(n));
      };
      switch (kind) {
        case Kind::kDrop: {
          const std::size_t count = 1 + pick(3);
          const std::size_t at = pick(size - count + 1);
          bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                      bytes.begin() + static_cast<std::ptrdiff_t>(at + count));
          break;
        }
        case Kind::kGarbage: {
          const std::size_t count = 1 + pick(8);
          const std::size_t at = pick(size + 1);
          std::vector<std::uint8_t> garbage(count);
          for (auto& b : garbage) b = static_cast<std::uint8_t>(random.next_u64());
          bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), garbage.begin(),
                       garbage.end());
          break;
        }
        case Kind::kFlipTimestamp: {
          const std::size_t bit = 5 + pick(27);
          bytes[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
          break;
        }
        case Kind::kFlipField: {
          const std::size_t value = pick(3 * sensors);
          bytes[4 + 4 * value + 3] ^= 0x40;  // bit 30: the exponent's MSB
          break;
        }
        case Kind::kFlipDuty: {
          const std::size_t duty = pick(4);
          bytes[4 + 12 * sensors + 2 * duty + 1] ^= 0x40;  // bit 14
          break;
        }
      }
      next_event = i + spacing + pick(spacing);
    }
    out.insert(out.end(), bytes.begin(), bytes.end());
    if ((i + 1) % kRecordsPerBurst == 0) burst_ends.push_back(out.size());
  }
  burst_ends.push_back(out.size());
  return out;
}

struct SoakResult {
  std::size_t emitted = 0;
  std::size_t missing = 0;
  std::size_t events = 0;
};

// Feeds a corrupted stream burst by burst (or in `chunk`-byte pieces) and checks the promises.
SoakResult soak(std::size_t sensors, std::uint64_t seed, std::size_t chunk, bool trust_boundaries) {
  const auto records = make_records(20'000, sensors, kNearWrap, seed);
  std::vector<Corruption> events;
  std::vector<std::size_t> burst_ends;
  const auto stream = corrupted_stream(records, sensors, 12, seed + 100, events, burst_ends);
  DecoderOptions options = options_for(sensors);
  options.trust_transfer_boundaries = trust_boundaries;
  RecordDecoder decoder(options);
  std::vector<DecodedRecord> out;
  if (chunk == 0) {
    std::size_t from = 0;
    for (const std::size_t end : burst_ends) {
      for (auto& r : decoder.feed({stream.data() + from, end - from}, 0)) out.push_back(r);
      from = end;
    }
  } else {
    out = decode(decoder, stream, chunk);
  }
  // 1. Every emitted record is exactly one the rig sent, each once, in order.
  std::map<std::uint32_t, std::size_t> index_of;
  for (std::size_t i = 0; i < records.size(); ++i) index_of[records[i].timestamp_us] = i;
  std::vector<bool> seen(records.size(), false);
  std::size_t last = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto found = index_of.find(out[k].record.timestamp_us);
    EXPECT_NE(found, index_of.end())
        << "emitted a timestamp the rig never sent: " << out[k].record.timestamp_us << " after "
        << (k > 0 ? out[k - 1].record.timestamp_us : 0) << " gap " << out[k].gap_us << " resync "
        << out[k].resynchronised << " last index " << last << " events near: " << [&] {
             std::string text;
             for (const auto& e : events)
               if (e.record + 3 >= last && e.record <= last + 6)
                 text += std::to_string(e.record) + ":" + std::to_string(static_cast<int>(e.kind)) +
                         " ";
             return text;
           }();
    if (found == index_of.end()) continue;
    EXPECT_EQ(out[k].record, records[found->second])
        << "record " << found->second << " emitted with other bytes";
    EXPECT_TRUE(k == 0 || found->second > last) << "out of order at " << found->second;
    EXPECT_FALSE(out[k].discontinuity);
    last = found->second;
    seen[found->second] = true;
  }
  // 2. What is missing is the hit record, at most the one before it and the one after it (the
  //    evidence of the new alignment): every record from two after a corruption on is back.
  // The stream's first record; its last when it waits for a successor that never comes.
  std::set<std::size_t> allowed = {0};
  if (!trust_boundaries) allowed.insert(records.size() - 1);
  for (const auto& e : events) {
    allowed.insert(e.record);
    allowed.insert(e.record - 1);
    allowed.insert(e.record + 1);
  }
  SoakResult result;
  result.events = events.size();
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (seen[i]) continue;
    ++result.missing;
    EXPECT_TRUE(allowed.count(i) > 0) << "record " << i << " lost away from any corruption";
  }
  result.emitted = out.size();
  return result;
}

TEST(RecordDecoder, InjectedCorruptionThreeSensorsInBursts) {
  const SoakResult r = soak(3, 1, 0, true);
  EXPECT_GT(r.events, 1000U);
  EXPECT_LE(r.missing, 3 * r.events + 1);
  std::printf("3 sensors, bursts: %zu corruptions, %zu of 20000 records lost, %zu emitted\n",
              r.events, r.missing, r.emitted);
}

TEST(RecordDecoder, InjectedCorruptionOneSensorInBursts) {
  const SoakResult r = soak(1, 2, 0, true);
  EXPECT_GT(r.events, 1000U);
  EXPECT_LE(r.missing, 3 * r.events + 1);
  std::printf("1 sensor, bursts: %zu corruptions, %zu of 20000 records lost\n", r.events,
              r.missing);
}

TEST(RecordDecoder, InjectedCorruptionInArbitraryChunksWithoutTrustedBoundaries) {
  // A UART trickles bytes: transfer ends say nothing, so every record waits for its successor.
  for (const std::size_t chunk : {1U, 7U, 64U}) {
    const SoakResult three = soak(3, 10 + chunk, chunk, false);
    const SoakResult one = soak(1, 20 + chunk, chunk, false);
    EXPECT_LE(three.missing, 3 * three.events + 1);
    EXPECT_LE(one.missing, 3 * one.events + 1);
  }
}

TEST(RecordDecoder, AnUndetectableMantissaFlipKeepsAlignment) {
  // No checksum: a flipped mantissa bit leaves a plausible value, and the record goes out
  // with it — from the right position: every other record is exact.
  auto records = make_records(50, 3, 4242);
  auto stream = bytes_of(records, 0, 50);
  stream[20 * 48 + 4 + 1] ^= 0x01;  // record 20, first field value, a low mantissa bit
  RecordDecoder decoder(options_for(3));
  const auto out = decode(decoder, stream, 240);
  ASSERT_EQ(out.size(), 49U);
  for (std::size_t i = 1; i < 50; ++i) {
    const RigRecord& got = out[i - 1].record;
    if (i == 20) {
      EXPECT_NE(got, records[i]);
      EXPECT_EQ(got.timestamp_us, records[i].timestamp_us);
      EXPECT_NEAR(got.field_mt[0][0], records[i].field_mt[0][0], 1e-3);
    } else {
      EXPECT_EQ(got, records[i]) << i;
    }
  }
}

TEST(RecordDecoder, PureGarbageNeverYieldsARecord) {
  Random random(99);
  std::vector<std::uint8_t> garbage(1 << 20);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(random.next_u64());
  for (const std::size_t sensors : {1U, 3U}) {
    RecordDecoder decoder(options_for(sensors));
    EXPECT_TRUE(decode(decoder, garbage, 240).empty()) << sensors;
    EXPECT_FALSE(decoder.aligned());
  }
}

TEST(RecordDecoder, TheWrongSensorCountNeverAligns) {
  const auto three = make_records(500, 3, 1000);
  RecordDecoder as_one(options_for(1));
  EXPECT_TRUE(decode(as_one, bytes_of(three, 0, 500), 240).empty());
  // The hard case: zero duties (0.0 as floats) and a firmware up for hours (a timestamp read
  // as a float is then a plausible few mT): two one-sensor records look like one three-sensor
  // record, 400 µs from the next. Only "exactly one sample apart" keeps it from aligning.
  auto one = make_records(500, 1, 0x4000'0000u);
  for (auto& r : one) r.duties = {};
  RecordDecoder as_three(options_for(3));
  EXPECT_TRUE(decode(as_three, bytes_of(one, 0, 500), 120).empty());
}

}  // namespace
}  // namespace maglev::rig
