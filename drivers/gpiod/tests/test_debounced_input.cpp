// The software debounce of the request line: what counts as a change, and when it changed.

#include <gtest/gtest.h>

#include "mpos/gpiod/debounced_input.hpp"

namespace mpos::gpiod {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(DebouncedInput, WithoutDebounceEveryEdgeCountsAtItsTimestamp) {
  DebouncedInput in;
  in.reset(false, 0);
  in.edge(true, 100);
  EXPECT_TRUE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 100);
  in.edge(false, 250);
  EXPECT_FALSE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 250);
}

TEST(DebouncedInput, AnEdgeRepeatingTheLevelIsNoChange) {
  DebouncedInput in;
  in.reset(false, 0);
  in.edge(true, 100);
  in.edge(true, 180);  // uAPI v1 can report two rising edges for a quick bounce
  EXPECT_EQ(in.level().changed_ns, 100);
}

TEST(DebouncedInput, APulseShorterThanTheDebounceIsNeverSeen) {
  DebouncedInput in(5 * kMs);
  in.reset(false, 0);
  in.edge(true, 1 * kMs);
  in.edge(false, 3 * kMs);
  in.settle(50 * kMs);
  EXPECT_FALSE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 0);
}

TEST(DebouncedInput, ALevelCountsOnceHeldAndFromTheEdgeThatBeganIt) {
  DebouncedInput in(5 * kMs);
  in.reset(false, 0);
  in.edge(true, 1 * kMs);
  in.settle(5 * kMs);  // held 4 ms
  EXPECT_FALSE(in.level().high);
  in.settle(6 * kMs);  // held 5 ms
  EXPECT_TRUE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 1 * kMs);
}

TEST(DebouncedInput, ALevelThatHeldLongEnoughCountsEvenWhenItEndedBeforeTheRead) {
  DebouncedInput in(5 * kMs);
  in.reset(false, 0);
  in.edge(true, 1 * kMs);
  in.edge(false, 20 * kMs);  // both edges drained in one read
  EXPECT_TRUE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 1 * kMs);
  in.settle(25 * kMs);
  EXPECT_FALSE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 20 * kMs);
}

TEST(DebouncedInput, BounceRestartsTheWait) {
  DebouncedInput in(5 * kMs);
  in.reset(false, 0);
  in.edge(true, 1 * kMs);
  in.edge(false, 2 * kMs);
  in.edge(true, 3 * kMs);
  in.settle(7 * kMs);  // high only since 3 ms
  EXPECT_FALSE(in.level().high);
  in.settle(8 * kMs);
  EXPECT_TRUE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 3 * kMs);
}

TEST(DebouncedInput, AResetToTheKnownLevelKeepsItsChangeTime) {
  DebouncedInput in(5 * kMs);
  in.reset(true, 100);
  in.reset(true, 900);  // a reopen that finds the same level
  EXPECT_EQ(in.level().changed_ns, 100);
  in.reset(false, 1000);  // taken at once: a level read from the wire is not a bounce
  EXPECT_FALSE(in.level().high);
  EXPECT_EQ(in.level().changed_ns, 1000);
}

}  // namespace
}  // namespace mpos::gpiod
