#include "mpos/rt/one_side_approach.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "delayed_robot.hpp"
#include "mpos/rt/controller.hpp"

namespace mpos::rt {
namespace {

LoopParams approach_x_up(double overshoot) {
  LoopParams p;
  p.approach_side[0] = 1;
  p.approach_overshoot[0] = overshoot;
  return p;
}

TEST(OneSideApproach, WithoutASideItAimsAtTheTargetItself) {
  OneSideApproach a;
  const LoopParams p;
  for (const double x : {1.0, -1.0, 0.0}) {
    EXPECT_EQ(a.aim(along(Dof::X, x), p), PoseVector::Zero());
    EXPECT_FALSE(a.pending());
  }
  EXPECT_EQ(a.approaches(), 0);
}

TEST(OneSideApproach, AimsPastTheTargetOnTheFarSideThenAtTheTarget) {
  OneSideApproach a;
  const LoopParams p = approach_x_up(0.3);
  // The last motion is to go up (+X), so the tool first goes below its target by 0.3 mm, even
  // from a start below it: the last leg must not start wherever the part happened to be.
  EXPECT_DOUBLE_EQ(a.aim(along(Dof::X, -1.0), p)[0], -0.3);
  EXPECT_TRUE(a.pending());
  EXPECT_DOUBLE_EQ(a.aim(along(Dof::X, -1.0), p)[0],
                   -0.3);  // beyond it: the loop goes up to it first
  EXPECT_TRUE(a.pending());
  EXPECT_DOUBLE_EQ(a.aim(along(Dof::X, -0.2), p)[0], -0.3);  // not within a quarter of it yet
  EXPECT_TRUE(a.pending());
  EXPECT_DOUBLE_EQ(a.aim(along(Dof::X, -0.23), p)[0], 0.0);
  EXPECT_FALSE(a.pending());
  EXPECT_DOUBLE_EQ(a.aim(along(Dof::X, -0.1), p)[0], 0.0);
  EXPECT_EQ(a.approaches(), 1);
  a.reset();
  EXPECT_DOUBLE_EQ(a.aim(along(Dof::X, 0.0), p)[0], -0.3);  // a new positioning starts over
  EXPECT_EQ(a.approaches(), 1);
}

TEST(OneSideApproach, AnOvershootOnTheLastLegStartsAgainAtMostThreeTimes) {
  OneSideApproach a;
  const LoopParams p = approach_x_up(0.3);
  for (int round = 1; round <= OneSideApproach::kMaxApproaches; ++round) {
    a.aim(along(Dof::X, -1.0), p);
    a.aim(along(Dof::X, -0.3), p);  // the far point
    ASSERT_FALSE(a.pending()) << round;
    // Sensor noise a little past the target, below the tolerance on average: not an overshoot.
    for (int i = 0; i < 50; ++i) {
      a.aim(along(Dof::X, i % 2 == 0 ? 0.02 : -0.015), p);
    }
    ASSERT_FALSE(a.pending()) << round;
    // Past the target by 0.05 mm for a while: bringing it back would turn the play over.
    for (int i = 0; i < 50 && !a.pending(); ++i) {
      a.aim(along(Dof::X, 0.05), p);
    }
    EXPECT_EQ(a.pending(), round < OneSideApproach::kMaxApproaches) << round;
  }
  EXPECT_EQ(a.approaches(), OneSideApproach::kMaxApproaches);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(a.aim(along(Dof::X, 0.05), p), PoseVector::Zero());  // given up: converges as without
  }
}

struct Positioned {
  double truth_x = 0.0, truth_y = 0.0;    // tool − target when the loop stopped
  double loaded_x = 0.0, loaded_y = 0.0;  // the same under the process force
  bool last_leg_one_way = true;  // no command against the approach side after the far point
  int approaches = 0;
};

// A robot with 0.15 mm of play in X and Y, a part off by (ex, ey), the predictive controller;
// the process afterwards pushes the tool −X and +Y. With `one_side` the approach is +X, −Y: the
// last motion goes against that force.
Positioned position(double ex, double ey, bool one_side) {
  LoopParams p;
  p.controller = ControllerKind::kPredictive;
  p.max_speed_mm_s = 1000.0;
  if (one_side) {
    p.approach_side[0] = 1;
    p.approach_side[1] = -1;
    p.approach_overshoot[0] = 0.3;
    p.approach_overshoot[1] = 0.3;
  }
  DelayedRobot robot{p.delay_cycles, p.lag_s, p.cycle_s, {}, PoseVector::Zero()};
  robot.play[0] = 0.15;
  robot.play[1] = 0.15;
  PoseVector error = PoseVector::Zero();
  error[0] = ex;
  error[1] = ey;
  Controller c;
  OneSideApproach a;
  PoseVector offset = PoseVector::Zero();
  Positioned r;
  bool last_leg = false;
  for (int k = 0; k < 800; ++k) {
    const PoseVector dr = robot.measure(error);
    const PoseVector aim = a.aim(dr, p);
    last_leg = last_leg || !a.pending();
    const PoseVector inc = c.increment(dr - aim, offset, p);
    if (one_side && last_leg && (inc[0] < -1e-9 || inc[1] > 1e-9)) {
      r.last_leg_one_way = false;
    }
    offset += inc;
    robot.command(offset);
  }
  PoseVector push = PoseVector::Zero();
  push[0] = -1.0;
  push[1] = 1.0;
  const PoseVector truth = robot.measure(error);
  const PoseVector loaded = robot.loaded(push) + error;
  r.truth_x = truth[0];
  r.truth_y = truth[1];
  r.loaded_x = loaded[0];
  r.loaded_y = loaded[1];
  r.approaches = a.approaches();
  return r;
}

TEST(OneSideApproach, TheLastMotionTakesUpThePlayAgainstTheProcessForceFromAnyStart) {
  for (const double ex : {1.0, -1.0, 0.05}) {
    for (const double ey : {0.7, -0.4}) {
      const Positioned one = position(ex, ey, true);
      EXPECT_LT(std::abs(one.truth_x), 0.01) << ex << " " << ey;
      EXPECT_LT(std::abs(one.truth_y), 0.01) << ex << " " << ey;
      // Under the force the tool stays where positioning left it.
      EXPECT_LT(std::abs(one.loaded_x), 0.01) << ex << " " << ey;
      EXPECT_LT(std::abs(one.loaded_y), 0.01) << ex << " " << ey;
      EXPECT_TRUE(one.last_leg_one_way) << ex << " " << ey;
      EXPECT_EQ(one.approaches, 1) << ex << " " << ey;
    }
  }
  // Without it the loop places the tool just as well, but a part that made the last motion go
  // with the force (−X, +Y) leaves the tool on the other flank: the force moves it by the play.
  const Positioned plain = position(1.0, -0.4, false);
  EXPECT_LT(std::abs(plain.truth_x), 0.01);
  EXPECT_LT(std::abs(plain.truth_y), 0.01);
  EXPECT_NEAR(plain.loaded_x, -0.15, 0.02);
  EXPECT_NEAR(plain.loaded_y, 0.15, 0.02);
}

}  // namespace
}  // namespace mpos::rt
