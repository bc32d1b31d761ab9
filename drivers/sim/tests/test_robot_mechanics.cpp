#include <gtest/gtest.h>

#include "mpos/sim/robot_mechanics.hpp"

namespace mpos::sim {
namespace {

MechanicsConfig quiet() {
  MechanicsConfig c;
  c.jitter_sigma.setZero();
  return c;
}

TEST(RobotMechanics, BacklashLagsByHalfThePlayAndShowsOnReversal) {
  RobotMechanics robot(quiet(), PoseVector::Zero(), 1);
  PoseVector cmd = PoseVector::Zero();
  EXPECT_DOUBLE_EQ(robot.step(cmd)[0], 0.0);  // starts in the middle of the play
  cmd[0] = 0.05;
  EXPECT_DOUBLE_EQ(robot.step(cmd)[0], 0.0);  // inside the play: the tool stays
  cmd[0] = 1.0;
  EXPECT_DOUBLE_EQ(robot.step(cmd)[0], 1.0 - 0.075);  // dragged along, half the play behind
  cmd[0] = 0.9;
  EXPECT_DOUBLE_EQ(robot.step(cmd)[0], 1.0 - 0.075);  // reversing: stays until the play is taken
  cmd[0] = 0.0;
  EXPECT_DOUBLE_EQ(robot.step(cmd)[0], 0.075);  // now lagging on the other side
  EXPECT_DOUBLE_EQ(robot.step(cmd)[1], 0.0);    // other DOFs untouched
}

// A force after positioning moves the tool across the play only when the last motion went
// with it: a tool that came up (+X) rests on the flank a downward force presses it against.
TEST(RobotMechanics, AProcessForceMovesTheToolOnlyWhenTheLastMotionWentItsWay) {
  PoseVector down = PoseVector::Zero();
  down[0] = -1.0;
  PoseVector cmd = PoseVector::Zero();
  RobotMechanics came_up(quiet(), PoseVector::Zero(), 1);
  cmd[0] = 1.0;
  came_up.step(cmd);
  EXPECT_DOUBLE_EQ(came_up.press(down, cmd)[0], 0.0);
  EXPECT_DOUBLE_EQ(came_up.step(cmd)[0], 1.0 - 0.075);  // and it stays there
  RobotMechanics came_down(quiet(), PoseVector::Zero(), 1);
  cmd[0] = -1.0;
  came_down.step(cmd);
  EXPECT_DOUBLE_EQ(came_down.press(down, cmd)[0], -0.15);  // the whole play
  EXPECT_DOUBLE_EQ(came_down.step(cmd)[0], -1.0 - 0.075);
  EXPECT_DOUBLE_EQ(came_down.step(cmd)[1], 0.0);  // a DOF without force: untouched
}

TEST(RobotMechanics, JitterIsSeededAndSmall) {
  RobotMechanics a(MechanicsConfig{}, PoseVector::Zero(), 42);
  RobotMechanics b(MechanicsConfig{}, PoseVector::Zero(), 42);
  double max_dev = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const PoseVector pa = a.step(PoseVector::Zero());
    EXPECT_EQ(pa, b.step(PoseVector::Zero()));
    max_dev = std::max(max_dev, pa.head<3>().cwiseAbs().maxCoeff());
  }
  EXPECT_GT(max_dev, 0.0);
  EXPECT_LT(max_dev, 0.02);  // 0.002 mm sigma: 10 sigma never happens
}

}  // namespace
}  // namespace mpos::sim
