#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "mpos/rt/controller.hpp"

namespace mpos::rt {
namespace {

// A robot that answers a correction `delay` cycles late and through a first-order lag, and a
// part 1 mm off in X: Δr is where the robot is plus the part's error.
struct DelayedRobot {
  int delay;
  double lag_s;
  double cycle_s;
  std::deque<PoseVector> in_flight;
  PoseVector position = PoseVector::Zero();

  PoseVector measure(const PoseVector& error) const { return error + position; }
  void command(const PoseVector& offset) {
    in_flight.push_back(offset);
    const PoseVector arriving =
        static_cast<int>(in_flight.size()) > delay ? in_flight.front() : PoseVector::Zero().eval();
    if (static_cast<int>(in_flight.size()) > delay) {
      in_flight.pop_front();
    }
    position += (1.0 - std::exp(-cycle_s / lag_s)) * (arriving - position);
  }
};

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

}  // namespace
}  // namespace mpos::rt
