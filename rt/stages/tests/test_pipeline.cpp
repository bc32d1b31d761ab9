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
  // At the robot's pace at least (the link stamps each packet when it is taken, and a session
  // opens only on packets that span more than a cycle).
  test::FakeController robot(true, false, config.rsi.cycle_ns, 1);
  constexpr int kPackets = 40;
  auto due = std::chrono::steady_clock::now();
  for (int i = 0; i < kPackets; ++i) {
    due += std::chrono::nanoseconds(config.rsi.cycle_ns);
    std::this_thread::sleep_until(due);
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

TEST(PipelineThreads, EachHasAName) {
  EXPECT_STREQ(to_string(PipelineThread::kRsi), "rsi");
  EXPECT_STREQ(to_string(PipelineThread::kCompute), "compute");
  EXPECT_STREQ(to_string(PipelineThread::kAcquisition), "acquisition");
}

}  // namespace
}  // namespace mpos::rt
