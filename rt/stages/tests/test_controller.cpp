#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "delayed_robot.hpp"
#include "mpos/rt/controller.hpp"

namespace mpos::rt {
namespace {

struct Outcome {
  int cycles_to_converge = -1;  // first cycle from which |Δr| stays below 0.01 mm
  double overshoot = 0.0;       // most negative Δr_X
};

Outcome run(const LoopParams& p, int delay) {
  DelayedRobot robot{delay, p.lag_s, p.cycle_s, {}, PoseVector::Zero()};
  Controller c;
  PoseVector error = PoseVector::Zero();
  error[0] = 1.0;
  PoseVector offset = PoseVector::Zero();
  Outcome r;
  for (int k = 0; k < 400; ++k) {
    const PoseVector dr = robot.measure(error);
    r.overshoot = std::min(r.overshoot, dr[0]);
    if (std::abs(dr[0]) < 0.01) {
      if (r.cycles_to_converge < 0) {
        r.cycles_to_converge = k;
      }
    } else {
      r.cycles_to_converge = -1;
    }
    offset += c.increment(dr, offset, p);
    robot.command(offset);
  }
  return r;
}

LoopParams params(ControllerKind kind) {
  LoopParams p;
  p.controller = kind;
  p.cycle_s = 0.012;
  p.delay_cycles = 3;
  p.lag_s = 0.016;
  p.max_speed_mm_s = 1000.0;  // no speed limit in the way of the dynamics
  return p;
}

TEST(Controller, ProportionalIsMinusKpTimesDeltaR) {
  LoopParams p = params(ControllerKind::kProportional);
  p.kp = 0.2;
  Controller c;
  PoseVector dr = PoseVector::Zero();
  dr[2] = 0.5;
  EXPECT_NEAR(c.increment(dr, PoseVector::Zero(), p)[2], -0.1, 1e-12);
}

TEST(Controller, PredictiveConvergesFasterThanThePaperPWithoutOvershoot) {
  const Outcome paper = run(params(ControllerKind::kProportional), 3);
  const Outcome predictive = run(params(ControllerKind::kPredictive), 3);
  ASSERT_GT(paper.cycles_to_converge, 0);
  ASSERT_GT(predictive.cycles_to_converge, 0);
  EXPECT_LT(predictive.cycles_to_converge, paper.cycles_to_converge);
  EXPECT_GT(predictive.overshoot, -0.01);
}

TEST(Controller, PredictiveStillConvergesWhenTheDelayIsMisjudged) {
  for (const int actual : {1, 2, 4, 5, 6}) {
    const Outcome r = run(params(ControllerKind::kPredictive), actual);
    EXPECT_GT(r.cycles_to_converge, 0) << "actual delay " << actual;
  }
}

TEST(Controller, SpeedLimitKeepsTheDirection) {
  LoopParams p = params(ControllerKind::kPredictive);
  p.max_speed_mm_s = 10.0;  // 0.12 mm per cycle
  PoseVector inc = PoseVector::Zero();
  inc[0] = -1.0;
  inc[1] = 0.5;
  const PoseVector out = limit_speed(inc, p);
  EXPECT_NEAR(out[0], -0.12, 1e-12);
  EXPECT_NEAR(out[1], 0.06, 1e-12);
}

// A part moving at `speed` mm/s along X from 0.5 mm off, tracked for 4 s: the mean |Δr_X| over
// the last second.
double tracking_lag(const LoopParams& p, double speed, bool feed_forward, Controller& c) {
  DelayedRobot robot{p.delay_cycles, p.lag_s, p.cycle_s, {}, PoseVector::Zero()};
  PoseVector offset = PoseVector::Zero();
  double sum = 0.0;
  int count = 0;
  const int cycles = static_cast<int>(4.0 / p.cycle_s);
  for (int k = 0; k < cycles; ++k) {
    PoseVector error = PoseVector::Zero();
    error[0] = -0.5 - speed * p.cycle_s * k;  // the target runs ahead: Δr = tool − target
    const PoseVector dr = robot.measure(error);
    if (k >= cycles - static_cast<int>(1.0 / p.cycle_s)) {
      sum += std::abs(dr[0]);
      ++count;
    }
    offset += c.increment(dr, offset, p, feed_forward);
    robot.command(offset);
  }
  return sum / count;
}

TEST(Controller, FeedsAConveyorsVelocityForward) {
  LoopParams p = params(ControllerKind::kPredictive);
  p.conveyor_mask = 1U << static_cast<unsigned>(Dof::X);
  for (const double speed : {1.0, 10.0, 100.0}) {
    Controller with;
    Controller without;
    const double fed = tracking_lag(p, speed, true, with);
    const double plain = tracking_lag(p, speed, false, without);
    // Without: about speed × (dead time + lag); with: nothing left of it.
    EXPECT_GT(plain, speed * 3 * p.cycle_s * 0.8) << speed;
    EXPECT_LT(fed, 1e-3 * std::max(1.0, speed / 10.0)) << speed << " mm/s: " << fed;
    EXPECT_NEAR(with.target_velocity()[0], speed, 1e-6 * speed) << speed;
    EXPECT_EQ(with.target_velocity()[1], 0.0);
  }
}

// Tracking at 100 mm/s, one answer misses its cycle (compute overran): the robot holds for a
// cycle and takes both increments with the next answer. Told what the robot held, the response
// model sees the hold; without, it takes the command as sent on time, the part seems to jump by
// a cycle's travel, and that is fed forward for a whole velocity window. Returns the worst
// |Δr_X| from ten cycles after the miss (the hold itself is the same either way) for a second.
double worst_after_a_missed_answer(bool tell_applied) {
  LoopParams p = params(ControllerKind::kPredictive);
  p.conveyor_mask = 1U << static_cast<unsigned>(Dof::X);
  DelayedRobot robot{p.delay_cycles, p.lag_s, p.cycle_s, {}, PoseVector::Zero()};
  Controller c;
  PoseVector offset = PoseVector::Zero();
  PoseVector held = PoseVector::Zero();  // what the robot took: the RSI books
  const int missed = 200;
  double worst = 0.0;
  for (int k = 0; k < missed + 84; ++k) {
    PoseVector error = PoseVector::Zero();
    error[0] = -0.5 - 100.0 * p.cycle_s * k;
    const PoseVector dr = robot.measure(error);
    if (k > missed + 10) {
      worst = std::max(worst, std::abs(dr[0]));
    }
    offset += c.increment(dr, offset, p, true, nullptr, tell_applied ? &held : nullptr);
    if (k != missed) {
      held = offset;  // the answer went out in time
    }
    robot.command(held);
  }
  return worst;
}

TEST(Controller, AMissedAnswerIsNotTakenForTheTargetJumping) {
  const double told = worst_after_a_missed_answer(true);
  const double untold = worst_after_a_missed_answer(false);
  EXPECT_LT(told, 0.6 * untold) << told << " vs " << untold;
}

TEST(Controller, FeedsForwardOnlyAlongTheConveyor) {
  LoopParams p = params(ControllerKind::kPredictive);
  p.conveyor_mask = 1U << static_cast<unsigned>(Dof::Y);  // the part moves along X: not fed
  Controller c;
  Controller plain;
  EXPECT_NEAR(tracking_lag(p, 10.0, true, c), tracking_lag(p, 10.0, false, plain), 1e-9);
  EXPECT_EQ(c.target_velocity()[0], 0.0);
}

// A part that stands, measured with noise, on a robot with 0.15 mm of play: the loop reverses
// within the play again and again while the tool does not follow. Without the play in the
// model that looks like a moving part, and feeding it forward keeps the tool wandering; with
// it, the tool stays as close as plain tracking keeps it.
TEST(Controller, ThePlayIsNotTakenForAMovingPart) {
  const auto rms_error = [](double modelled_play, bool feed_forward) {
    LoopParams p = params(ControllerKind::kPredictive);
    p.conveyor_mask = 1U << static_cast<unsigned>(Dof::X);
    p.backlash[0] = modelled_play;
    DelayedRobot robot{p.delay_cycles, p.lag_s, p.cycle_s, {}, PoseVector::Zero()};
    robot.play[0] = 0.15;
    Controller c;
    PoseVector offset = PoseVector::Zero();
    std::uint64_t lcg = 12345;
    double sum = 0.0;
    const int cycles = 3000;
    for (int k = 0; k < cycles; ++k) {
      lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
      const double noise = 0.01 * (static_cast<double>(lcg >> 11U) * 0x1.0p-53 - 0.5);
      PoseVector error = PoseVector::Zero();
      error[0] = 0.02;
      const PoseVector truth = robot.measure(error);
      PoseVector measured = truth;
      measured[0] += noise;
      offset += c.increment(measured, offset, p, feed_forward);
      robot.command(offset);
      if (k >= cycles / 2) {
        sum += truth[0] * truth[0];
      }
    }
    return std::sqrt(sum / (cycles / 2));
  };
  const double plain = rms_error(0.15, false);
  const double modelled = rms_error(0.15, true);
  const double unmodelled = rms_error(0.0, true);
  EXPECT_LT(modelled, 1.5 * plain + 1e-3) << modelled << " vs plain " << plain;
  EXPECT_GT(unmodelled, 1.5 * modelled) << unmodelled << " vs " << modelled;
}

}  // namespace
}  // namespace mpos::rt
