// The RT threads never touch the heap once their loops run: malloc and friends are interposed
// in this binary and count calls made on threads that have entered an RT loop. The whole
// pipeline runs — a real RSI link on loopback, a replayed trace as signals, a model from the
// shipped example trace, tracking — for more than 10 000 robot cycles; the count must be 0.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <thread>

#include "heap_counter.hpp"
#include "mpos/hal/clock.hpp"
#include "mpos/replay/trace_replay_source.hpp"
#include "mpos/rsi/udp_rsi_link.hpp"
#include "mpos/rt/loop_hooks.hpp"
#include "mpos/rt/pipeline.hpp"
#include "mpos/training/solver.hpp"

namespace mpos {
namespace {

TEST(NoHeapInRtLoop, CountingWorks) {
  // The counter must see an allocation on a counting thread, or a 0 below would prove nothing.
  std::thread t([] {
    test::start_heap_counting("probe");
    void* volatile p = std::malloc(64);  // volatile: the compiler may not elide the pair
    std::free(p);
    test::stop_heap_counting("probe");
  });
  t.join();
  EXPECT_EQ(test::heap_calls(), 2U);
  test::reset_heap_counter();
}

TEST(NoHeapInRtLoop, WholePipelineOverTenThousandCycles) {
  const std::string examples = std::string(MPOS_SOURCE_DIR) + "/training/examples/";
  const Trace trace = read_trace(examples + "xyz.trace.csv");
  const Solution solution = solve(trace);

  rsi::UdpRsiLinkConfig lc;
  lc.listen = net::make_endpoint("127.0.0.1", 0);
  lc.robot = net::make_endpoint("127.0.0.1", 0);
  lc.input_tags = {"AK.A1"};
  lc.output_tags = {"DiO", "Out.o1", "Out.o2"};
  rsi::UdpRsiLink link(lc);

  replay::TraceReplaySource replay(trace, {{"s1", 0}, {"s2", 1}, {"s3", 2}, {"s4", 3}}, true);
  rt::AcquisitionStage acquisition;
  std::array<rt::SignalLimits, kMaxSignals> limits{};
  acquisition.configure(5, limits);  // four replayed signals and one from an RSI tag
  acquisition.add_source(&replay);

  // A 1 ms cycle keeps the test short; the robot below keeps it.
  rt::PipelineConfig pc;
  pc.acquisition_period_ns = 1'000'000;
  pc.rsi.cycle_ns = 1'000'000;
  pc.rsi.silence_cycles = 250;    // this test is about the heap: a stall of the VM is no silence
                                  // (CI saw one of 107 ms)
  pc.answer_budget_ns = 200'000;  // at most a quarter of the cycle, as mposd's config allows
  pc.rsi.status_output = 0;
  pc.rsi.done_output = 1;
  pc.rsi.fault_output = 2;
  rt::Pipeline pipeline(pc, link, acquisition);
  rt::RsiTagSource tags;
  tags.add_channel({0, 4});
  pipeline.use_rsi_tags(tags);

  rt::ActiveModel model;
  model.version = 1;
  model.signals = 4;
  model.dofs = 3;
  for (std::uint8_t i = 0; i < 4; ++i) {
    model.frame_index[i] = i;
    model.s0[i] = solution.nominal_s[i];
  }
  for (std::uint8_t j = 0; j < 3; ++j) {
    model.dof[j] = solution.dofs[j];
  }
  model.jacobian.topLeftCorner(4, 3) = solution.jacobian;
  // The default (predictive) controller, open loop on a replay: a tiny gain keeps the offset
  // far from its limit.
  model.params.gain = 1e-4;
  model.params.cycle_s = 0.001;
  model.params.max_offset_mm = 500.0;
  pipeline.publish_model(model);
  // First a training motion (its trace rows go through their ring), then tracking.
  rt::ControlRequest train;
  train.kind = rt::LoopRequest::kTrain;
  train.plan.sweeps = 1;
  train.plan.sweep[0] = {Dof::X, 0.2, 2.0};
  train.plan.settle_cycles = 10;
  train.plan.nominal_cycles = 20;
  train.plan.cycle_s = 0.004;
  ASSERT_TRUE(pipeline.request(train));

  rt::set_loop_hooks(&test::start_heap_counting, &test::stop_heap_counting);
  pipeline.start();

  // The robot: a packet every millisecond, its answer awaited until the next is due, and
  // Delay.D counting the answers that did not come in time, as a controller does.
  net::UdpSocket robot(net::make_endpoint("127.0.0.1", 0));
  const net::Endpoint mposd = link.local();
  char rx[4096];
  std::uint64_t answered = 0;
  std::uint64_t missed = 0;
  std::int64_t due = monotonic_ns();
  // At least 10 500 packets, and at least 2000 of them while tracking; the compute thread may
  // step less often than packets come on a loaded machine, so the training motion's 545 steps
  // may take more packets.
  constexpr std::uint64_t kCycles = 10'500;
  constexpr std::uint64_t kTrackingCycles = 2'000;
  constexpr std::uint64_t kMaxCycles = 200'000;
  std::uint64_t training_rows = 0;
  std::uint64_t control_rows = 0;  // the control trace, recorded outside the training
  bool tracking = false;
  std::uint64_t tracking_from = kMaxCycles;
  rt::TrainingSample row;
  // A loaded machine can stall this robot long enough for mposd to fault the motion (its
  // silence or period checks do their job), also near the end: the loop then runs on until
  // the restarted tracking has run its cycles. The heap is what this test is about: the motion is
  // asked for again, every fault printed. A period mismatch holds until 32 packets have come on
  // time again, and a motion asked for before that faults at once: so while the fault stands,
  // it is asked again every kRestartSpacing packets, a bounded number of times.
  constexpr int kMaxRestarts = 20;
  constexpr std::uint64_t kRestartSpacing = 200;
  int restarts = 0;
  std::uint64_t next_restart_ipoc = 0;  // no new request before this packet
  const std::int64_t loop_start_ns = monotonic_ns();
  for (std::uint64_t ipoc = 1;
       ipoc <= kMaxCycles && (ipoc <= kCycles || ipoc <= tracking_from + kTrackingCycles ||
                              pipeline.last_command().state != rt::LoopState::kTracking);
       ++ipoc) {
    const rt::CorrectionCommand now = pipeline.last_command();
    if (now.fault != rt::FaultCode::kNone && ipoc >= next_restart_ipoc) {
      ASSERT_LT(restarts, kMaxRestarts) << "mposd faulted the motion " << restarts + 1
                                        << " times, last " << rt::to_string(now.fault);
      std::printf("restart %d at IPOC %llu after the fault %s (%d)\n", ++restarts,
                  static_cast<unsigned long long>(ipoc), rt::to_string(now.fault),
                  static_cast<int>(now.fault_detail));
      if (now.trainings_done == 1) {
        ASSERT_TRUE(pipeline.request(rt::LoopRequest::kTrack));
        tracking = true;
        tracking_from = ipoc;
      } else {
        while (pipeline.pop_training_sample(row)) {
        }
        training_rows = 0;  // the aborted training's rows do not count
        ASSERT_TRUE(pipeline.request(train));
      }
      next_restart_ipoc = ipoc + kRestartSpacing;
    }
    // The training motion takes 2 s of packets: a minute means it is stuck, said with its state.
    ASSERT_TRUE(tracking || monotonic_ns() - loop_start_ns < 60'000'000'000)
        << "the training never finished: state " << rt::to_string(now.state) << ", fault "
        << rt::to_string(now.fault) << ", trainings done " << now.trainings_done << ", ipoc "
        << ipoc << ", answered " << answered << ", missed " << missed;
    // Tracking starts once the training motion is over (the compute thread steps once per
    // wake-up, and several packets may share one when they come this fast).
    if (!tracking && now.trainings_done == 1) {
      EXPECT_EQ(now.state, rt::LoopState::kIdle);
      ASSERT_TRUE(pipeline.request(rt::LoopRequest::kTrack));
      tracking = true;
      tracking_from = ipoc;
    }
    while (pipeline.pop_training_sample(row)) {
      ++(row.loop_state == rt::LoopState::kTraining ? training_rows : control_rows);
    }
    char tx[256];
    const int n = std::snprintf(
        tx, sizeof tx,
        "<Rob Type=\"KUKA\"><RIst X=\"1000\" Y=\"0\" Z=\"800\" A=\"0\" B=\"0\" C=\"0\"/>"
        "<AK A1=\"%llu\"/><Delay D=\"%llu\"/><IPOC>%llu</IPOC></Rob>",
        static_cast<unsigned long long>(ipoc % 7), static_cast<unsigned long long>(missed),
        static_cast<unsigned long long>(ipoc));
    ASSERT_TRUE(robot.send_to(tx, static_cast<std::size_t>(n), mposd));
    due += 1'000'000;
    bool taken = false;
    for (std::int64_t left = due - monotonic_ns(); !taken && left > 0;
         left = due - monotonic_ns()) {
      std::size_t size = 0;
      net::Endpoint from;
      if (robot.receive(rx, sizeof rx, size, from, left) == net::RecvStatus::kData) {
        const std::string tag = "<IPOC>" + std::to_string(ipoc) + "</IPOC>";
        taken = std::string_view(rx, size).find(tag) != std::string_view::npos;
      }
    }
    answered += taken ? 1 : 0;
    missed += taken ? 0 : 1;
    const std::int64_t wait = due - monotonic_ns();
    if (wait > 0) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    } else if (wait < -50'000'000) {
      due = monotonic_ns();  // the machine stalled: start the schedule again from now
    }
  }
  const rt::CorrectionCommand while_tracking = pipeline.last_command();
  while (pipeline.pop_training_sample(row)) {
    ++(row.loop_state == rt::LoopState::kTraining ? training_rows : control_rows);
  }
  // A malformed packet goes through the same loop, and the robot going silent too.
  robot.send_to("<Rob><IPOC>", 11, mposd);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // twice the silence
  pipeline.stop();
  rt::set_loop_hooks(nullptr, nullptr);

  EXPECT_EQ(test::heap_counting_threads(), 3);
  EXPECT_EQ(while_tracking.trainings_done, 1U);
  EXPECT_EQ(training_rows, 20U + 500U + 25U);    // nominal, 2 s moving at 4 ms, at rest
  EXPECT_GE(control_rows, kTrackingCycles / 2);  // tracking records the control trace
  EXPECT_GE(answered, 10'000U);
  EXPECT_GE(pipeline.link_counters().answers.load(), 10'000U);
  EXPECT_EQ(pipeline.link_counters().malformed.load(), 1U);
  EXPECT_EQ(while_tracking.state, rt::LoopState::kTracking)
      << rt::to_string(while_tracking.fault) << " "
      << static_cast<int>(while_tracking.fault_detail);
  EXPECT_NE(while_tracking.offset, PoseVector::Zero());
  EXPECT_EQ(pipeline.last_command().fault, rt::FaultCode::kRobotLost)  // silence: safe stop
      << "detail " << static_cast<int>(pipeline.last_command().fault_detail) << ", IPOC "
      << pipeline.last_command().ipoc;
  EXPECT_EQ(pipeline.link_counters().silences.load(), 1U);
  EXPECT_EQ(test::heap_calls(), 0U) << "heap calls on RT threads after start-up";
}

}  // namespace
}  // namespace mpos
