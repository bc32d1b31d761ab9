// The whole pipeline — its RSI, compute and acquisition threads and the rings between them —
// driven through MemoryRobotLink, without a socket (tests/rt/test_no_heap_in_rt_loop.cpp runs
// it over loopback UDP). Waits are for a condition, each with a generous guard; nothing asserts
// on time.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "fake_controller.hpp"
#include "memory_robot_link.hpp"
#include "mpos/rt/pipeline.hpp"

namespace mpos::rt {
namespace {

// Waits until `done` holds; false if it did not within a minute (a hung pipeline, not a slow one).
bool wait_until(const std::function<bool()>& done) {
  const auto guard = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (!done()) {
    if (std::chrono::steady_clock::now() > guard) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

// A signal source that only counts the acquisition cycles that polled it.
class CountingSource final : public SignalSource {
 public:
  std::string_view kind() const noexcept override { return "counting"; }
  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override {
    frame.values[0] = 1.0;
    frame.sample_ns[0] = now_ns;
    frame.state[0] = SignalState::kValid;
    polls_.fetch_add(1);
  }
  SourceCounters source_counters() const noexcept override { return {polls_.load(), 0, 0, 0, 0}; }
  std::uint64_t polls() const { return polls_.load(); }

 private:
  std::atomic<std::uint64_t> polls_{0};
};

class PipelineTest : public ::testing::Test {
 protected:
  PipelineTest() {
    acquisition_.configure(1, {});
    acquisition_.add_source(&source_);
  }

  // Fast acquisition and small rings: a ring that filled would show within a few milliseconds.
  static PipelineConfig small_config() {
    PipelineConfig c;
    c.acquisition_period_ns = 100'000;
    c.ring_capacity = 4;
    c.rsi.cycle_ns = 4'000'000;
    return c;
  }

  test::MemoryRobotLink link_;
  CountingSource source_;
  AcquisitionStage acquisition_;
};

TEST_F(PipelineTest, AnswersEachPacketWithItsIpocAndCountsWhatIsNotAPacket) {
  PipelineConfig config = small_config();
  config.rsi.cycle_ns = 1'000'000;
  config.rsi.silence_cycles = 1000;  // a stall of this thread is no silence
  Pipeline pipeline(config, link_, acquisition_);
  pipeline.start();
  // A cycle at least between packets, counted from the answer rather than on a schedule: a
  // session opens only on packets that span 1.5 cycles, and a schedule this thread fell behind
  // (CI under ASan) would send a burst that does not (issue 12's CI saw a fourth opening packet).
  test::FakeController robot(true, false, config.rsi.cycle_ns, 1);
  constexpr int kPackets = 40;
  for (int i = 0; i < kPackets; ++i) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(config.rsi.cycle_ns));
    const RobotInput in = robot.next();
    ASSERT_TRUE(link_.send(in));
    RobotOutput out;
    ASSERT_TRUE(wait_until([&] { return link_.take_answer(out); })) << "packet " << i;
    EXPECT_EQ(out.ipoc, in.ipoc);
  }
  ASSERT_TRUE(link_.send_malformed());
  ASSERT_TRUE(link_.send_foreign());
  ASSERT_TRUE(link_.send_foreign());
  ASSERT_TRUE(wait_until([&] { return link_.taken() == kPackets + 3; }));
  // The compute thread ran on the packets, up to the newest.
  EXPECT_TRUE(wait_until([&] { return pipeline.last_command().ipoc == robot.ipoc() - 1; }));
  pipeline.stop();  // joined: every count the RSI thread made is in
  const LinkCounters& c = pipeline.link_counters();
  EXPECT_EQ(c.packets.load(), kPackets);
  EXPECT_EQ(c.answers.load(), kPackets);
  EXPECT_EQ(c.malformed.load(), 1U);
  EXPECT_EQ(c.foreign.load(), 2U);
  EXPECT_EQ(c.opening.load(), 3U);  // then the session opened
}

// Issue 12: the late count started after the packet was read, so a thread woken late hid it.
// Packets taken 25 ms after they reached the host, at a 20 ms cycle: every answer is late.
TEST_F(PipelineTest, LateAnswersAreCountedFromThePacketsArrivalNotFromTheWakeUp) {
  PipelineConfig config = small_config();
  config.rsi.cycle_ns = 20'000'000;
  config.rsi.silence_cycles = 1000;
  constexpr std::int64_t kWakeUp = 25'000'000;
  link_.set_wire_delay_ns(kWakeUp);
  Pipeline pipeline(config, link_, acquisition_);
  pipeline.start();
  test::FakeController robot(true, false, config.rsi.cycle_ns, 1);
  constexpr int kPackets = 8;
  for (int i = 0; i < kPackets; ++i) {
    ASSERT_TRUE(link_.send(robot.next()));
    RobotOutput out;
    ASSERT_TRUE(wait_until([&] { return link_.take_answer(out); })) << "packet " << i;
  }
  pipeline.stop();
  const LinkCounters& c = pipeline.link_counters();
  EXPECT_EQ(c.answers.load(), kPackets);
  EXPECT_EQ(c.late.load(), kPackets);
  const LatencySnapshot wakeup = pipeline.latency(Pipeline::Latency::kRsiWakeup);
  EXPECT_EQ(wakeup.count, kPackets);
  EXPECT_GE(wakeup.min_ns, static_cast<std::uint64_t>(kWakeUp));
  EXPECT_GE(pipeline.answer_latency().min_ns, static_cast<std::uint64_t>(kWakeUp));
  EXPECT_EQ(pipeline.stamped_answers(), 0U);  // the memory link has no send stamps
}

TEST_F(PipelineTest, ASilentRobotCountsNoRingDrops) {
  Pipeline pipeline(small_config(), link_, acquisition_);
  pipeline.start();
  // Fifty times the rings' capacity in acquisition cycles, none of them drained by compute (no
  // packet wakes it).
  ASSERT_TRUE(wait_until([&] { return source_.polls() >= 200; }));
  pipeline.stop();
  EXPECT_EQ(pipeline.ring_drops(), 0U);
  EXPECT_EQ(pipeline.link_counters().packets.load(), 0U);
}

TEST_F(PipelineTest, EventsTheNonRtSideDoesNotDrainAreCountedAsDrops) {
  Pipeline pipeline(small_config(), link_, acquisition_);
  pipeline.start();
  // Each malformed datagram is an event for the log; nobody pops them while they come.
  constexpr std::uint64_t kMalformed = 3000;
  for (std::uint64_t i = 0; i < kMalformed; ++i) {
    ASSERT_TRUE(wait_until([&] { return link_.send_malformed(); }));
  }
  ASSERT_TRUE(wait_until([&] { return link_.taken() == kMalformed; }));
  pipeline.stop();
  std::uint64_t logged = 0;
  RtEvent e;
  while (pipeline.pop_event(e)) {
    EXPECT_EQ(e.kind, RtEvent::Kind::kMalformed);
    ++logged;
  }
  EXPECT_GT(logged, 0U);
  EXPECT_GT(pipeline.ring_drops(), 0U);
  EXPECT_EQ(logged + pipeline.ring_drops(), kMalformed);
}

// Each answer carries the command computed from its own packet, or it is counted as an overrun
// (compute did not finish within the answer budget): never silently an older one.
TEST_F(PipelineTest, AnAnswerCarriesItsOwnPacketsCommandOrCountsAnOverrun) {
  PipelineConfig config = small_config();
  config.rsi.cycle_ns = 20'000'000;
  config.rsi.silence_cycles = 1000;
  config.answer_budget_ns = 5'000'000;
  config.cycle_ring_capacity = 256;
  Pipeline pipeline(config, link_, acquisition_);
  pipeline.start();
  test::FakeController robot(true, false, config.rsi.cycle_ns, 1);
  constexpr int kPackets = 30;
  auto due = std::chrono::steady_clock::now();
  for (int i = 0; i < kPackets; ++i) {
    due += std::chrono::nanoseconds(config.rsi.cycle_ns);
    std::this_thread::sleep_until(due);
    ASSERT_TRUE(link_.send(robot.next()));
    RobotOutput out;
    ASSERT_TRUE(wait_until([&] { return link_.take_answer(out); })) << "packet " << i;
  }
  pipeline.stop();
  std::uint64_t own = 0;
  std::uint64_t answered = 0;
  CycleSample cycle;
  while (pipeline.pop_cycle(cycle)) {
    ++answered;
    own += cycle.command.ipoc == cycle.ipoc ? 1U : 0U;
  }
  EXPECT_EQ(answered, static_cast<std::uint64_t>(kPackets));
  EXPECT_GT(own, 0U);
  // The packets before the session opened are answered with no new correction: no command.
  const std::uint64_t opening = pipeline.link_counters().opening.load();
  EXPECT_EQ(own + pipeline.compute_overruns() + opening, answered)
      << own << " answers with their own packet's command, " << pipeline.compute_overruns()
      << " overruns, " << opening << " before the session opened";
}

// A handshake on its own lines (as GPIO is): levels set by the test, writes recorded.
class FakeHandshake final : public DigitalIo {
 public:
  std::string_view kind() const noexcept override { return "fake"; }
  bool has(HandshakeLine /*line*/) const noexcept override { return true; }
  bool read(HandshakeLine line, LineLevel& out) noexcept override {
    if (line != HandshakeLine::kRequest) {
      return false;
    }
    out.high = request.load();
    return true;
  }
  void write(HandshakeLine line, bool high) noexcept override {
    if (line == HandshakeLine::kFault) {
      fault.store(high);
    } else if (line == HandshakeLine::kDone) {
      done.store(high);
    } else if (line == HandshakeLine::kCameraTrigger && high) {
      triggers.fetch_add(1);
    }
  }
  std::atomic<bool> request{false};
  std::atomic<bool> fault{false};
  std::atomic<bool> done{false};
  std::atomic<int> triggers{0};
};

TEST_F(PipelineTest, AHandshakeOnItsOwnLinesStartsAndStopsTheLoopAndShowsItsState) {
  PipelineConfig config = small_config();
  config.rsi.cycle_ns = 4'000'000;
  config.rsi.silence_cycles = 1000;
  Pipeline pipeline(config, link_, acquisition_);
  FakeHandshake io;
  pipeline.use_handshake(io);
  pipeline.start();
  test::FakeController robot(true, false, config.rsi.cycle_ns, 1);
  auto due = std::chrono::steady_clock::now();
  const auto packet = [&] {
    due += std::chrono::nanoseconds(config.rsi.cycle_ns);
    std::this_thread::sleep_until(due);
    ASSERT_TRUE(link_.send(robot.next()));
    RobotOutput out;
    ASSERT_TRUE(wait_until([&] { return link_.take_answer(out); }));
  };
  for (int i = 0; i < 20; ++i) {
    packet();
  }
  EXPECT_FALSE(io.fault.load());
  io.request.store(true);  // positioning asked for, with no model: a fault the line shows
  // The line is written right after the step; the command view the test reads a moment later.
  for (int i = 0;
       i < 200 && !(io.fault.load() && pipeline.last_command().fault == FaultCode::kNoModel); ++i) {
    packet();
  }
  EXPECT_TRUE(io.fault.load());
  EXPECT_EQ(pipeline.last_command().fault, FaultCode::kNoModel);
  io.request.store(false);  // handed back: idle, the fault line drops
  for (int i = 0; i < 200 && (io.fault.load() || pipeline.last_command().state != LoopState::kIdle);
       ++i) {
    packet();
  }
  EXPECT_FALSE(io.fault.load());
  EXPECT_EQ(pipeline.last_command().state, LoopState::kIdle);
  EXPECT_FALSE(io.done.load());
  pipeline.stop();
  // A trigger pulse per compute step: one per packet that drives the loop, fewer when two
  // packets share a step.
  EXPECT_GE(io.triggers.load(), 10);
  EXPECT_LE(static_cast<std::uint64_t>(io.triggers.load()),
            pipeline.link_counters().packets.load());
}

TEST_F(PipelineTest, ARequestTagAndAnotherHandshakeAreNotBothAllowed) {
  PipelineConfig config = small_config();
  config.request_tag = 0;
  Pipeline pipeline(config, link_, acquisition_);
  FakeHandshake io;
  EXPECT_THROW(pipeline.use_handshake(io), std::invalid_argument);
}

// Two measured signals, 5 and 2, in slots 0 and 1.
class TwoValueSource final : public SignalSource {
 public:
  std::string_view kind() const noexcept override { return "two"; }
  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override {
    for (std::size_t i = 0; i < 2; ++i) {
      frame.values[static_cast<Eigen::Index>(i)] = i == 0 ? 5.0 : 2.0;
      frame.sample_ns[i] = now_ns;
      frame.state[i] = SignalState::kValid;
    }
  }
  SourceCounters source_counters() const noexcept override { return {}; }
};

TEST_F(PipelineTest, DerivedSignalsAreComputedOnTheFramesComputeStepsOnAndShown) {
  TwoValueSource two;
  AcquisitionStage acquisition;
  acquisition.configure(3, {});
  acquisition.add_source(&two);
  PipelineConfig config = small_config();
  config.rsi.silence_cycles = 1000;
  Pipeline pipeline(config, link_, acquisition);
  DerivedSignals derived;
  DerivedSignal d;
  d.op = DerivedOp::kDifference;
  d.slot = 2;
  d.inputs = 2;
  d.input = {0, 1};
  derived.add(d);
  pipeline.use_derived_signals(derived);
  pipeline.start();
  EXPECT_THROW(pipeline.use_derived_signals(derived), std::logic_error) << "only before start";
  test::FakeController robot(true, false, config.rsi.cycle_ns, 1);
  // Compute steps once per packet: the derived value shows once it has.
  const bool shown = wait_until([&] {
    link_.send(robot.next());
    RobotOutput out;
    link_.take_answer(out);
    return pipeline.last_frame().valid(2);
  });
  pipeline.stop();
  ASSERT_TRUE(shown);
  EXPECT_DOUBLE_EQ(pipeline.last_frame().values[2], 3.0);
}

TEST(PipelineThreads, EachHasAName) {
  EXPECT_STREQ(to_string(PipelineThread::kRsi), "rsi");
  EXPECT_STREQ(to_string(PipelineThread::kCompute), "compute");
  EXPECT_STREQ(to_string(PipelineThread::kAcquisition), "acquisition");
}

}  // namespace
}  // namespace mpos::rt
