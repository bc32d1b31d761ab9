#include <gtest/gtest.h>

#include "mpos/rt/rsi_answer.hpp"

#include <cmath>

namespace mpos::rt {
namespace {

RobotInput packet(std::uint64_t ipoc) {
  RobotInput in;
  in.ipoc = ipoc;
  return in;
}

CorrectionCommand command(std::uint64_t session, double x) {
  CorrectionCommand c;
  c.session = session;
  c.offset[0] = x;
  c.state = LoopState::kTracking;
  return c;
}

TEST(RsiAnswer, EchoesIpocAndSendsZeroWhenNothingIsCommanded) {
  RsiAnswerer a(RsiParams{});
  LinkCounters n;
  RobotOutput out;
  EXPECT_TRUE(a.on_packet(packet(1000), n));
  a.answer(packet(1000), CorrectionCommand{}, out);
  EXPECT_EQ(out.ipoc, 1000U);
  EXPECT_EQ(out.correction, PoseVector::Zero());
}

TEST(RsiAnswer, RelativeModeSendsEachIncrementOnce) {
  RsiParams p;
  p.relative = true;
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(4), n);
  a.answer(packet(4), command(1, 0.1), out);
  EXPECT_DOUBLE_EQ(out.correction[0], 0.1);
  a.on_packet(packet(8), n);
  a.answer(packet(8), command(1, 0.1), out);  // the same offset again: nothing new to send
  EXPECT_DOUBLE_EQ(out.correction[0], 0.0);
  a.on_packet(packet(12), n);
  a.answer(packet(12), command(1, 0.25), out);
  EXPECT_NEAR(out.correction[0], 0.15, 1e-12);
}

TEST(RsiAnswer, AbsoluteModeSendsTheWholeOffset) {
  RsiParams p;
  p.relative = false;
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(4), n);
  a.answer(packet(4), command(1, 0.1), out);
  EXPECT_DOUBLE_EQ(out.correction[0], 0.1);
  a.on_packet(packet(8), n);
  a.answer(packet(8), command(1, 0.1), out);
  EXPECT_DOUBLE_EQ(out.correction[0], 0.1);
}

TEST(RsiAnswer, BothModesGiveTheSameMotion) {
  RsiParams rel;
  RsiParams abs;
  abs.relative = false;
  RsiAnswerer a(rel);
  RsiAnswerer b(abs);
  LinkCounters n;
  double robot_offset_relative = 0.0;
  const double offsets[] = {0.1, 0.3, 0.3, 0.2, 0.9, 1.0};
  std::uint64_t ipoc = 0;
  for (double x : offsets) {
    ipoc += 4;
    RobotOutput ra;
    RobotOutput rb;
    a.on_packet(packet(ipoc), n);
    b.on_packet(packet(ipoc), n);
    a.answer(packet(ipoc), command(1, x), ra);
    b.answer(packet(ipoc), command(1, x), rb);
    robot_offset_relative += ra.correction[0];
    EXPECT_NEAR(robot_offset_relative, rb.correction[0], 1e-12);
  }
}

TEST(RsiAnswer, SendsWholeWireStepsAndKeepsTheRest) {
  // 0.00012 per cycle on a wire of 0.0001: 0.0001, 0.0001 (0.00024 → 0.0002), 0.0002 …, the
  // robot's sum never drifts from the wanted offset by more than half a digit.
  RsiAnswerer a(RsiParams{});
  LinkCounters n;
  double robot = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    RobotOutput out;
    a.on_packet(packet(static_cast<std::uint64_t>(4 * k)), n);
    a.answer(packet(static_cast<std::uint64_t>(4 * k)), command(1, 0.00012 * k), out);
    robot += out.correction[0];
    const double digits = out.correction[0] / 1e-4;
    EXPECT_NEAR(digits, std::round(digits), 1e-6);
    EXPECT_LE(std::abs(robot - 0.00012 * k), 0.5e-4 + 1e-12) << k;
  }
}

TEST(RsiAnswer, PacesABacklogAtTheStepLimit) {
  RsiParams p;
  p.max_step_mm = 0.5;
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(4), n);
  a.answer(packet(4), command(1, 0.8), out);
  EXPECT_DOUBLE_EQ(out.correction[0], 0.5);
  a.on_packet(packet(8), n);
  a.answer(packet(8), command(1, 0.8), out);
  EXPECT_NEAR(out.correction[0], 0.3, 1e-12);  // the rest follows, nothing is lost
}

TEST(RsiAnswer, UndrivenDofsAndStaleSessionsSendNothing) {
  RsiParams p;
  p.dof_mask = 0x02;  // Y only
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(4), n);
  a.answer(packet(4), command(1, 0.2), out);
  EXPECT_DOUBLE_EQ(out.correction[0], 0.0);
  RsiAnswerer b(RsiParams{});
  b.on_packet(packet(4), n);
  b.answer(packet(4), command(7, 0.2), out);  // from another session
  EXPECT_DOUBLE_EQ(out.correction[0], 0.0);
}

TEST(RsiAnswer, CountsLostPacketsInLearnedIpocSteps) {
  RsiAnswerer a(RsiParams{});
  LinkCounters n;
  a.on_packet(packet(100), n);
  a.on_packet(packet(104), n);
  a.on_packet(packet(108), n);
  a.on_packet(packet(120), n);  // 112 and 116 missing
  EXPECT_EQ(n.lost.load(), 2U);
  EXPECT_EQ(n.packets.load(), 4U);
}

TEST(RsiAnswer, IpocGoingBackIsARestartAndResetsTheOffset) {
  RsiParams p;
  p.relative = false;
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(500), n);
  a.answer(packet(500), command(1, 0.2), out);
  EXPECT_TRUE(a.on_packet(packet(4), n));
  EXPECT_EQ(n.restarts.load(), 1U);
  EXPECT_EQ(a.session(), 2U);
  a.answer(packet(4), command(1, 0.2), out);  // the old session's offset is not resent
  EXPECT_DOUBLE_EQ(out.correction[0], 0.0);
}

TEST(RsiAnswer, SilenceAfterTheConfiguredCycles) {
  RsiParams p;
  p.cycle_ns = 4'000'000;
  p.silence_cycles = 3;
  RsiAnswerer a(p);
  LinkCounters n;
  EXPECT_FALSE(a.on_silence(100'000'000, n));  // never connected: nothing to lose
  a.on_packet(packet(4), n);
  EXPECT_FALSE(a.on_silence(8'000'000, n));
  EXPECT_TRUE(a.on_silence(4'000'000, n));
  EXPECT_FALSE(a.connected());
  EXPECT_EQ(n.silences.load(), 1U);
  EXPECT_TRUE(a.on_packet(packet(8), n));  // back: a new session
}

TEST(RsiAnswer, WritesStatusDoneAndFaultOutputs) {
  RsiParams p;
  p.status_output = 0;
  p.done_output = 1;
  p.fault_output = 2;
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(4), n);
  CorrectionCommand c = command(1, 0.0);
  c.state = LoopState::kDone;
  a.answer(packet(4), c, out);
  EXPECT_DOUBLE_EQ(out.outputs[0], static_cast<double>(LoopState::kDone));
  EXPECT_DOUBLE_EQ(out.outputs[1], 1.0);
  EXPECT_DOUBLE_EQ(out.outputs[2], 0.0);
  c.state = LoopState::kFault;
  a.answer(packet(4), c, out);
  EXPECT_DOUBLE_EQ(out.outputs[2], 1.0);
}

TEST(RsiAnswer, APacketOvertakenOnTheWayIsStaleNotARestart) {
  RsiParams p;
  p.relative = true;
  RsiAnswerer a(p);
  LinkCounters n;
  RobotOutput out;
  a.on_packet(packet(4000), n);
  a.on_packet(packet(4004), n);
  a.answer(packet(4004), command(1, 0.0), out);
  a.on_packet(packet(4012), n);  // 4008 is late on the way
  a.answer(packet(4012), command(1, 0.2), out);
  EXPECT_NEAR(out.correction[0], 0.2, 1e-12);
  EXPECT_FALSE(a.on_packet(packet(4008), n));  // not a new session
  EXPECT_TRUE(a.stale());
  a.answer(packet(4008), command(1, 0.5), out);
  EXPECT_EQ(out.ipoc, 4008U);
  EXPECT_EQ(out.correction, PoseVector::Zero());  // nothing new on a packet the robot dropped
  EXPECT_EQ(n.stale.load(), 1U);
  EXPECT_EQ(n.lost.load(), 0U);  // the gap it left was counted, then taken back
  EXPECT_EQ(n.restarts.load(), 0U);
  a.on_packet(packet(4016), n);
  a.answer(packet(4016), command(1, 0.5), out);
  EXPECT_NEAR(out.correction[0], 0.3, 1e-12);  // the increment goes out with the next one
  EXPECT_FALSE(a.stale());
  EXPECT_TRUE(a.on_packet(packet(100), n));  // far back: the controller restarted RSI
  EXPECT_EQ(n.restarts.load(), 1U);
}

}  // namespace
}  // namespace mpos::rt
