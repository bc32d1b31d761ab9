#include <gtest/gtest.h>

#include "fake_controller.hpp"
#include "mpos/rt/rsi_answer.hpp"

namespace mpos::rt {
namespace {

using test::FakeController;

CorrectionCommand command(std::uint64_t session, double x, LoopState state = LoopState::kTracking) {
  CorrectionCommand c;
  c.session = session;
  c.offset[0] = x;
  c.state = state;
  return c;
}

RsiParams params(bool relative) {
  RsiParams p;
  p.cycle_ns = 4'000'000;
  p.relative = relative;
  p.limits.max_speed_mm_s = 1000.0;  // 4 mm per cycle: the step limit is what paces, unless set
  p.limits.max_rate_mm_s = 1e6;
  return p;
}

// The RSI stage and a controller talking: each exchange is one packet and its answer.
struct Link {
  explicit Link(RsiParams p, bool holdon = false)
      : answerer(with_holdon(p, holdon)), robot(p.relative, holdon, p.cycle_ns) {}
  static RsiParams with_holdon(RsiParams p, bool holdon) {
    p.holdon = holdon;
    return p;
  }

  // One packet; the answer is taken (or missed) as the controller would.
  PacketOutcome exchange(const CorrectionCommand& c, bool taken = true) {
    return send(robot.next(), c, taken);
  }
  PacketOutcome send(const RobotInput& in, const CorrectionCommand& c, bool taken = true) {
    const PacketOutcome o = answerer.on_packet(in, counters);
    last_in = in;
    if (o.answer) {
      if (o.repeat) {
        out.ipoc = in.ipoc;  // the pipeline resends the last answer
      } else {
        answerer.answer(in, o, c, out);
      }
      if (o.drives_loop || o.repeat) {
        taken ? robot.take(out) : robot.miss();
      }
    }
    return o;
  }
  // A session opened and its packet period measured: the robot may move from here on.
  void open() {
    for (int i = 0; i < 12; ++i) {
      exchange(CorrectionCommand{});
    }
    ASSERT_EQ(answerer.session(), 1U);
    ASSERT_TRUE(answerer.period_ready());
  }
  double held_mm(Eigen::Index d = 0) const { return static_cast<double>(robot.held[d]) * 1e-4; }
  // One more packet that moves nothing: the books before its answer must be what the robot
  // holds.
  bool books_match() {
    exchange(command(answerer.session(), 0.0, LoopState::kDone));
    return answerer.applied_digits() == robot.held;
  }

  RsiAnswerer answerer;
  FakeController robot;
  LinkCounters counters;
  RobotOutput out;
  RobotInput last_in;
};

TEST(RsiAnswer, OpensASessionOnFourPacketsInStepAndAnswersThemAll) {
  Link l(params(true));
  for (int i = 0; i < 3; ++i) {
    const PacketOutcome o = l.exchange(command(1, 0.2));
    EXPECT_EQ(o.order, PacketOrder::kOpening);
    EXPECT_TRUE(o.answer);
    EXPECT_FALSE(o.drives_loop);
    EXPECT_EQ(l.out.ipoc, l.last_in.ipoc);
    EXPECT_EQ(l.out.correction, PoseVector::Zero());
  }
  const PacketOutcome o = l.exchange(command(1, 0.2));
  EXPECT_EQ(o.order, PacketOrder::kOpened);
  EXPECT_TRUE(o.new_session);
  EXPECT_TRUE(o.drives_loop);
  EXPECT_EQ(l.answerer.session(), 1U);
  EXPECT_TRUE(l.answerer.connected());
  EXPECT_EQ(l.counters.opening.load(), 3U);
}

TEST(RsiAnswer, NothingMovesUntilThePacketPeriodIsMeasured) {
  Link l(params(true));
  for (int i = 0; i < 4 + 6; ++i) {
    l.exchange(command(1, 0.2));
    EXPECT_EQ(l.out.correction, PoseVector::Zero()) << i;
  }
  l.exchange(command(1, 0.2));  // the eighth interval
  l.exchange(command(1, 0.2));
  EXPECT_TRUE(l.answerer.period_ready());
  EXPECT_NEAR(l.held_mm(), 0.2, 1e-12);
}

TEST(RsiAnswer, RelativeModeSendsEachIncrementOnce) {
  Link l(params(true));
  l.open();
  l.exchange(command(1, 0.1));
  EXPECT_NEAR(l.out.correction[0], 0.1, 1e-12);
  l.exchange(command(1, 0.1));  // the same offset again: nothing new to send
  EXPECT_EQ(l.out.correction[0], 0.0);
  l.exchange(command(1, 0.25));
  EXPECT_NEAR(l.out.correction[0], 0.15, 1e-12);
  EXPECT_NEAR(l.held_mm(), 0.25, 1e-12);
  EXPECT_EQ(l.answerer.applied_digits()[0], 1000);  // the books before the last answer
}

TEST(RsiAnswer, BothModesGiveTheSameMotion) {
  Link rel(params(true));
  Link abs(params(false));
  rel.open();
  abs.open();
  for (double x : {0.1, 0.3, 0.3, 0.2, 0.6, 1.0, 0.6}) {
    rel.exchange(command(1, x));
    abs.exchange(command(1, x));
    EXPECT_EQ(rel.robot.held, abs.robot.held);
  }
  EXPECT_NEAR(abs.held_mm(), 0.6, 1e-12);
}

TEST(RsiAnswer, SendsWholeWireDigitsAndTheRobotSumStaysWithinHalfADigit) {
  Link l(params(true));
  l.open();
  for (int k = 1; k <= 1000; ++k) {
    l.exchange(command(1, 0.00012 * k));
    const double digits = l.out.correction[0] / 1e-4;
    EXPECT_NEAR(digits, std::round(digits), 1e-6);
    EXPECT_LE(std::abs(l.held_mm() - 0.00012 * k), 0.5e-4 + 1e-12) << k;
  }
}

TEST(RsiAnswer, PacesABacklogAtTheStepLimitAndTheSpeedLimit) {
  RsiParams p = params(true);
  p.limits.max_step_mm = 0.5;
  Link l(p);
  l.open();
  l.exchange(command(1, 0.8));
  EXPECT_DOUBLE_EQ(l.out.correction[0], 0.5);
  l.exchange(command(1, 0.8));
  EXPECT_NEAR(l.out.correction[0], 0.3, 1e-12);  // the rest follows, nothing is lost
  p.limits.max_speed_mm_s = 10.0;                // 0.04 mm per 4 ms packet
  Link slow(p);
  slow.open();
  for (int i = 0; i < 5; ++i) {
    slow.exchange(command(1, 0.8));
    EXPECT_NEAR(slow.out.correction[0], 0.04, 1e-12);
  }
}

TEST(RsiAnswer, NeverHoldsMoreThanTheOffsetLimitNorMovesMoreThanTheRateInASecond) {
  RsiParams p = params(false);
  p.limits.max_offset_mm = 1.0;
  p.limits.max_rate_mm_s = 2.0;
  Link l(p);
  l.open();
  for (int i = 0; i < 10; ++i) {
    l.exchange(command(1, 5.0));
  }
  EXPECT_NEAR(l.held_mm(), 1.0, 1e-12);  // held at the limit, never beyond
  double moved = 0.0;
  for (int i = 0; i < 250; ++i) {  // one second at 4 ms, back and forth
    const double before = l.held_mm();
    l.exchange(command(1, i % 100 < 50 ? -5.0 : 5.0));
    moved += std::abs(l.held_mm() - before);
  }
  EXPECT_LE(moved, 2.0 + 1e-9);
}

TEST(RsiAnswer, UndrivenDofsAndOtherSessionsAndStoppedMotionSendNothing) {
  RsiParams p = params(true);
  p.limits.dof_mask = 0x02;  // Y only
  Link l(p);
  l.open();
  l.exchange(command(1, 0.2));
  EXPECT_EQ(l.out.correction[0], 0.0);
  Link m(params(true));
  m.open();
  m.exchange(command(7, 0.2));  // from another session
  EXPECT_EQ(m.out.correction[0], 0.0);
  m.exchange(command(1, 0.2, LoopState::kFault));  // a fault holds what the robot has
  EXPECT_EQ(m.out.correction[0], 0.0);
}

TEST(RsiAnswer, APacketFromAnotherPortIsForeignAndNotAnswered) {
  Link l(params(true));
  l.open();
  l.exchange(command(1, 3.0));
  RobotInput stray = l.robot.next();
  stray.ipoc -= 4000;
  stray.source_port = 50001;
  const PacketOutcome o = l.answerer.on_packet(stray, l.counters);
  EXPECT_EQ(o.order, PacketOrder::kForeign);
  EXPECT_FALSE(o.answer);
  EXPECT_EQ(l.counters.foreign.load(), 1U);
  EXPECT_EQ(l.answerer.session(), 1U);
}

TEST(RsiAnswer, AConfiguredRobotPortIsTheOnlyOne) {
  RsiParams p = params(true);
  p.robot_port = 50002;
  Link l(p);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(l.exchange(command(1, 0.0)).order, PacketOrder::kForeign);  // sent from 50000
  }
  l.robot.port = 50002;
  for (int i = 0; i < 4; ++i) {
    l.exchange(command(1, 0.0));
  }
  EXPECT_EQ(l.answerer.session(), 1U);
}

// Issue 9: one <Rob> with IPOC − 4000 zeroed the books; then a part 12 mm away was "done" with
// the robot at 11.9985 mm against max_offset_mm 10.
TEST(RsiAnswer, ALoneStrayWithAnOldIpocFromTheRobotsPortIsNoRestart) {
  for (const bool relative : {true, false}) {
    RsiParams p = params(relative);
    p.limits.max_offset_mm = 10.0;
    Link l(p);
    l.open();
    for (int i = 0; i < 10; ++i) {
      l.exchange(command(1, 3.0));
    }
    ASSERT_NEAR(l.held_mm(), 3.0, 1e-12);
    RobotInput stray = l.last_in;
    stray.ipoc -= 4000;
    const PacketOutcome o = l.answerer.on_packet(stray, l.counters);
    EXPECT_EQ(o.order, PacketOrder::kOutOfSequence);
    EXPECT_FALSE(o.drives_loop);
    l.answerer.answer(stray, o, command(1, 3.0), l.out);
    EXPECT_EQ(l.out.ipoc, stray.ipoc);
    EXPECT_EQ(l.out.correction, PoseVector::Zero());
    EXPECT_EQ(l.counters.out_of_sequence.load(), 1U);
    for (int i = 0; i < 400; ++i) {
      l.exchange(command(1, 12.0));
    }
    EXPECT_EQ(l.answerer.session(), 1U) << relative;
    EXPECT_EQ(l.counters.restarts.load(), 0U);
    EXPECT_NEAR(l.held_mm(), 10.0, 1e-12) << relative;  // never beyond the limit
    EXPECT_TRUE(l.books_match());
  }
}

TEST(RsiAnswer, AStrayWithAFutureIpocFromTheRobotsPortIsOutOfSequence) {
  Link l(params(true));
  l.open();
  l.exchange(command(1, 0.2));
  RobotInput stray = l.last_in;  // a copy with the robot's own Delay.D, three steps ahead
  stray.ipoc += 3 * 4;
  const PacketOutcome o = l.answerer.on_packet(stray, l.counters);
  EXPECT_EQ(o.order, PacketOrder::kOutOfSequence);  // Delay.D counted no packet it skips
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(l.exchange(command(1, 0.4)).order, PacketOrder::kNext);
  }
  EXPECT_EQ(l.answerer.fault(), LinkFault::kNone);
  EXPECT_EQ(l.counters.lost.load(), 0U);
  EXPECT_NEAR(l.held_mm(), 0.4, 1e-12);
  EXPECT_TRUE(l.books_match());
}

TEST(RsiAnswer, ARestartIsBelievedOnlyWhenTheNewSequenceHoldsForFourPackets) {
  Link l(params(false));
  l.open();
  for (int i = 0; i < 10; ++i) {
    l.exchange(command(1, 0.3));
  }
  l.robot.restart();
  l.robot.set_ipoc(4);
  for (int i = 0; i < 3; ++i) {
    const PacketOutcome o = l.exchange(command(1, 0.3));
    EXPECT_EQ(o.order, PacketOrder::kOutOfSequence);
    EXPECT_EQ(l.out.correction, PoseVector::Zero());  // a restarted robot holds nothing
  }
  const PacketOutcome o = l.exchange(command(1, 0.3));
  EXPECT_EQ(o.order, PacketOrder::kRestart);
  EXPECT_TRUE(o.new_session);
  EXPECT_EQ(l.counters.restarts.load(), 1U);
  EXPECT_EQ(l.answerer.session(), 2U);
  EXPECT_EQ(l.out.correction, PoseVector::Zero());  // the old session's offset is not resent
  EXPECT_EQ(l.answerer.applied_digits(), Digits::Zero());
}

TEST(RsiAnswer, RegularPacketsBetweenStraysKeepTheSession) {
  Link l(params(true));
  l.open();
  for (int i = 0; i < 20; ++i) {
    RobotInput stray = l.last_in;
    stray.ipoc = 7 + static_cast<std::uint64_t>(i) * 4;  // a sequence of its own, interleaved
    l.send(stray, command(1, 0.0));
    l.exchange(command(1, 0.0));
  }
  EXPECT_EQ(l.answerer.session(), 1U);
  EXPECT_EQ(l.counters.restarts.load(), 0U);
  EXPECT_EQ(l.counters.out_of_sequence.load(), 20U);
}

// Issue 9: 1.5 s of duplicates in relative mode and mposd believed 6.2027 mm while the robot
// was at 6.0001 mm.
TEST(RsiAnswer, ADuplicateGetsTheSameAnswerAndDrivesNothing) {
  Link l(params(true));
  l.open();
  for (int i = 0; i < 375; ++i) {  // 1.5 s at 4 ms
    l.exchange(command(1, 0.016 * i));
    const RobotOutput first = l.out;
    const PacketOutcome o = l.answerer.on_packet(l.last_in, l.counters);
    EXPECT_EQ(o.order, PacketOrder::kDuplicate);
    EXPECT_TRUE(o.repeat);
    EXPECT_FALSE(o.drives_loop);
    EXPECT_EQ(first.ipoc, l.last_in.ipoc);
  }
  EXPECT_EQ(l.counters.duplicates.load(), 375U);
  EXPECT_NEAR(l.held_mm(), 0.016 * 374, 1e-9);
  EXPECT_TRUE(l.books_match());
}

TEST(RsiAnswer, APacketOvertakenOnTheWayIsStaleAndLateNotLost) {
  Link l(params(true));
  l.open();
  const RobotInput overtaken = l.robot.next();  // on its way, overtaken by the next one
  l.robot.miss();
  l.exchange(command(1, 0.2));
  EXPECT_EQ(l.counters.lost.load(), 1U);
  const PacketOutcome o = l.answerer.on_packet(overtaken, l.counters);
  EXPECT_EQ(o.order, PacketOrder::kStale);
  l.answerer.answer(overtaken, o, command(1, 0.5), l.out);
  EXPECT_EQ(l.out.ipoc, overtaken.ipoc);
  EXPECT_EQ(l.out.correction, PoseVector::Zero());  // nothing new on a packet the robot dropped
  EXPECT_EQ(l.counters.stale.load(), 1U);
  EXPECT_EQ(l.counters.lost.load(), 0U);  // the gap it left was counted, then taken back
  EXPECT_EQ(l.answerer.on_packet(overtaken, l.counters).order, PacketOrder::kStale);
  EXPECT_EQ(l.counters.duplicates.load(), 1U);  // the second time it is a duplicate
  l.exchange(command(1, 0.5));
  EXPECT_NEAR(l.held_mm(), 0.5, 1e-12);
  EXPECT_EQ(l.counters.restarts.load(), 0U);
}

// Issue 9: one odd IPOC step made 446 "lost" packets of none.
TEST(RsiAnswer, AnOddIpocStepDoesNotChangeTheLearnedStep) {
  Link l(params(true));
  l.open();
  RobotInput odd = l.last_in;
  odd.ipoc += 1;
  EXPECT_EQ(l.answerer.on_packet(odd, l.counters).order, PacketOrder::kOutOfSequence);
  for (int i = 0; i < 446; ++i) {
    l.exchange(command(1, 0.0));
  }
  EXPECT_EQ(l.counters.lost.load(), 0U);
  l.robot.lose();
  l.robot.lose();
  l.exchange(command(1, 0.0));
  EXPECT_EQ(l.counters.lost.load(), 2U);
}

// Issue 9: a foreign datagram every 2 ms kept a stopped robot "connected".
TEST(RsiAnswer, SilenceIsTheTimeSinceTheLastPacketOfTheSession) {
  RsiParams p = params(true);
  p.silence_cycles = 10;
  Link l(p);
  EXPECT_FALSE(l.answerer.check_silence(1'000'000'000'000, l.counters));  // nothing to lose
  l.open();
  const std::int64_t last = l.last_in.arrival_ns;
  for (std::int64_t t = last + 2'000'000; t < last + 40'000'000; t += 2'000'000) {
    EXPECT_FALSE(l.answerer.check_silence(t, l.counters));  // a foreign datagram arrived at t
  }
  EXPECT_TRUE(l.answerer.check_silence(last + 40'000'000, l.counters));
  EXPECT_FALSE(l.answerer.connected());
  EXPECT_EQ(l.counters.silences.load(), 1U);
  EXPECT_FALSE(l.answerer.check_silence(last + 80'000'000, l.counters));  // counted once
}

// Issue 9: in absolute mode a robot back with its correction reset got the whole old offset
// (3.0 mm in one step, max_step_mm 0.5).
TEST(RsiAnswer, ARobotBackAfterASilenceWithANewSessionStartsFromNothing) {
  RsiParams p = params(false);
  Link l(p);
  l.open();
  for (int i = 0; i < 20; ++i) {
    l.exchange(command(1, 3.0));
  }
  ASSERT_NEAR(l.held_mm(), 3.0, 1e-12);
  l.robot.pause(200'000'000);  // RSI off, the program moves, RSI on again
  ASSERT_TRUE(l.answerer.check_silence(l.robot.now_ns(), l.counters));
  l.robot.restart();
  l.robot.set_ipoc(l.robot.ipoc() + 200);
  for (int i = 0; i < 40; ++i) {
    const Digits before = l.robot.held;
    l.exchange(command(1, 3.0));  // the compute stage still wants 3 mm of the old session
    EXPECT_LE(std::abs(l.robot.held[0] - before[0]), 5000) << i;
  }
  EXPECT_EQ(l.answerer.session(), 2U);
  EXPECT_EQ(l.robot.held, Digits::Zero());  // a command of the old session moves nothing
  EXPECT_TRUE(l.books_match());
}

TEST(RsiAnswer, ARobotBackAfterASilenceInTheSameSessionKeepsItsBooks) {
  for (const bool holdon : {false, true}) {
    Link l(params(true), holdon);
    l.open();
    for (int i = 0; i < 10; ++i) {
      l.exchange(command(1, 3.0));
    }
    for (int i = 0; i < 30; ++i) {  // 120 ms without a packet reaching mposd
      l.robot.lose();
    }
    ASSERT_TRUE(l.answerer.check_silence(l.robot.now_ns(), l.counters));
    const PacketOutcome o = l.exchange(command(1, 3.0, LoopState::kFault));
    EXPECT_TRUE(o.resumed);
    EXPECT_EQ(l.answerer.session(), 1U);
    EXPECT_EQ(l.counters.resumed.load(), 1U);
    EXPECT_TRUE(l.books_match()) << holdon;
    EXPECT_NEAR(l.held_mm(), 3.0, 1e-12) << holdon;  // relative: nothing lost, nothing repeated
  }
}

// Seen in the hostile-network test (12 ms, relative, seed 2301): one stray copy arriving while
// the robot was silent made mposd take the robot for a new session, and its books fell to 0
// while the robot, still in its session, held 2.8 mm.
TEST(RsiAnswer, AStrayDuringASilenceDoesNotEndTheSession) {
  Link l(params(true));
  l.open();
  for (int i = 0; i < 10; ++i) {
    l.exchange(command(1, 3.0));
  }
  const RobotInput last = l.last_in;
  for (int i = 0; i < 30; ++i) {
    l.robot.lose();
  }
  ASSERT_TRUE(l.answerer.check_silence(l.robot.now_ns(), l.counters));
  RobotInput stray = l.robot.next();  // a copy of a packet lost on the way, with an old IPOC
  l.robot.miss();
  stray.ipoc = last.ipoc + 4;
  EXPECT_EQ(l.answerer.on_packet(stray, l.counters).order, PacketOrder::kOutOfSequence);
  const PacketOutcome o = l.exchange(command(1, 3.0, LoopState::kFault));
  EXPECT_TRUE(o.resumed);
  EXPECT_EQ(l.answerer.session(), 1U);
  EXPECT_TRUE(l.books_match());
  EXPECT_NEAR(l.held_mm(), 3.0, 1e-12);
}

// Issue 9: after late answers or a silence the robot saw single steps of 1.16–2.06 mm.
TEST(RsiAnswer, AbsoluteModePacesFromWhatTheRobotHoldsAfterALateAnswer) {
  RsiParams p = params(false);
  p.limits.max_step_mm = 0.5;
  Link l(p);
  l.open();
  for (int i = 0; i < 20; ++i) {
    l.exchange(command(1, 3.0));
  }
  l.exchange(command(1, 3.0), false);  // late: HOLDON=0, the correction falls to 0
  ASSERT_EQ(l.robot.held, Digits::Zero());
  for (int i = 0; i < 8; ++i) {
    const Digits before = l.robot.held;
    l.exchange(command(1, 3.0));
    EXPECT_LE(std::abs(l.robot.held[0] - before[0]), 5000) << i;
    EXPECT_EQ(l.answerer.applied_digits(), before);
  }
  EXPECT_NEAR(l.held_mm(), 3.0, 1e-12);
}

TEST(RsiAnswer, RelativeModeSendsAgainWhatTheRobotDidNotTake) {
  for (const bool holdon : {false, true}) {
    Link l(params(true), holdon);
    l.open();
    l.exchange(command(1, 0.1));
    l.exchange(command(1, 0.2), false);  // late: HOLDON=0 adds nothing, HOLDON=1 0.1 again
    l.robot.lose();                      // one lost on the way: likewise
    l.exchange(command(1, 0.2));
    l.exchange(command(1, 0.2));
    EXPECT_NEAR(l.held_mm(), 0.2, 1e-12) << holdon;
    EXPECT_TRUE(l.books_match()) << holdon;
    EXPECT_EQ(l.counters.lost.load(), 1U);
  }
}

// Issue 9: a robot sending every 4 ms against a configured 12 ms was driven at 31 mm/s
// against max_speed_mm_s 10.
TEST(RsiAnswer, ARobotFasterThanConfiguredIsFoundOutAndNeverDrivenTooFast) {
  RsiParams p = params(true);
  p.cycle_ns = 12'000'000;
  p.limits.max_speed_mm_s = 10.0;
  RsiAnswerer a(p);
  FakeController robot(true, false, 4'000'000);
  LinkCounters n;
  RobotOutput out;
  double fastest = 0.0;
  for (int i = 0; i < 100; ++i) {
    const RobotInput in = robot.next();
    const PacketOutcome o = a.on_packet(in, n);
    a.answer(in, o, command(1, 5.0), out);
    robot.take(out);
    fastest = std::max(fastest, std::abs(out.correction[0]) / 0.004);
  }
  EXPECT_LE(fastest, 10.0 + 1e-9);  // mm/s over the robot's real period
  EXPECT_EQ(a.fault(), LinkFault::kCycleMismatch);
  EXPECT_NEAR(static_cast<double>(n.period_ns.load()), 4e6, 1e5);
  EXPECT_EQ(out.correction, PoseVector::Zero());  // and from then on, nothing moves
}

TEST(RsiAnswer, WithoutDelayOrWithADelayThatDoesNotAddUpNothingMoves) {
  Link none(params(true));
  none.robot.send_delay = false;
  for (int i = 0; i < 20; ++i) {
    none.exchange(command(1, 0.3));
  }
  EXPECT_EQ(none.answerer.fault(), LinkFault::kNoDelay);
  EXPECT_EQ(none.robot.held, Digits::Zero());

  Link odd(params(true));
  odd.open();
  odd.exchange(command(1, 0.3));
  RobotInput in = odd.robot.next();
  in.delay += 5;  // five answers not taken, though none was missing
  odd.send(in, command(1, 0.3));
  EXPECT_EQ(odd.answerer.fault(), LinkFault::kDelayInconsistent);
  const Digits held = odd.robot.held;
  odd.exchange(command(1, 0.6));
  EXPECT_EQ(odd.robot.held, held);
}

TEST(RsiAnswer, WritesStatusDoneAndFaultOutputs) {
  RsiParams p = params(true);
  p.status_output = 0;
  p.done_output = 1;
  p.fault_output = 2;
  Link l(p);
  l.open();
  l.exchange(command(1, 0.0, LoopState::kDone));
  EXPECT_DOUBLE_EQ(l.out.outputs[0], static_cast<double>(LoopState::kDone));
  EXPECT_DOUBLE_EQ(l.out.outputs[1], 1.0);
  EXPECT_DOUBLE_EQ(l.out.outputs[2], 0.0);
  l.exchange(command(1, 0.0, LoopState::kFault));
  EXPECT_DOUBLE_EQ(l.out.outputs[2], 1.0);
}

TEST(RsiAnswer, ARequestTheLoopHasNotSeenYetIsAnsweredWithNeitherDoneNorFault) {
  RsiParams p = params(true);
  p.done_output = 0;
  p.fault_output = 1;
  p.request_input = 2;
  Link l(p);
  l.open();
  RobotInput in = l.robot.next();
  in.tag_mask = 1U << 2;
  in.tags[2] = 1.0;  // the robot program asks for a new positioning
  CorrectionCommand old = command(1, 0.0, LoopState::kFault);  // the last one's fault
  l.send(in, old);
  EXPECT_EQ(l.out.outputs[1], 0.0);
  old.request_flag = true;  // the loop has taken the request, and faulted again
  l.send(l.robot.next(), old);
  EXPECT_EQ(l.out.outputs[1], 1.0);
}

}  // namespace
}  // namespace mpos::rt
