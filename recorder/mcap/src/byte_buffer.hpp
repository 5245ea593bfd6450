#pragma once
// Growable byte buffer for building records, with little-endian appends. Unlike
// std::vector<uint8_t> it never zero-fills what it is about to overwrite, and clear() keeps
// the capacity, so a reused buffer costs no allocation on the hot path.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string_view>

namespace maglev::mcap::detail {

static_assert(std::endian::native == std::endian::little,
              "records are serialized with memcpy of native integers");

template <class T>
inline void store_le(std::uint8_t* out, T value) noexcept {
  std::memcpy(out, &value, sizeof(T));
}

template <class T>
inline T load_le(const std::uint8_t* in) noexcept {
  T value;
  std::memcpy(&value, in, sizeof(T));
  return value;
}

class ByteBuffer {
 public:
  ByteBuffer() = default;
  explicit ByteBuffer(std::size_t capacity) { reserve(capacity); }

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  std::uint8_t* data() noexcept { return data_.get(); }
  const std::uint8_t* data() const noexcept { return data_.get(); }
  std::span<const std::uint8_t> span() const noexcept { return {data_.get(), size_}; }
  void clear() noexcept { size_ = 0; }

  void reserve(std::size_t capacity) {
    if (capacity <= capacity_) return;
    auto grown = std::make_unique_for_overwrite<std::uint8_t[]>(capacity);
    if (size_ != 0) std::memcpy(grown.get(), data_.get(), size_);
    data_ = std::move(grown);
    capacity_ = capacity;
  }

  // Sets the size, keeping existing bytes; new bytes are uninitialized.
  void resize(std::size_t size) {
    ensure_room(size > size_ ? size - size_ : 0);
    size_ = size;
  }

  // Makes room for `count` more bytes and returns where they go; the size grows by `count`.
  std::uint8_t* extend(std::size_t count) {
    ensure_room(count);
    std::uint8_t* const out = data_.get() + size_;
    size_ += count;
    return out;
  }

  void append(std::span<const std::uint8_t> bytes) {
    if (bytes.empty()) return;
    std::memcpy(extend(bytes.size()), bytes.data(), bytes.size());
  }
  void append(std::string_view text) {
    if (text.empty()) return;
    std::memcpy(extend(text.size()), text.data(), text.size());
  }
  void put_u8(std::uint8_t value) { *extend(1) = value; }
  void put_u16(std::uint16_t value) { store_le(extend(2), value); }
  void put_u32(std::uint32_t value) { store_le(extend(4), value); }
  void put_u64(std::uint64_t value) { store_le(extend(8), value); }
  // MCAP String: uint32 byte length, then the bytes.
  void put_string(std::string_view text) {
    put_u32(static_cast<std::uint32_t>(text.size()));
    append(text);
  }

  template <class T>
  void patch(std::size_t position, T value) noexcept {
    store_le(data_.get() + position, value);
  }

 private:
  void ensure_room(std::size_t count) {
    if (capacity_ - size_ >= count) return;
    reserve(std::max(capacity_ * 2, std::max<std::size_t>(size_ + count, 256)));
  }

  std::unique_ptr<std::uint8_t[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

inline std::span<const std::uint8_t> as_bytes(std::string_view text) noexcept {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

}  // namespace maglev::mcap::detail
