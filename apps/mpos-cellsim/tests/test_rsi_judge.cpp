// The robot side of RSI on its own: which answers the simulated controller takes, what a taken
// or a late one does to the held correction (relative/absolute, HOLDON), Delay.D and the late
// limit. Packets are opened by hand and answers handed over as datagrams with arrival stamps,
// so every case is exact and none depends on timing.

#include "rsi_judge.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mpos::cellsim {
namespace {

constexpr std::int64_t kDue = 1'000'000;  // every packet's deadline (CLOCK_REALTIME ns)

std::string sen(std::uint64_t ipoc, double x, const std::string& type = "ImFree",
                const std::string& tags = "") {
  return "<Sen Type=\"" + type + "\"><RKorr X=\"" + std::to_string(x) +
         "\" Y=\"0\" Z=\"0\" A=\"0\" B=\"0\" C=\"0\"/>" + tags + "<IPOC>" + std::to_string(ipoc) +
         "</IPOC></Sen>";
}

CellSimConfig config(bool relative, bool holdon, int late_limit = 0) {
  CellSimConfig c;
  c.relative = relative;
  c.holdon = holdon;
  c.late_limit = late_limit;
  c.status_tag = "DiO";
  c.done_tag = "Out.o1";
  c.fault_tag = "Out.o2";
  return c;
}

class Judged {
 public:
  explicit Judged(const CellSimConfig& c) : config_(c), judge(config_, counters, events) {}

  // The packet of `cycle` went out at 0 and is due at kDue.
  SentPacket& send(std::uint64_t cycle) {
    SentPacket& p = judge.open(cycle, ipoc(cycle));
    p.expected = true;
    p.on_wire = true;
    p.due_rt_ns = kDue;
    return p;
  }
  std::uint64_t ipoc(std::uint64_t cycle) const {
    return config_.first_ipoc + cycle * static_cast<std::uint64_t>(config_.cycle_ms);
  }
  // Sends packet `cycle`, answers it with RKorr X = x on time (or not at all), and judges it.
  Verdict cycle(std::uint64_t cycle, bool answer, double x = 0.0) {
    SentPacket& p = send(cycle);
    if (answer) {
      judge.take(sen(ipoc(cycle), x), kDue / 2);
    }
    return judge.judge(p, 0);
  }

 private:
  CellSimConfig config_;

 public:
  Counters counters;
  std::vector<std::string> events;
  RsiJudge judge;
};

TEST(RsiJudge, RelativeModeAddsEachTakenRkorr) {
  Judged j(config(true, false));
  EXPECT_EQ(j.cycle(0, true, 0.5), Verdict::kTaken);
  EXPECT_EQ(j.cycle(1, true, 0.25), Verdict::kTaken);
  EXPECT_DOUBLE_EQ(j.judge.held()[0], 0.75);
  EXPECT_DOUBLE_EQ(j.judge.max_step()[0], 0.5);
  EXPECT_DOUBLE_EQ(j.judge.max_total()[0], 0.75);
  EXPECT_EQ(j.counters.answers, 2U);
  EXPECT_EQ(j.judge.delay(), 0);
  EXPECT_EQ(j.judge.last_latency_ns(), kDue / 2);
}

TEST(RsiJudge, AbsoluteModeTakesRkorrAsTheCorrection) {
  Judged j(config(false, true));
  j.cycle(0, true, 0.5);
  j.cycle(1, true, 0.25);
  EXPECT_DOUBLE_EQ(j.judge.held()[0], 0.25);
}

// docs/rsi-protocol.md §4: what a late packet leaves in the RKorr channel.
TEST(RsiJudge, HoldonDecidesWhatALatePacketLeaves) {
  const auto after_late = [](bool relative, bool holdon) {
    Judged j(config(relative, holdon));
    j.cycle(0, true, 0.5);
    EXPECT_EQ(j.cycle(1, false), Verdict::kLate);
    EXPECT_EQ(j.judge.delay(), 1);
    EXPECT_EQ(j.counters.missing, 1U);
    return j.judge.held()[0];
  };
  EXPECT_DOUBLE_EQ(after_late(true, false), 0.5);   // relative, HOLDON=0: nothing added
  EXPECT_DOUBLE_EQ(after_late(true, true), 1.0);    // relative, HOLDON=1: the last RKorr again
  EXPECT_DOUBLE_EQ(after_late(false, false), 0.0);  // absolute, HOLDON=0: reset
  EXPECT_DOUBLE_EQ(after_late(false, true), 0.5);   // absolute, HOLDON=1: kept
}

TEST(RsiJudge, TheLateLimitCountsLatePacketsInARow) {
  Judged j(config(true, false, 3));
  EXPECT_EQ(j.cycle(0, false), Verdict::kLate);
  EXPECT_EQ(j.cycle(1, false), Verdict::kLate);
  EXPECT_EQ(j.cycle(2, true), Verdict::kTaken);  // the run starts again
  EXPECT_EQ(j.cycle(3, false), Verdict::kLate);
  EXPECT_EQ(j.cycle(4, false), Verdict::kLate);
  EXPECT_EQ(j.cycle(5, false), Verdict::kLateLimit);
  EXPECT_EQ(j.counters.late, 5U);
  EXPECT_EQ(j.judge.delay(), 5);  // Delay.D counts the whole session
  j.judge.new_session();
  EXPECT_EQ(j.judge.delay(), 0);
  EXPECT_EQ(j.counters.consecutive_late, 0U);
}

TEST(RsiJudge, AnswersThatAreNotTakenLeaveThePacketLate) {
  Judged j(config(true, false));
  SentPacket& p = j.send(0);
  j.judge.take("not xml", 10);
  j.judge.take(sen(j.ipoc(7), 1.0), 10);      // a packet never sent
  j.judge.take(sen(j.ipoc(0) + 1, 1.0), 10);  // not on the IPOC grid
  j.judge.take(sen(j.ipoc(0), 1.0, "Other"), 10);
  j.judge.take(sen(j.ipoc(0), 1.0), 10);  // its only answer was the wrong Type
  EXPECT_EQ(j.counters.malformed, 1U);
  EXPECT_EQ(j.counters.wrong_ipoc, 2U);
  EXPECT_EQ(j.counters.wrong_type, 1U);
  EXPECT_EQ(j.counters.duplicate, 1U);
  EXPECT_EQ(j.judge.judge(p, 0), Verdict::kLate);
  EXPECT_EQ(j.counters.missing, 0U);  // an answer came, just not a usable one
  EXPECT_DOUBLE_EQ(j.judge.held()[0], 0.0);
}

TEST(RsiJudge, AnAnswerAfterItsDeadlineIsLateAndNoLongerMissing) {
  Judged j(config(true, false));
  SentPacket& early = j.send(0);
  j.judge.take(sen(j.ipoc(0), 1.0), kDue + 1);  // past the next packet's due time
  EXPECT_EQ(j.judge.judge(early, 0), Verdict::kLate);
  EXPECT_EQ(j.counters.late_arrived, 1U);

  SentPacket& lost = j.send(1);
  EXPECT_EQ(j.judge.judge(lost, 0), Verdict::kLate);
  EXPECT_EQ(j.counters.missing, 1U);
  j.judge.take(sen(j.ipoc(1), 1.0), kDue + 5);  // it did come, after all
  EXPECT_EQ(j.counters.missing, 0U);
  EXPECT_EQ(j.counters.late_arrived, 2U);
  EXPECT_DOUBLE_EQ(j.judge.held()[0], 0.0);
}

TEST(RsiJudge, APacketThatIsNotOnTheWireOrAbandonedTakesNoAnswer) {
  Judged j(config(true, false));
  SentPacket& held_back = j.send(0);
  held_back.on_wire = false;  // a delayed packet not sent yet
  j.judge.take(sen(j.ipoc(0), 1.0), 10);
  EXPECT_EQ(j.counters.wrong_ipoc, 1U);

  SentPacket& p = j.send(1);
  j.judge.abandon_pending();
  EXPECT_TRUE(p.abandoned);
  j.judge.take(sen(j.ipoc(1), 1.0), 10);
  EXPECT_FALSE(p.answered);
  EXPECT_EQ(j.counters.wrong_ipoc, 1U);  // not counted as anything: nobody waits for it
}

TEST(RsiJudge, ReadsTheProgramFlagsOfATakenAnswer) {
  Judged j(config(true, false));
  SentPacket& p = j.send(0);
  j.judge.take(sen(j.ipoc(0), 0.0, "ImFree", "<DiO>3</DiO><Out o1=\"1\" o2=\"0\"/>"), 10);
  ASSERT_EQ(j.judge.judge(p, 0), Verdict::kTaken);
  EXPECT_TRUE(j.judge.flags().received);
  EXPECT_DOUBLE_EQ(j.judge.flags().status, 3.0);
  EXPECT_DOUBLE_EQ(j.judge.flags().done, 1.0);
  EXPECT_DOUBLE_EQ(j.judge.flags().fault, 0.0);
}

TEST(RsiJudge, ResettingTheCorrectionForgetsTheLastRkorr) {
  Judged j(config(true, true));
  j.cycle(0, true, 0.5);
  j.judge.reset_correction();
  j.cycle(1, false);  // HOLDON=1 would repeat 0.5 had it been kept
  EXPECT_DOUBLE_EQ(j.judge.held()[0], 0.0);
}

TEST(RsiJudge, ViolationsOfTheControllersLimitsAreLogged) {
  CellSimConfig c = config(true, false);
  c.limits.step_mm = 0.1;
  Judged j(c);
  j.cycle(0, true, 0.05);
  EXPECT_TRUE(j.events.empty());
  j.cycle(1, true, 0.5);
  EXPECT_EQ(j.judge.monitor().total(), 1U);
  ASSERT_EQ(j.events.size(), 1U);
  EXPECT_NE(j.events[0].find("answer to IPOC " + std::to_string(j.ipoc(1))), std::string::npos)
      << j.events[0];
}

}  // namespace
}  // namespace mpos::cellsim
