#include "maglev/recording/step_order.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace maglev::recording {
namespace {

struct Written {
  std::size_t topic;
  std::uint64_t step;
};

TEST(StepOrder, WritesByStepThenTopicWhateverTheArrivalOrder) {
  StepOrder order({1, 2}, 3);  // topic 0 every step, topic 1 every 2 steps
  std::vector<Written> written;
  const auto emit = [&](std::size_t t, std::uint64_t step, std::int64_t,
                        std::span<const std::uint8_t>, std::uint64_t) {
    written.push_back({t, step});
  };
  order.push(1, 0, 0, {1}, 0);
  order.drain(emit);
  EXPECT_TRUE(written.empty());  // topic 0 has nothing yet
  EXPECT_EQ(order.complete_through(), -1);
  order.push(0, 0, 0, {1}, 0);
  order.push(0, 1, 0, {1}, 0);
  order.drain(emit);
  EXPECT_EQ(order.complete_through(), 1);  // topic 1's step 0 covers steps 0..1
  order.push(0, 2, 0, {1}, 0);
  order.push(0, 3, 0, {1}, 0);
  order.push(1, 2, 0, {1}, 0);
  order.drain(emit);
  ASSERT_EQ(written.size(), 6u);
  const std::vector<std::pair<std::size_t, std::uint64_t>> expected = {{0, 0}, {1, 0}, {0, 1},
                                                                       {0, 2}, {1, 2}, {0, 3}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(written[i].topic, expected[i].first) << i;
    EXPECT_EQ(written[i].step, expected[i].second) << i;
  }
  EXPECT_EQ(order.complete_through(), 3);
  EXPECT_EQ(order.missed(), 0u);
}

TEST(StepOrder, CountsWhatNeverArrived) {
  StepOrder order({2}, 100);
  order.push(0, 0, 0, {}, 0);
  order.push(0, 8, 0, {}, 0);  // steps 2, 4, 6 missing
  EXPECT_EQ(order.missed(), 3u);
  EXPECT_THROW(order.push(0, 8, 0, {}, 0), std::runtime_error);  // out of order
}

// An observer's topic beside a real-time run is written as it comes and never holds the rest
// back: the run's recording is complete through its last step even once the observer left.
TEST(StepOrder, AFollowingTopicNeverHoldsTheOthersBack) {
  StepOrder order({1, 1}, 3);
  order.follow_only(1);
  std::vector<Written> written;
  const auto emit = [&](std::size_t t, std::uint64_t step, std::int64_t,
                        std::span<const std::uint8_t>, std::uint64_t) {
    written.push_back({t, step});
  };
  order.push(1, 0, 0, {1}, 0);
  order.push(0, 0, 0, {1}, 0);
  order.push(0, 1, 0, {1}, 0);
  order.drain(emit);
  EXPECT_EQ(order.complete_through(), 1);  // topic 1 has nothing of step 1: no matter
  order.push(1, 1, 0, {1}, 0);             // late: written at the next drain
  order.push(0, 2, 0, {1}, 0);
  order.push(0, 3, 0, {1}, 0);
  order.drain(emit);
  EXPECT_EQ(order.complete_through(), 3);  // the observer left after step 1
  ASSERT_EQ(written.size(), 6u);
  EXPECT_EQ(written[1].topic, 1u);
  EXPECT_EQ(written[3].topic, 1u);
  EXPECT_EQ(written[3].step, 1u);
}

}  // namespace
}  // namespace maglev::recording
