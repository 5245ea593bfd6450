// A client's queue: bounded, drop-oldest, counted.
#include "maglev/live/frame_queue.hpp"

#include <gtest/gtest.h>

namespace maglev::live {
namespace {

std::vector<std::uint8_t> frame(std::uint8_t tag, std::size_t size) {
  return std::vector<std::uint8_t>(size, tag);
}

TEST(FrameQueue, DropsTheOldestWhenFullOfFrames) {
  FrameQueue queue(3, 1000);
  for (std::uint8_t i = 0; i < 5; ++i) queue.push(frame(i, 10));
  EXPECT_EQ(queue.size(), 3u);
  EXPECT_EQ(queue.dropped(), 2u);
  EXPECT_EQ(queue.pop()->front(), 2) << "the oldest two went";
  EXPECT_EQ(queue.pop()->front(), 3);
  EXPECT_EQ(queue.pop()->front(), 4);
  EXPECT_FALSE(queue.pop().has_value());
  EXPECT_EQ(queue.bytes(), 0u);
}

TEST(FrameQueue, DropsTheOldestWhenFullOfBytes) {
  FrameQueue queue(100, 25);
  queue.push(frame(1, 10));
  queue.push(frame(2, 10));
  queue.push(frame(3, 10));  // 30 > 25: frame 1 goes
  EXPECT_EQ(queue.size(), 2u);
  EXPECT_EQ(queue.bytes(), 20u);
  EXPECT_EQ(queue.dropped(), 1u);
  EXPECT_EQ(queue.pop()->front(), 2);
}

TEST(FrameQueue, AFrameLargerThanTheQueueIsDroppedItself) {
  FrameQueue queue(10, 25);
  queue.push(frame(1, 10));
  queue.push(frame(2, 30));
  EXPECT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue.dropped(), 1u);
  EXPECT_EQ(queue.pop()->front(), 1);
}

}  // namespace
}  // namespace maglev::live
