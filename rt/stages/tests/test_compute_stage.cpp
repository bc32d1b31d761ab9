#include <gtest/gtest.h>

#include "mpos/rt/compute_stage.hpp"

namespace mpos::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A model with J = identity on X, Y, Z from signals 0, 1, 2, s0 = (10, 20, 30).
ActiveModel xyz_model() {
  ActiveModel m;
  m.version = 1;
  m.signals = 3;
  m.dofs = 3;
  for (std::uint8_t i = 0; i < 3; ++i) {
    m.frame_index[i] = i;
    m.dof[i] = static_cast<Dof>(i);
    m.jacobian(i, i) = 1.0;
  }
  m.s0.head<3>() << 10.0, 20.0, 30.0;
  m.params.controller = ControllerKind::kProportional;  // the paper's law: easy to predict
  return m;
}

SignalFrame frame(double s1, double s2, double s3) {
  SignalFrame f;
  f.sequence = 1;
  f.count = 3;
  f.values.head<3>() << s1, s2, s3;
  return f;
}

// Steps with a frame stamped at `now`, as the acquisition stage stamps them.
SignalFrame timed(SignalFrame f, std::int64_t now) {
  f.timestamp_ns = now;
  return f;
}

// One cycle, after a packet from a robot that took every answer so far.
const CorrectionCommand& step_at(ComputeStage& c, const ActiveModel& m, SignalFrame f,
                                 std::int64_t now) {
  f.timestamp_ns = now;
  RobotInput in;
  in.has_pose = true;
  c.robot_input(in, RobotLinkState{c.last().offset, LinkFault::kNone, true});
  return c.step(m, f, now);
}

TEST(ComputeStage, IdleComputesDeltaRButCommandsNothing) {
  ComputeStage c;
  const auto& cmd = step_at(c, xyz_model(), frame(11.0, 20.0, 30.0), 0);
  EXPECT_EQ(cmd.state, LoopState::kIdle);
  EXPECT_DOUBLE_EQ(cmd.delta_r[0], 1.0);
  EXPECT_EQ(cmd.offset, PoseVector::Zero());
}

TEST(ComputeStage, TrackingIntegratesMinusKpTimesDeltaR) {
  ComputeStage c;
  ActiveModel m = xyz_model();
  m.params.kp = 0.2;
  c.request(LoopRequest::kTrack);
  const auto& a = step_at(c, m, frame(10.5, 19.8, 30.0), 0);  // Δs = (0.5, −0.2, 0)
  EXPECT_EQ(a.state, LoopState::kTracking);
  EXPECT_NEAR(a.offset[0], -0.1, 1e-12);
  EXPECT_NEAR(a.offset[1], 0.04, 1e-12);
  const auto& b = step_at(c, m, frame(10.5, 19.8, 30.0), 12 * kMs);
  EXPECT_NEAR(b.offset[0], -0.2, 1e-12);  // the increment is added once per cycle
}

TEST(ComputeStage, UsesTheTransposeOfJ) {
  ActiveModel m = xyz_model();
  m.jacobian.setZero();
  m.jacobian(0, 1) = 2.0;  // signal 0 → Y with weight 2: Δr_Y = J(0,1)·Δs_0
  m.params.kp = 0.5;
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  const auto& cmd = step_at(c, m, frame(10.1, 20.0, 30.0), 0);
  EXPECT_NEAR(cmd.delta_r[1], 0.2, 1e-12);
  EXPECT_NEAR(cmd.offset[1], -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(cmd.offset[0], 0.0);
}

TEST(ComputeStage, ControllerNeverExceedsItsSpeed) {
  LoopParams p;
  p.kp = 1.0;
  p.cycle_s = 0.012;
  p.max_speed_mm_s = 10.0;  // 0.12 mm per cycle
  PoseVector dr = PoseVector::Zero();
  dr[0] = 3.0;
  dr[1] = -1.5;
  const PoseVector inc = controller_increment(dr, p);
  EXPECT_NEAR(inc[0], -0.12, 1e-12);
  EXPECT_NEAR(inc[1], 0.06, 1e-12);  // scaled with X: the direction is kept
}

TEST(ComputeStage, PositioningStopsAfterTheHoldTime) {
  ActiveModel m = xyz_model();
  m.params.tolerance_mm = 0.01;
  m.params.hold_s = 0.12;
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  EXPECT_EQ(step_at(c, m, frame(10.5, 20.0, 30.0), 0).state, LoopState::kPositioning);
  // Within tolerance from t = 12 ms; done once 120 ms have passed inside it.
  std::int64_t t = 12 * kMs;
  for (; t < 12 * kMs + 120 * kMs; t += 12 * kMs) {
    EXPECT_EQ(step_at(c, m, frame(10.005, 20.0, 30.0), t).state, LoopState::kPositioning) << t;
  }
  EXPECT_EQ(step_at(c, m, frame(10.005, 20.0, 30.0), t).state, LoopState::kDone);
}

// With a one-side approach on X (last motion +X, 0.3 mm past), a part already within tolerance
// is not done at once: the tool goes below the target first and comes up to it.
TEST(ComputeStage, AOneSideApproachVisitsItsFarPointBeforeItIsDone) {
  ActiveModel m = xyz_model();
  m.params.approach_side[0] = 1;
  m.params.approach_overshoot[0] = 0.3;
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  double lowest = 0.0;
  double lowest_then_highest = -1.0;  // the offset's rise after its lowest point
  std::int64_t t = 0;
  // The tool follows the offset at once; the part is 0.004 mm off, within tolerance.
  for (int i = 0; i < 400 && c.last().state != LoopState::kDone; ++i, t += 12 * kMs) {
    const double x = c.last().offset[0];
    if (x < lowest) {
      lowest = x;
      lowest_then_highest = x;
    }
    lowest_then_highest = std::max(lowest_then_highest, x);
    EXPECT_GE(x, lowest_then_highest - 1e-12) << "the last leg went back down at " << i;
    step_at(c, m, frame(10.004 + x, 20.0, 30.0), t);
    ASSERT_NE(c.last().state, LoopState::kFault);
  }
  EXPECT_EQ(c.last().state, LoopState::kDone);
  EXPECT_LT(lowest, -0.004 - 0.75 * 0.3);
  EXPECT_NEAR(c.last().offset[0], -0.004, 0.01);
  EXPECT_EQ(c.last().approaches, 1);
}

// Tracking with a conveyor encoder (slot 3, mm along X) moving at 100 mm/s: its velocity is fed
// forward although Δr shows nothing yet; told not to use it, the loop sees a part that stands.
TEST(ComputeStage, TrackingFeedsAConveyorEncodersVelocityForward) {
  const auto offset_after = [](bool use_encoder) {
    ActiveModel m = xyz_model();
    m.params.controller = ControllerKind::kPredictive;
    m.params.conveyor_mask = 1U;
    m.params.encoder_slot = 3;
    m.params.encoder_direction[0] = 1.0;
    m.params.max_speed_mm_s = 200.0;
    m.params.max_step_mm = 5.0;
    m.params.max_rate_mm_s = 300.0;
    m.params.max_offset_mm = 100.0;
    ComputeStage c;
    ControlRequest track;
    track.kind = LoopRequest::kTrack;
    track.use_encoder = use_encoder;
    c.request(track);
    SignalFrame f = frame(10.0, 20.0, 30.0);
    f.count = 4;
    std::int64_t t = 0;
    for (int k = 0; k < 20; ++k, t += 12 * kMs) {
      f.values[3] = 1.2 * k;
      f.sample_ns[3] = t;
      step_at(c, m, f, t);
      EXPECT_EQ(c.last().state, LoopState::kTracking) << k;
    }
    return c.last().offset[0];
  };
  // From the eighth reading on: 1.2 mm a cycle and the look-ahead on top.
  EXPECT_GT(offset_after(true), 12 * 1.2);
  EXPECT_EQ(offset_after(false), 0.0);
}

TEST(ComputeStage, AMotionSweepingThroughZeroDoesNotStopItThoughItsMeanIsZero) {
  ActiveModel m = xyz_model();
  m.params.kp = 1e-6;  // Δr is what the frames say
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  for (int k = 0; k <= 10; ++k) {
    const double dr = 0.2 - 0.04 * k;  // +0.2 … −0.2 mm: mean 0 over the hold time
    EXPECT_EQ(step_at(c, m, frame(10.0 + dr, 20.0, 30.0), k * 12 * kMs).state,
              LoopState::kPositioning)
        << k;
  }
}

TEST(ComputeStage, NoiseAroundZeroWithinTheBandStops) {
  ActiveModel m = xyz_model();
  m.params.kp = 1e-6;
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  LoopState s = LoopState::kPositioning;
  for (int k = 0; k <= 10; ++k) {
    s = step_at(c, m, frame(10.0 + (k % 2 == 0 ? 0.02 : -0.02), 20.0, 30.0), k * 12 * kMs).state;
  }
  EXPECT_EQ(s, LoopState::kDone);  // single samples at 2× the tolerance, the mean within it
}

TEST(ComputeStage, AZeroCrossingDoesNotStopIt) {
  ActiveModel m = xyz_model();
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  step_at(c, m, frame(10.0, 20.0, 30.0), 0);         // inside
  step_at(c, m, frame(10.5, 20.0, 30.0), 60 * kMs);  // out again: the hold restarts
  EXPECT_EQ(step_at(c, m, frame(10.0, 20.0, 30.0), 130 * kMs).state, LoopState::kPositioning);
}

TEST(ComputeStage, ALostSignalWithoutADropModelStopsAndNamesTheBlindDof) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  ActiveModel m = xyz_model();
  m.without[1].blind_dof = Dof::Y;  // as solved: without signal 1 nothing sees Y
  step_at(c, m, frame(10.0, 20.0, 30.0), 0);
  SignalFrame f = frame(10.0, 20.0, 30.0);
  f.state[1] = SignalState::kTimeout;
  const auto& cmd = step_at(c, m, f, 12 * kMs);
  EXPECT_EQ(cmd.state, LoopState::kFault);
  EXPECT_EQ(cmd.fault, FaultCode::kUnobservable);
  EXPECT_EQ(cmd.fault_detail, static_cast<std::uint8_t>(Dof::Y));
  EXPECT_EQ(cmd.invalid_mask, 0b010U);
  EXPECT_EQ(cmd.offset, PoseVector::Zero());
}

TEST(ComputeStage, AMotionWaitsForItsSignalsAtTheStartThenFaults) {
  ComputeStage c;
  ActiveModel m = xyz_model();
  m.params.mask_wait_s = 0.1;
  c.request(LoopRequest::kPosition);
  SignalFrame stale = frame(10.5, 20.0, 30.0);
  stale.state[0] = SignalState::kTimeout;  // RSI was off: the robot's tags are old
  EXPECT_EQ(step_at(c, m, stale, 0).state, LoopState::kPositioning);
  EXPECT_EQ(step_at(c, m, stale, 96 * kMs).state, LoopState::kPositioning);
  EXPECT_EQ(c.last().offset, PoseVector::Zero());
  EXPECT_EQ(step_at(c, m, stale, 120 * kMs).fault, FaultCode::kUnobservable);
  c.request(LoopRequest::kPosition);
  step_at(c, m, stale, 200 * kMs);
  const auto& cmd = step_at(c, m, frame(10.5, 20.0, 30.0), 212 * kMs);  // the tags came back
  EXPECT_EQ(cmd.state, LoopState::kPositioning);
  EXPECT_NE(cmd.offset, PoseVector::Zero());
}

// Four signals for X: 0 and 3 both see it; losing 3 switches to the J solved without it.
ActiveModel redundant_model() {
  ActiveModel m = xyz_model();
  m.signals = 4;
  m.frame_index[3] = 3;
  m.s0[3] = 40.0;
  m.jacobian(0, 0) = 0.5;
  m.jacobian(3, 0) = 0.5;
  ModelVariant& without3 = m.without[3];
  without3.observable = true;
  without3.jacobian = m.jacobian;
  without3.jacobian(0, 0) = 1.0;
  without3.jacobian(3, 0) = 0.0;
  return m;
}

SignalFrame frame4(double s0, double s3) {
  SignalFrame f = frame(s0, 20.0, 30.0);
  f.count = 4;
  f.values[3] = s3;
  return f;
}

TEST(ComputeStage, ALostSignalSwitchesToItsDropModelInTheSameCycle) {
  ComputeStage c;
  ActiveModel m = redundant_model();
  c.request(LoopRequest::kTrack);
  const auto& a = step_at(c, m, frame4(10.2, 40.4), 0);
  EXPECT_EQ(a.model_variant, kFullModelVariant);
  EXPECT_NEAR(a.delta_r[0], 0.5 * 0.2 + 0.5 * 0.4, 1e-12);
  SignalFrame f = frame4(10.2, std::nan(""));
  f.state[3] = SignalState::kNotFinite;
  const auto& b = step_at(c, m, f, 12 * kMs);
  EXPECT_EQ(b.state, LoopState::kTracking);
  EXPECT_EQ(b.model_variant, 1 + 3);
  EXPECT_NEAR(b.delta_r[0], 0.2, 1e-12);  // signal 0 alone, with weight 1, and no NaN
  const auto& back = step_at(c, m, frame4(10.2, 40.4), 24 * kMs);
  EXPECT_EQ(back.model_variant, kFullModelVariant);  // recovered: back to the full model
}

TEST(ComputeStage, TwoLostSignalsHoldUntilTheirMaskIsSolvedThenGoOn) {
  ComputeStage c;
  ActiveModel m = redundant_model();
  m.params.mask_wait_s = 0.5;
  c.request(LoopRequest::kTrack);
  step_at(c, m, frame4(10.0, 40.0), 0);
  SignalFrame f = frame4(10.2, std::nan(""));
  f.state[3] = SignalState::kNotFinite;
  f.state[2] = SignalState::kTimeout;
  const auto& held = step_at(c, m, f, 12 * kMs);
  EXPECT_EQ(held.state, LoopState::kTracking);
  EXPECT_EQ(held.model_variant, kNoModelVariant);
  EXPECT_EQ(held.offset, PoseVector::Zero());
  m.mask = 0b1100U;
  m.mask_variant.observable = true;
  m.mask_variant.jacobian(0, 0) = 1.0;
  m.mask_variant.jacobian(1, 1) = 1.0;
  const auto& moving = step_at(c, m, f, 100 * kMs);
  EXPECT_EQ(moving.model_variant, kMaskModelVariant);
  EXPECT_NEAR(moving.offset[0], -0.2 * m.params.kp, 1e-12);
}

// Issue 12 (the demo, 4 ms): signal 3 was dead before the motion began; signal 0 is lost during
// its first half second. The fault came when the start's wait for signals ran out, 48 cycles
// after the re-solve had shown X blind. Now it comes in the cycle the re-solve is swapped in.
TEST(ComputeStage, ALossThatLeavesADofBlindFaultsWhenItsReSolveArrivesEvenAtAMotionsStart) {
  ComputeStage c;
  ActiveModel m = redundant_model();
  m.params.mask_wait_s = 0.5;
  c.request(LoopRequest::kPosition);
  SignalFrame dead3 = frame4(10.2, 40.0);
  dead3.state[3] = SignalState::kTimeout;
  step_at(c, m, dead3, 0);
  SignalFrame both = dead3;
  both.state[0] = SignalState::kNotFinite;
  const auto& held = step_at(c, m, both, 40 * kMs);
  EXPECT_EQ(held.state, LoopState::kPositioning);  // no J for the two yet: held
  EXPECT_EQ(held.model_variant, kNoModelVariant);
  m.mask = 0b1001U;  // the non-RT side's re-solve: nothing left sees X
  m.mask_variant.observable = false;
  m.mask_variant.blind_dof = Dof::X;
  const auto& cmd = step_at(c, m, both, 44 * kMs);
  EXPECT_EQ(cmd.state, LoopState::kFault);
  EXPECT_EQ(cmd.fault, FaultCode::kUnobservable);
  EXPECT_EQ(cmd.fault_detail, static_cast<std::uint8_t>(Dof::X));
}

TEST(ComputeStage, AnUnsolvedMaskFaultsAfterTheWait) {
  ComputeStage c;
  ActiveModel m = redundant_model();
  m.params.mask_wait_s = 0.05;
  c.request(LoopRequest::kTrack);
  step_at(c, m, frame4(10.0, 40.0), 0);
  SignalFrame f = frame4(10.2, 40.0);
  f.state[3] = SignalState::kTimeout;
  f.state[2] = SignalState::kTimeout;
  step_at(c, m, f, 12 * kMs);
  const auto& cmd = step_at(c, m, f, 72 * kMs);
  EXPECT_EQ(cmd.fault, FaultCode::kSignalInvalid);
  EXPECT_EQ(cmd.fault_detail, 2);  // the first lost signal, as a frame index
}

TEST(ComputeStage, WaitsForTheFirstFrameAndFaultsOnAStaleOne) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  EXPECT_EQ(c.step(xyz_model(), SignalFrame{}, 0).state, LoopState::kTracking);
  SignalFrame old = frame(10.0, 20.0, 30.0);
  old.timestamp_ns = 0;
  const auto& cmd = c.step(xyz_model(), old, 500 * kMs);
  EXPECT_EQ(cmd.fault, FaultCode::kSignalInvalid);
  EXPECT_EQ(cmd.fault_detail, kStaleFrameDetail);
}

TEST(ComputeStage, NoModelFaults) {
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  EXPECT_EQ(step_at(c, ActiveModel{}, frame(1, 2, 3), 0).fault, FaultCode::kNoModel);
}

TEST(ComputeStage, StepLimitFaultsInsteadOfClamping) {
  ActiveModel m = xyz_model();
  m.params.kp = 1.0;
  m.params.max_speed_mm_s = 100.0;  // a controller that would command 1.2 mm per cycle
  m.params.max_step_mm = 0.5;
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  const auto& cmd = step_at(c, m, frame(13.0, 20.0, 30.0), 0);
  EXPECT_EQ(cmd.fault, FaultCode::kStepLimit);
  EXPECT_EQ(cmd.fault_detail, 0);
  EXPECT_EQ(cmd.offset, PoseVector::Zero());  // nothing of the wild step was kept
}

TEST(ComputeStage, OffsetLimitFaults) {
  ActiveModel m = xyz_model();
  m.params.kp = 1.0;
  m.params.max_offset_mm = 0.3;
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  std::int64_t t = 0;
  LoopState s = LoopState::kTracking;
  for (int i = 0; i < 10 && s == LoopState::kTracking; ++i, t += 12 * kMs) {
    s = step_at(c, m, frame(10.1, 20.0, 30.0), t).state;
  }
  EXPECT_EQ(c.last().fault, FaultCode::kOffsetLimit);
  EXPECT_LE(std::abs(c.last().offset[0]), 0.3);
}

TEST(ComputeStage, RateLimitFaultsWhenASecondAddsUpTooMuch) {
  ActiveModel m = xyz_model();
  m.params.kp = 1.0;
  m.params.max_speed_mm_s = 40.0;  // 0.48 mm per 12 ms cycle: under the 0.5 mm step limit
  m.params.max_rate_mm_s = 10.0;   // but 40 mm/s is far over 10 mm per second
  m.params.max_offset_mm = 100.0;
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  std::int64_t t = 0;
  int cycles = 0;
  for (; cycles < 100 && c.last().state != LoopState::kFault; ++cycles, t += 12 * kMs) {
    step_at(c, m, frame(13.0, 20.0, 30.0), t);
  }
  EXPECT_EQ(c.last().fault, FaultCode::kRateLimit);
  EXPECT_EQ(c.last().fault_detail, 0);
  EXPECT_LE(c.last().offset[0], 0.0);
  EXPECT_GE(c.last().offset[0], -10.0);  // never beyond the rate of one second
  EXPECT_EQ(cycles, 21);                 // 20 × 0.48 = 9.6 mm; the 21st step would pass 10
}

TEST(ComputeStage, RateLimitForgetsWhatIsOlderThanASecond) {
  ActiveModel m = xyz_model();
  m.params.kp = 1.0;
  m.params.max_speed_mm_s = 40.0;
  m.params.max_rate_mm_s = 10.0;
  m.params.max_offset_mm = 100.0;
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  // 0.48 mm every 100 ms is 4.8 mm per second: fine for ever.
  for (int i = 0; i < 50; ++i) {
    step_at(c, m, frame(13.0, 20.0, 30.0), i * 100 * kMs);
  }
  EXPECT_EQ(c.last().state, LoopState::kTracking);
  EXPECT_NEAR(c.last().offset[0], -24.0, 1e-9);
}

TEST(ComputeStage, NotFiniteFaults) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  const auto& cmd = step_at(c, xyz_model(), frame(std::nan(""), 20.0, 30.0), 0);
  EXPECT_EQ(cmd.fault, FaultCode::kNotFinite);
}

TEST(ComputeStage, TimeoutFaults) {
  ActiveModel m = xyz_model();
  m.params.timeout_s = 0.1;
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  step_at(c, m, frame(11.0, 20.0, 30.0), 0);
  EXPECT_EQ(step_at(c, m, frame(11.0, 20.0, 30.0), 200 * kMs).fault, FaultCode::kTimeout);
}

TEST(ComputeStage, AFirstConnectionKeepsTheRequestedMotion) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  step_at(c, xyz_model(), frame(10.0, 20.0, 30.0), 0);
  c.link_reset(1, false, PoseVector::Zero());
  EXPECT_EQ(step_at(c, xyz_model(), frame(10.5, 20.0, 30.0), 0).state, LoopState::kTracking);
  c.link_reset(2, false, PoseVector::Zero());  // a restart while moving
  EXPECT_EQ(c.last().fault, FaultCode::kRobotLost);
}

TEST(ComputeStage, LinkResetClearsTheOffsetAndStopsMotion) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  step_at(c, xyz_model(), frame(10.5, 20.0, 30.0), 0);
  EXPECT_NE(c.last().offset, PoseVector::Zero());
  c.link_reset(2, true, PoseVector::Zero());
  EXPECT_EQ(c.last().offset, PoseVector::Zero());
  EXPECT_EQ(c.last().session, 2U);
  EXPECT_EQ(c.last().fault, FaultCode::kRobotLost);
  c.request(LoopRequest::kStop);
  EXPECT_EQ(step_at(c, xyz_model(), frame(10.5, 20.0, 30.0), 0).state, LoopState::kIdle);
}

RobotInput robot_at(double x) {
  RobotInput in;
  in.ipoc = 1;
  in.has_pose = true;
  in.pose << x, 0.0, 800.0, 0.0, 0.0, 0.0;
  return in;
}

TEST(ComputeStage, TrainingFollowsThePlanRecordsEveryCycleAndEnds) {
  ComputeStage c;
  ActiveModel none;  // a training needs no model
  none.params.cycle_s = 0.012;
  ControlRequest r;
  r.kind = LoopRequest::kTrain;
  r.plan.sweeps = 1;
  r.plan.sweep[0] = {Dof::Y, 0.6, 0.48};  // 0 → −0.6 → +0.6 → 0 in 40 cycles, 0.06 mm each
  r.plan.settle_cycles = 2;
  r.plan.nominal_cycles = 3;
  r.plan.tail_cycles = 1;
  c.request(r);
  int rows = 0;
  int nominal = 0;
  double lowest = 0.0;
  std::int64_t t = 0;
  for (int cycle = 0; cycle < 60 && (cycle == 0 || c.last().state == LoopState::kTraining);
       ++cycle, t += 12 * kMs) {
    c.robot_input(robot_at(1000.0), RobotLinkState{c.last().offset, LinkFault::kNone, true});
    const auto& cmd = c.step(none, timed(frame(10.0, 20.0, 30.0), t), t);
    lowest = std::min(lowest, cmd.offset[1]);
    EXPECT_EQ(cmd.offset[0], 0.0);  // the other DOFs stay still
    if (const TrainingSample* row = c.training_sample()) {
      ++rows;
      nominal += row->nominal ? 1 : 0;
      EXPECT_EQ(row->pose[0], 1000.0);
      EXPECT_EQ(row->count, 3U);
    }
  }
  EXPECT_EQ(c.last().state, LoopState::kIdle);
  EXPECT_EQ(c.last().trainings_done, 1U);
  EXPECT_EQ(nominal, 3);
  EXPECT_EQ(rows, 3 + 40 + 1);
  EXPECT_NEAR(lowest, -0.6, 1e-9);
  EXPECT_NEAR(c.last().offset[1], 0.0, 1e-9);  // back at the nominal pose
}

TEST(ComputeStage, TrainingWithoutTheRobotPoseFaults) {
  ComputeStage c;
  ControlRequest r;
  r.kind = LoopRequest::kTrain;
  r.plan.sweeps = 1;
  r.plan.sweep[0] = {Dof::X, 1.0, 1.0};
  c.request(r);
  RobotInput in;
  in.has_pose = false;
  c.robot_input(in, RobotLinkState{PoseVector::Zero(), LinkFault::kNone, true});
  EXPECT_EQ(c.step(ActiveModel{}, timed(frame(10.0, 20.0, 30.0), 0), 0).fault,
            FaultCode::kNoRobotPose);
}

TEST(ComputeStage, TrainingMotionStillObeysTheSafetyLimits) {
  ComputeStage c;
  ActiveModel m;
  m.params.max_step_mm = 0.01;  // the plan's 0.06 mm per cycle is too fast for this
  ControlRequest r;
  r.kind = LoopRequest::kTrain;
  r.plan.sweeps = 1;
  r.plan.sweep[0] = {Dof::Y, 0.6, 0.48};
  r.plan.settle_cycles = 0;
  r.plan.nominal_cycles = 1;
  c.request(r);
  for (int i = 0; i < 5; ++i) {
    step_at(c, m, frame(10.0, 20.0, 30.0), i * 12 * kMs);
  }
  EXPECT_EQ(c.last().fault, FaultCode::kStepLimit);
  EXPECT_EQ(c.last().fault_detail, 1);
}

TEST(ComputeStage, ALinkThatCannotBeTrustedStopsMotionAndSaysWhy) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  step_at(c, xyz_model(), frame(10.5, 20.0, 30.0), 0);
  RobotInput in;
  c.robot_input(in, RobotLinkState{c.last().offset, LinkFault::kCycleMismatch, true});
  const CorrectionCommand& cmd = c.step(xyz_model(), timed(frame(10.5, 20.0, 30.0), kMs), kMs);
  EXPECT_EQ(cmd.fault, FaultCode::kRobotLink);
  EXPECT_EQ(cmd.fault_detail, static_cast<std::uint8_t>(LinkFault::kCycleMismatch));
  EXPECT_EQ(cmd.link_fault, LinkFault::kCycleMismatch);
}

TEST(ComputeStage, HoldsUntilTheRobotsPeriodIsMeasured) {
  ComputeStage c;
  c.request(LoopRequest::kTrack);
  RobotInput in;
  c.robot_input(in, RobotLinkState{PoseVector::Zero(), LinkFault::kNone, false});
  const CorrectionCommand& cmd = c.step(xyz_model(), timed(frame(10.5, 20.0, 30.0), 0), 0);
  EXPECT_EQ(cmd.state, LoopState::kTracking);
  EXPECT_EQ(cmd.offset, PoseVector::Zero());
}

TEST(ComputeStage, IsNotDoneWhileTheRobotHasNotTakenTheOffset) {
  ActiveModel m = xyz_model();
  ComputeStage c;
  c.request(LoopRequest::kPosition);
  c.step(m, timed(frame(10.5, 20.0, 30.0), 0), 0);
  const PoseVector wanted = c.last().offset;
  ASSERT_NE(wanted, PoseVector::Zero());
  // The sensors say the part is reached, but the robot still holds nothing (its answers were
  // late, say): that is no stop.
  std::int64_t t = 0;
  for (int i = 0; i < 30; ++i) {
    t += 12 * kMs;
    RobotInput in;
    c.robot_input(in, RobotLinkState{PoseVector::Zero(), LinkFault::kNone, true});
    EXPECT_EQ(c.step(m, timed(frame(10.0, 20.0, 30.0), t), t).state, LoopState::kPositioning);
  }
  for (int i = 0; i < 30 && c.last().state == LoopState::kPositioning; ++i) {
    t += 12 * kMs;
    step_at(c, m, frame(10.0, 20.0, 30.0), t);
  }
  EXPECT_EQ(c.last().state, LoopState::kDone);
}

TEST(ComputeStage, ANewMotionStartsFromWhatTheRobotHolds) {
  ComputeStage c;
  RobotInput in;
  PoseVector held = PoseVector::Zero();
  held[0] = 1.5;
  c.robot_input(in, RobotLinkState{held, LinkFault::kNone, true});
  c.request(LoopRequest::kTrack);
  const CorrectionCommand& cmd = c.step(xyz_model(), timed(frame(10.0, 20.0, 30.0), 0), 0);
  EXPECT_DOUBLE_EQ(cmd.offset[0], 1.5);
  EXPECT_DOUBLE_EQ(cmd.robot_applied[0], 1.5);
}

}  // namespace
}  // namespace mpos::rt
