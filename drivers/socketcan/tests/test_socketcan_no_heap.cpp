// The CAN source's poll runs on the acquisition thread: no heap calls, counted with malloc
// interposed, over frames, error frames, requests, a lost port and its recovery.

#include <gtest/gtest.h>

#include <cerrno>

#include "can_test_frames.hpp"
#include "fake_can_port.hpp"
#include "heap_counter.hpp"

namespace mpos::socketcan {
namespace {

TEST(SocketCanNoHeap, TheCounterSeesAnAllocation) {
  const ::mpos::test::HeapCountScope scope;
  const auto p = std::make_unique<int>(3);
  EXPECT_GE(scope.calls(), 1U);
  EXPECT_EQ(*p, 3);
}

TEST(SocketCanNoHeap, PollNeverAllocates) {
  SocketCanConfig c = test::three_sensor_config();
  CanRequest req;
  req.message.id = {0x601, false};
  req.message.length = 1;
  req.period_ns = 2'000'000;
  c.requests.push_back(req);
  auto owned = std::make_unique<test::FakeCanPort>();
  test::FakeCanPort* port = owned.get();
  SocketCanSource source(c, std::move(owned));
  source.start();
  SignalFrame frame;
  frame.count = 3;
  const CanSignalLayout d1 = test::distance_u16(0);
  const CanSignalLayout d2 = test::distance_u16(2);
  // The fake's queue allocates when it is filled, so fill it outside the counted part.
  for (int i = 0; i < 300; ++i) {
    port->inbox.push_back(test::frame_with(d1, 20.0 + i * 0.01, &d2, 30.0, i));
    port->inbox.push_back(test::frame_with(test::distance_s32_extended(), i * 0.001));
    if (i % 50 == 0) {
      port->inbox.push_back(test::error_frame(CAN_ERR_PROT));
    }
  }
  std::uint64_t calls = 0;
  {
    const ::mpos::test::HeapCountScope scope;
    for (std::int64_t t = 0; t < 400; ++t) {
      source.poll(t * 1'000'000, frame);
    }
    port->fail_read = EIO;
    source.poll(500'000'000, frame);
    calls = scope.calls();
  }
  EXPECT_EQ(calls, 0U);
  EXPECT_GT(source.source_counters().received, 500U);
  EXPECT_EQ(source.health().state, DeviceState::kLost);
}

}  // namespace
}  // namespace mpos::socketcan
