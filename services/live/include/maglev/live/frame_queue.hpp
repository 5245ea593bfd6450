#pragma once
// One client's outgoing data frames: bounded in count and bytes; when full, the oldest frame
// goes (and is counted), so a client that reads slowly or not at all costs bounded memory and
// never holds back the source. Not thread-safe: its owner locks.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace maglev::live {

class FrameQueue {
 public:
  FrameQueue(std::size_t max_frames, std::size_t max_bytes);

  // Appends `frame`, dropping the oldest frames until both bounds hold (a frame larger than
  // max_bytes on its own is dropped itself).
  void push(std::vector<std::uint8_t> frame);
  std::optional<std::vector<std::uint8_t>> pop();

  bool empty() const { return frames_.empty(); }
  std::size_t size() const { return frames_.size(); }
  std::size_t bytes() const { return bytes_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::size_t max_frames_;
  std::size_t max_bytes_;
  std::deque<std::vector<std::uint8_t>> frames_;
  std::size_t bytes_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace maglev::live
