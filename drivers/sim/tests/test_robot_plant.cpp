#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "mpos/sim/robot_plant.hpp"

namespace mpos::sim {
namespace {

// No mechanics and no repeatability error: the tool is exactly where the controller reports.
RobotPlantConfig ideal_arm() {
  RobotPlantConfig c;
  c.mechanics.backlash.setZero();
  c.mechanics.jitter_sigma.setZero();
  c.repeatability_mm = 0.0;
  c.repeatability_deg = 0.0;
  return c;
}

TEST(RobotPlant, StartsAtTheProgramPoseWithoutCorrection) {
  PoseVector program;
  program << 1000.0, 0.0, 800.0, 0.0, 0.0, 0.0;
  const RobotPlant plant(ideal_arm(), program, 1);
  EXPECT_EQ(plant.reported_pose(), program);
  EXPECT_EQ(plant.tool_pose(), program);
  EXPECT_EQ(plant.program_pose(), program);
}

TEST(RobotPlant, AStepInCorrectionActsAfterTheDelayAndReaches63PercentAfterTheLag) {
  RobotPlantConfig c = ideal_arm();
  c.delay_cycles = 2;
  c.lag_s = 0.016;
  RobotPlant plant(c, PoseVector::Zero(), 1);
  const double dt = 0.004;
  const PoseVector step = along(Dof::X, 1.0);
  plant.step(step, dt);  // call 0: the correction arrives
  EXPECT_EQ(plant.reported_pose()[0], 0.0);
  plant.step(step, dt);  // call 1: still in the dead time
  EXPECT_EQ(plant.reported_pose()[0], 0.0);
  plant.step(step, dt);  // call 2 = 0 + delay_cycles: starts to act
  EXPECT_NEAR(plant.reported_pose()[0], 1.0 - std::exp(-0.25), 1e-12);
  plant.step(step, dt);
  plant.step(step, dt);
  plant.step(step, dt);  // lag_s / dt = 4 acting cycles
  EXPECT_NEAR(plant.reported_pose()[0], 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_GT(plant.reported_pose()[0], 0.63);
  EXPECT_LT(plant.reported_pose()[0], 0.64);
  for (int i = 0; i < 100; ++i) {
    plant.step(step, dt);
  }
  EXPECT_NEAR(plant.reported_pose()[0], 1.0, 1e-9);
  EXPECT_EQ(plant.program_pose()[0], 0.0);  // <RSol> never includes the correction
  EXPECT_EQ(plant.reported_pose()[1], 0.0);
}

TEST(RobotPlant, TheDelayCountsCyclesAtA12msCycleToo) {
  RobotPlantConfig c = ideal_arm();
  c.delay_cycles = 1;
  c.lag_s = 0.016;
  RobotPlant plant(c, PoseVector::Zero(), 1);
  plant.step(along(Dof::X, 2.0), 0.012);
  EXPECT_EQ(plant.reported_pose()[0], 0.0);
  plant.step(along(Dof::X, 2.0), 0.012);
  EXPECT_NEAR(plant.reported_pose()[0], 2.0 * (1.0 - std::exp(-0.75)), 1e-12);
}

TEST(RobotPlant, NoDelayAndNoLagFollowAtOnce) {
  RobotPlantConfig c = ideal_arm();
  c.delay_cycles = 0;
  c.lag_s = 0.0;
  RobotPlant plant(c, PoseVector::Zero(), 1);
  PoseVector corr;
  corr << 0.1, -0.2, 0.3, 0.01, -0.02, 0.03;
  plant.step(corr, 0.004);
  EXPECT_EQ(plant.reported_pose(), corr);
  EXPECT_EQ(plant.tool_pose(), corr);
}

TEST(RobotPlant, ToolLagsTheReportedPoseByHalfTheBacklash) {
  RobotPlantConfig c = ideal_arm();
  c.delay_cycles = 0;
  c.lag_s = 0.0;
  c.mechanics.backlash[0] = 0.15;
  RobotPlant plant(c, PoseVector::Zero(), 1);
  plant.step(along(Dof::X, 1.0), 0.004);
  EXPECT_DOUBLE_EQ(plant.reported_pose()[0], 1.0);
  EXPECT_DOUBLE_EQ(plant.tool_pose()[0], 1.0 - 0.075);
}

TEST(RobotPlant, RepeatabilityIsBoundedAndRedrawnOnEveryMove) {
  RobotPlantConfig c = ideal_arm();
  c.repeatability_mm = 0.15;
  c.repeatability_deg = 0.005;
  PoseVector program;
  program << 1000.0, 0.0, 800.0, 0.0, 0.0, 0.0;
  RobotPlant plant(c, program, 7);
  PoseVector previous = plant.tool_pose() - program;
  PoseVector largest = PoseVector::Zero();
  PoseVector sum = PoseVector::Zero();
  const int moves = 400;
  for (int i = 0; i < moves; ++i) {
    plant.move_to(program);
    const PoseVector error = plant.tool_pose() - program;
    EXPECT_TRUE(error.isApprox(plant.repeatability_error(), 1e-9));
    for (Eigen::Index d = 0; d < 6; ++d) {
      EXPECT_LE(std::abs(error[d]), d < 3 ? 0.15 : 0.005) << d;
      EXPECT_NE(error[d], previous[d]) << "move " << i << " DOF " << d;
    }
    EXPECT_EQ(plant.reported_pose(), program);  // the controller believes it is there
    largest = largest.cwiseMax(error.cwiseAbs());
    sum += error;
    previous = error;
  }
  // Uniform over the whole band: the extremes are reached and the mean is near zero.
  EXPECT_GT(largest[0], 0.14);
  EXPECT_GT(largest[3], 0.0045);
  EXPECT_LT(std::abs(sum[0] / moves), 0.02);
}

TEST(RobotPlant, MoveToResetsTheCorrectionIncludingTheOneInTheDeadTime) {
  RobotPlantConfig c = ideal_arm();
  c.delay_cycles = 2;
  c.lag_s = 0.0;
  RobotPlant plant(c, PoseVector::Zero(), 1);
  for (int i = 0; i < 5; ++i) {
    plant.step(along(Dof::X, 3.0), 0.004);
  }
  EXPECT_DOUBLE_EQ(plant.reported_pose()[0], 3.0);
  plant.step(along(Dof::X, 5.0), 0.004);  // in the dead time when the program moves
  const PoseVector home = along(Dof::X, 10.0);
  plant.move_to(home);
  EXPECT_EQ(plant.reported_pose(), home);
  EXPECT_EQ(plant.applied_correction(), PoseVector::Zero());
  for (int i = 0; i < 5; ++i) {
    plant.step(PoseVector::Zero(), 0.004);
    EXPECT_EQ(plant.reported_pose(), home) << i;
  }
}

TEST(RobotPlant, IsReproducibleFromItsSeed) {
  const RobotPlantConfig c;  // the defaults: backlash, jitter, repeatability
  RobotPlant a(c, PoseVector::Zero(), 11);
  RobotPlant b(c, PoseVector::Zero(), 11);
  RobotPlant other(c, PoseVector::Zero(), 12);
  bool differs = false;
  for (int i = 0; i < 50; ++i) {
    const PoseVector corr = along(Dof::X, 0.01 * i);
    a.step(corr, 0.004);
    b.step(corr, 0.004);
    other.step(corr, 0.004);
    EXPECT_EQ(a.tool_pose(), b.tool_pose());
    differs = differs || a.tool_pose() != other.tool_pose();
  }
  a.move_to(PoseVector::Zero());
  b.move_to(PoseVector::Zero());
  EXPECT_EQ(a.tool_pose(), b.tool_pose());
  EXPECT_TRUE(differs);
}

TEST(RobotPlant, RefusesBadSettings) {
  RobotPlantConfig c;
  c.delay_cycles = -1;
  EXPECT_THROW(RobotPlant(c, PoseVector::Zero(), 1), std::invalid_argument);
  c = RobotPlantConfig{};
  c.lag_s = -0.001;
  EXPECT_THROW(RobotPlant(c, PoseVector::Zero(), 1), std::invalid_argument);
  c = RobotPlantConfig{};
  c.repeatability_mm = std::nan("");
  EXPECT_THROW(RobotPlant(c, PoseVector::Zero(), 1), std::invalid_argument);
  c = RobotPlantConfig{};
  c.mechanics.backlash[2] = -0.1;
  EXPECT_THROW(RobotPlant(c, PoseVector::Zero(), 1), std::invalid_argument);
  RobotPlant plant(RobotPlantConfig{}, PoseVector::Zero(), 1);
  EXPECT_THROW(plant.step(PoseVector::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(plant.step(along(Dof::X, std::nan("")), 0.004), std::invalid_argument);
}

}  // namespace
}  // namespace mpos::sim
