#include <gtest/gtest.h>

#include <initializer_list>

#include "mpos/rt/packet_period.hpp"
#include "mpos/rt/rsi_session.hpp"

namespace mpos::rt {
namespace {

constexpr std::int64_t kCycle = 4'000'000;

TEST(RsiSession, OpensDespiteDuplicatesAndReorderingWhileItOpens) {
  RsiSession s(0, 10, kCycle);
  // Every packet twice, and every other pair swapped on the way.
  const std::uint64_t order[] = {100, 100, 108, 104, 104, 108, 112, 116, 116, 124, 120, 128};
  std::int64_t t = 0;
  for (std::uint64_t ipoc : order) {
    s.judge(ipoc, 7, t += kCycle / 2);
  }
  EXPECT_TRUE(s.open());
  EXPECT_EQ(s.step(), 4U);
  EXPECT_EQ(s.port(), 7U);
}

// Seen in the hostile-network test: every other packet overtaken while a session opens made a
// step of two cycles.
TEST(RsiSession, EveryOtherPacketOvertakenStillGivesTheStepOfOneCycle) {
  RsiSession s(0, 10, kCycle);
  const std::uint64_t order[] = {1012, 1000, 1036, 1024, 1060, 1048, 1084, 1072};
  std::int64_t t = 0;
  for (std::uint64_t ipoc : order) {
    s.judge(ipoc, 7, t += kCycle);
  }
  ASSERT_TRUE(s.open());
  EXPECT_EQ(s.step(), 12U);
  EXPECT_EQ(s.newest(), 1084U);  // opened on its newest packet, not on 1072 that came after it
  EXPECT_EQ(s.judge(1096, 7, t += kCycle).order, PacketOrder::kNext);
}

TEST(RsiSession, AFarStrayOrAnOddOneInTheRunOpensNothingWrong) {
  RsiSession far(0, 10, kCycle);
  std::int64_t t = 0;
  far.judge(9000, 7, t += kCycle);  // a stray, far ahead
  for (const std::uint64_t ipoc : std::initializer_list<std::uint64_t>{100, 104, 108, 112}) {
    far.judge(ipoc, 7, t += kCycle);
  }
  EXPECT_FALSE(far.open());  // 9000 makes the run thin
  for (const std::uint64_t ipoc : std::initializer_list<std::uint64_t>{116, 120, 124, 128, 132}) {
    far.judge(ipoc, 7, t += kCycle);
  }
  ASSERT_TRUE(far.open());  // once it has aged out of the run
  EXPECT_LE(far.newest(), 132U);
  EXPECT_EQ(far.step(), 4U);
  RsiSession odd(0, 10, kCycle);
  t = 0;
  for (const std::uint64_t ipoc :
       std::initializer_list<std::uint64_t>{100, 101, 104, 108, 112, 116, 120, 124, 128, 132}) {
    odd.judge(ipoc, 7, t += kCycle);
  }
  ASSERT_TRUE(odd.open());
  EXPECT_EQ(odd.step(), 4U);
}

TEST(RsiSession, ABurstOfDelayedPacketsReleasedAtOnceOpensNothing) {
  RsiSession s(0, 10, kCycle);
  for (std::uint64_t i = 0; i < 20; ++i) {
    EXPECT_EQ(s.judge(100 + 4 * i, 7, 1'000'000 + static_cast<std::int64_t>(i) * 1000).order,
              PacketOrder::kOpening);
  }
  EXPECT_FALSE(s.open());
}

TEST(RsiSession, TheStepIsLearnedFromThreeEqualIncrementsNotFromOneOddGap) {
  RsiSession s(0, 10, kCycle);
  std::int64_t t = 0;
  // 100, 112 (two lost), 116, 120, 124: the step is 4, not 12.
  for (const std::uint64_t ipoc : std::initializer_list<std::uint64_t>{100, 112, 116, 120, 124}) {
    s.judge(ipoc, 7, t += kCycle);
  }
  ASSERT_TRUE(s.open());
  EXPECT_EQ(s.step(), 4U);
  const PacketVerdict v = s.judge(136, 7, t += 3 * kCycle);
  EXPECT_EQ(v.order, PacketOrder::kNext);
  EXPECT_EQ(v.missing, 2U);
}

TEST(RsiSession, AJumpFurtherThanTheSilenceIsOutOfSequenceUnlessTheRobotWasSilent) {
  RsiSession s(0, 10, kCycle);
  std::int64_t t = 0;
  for (const std::uint64_t ipoc : std::initializer_list<std::uint64_t>{100, 104, 108, 112}) {
    s.judge(ipoc, 7, t += kCycle);
  }
  ASSERT_TRUE(s.open());
  EXPECT_EQ(s.judge(112 + 4 * 11, 7, t += kCycle).order, PacketOrder::kOutOfSequence);
  EXPECT_EQ(s.judge(116, 7, t += kCycle).order, PacketOrder::kNext);
  s.set_silent(true);
  const PacketVerdict v = s.judge(116 + 4 * 100, 7, t += 100 * kCycle);
  EXPECT_EQ(v.order, PacketOrder::kNext);
  EXPECT_EQ(v.missing, 99U);
}

TEST(RsiSession, ARobotStartingAgainFromANewPortAfterASilenceIsANewSession) {
  RsiSession s(0, 10, kCycle);
  std::int64_t t = 0;
  for (const std::uint64_t ipoc : std::initializer_list<std::uint64_t>{100, 104, 108, 112}) {
    s.judge(ipoc, 7, t += kCycle);
  }
  EXPECT_EQ(s.judge(500, 8, t += kCycle).order, PacketOrder::kForeign);  // not silent yet
  s.set_silent(true);
  PacketOrder last = PacketOrder::kForeign;
  for (const std::uint64_t ipoc : std::initializer_list<std::uint64_t>{900, 904, 908, 912}) {
    last = s.judge(ipoc, 8, t += kCycle).order;
  }
  EXPECT_EQ(last, PacketOrder::kRestart);
  EXPECT_EQ(s.port(), 8U);
}

TEST(PacketPeriod, IsTheMedianSoAStallThatBunchesPacketsMovesNothing) {
  PacketPeriod p(kCycle);
  std::int64_t t = 0;
  for (int i = 0; i < 40; ++i) {
    // Every tenth packet is read 9 ms late and the next two right after it.
    const std::int64_t jitter = (i % 10 == 0) ? 9'000'000 : 0;
    p.add(t + jitter, 1);
    t += kCycle;
  }
  ASSERT_TRUE(p.ready());
  EXPECT_EQ(p.period_ns(), kCycle);
  EXPECT_FALSE(p.mismatch());
}

TEST(PacketPeriod, ARobotThreeTimesFasterIsAMismatchAfterAWindowAndRightAgainAfterAnother) {
  PacketPeriod p(12'000'000);
  std::int64_t t = 0;
  int packets = 0;
  while (!p.mismatch() && packets < 100) {
    p.add(t += 4'000'000, 1);
    ++packets;
  }
  EXPECT_TRUE(p.mismatch());
  EXPECT_EQ(packets, static_cast<int>(PacketPeriod::kMinIntervals + PacketPeriod::kIntervals));
  for (int i = 0; i < 100 && p.mismatch(); ++i) {
    p.add(t += 12'000'000, 1);
  }
  EXPECT_FALSE(p.mismatch());
  PacketPeriod lossy(4'000'000);  // lost packets: the interval is per IPOC step
  t = 0;
  for (int i = 0; i < 40; ++i) {
    lossy.add(t += 8'000'000, 2);
  }
  EXPECT_EQ(lossy.period_ns(), 4'000'000);
  EXPECT_FALSE(lossy.mismatch());
}

TEST(PacketPeriod, PacingIsNeverLongerThanTheCycleWhenPacketsArriveSlower) {
  PacketPeriod p(12'000'000);
  std::int64_t t = 0;
  for (int i = 0; i < 40; ++i) {
    p.add(t += 24'000'000, 1);  // every packet held back further: twice the cycle apart
  }
  ASSERT_TRUE(p.ready());
  EXPECT_EQ(p.period_ns(), 24'000'000);
  EXPECT_EQ(p.pacing_ns(), 12'000'000);
  PacketPeriod fast(12'000'000);
  t = 0;
  for (int i = 0; i < 40; ++i) {
    fast.add(t += 4'000'000, 1);
  }
  EXPECT_EQ(fast.pacing_ns(), 3'600'000);
}

}  // namespace
}  // namespace mpos::rt
