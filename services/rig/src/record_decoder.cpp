#include "maglev/rig/record_decoder.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace maglev::rig {

RecordDecoder::RecordDecoder(DecoderOptions options)
    : options_(options), record_size_(record_size(options.sensor_count)) {
  if (options_.sensor_count < 1 || options_.sensor_count > kMaxSensors)
    throw std::invalid_argument("rig decoder: sensor count must be 1..3, got " +
                                std::to_string(options_.sensor_count));
  if (options_.expected_increment_us == 0 ||
      2 * options_.tolerance_us >= options_.expected_increment_us)
    throw std::invalid_argument(
        "rig decoder: the timestamp tolerance must be below half the increment");
  if (options_.confirm_records < 2)
    throw std::invalid_argument("rig decoder: at least 2 records must confirm an alignment");
}

bool RecordDecoder::plausible(const std::uint8_t* record) const {
  const std::uint8_t* p = record + 4;
  for (std::size_t i = 0; i < 3 * options_.sensor_count; ++i, p += 4) {
    const float value = read_f32_le(p);
    if (!std::isfinite(value)) return false;
    const float magnitude = std::fabs(value);
    if (magnitude > options_.field_limit_mt) return false;
    if (magnitude != 0.0F && magnitude < options_.min_nonzero_field_mt) return false;
  }
  for (int i = 0; i < 4; ++i, p += 2) {
    const std::int16_t duty = read_i16_le(p);
    if (duty > options_.duty_limit || duty < -options_.duty_limit) return false;
  }
  return true;
}

bool RecordDecoder::linked(std::uint32_t earlier_us, std::uint32_t later_us) const {
  const std::uint32_t delta = later_us - earlier_us;  // modulo 2^32: the wrap is invisible
  const std::uint32_t increment = options_.expected_increment_us;
  const std::uint32_t samples = (delta + increment / 2) / increment;
  if (samples < 1 || samples > 1 + options_.max_skipped_samples) return false;
  const std::int64_t error =
      static_cast<std::int64_t>(delta) - static_cast<std::int64_t>(samples) * increment;
  return std::llabs(error) <= options_.tolerance_us;
}

RecordDecoder::Tail RecordDecoder::tail_at(std::size_t offset) const {
  const std::size_t next = offset + record_size_;
  if (buffer_.size() >= next + 4)
    return linked(read_u32_le(&buffer_[offset]), read_u32_le(&buffer_[next])) ? Tail::kConfirmed
                                                                              : Tail::kFailed;
  // The bytes so far end exactly after this record: the end of a transfer.
  if (buffer_.size() == next && options_.trust_transfer_boundaries) return Tail::kConfirmed;
  return Tail::kWait;
}

bool RecordDecoder::consecutive(std::uint32_t earlier_us, std::uint32_t later_us) const {
  const std::uint32_t delta = later_us - earlier_us;
  const std::uint32_t increment = options_.expected_increment_us;
  return delta + options_.tolerance_us >= increment && delta <= increment + options_.tolerance_us;
}

bool RecordDecoder::chain_at(std::size_t offset) const {
  // Exactly one sample apart: with skips allowed, a one-sensor stream read as three sensors
  // (two records per candidate, 400 µs apart) could chain.
  for (std::size_t i = 0; i < options_.confirm_records; ++i) {
    const std::size_t at = offset + i * record_size_;
    if (!plausible(&buffer_[at])) return false;
    if (i > 0 && !consecutive(read_u32_le(&buffer_[at - record_size_]), read_u32_le(&buffer_[at])))
      return false;
  }
  return true;
}

std::int64_t RecordDecoder::arrival_of(std::uint64_t stream_end) {
  // Chunks wholly before this record's end can be forgotten: records come in stream order.
  while (chunks_.size() > 1 && chunks_.front().first < stream_end) chunks_.pop_front();
  return chunks_.empty() ? 0 : chunks_.front().second;
}

void RecordDecoder::emit(std::size_t offset, bool resynchronised, const Handler& on_record) {
  DecodedRecord out;
  out.record = parse_record({&buffer_[offset], record_size_}, options_.sensor_count);
  out.arrival = arrival_of(buffer_start_ + offset + record_size_);
  out.resynchronised = resynchronised || !have_previous_;
  if (have_previous_) {
    out.gap_us = out.record.timestamp_us - previous_us_;
    // Backwards (a huge forward uint32 delta) or too far ahead: not the same timeline.
    out.discontinuity = out.gap_us < options_.expected_increment_us - options_.tolerance_us ||
                        out.gap_us > options_.max_gap_us;
    if (!out.discontinuity) {
      const std::uint32_t samples =
          (out.gap_us + options_.expected_increment_us / 2) / options_.expected_increment_us;
      if (samples > 1) stats_.skipped_samples += samples - 1;
    }
  }
  if (resynchronised && have_previous_) ++stats_.resyncs;
  have_previous_ = true;
  previous_us_ = out.record.timestamp_us;
  emitted_end_ = buffer_start_ + offset + record_size_;
  ++stats_.records;
  on_record(out);
}

void RecordDecoder::feed(std::span<const std::uint8_t> bytes, std::int64_t arrival,
                         const Handler& on_record) {
  if (bytes.empty()) return;
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  stats_.bytes += bytes.size();
  chunks_.emplace_back(buffer_start_ + buffer_.size(), arrival);
  for (;;) {
    if (locked_) {
      if (buffer_.size() < position_ + record_size_) break;
      const std::uint8_t* candidate = &buffer_[position_];
      if (!plausible(candidate) || !linked(previous_us_, read_u32_le(candidate))) {
        locked_ = false;  // search from this very record: after a stall it is fine
        continue;
      }
      const Tail tail = tail_at(position_);
      if (tail == Tail::kWait) break;
      if (tail == Tail::kFailed) {
        locked_ = false;
        continue;
      }
      emit(position_, false, on_record);
      position_ += record_size_;
      continue;
    }
    // Searching: the first offset where confirm_records records chain.
    const std::size_t needed = options_.confirm_records * record_size_;
    bool found = false;
    while (buffer_.size() >= position_ + needed) {
      if (chain_at(position_)) {
        found = true;
        break;
      }
      ++position_;
      ++stats_.bytes_discarded;
    }
    if (!found) break;
    // The chain's first record is emitted only when it starts exactly where the last emitted
    // record ended (a stall, a restart: nothing was skipped). Otherwise it is evidence only:
    // a candidate one byte before a record that lost its first byte carries that record's
    // content with a foreign low timestamp byte, and may still chain.
    const bool contiguous = have_previous_ && buffer_start_ + position_ == emitted_end_;
    if (!contiguous) {
      position_ += record_size_;
      stats_.bytes_discarded += record_size_;
    }
    emit(position_, true, on_record);
    position_ += record_size_;
    locked_ = true;
  }
  compact();
}

std::vector<DecodedRecord> RecordDecoder::feed(std::span<const std::uint8_t> bytes,
                                               std::int64_t arrival) {
  std::vector<DecodedRecord> out;
  feed(bytes, arrival, [&](const DecodedRecord& record) { out.push_back(record); });
  return out;
}

void RecordDecoder::compact() {
  // Keep the buffer short: drop what has been consumed once it is a good part of it.
  while (chunks_.size() > 1 && chunks_.front().first <= buffer_start_ + position_)
    chunks_.pop_front();
  if (position_ < 4096 && position_ * 2 < buffer_.size()) return;
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(position_));
  buffer_start_ += position_;
  position_ = 0;
}

void RecordDecoder::reset() {
  buffer_start_ += buffer_.size();
  buffer_.clear();
  position_ = 0;
  chunks_.clear();
  locked_ = false;
  emitted_end_ = std::numeric_limits<std::uint64_t>::max();  // bytes were lost in between
}

}  // namespace maglev::rig
