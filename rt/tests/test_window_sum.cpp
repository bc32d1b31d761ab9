#include <gtest/gtest.h>

#include "mpos/hal/pose.hpp"
#include "mpos/rt/window_sum.hpp"

namespace mpos::rt {
namespace {

PoseVector x(double v) {
  PoseVector p = PoseVector::Zero();
  p[0] = v;
  return p;
}

TEST(WindowSum, SumsWhatCameWithinTheSpanAndForgetsTheRest) {
  WindowSum<PoseVector, 8> w(1'000);
  w.add(x(1.0), 0);
  w.add(x(2.0), 500);
  w.forget_before(999);
  EXPECT_DOUBLE_EQ(w.sum()[0], 3.0);
  w.forget_before(1'000);  // the first is a whole span old
  EXPECT_DOUBLE_EQ(w.sum()[0], 2.0);
  w.forget_before(10'000);
  EXPECT_DOUBLE_EQ(w.sum()[0], 0.0);
  EXPECT_FALSE(w.full());
}

TEST(WindowSum, AFullRingSaysSoAndAddingDropsTheOldest) {
  WindowSum<PoseVector, 3> w(1'000'000);
  for (int i = 1; i <= 3; ++i) {
    w.add(x(i), i);
  }
  EXPECT_TRUE(w.full());
  EXPECT_DOUBLE_EQ(w.sum()[0], 6.0);
  w.add(x(10.0), 4);
  EXPECT_DOUBLE_EQ(w.sum()[0], 15.0);  // 2 + 3 + 10
  w.drop_oldest();
  EXPECT_DOUBLE_EQ(w.sum()[0], 13.0);
  EXPECT_FALSE(w.full());
}

}  // namespace
}  // namespace mpos::rt
