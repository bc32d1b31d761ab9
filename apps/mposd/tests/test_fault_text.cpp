#include <gtest/gtest.h>

#include "fault_text.hpp"

namespace mpos::daemon {
namespace {

TEST(FaultText, ACycleMismatchNamesBothPeriods) {
  EXPECT_EQ(fault_text(rt::FaultCode::kRobotLink,
                       static_cast<std::uint32_t>(rt::LinkFault::kCycleMismatch),
                       FaultContext{4'000'000, 12}),
            "robot_link: the robot's packets come every 4.0 ms, robot.cycle_ms is 12");
}

TEST(FaultText, ALinkWithoutDelayTellsWhatToConfigure) {
  const std::string t =
      fault_text(rt::FaultCode::kRobotLink, static_cast<std::uint32_t>(rt::LinkFault::kNoDelay),
                 FaultContext{});
  EXPECT_NE(t.find("DEF_Delay"), std::string::npos) << t;
}

TEST(FaultText, LimitsNameTheirDofAndUnobservableItsBlindDof) {
  EXPECT_EQ(fault_text(rt::FaultCode::kOffsetLimit, 2, FaultContext{}), "offset_limit (Z)");
  EXPECT_EQ(fault_text(rt::FaultCode::kUnobservable, 1, FaultContext{}),
            "unobservable: the remaining signals cannot see Y");
  EXPECT_EQ(fault_text(rt::FaultCode::kTimeout, 0, FaultContext{}), "timeout");
}

}  // namespace
}  // namespace mpos::daemon
