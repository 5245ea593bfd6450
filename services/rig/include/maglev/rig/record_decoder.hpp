#pragma once
// Finds the rig's records in its unframed byte stream and keeps their alignment.
//
// The stream has no framing and no checksum, so alignment is evidence, never assumed:
// * A candidate record is PLAUSIBLE when every field value is finite, within ±field_limit_mt
//   and either exactly 0 or at least min_nonzero_field_mt in magnitude (a random word passes
//   with p ≈ 0.1), and every duty is within ±4096 (p ≈ 1/8).
// * Two records are LINKED when the second timestamp is k·increment ± tolerance after the
//   first (uint32 arithmetic, so the wrap is invisible), 1 <= k <= 1 + max_skipped_samples.
// * A record is emitted only when it is plausible, linked to the record before it, and its END
//   is proven to be a record boundary: the next record's timestamp is linked to it, or (with
//   trust_transfer_boundaries) the bytes received so far end exactly there — USB delivers a
//   burst in one transfer, so the last record of a burst need not wait 1 ms for the next one.
// * When any of that fails, the decoder searches byte by byte for confirm_records plausible
//   records exactly one sample apart (exactly one: a one-sensor stream read as three sensors
//   puts two records in each candidate, 400 µs apart, which a link with skips would accept).
//   It resumes at the second of them — the first only proves where the second starts — or at
//   the first when that starts exactly where the last emitted record ended (after a stall or a
//   firmware restart nothing was skipped). A candidate found after skipped bytes may overlap
//   the record before: one byte early on a record that lost its first byte, it carries that
//   record's content under a foreign low timestamp byte, and still chains.
// So a fresh decoder's first record, and the record after each loss of alignment, are not
// emitted; a single corruption costs at most the records before, at and after it.
// A corrupted byte inside a field's mantissa that leaves the value plausible cannot be seen
// without a checksum (the record is then emitted, correctly aligned, with that value).

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "maglev/rig/protocol.hpp"

namespace maglev::rig {

struct DecoderOptions {
  std::size_t sensor_count = 3;
  std::uint32_t expected_increment_us = kSamplePeriodUs;
  std::uint32_t tolerance_us = 20;
  std::uint32_t max_skipped_samples = 4;  // a link may skip this many samples
  std::size_t confirm_records = 3;        // chain length that re-establishes alignment
  float field_limit_mt = 200.0F;          // the TLE493D reads ±160 mT
  float min_nonzero_field_mt = 1e-6F;
  std::int16_t duty_limit = kDutyFullScale;
  // A resynchronised record more than this after the last one (or before it) is a
  // discontinuity: the firmware restarted, or the stream was away for very long.
  std::uint32_t max_gap_us = 10'000'000;
  bool trust_transfer_boundaries = true;
};

struct DecodedRecord {
  RigRecord record;
  std::int64_t arrival = 0;     // the time given with the bytes that completed it
  std::uint32_t gap_us = 0;     // timestamp increment since the previous emitted record
  bool resynchronised = false;  // the first record after a loss of alignment (or the first)
  bool discontinuity = false;   // timestamps went backwards or jumped by more than max_gap_us
};

struct DecoderStats {
  std::uint64_t bytes = 0;            // fed
  std::uint64_t records = 0;          // emitted
  std::uint64_t resyncs = 0;          // alignment lost and found again (not counting the first)
  std::uint64_t bytes_discarded = 0;  // skipped while searching for alignment
  std::uint64_t skipped_samples = 0;  // timestamp gaps between emitted records, in samples
};

class RecordDecoder {
 public:
  using Handler = std::function<void(const DecodedRecord&)>;
  explicit RecordDecoder(DecoderOptions options);

  // Appends bytes that arrived at `arrival` (any monotonic unit the caller likes) and emits
  // every record that is now proven aligned, in stream order.
  void feed(std::span<const std::uint8_t> bytes, std::int64_t arrival, const Handler& on_record);
  std::vector<DecodedRecord> feed(std::span<const std::uint8_t> bytes, std::int64_t arrival);

  // Forgets buffered bytes and alignment (after the port's input was flushed).
  void reset();

  bool aligned() const { return locked_; }
  std::size_t record_bytes() const { return record_size_; }
  const DecoderStats& stats() const { return stats_; }
  const DecoderOptions& options() const { return options_; }

  // The checks themselves (public for the tests).
  bool plausible(const std::uint8_t* record) const;
  bool linked(std::uint32_t earlier_us, std::uint32_t later_us) const;
  bool consecutive(std::uint32_t earlier_us, std::uint32_t later_us) const;  // one sample apart

 private:
  enum class Tail { kConfirmed, kWait, kFailed };
  Tail tail_at(std::size_t offset) const;
  bool chain_at(std::size_t offset) const;
  void emit(std::size_t offset, bool resynchronised, const Handler& on_record);
  std::int64_t arrival_of(std::uint64_t stream_end);
  void compact();

  DecoderOptions options_;
  std::size_t record_size_;
  std::vector<std::uint8_t> buffer_;
  std::size_t position_ = 0;                                   // next unexamined byte in buffer_
  std::uint64_t buffer_start_ = 0;                             // stream offset of buffer_[0]
  std::deque<std::pair<std::uint64_t, std::int64_t>> chunks_;  // (stream end, arrival)
  bool locked_ = false;
  bool have_previous_ = false;
  std::uint32_t previous_us_ = 0;
  std::uint64_t emitted_end_ = 0;  // stream offset just after the last emitted record
  DecoderStats stats_;
};

}  // namespace maglev::rig
