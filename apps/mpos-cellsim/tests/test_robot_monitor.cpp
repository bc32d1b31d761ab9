#include <gtest/gtest.h>

#include "robot_monitor.hpp"

namespace mpos::cellsim {
namespace {

PoseVector x(double v) {
  PoseVector p = PoseVector::Zero();
  p[0] = v;
  return p;
}

MonitorLimits limits() {
  MonitorLimits l;
  l.step_mm = 0.5;
  l.speed_mm_s = 10.0;  // 0.04 mm per 4 ms cycle
  l.rate_mm_s = 1.0;
  l.offset_mm = 2.0;
  return l;
}

TEST(RobotMonitor, AStepAtEveryLimitIsNoViolation) {
  RobotMonitor m(limits(), 0.004);
  double held = 0.0;
  for (int i = 0; i < 25; ++i) {  // 25 × 0.04 = 1.0 mm in 100 ms: at the speed and rate limit
    m.taken(x(held), x(held + 0.04), 1000U + 4U * static_cast<std::uint64_t>(i), i * 4'000'000LL);
    held += 0.04;
  }
  EXPECT_EQ(m.report().total(), 0U);
  EXPECT_NEAR(m.report().worst_mm[static_cast<std::size_t>(Violation::kSpeed)], 10.0, 1e-9);
  EXPECT_NEAR(m.report().worst_mm[static_cast<std::size_t>(Violation::kRate)], 1.0, 1e-9);
}

TEST(RobotMonitor, CountsEachKindAndRemembersTheFirst) {
  RobotMonitor m(limits(), 0.004);
  m.taken(x(0.0), x(0.6), 1004, 0);  // step, speed
  EXPECT_EQ(m.report().count[static_cast<std::size_t>(Violation::kStep)], 1U);
  EXPECT_EQ(m.report().count[static_cast<std::size_t>(Violation::kSpeed)], 1U);
  EXPECT_EQ(m.report().first_ipoc, 1004U);
  EXPECT_EQ(m.report().first, Violation::kStep);
  m.taken(x(0.6), x(0.0), 1008, 4'000'000);  // and the rate: 1.2 mm within a second
  EXPECT_EQ(m.report().count[static_cast<std::size_t>(Violation::kRate)], 1U);
  RobotMonitor far(limits(), 0.004);
  for (int i = 0; i < 100; ++i) {
    far.taken(x(0.03 * i), x(0.03 * (i + 1)), 1000U + 4U * static_cast<std::uint64_t>(i),
              i * 400'000'000LL);
  }
  EXPECT_EQ(far.report().count[static_cast<std::size_t>(Violation::kRate)], 0U);    // slow enough
  EXPECT_GT(far.report().count[static_cast<std::size_t>(Violation::kOffset)], 0U);  // 3 mm > 2
}

TEST(RobotMonitor, AZeroLimitIsNotChecked) {
  RobotMonitor m(MonitorLimits{}, 0.004);
  m.taken(x(0.0), x(50.0), 1, 0);
  EXPECT_EQ(m.report().total(), 0U);
  EXPECT_DOUBLE_EQ(m.report().worst_mm[static_cast<std::size_t>(Violation::kOffset)], 50.0);
}

}  // namespace
}  // namespace mpos::cellsim
