#include "maglev/live/frame_queue.hpp"

#include <stdexcept>

namespace maglev::live {

FrameQueue::FrameQueue(std::size_t max_frames, std::size_t max_bytes)
    : max_frames_(max_frames), max_bytes_(max_bytes) {
  if (max_frames == 0 || max_bytes == 0)
    throw std::invalid_argument("a client queue needs room for at least one frame");
}

void FrameQueue::push(std::vector<std::uint8_t> frame) {
  if (frame.size() > max_bytes_) {
    ++dropped_;
    return;
  }
  while (!frames_.empty() &&
         (frames_.size() + 1 > max_frames_ || bytes_ + frame.size() > max_bytes_)) {
    bytes_ -= frames_.front().size();
    frames_.pop_front();
    ++dropped_;
  }
  bytes_ += frame.size();
  frames_.push_back(std::move(frame));
}

std::optional<std::vector<std::uint8_t>> FrameQueue::pop() {
  if (frames_.empty()) return std::nullopt;
  std::vector<std::uint8_t> frame = std::move(frames_.front());
  frames_.pop_front();
  bytes_ -= frame.size();
  return frame;
}

}  // namespace maglev::live
