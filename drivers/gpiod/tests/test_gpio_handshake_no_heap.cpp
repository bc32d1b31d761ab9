// read() and write() run on the RT thread, so after start() they must never touch the heap:
// not while edges arrive and outputs toggle, not while the FIFO overflows, not when the device
// is lost. malloc and friends are interposed (tests/support/heap_counter.hpp) and counted while
// a test has opened a counting window (the libgpiod backend's RT calls are plain syscalls, see
// its comments).

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>

#include "handshake_fixture.hpp"
#include "heap_counter.hpp"

namespace {

// Runs `rt_work` counting on this thread and returns how many heap calls it made.
template <typename F>
std::uint64_t heap_calls_during(F&& rt_work) {
  const mpos::test::HeapCountScope scope;
  rt_work();
  return scope.calls();
}

}  // namespace

namespace mpos::gpiod::test {
namespace {

TEST(GpioHandshakeNoHeap, TheCounterSeesAnAllocation) {
  // Without this, a 0 below would prove nothing.
  const std::uint64_t calls = heap_calls_during([] {
    auto* volatile p = new int(7);
    delete p;
  });
  EXPECT_EQ(calls, 2U);  // the new and the delete
}

TEST(GpioHandshakeNoHeap, ReadAndWriteNeverAllocateAfterStart) {
  GpioHandshakeConfig config = all_lines_config();
  config.request_debounce_ms = 2;
  config.line(HandshakeLine::kFault).active_low = true;
  FakeHandshake h(config);
  h.fake->set_now(0);
  h.io->start();

  std::int64_t now = 0;
  std::uint64_t calls = 0;
  LineLevel level;
  for (int cycle = 0; cycle < 10'000; ++cycle) {
    now += 4 * kMs;
    h.fake->set_now(now);
    if (cycle % 7 == 0) {
      h.fake->drive("mpos-request", cycle % 14 == 0, now - kMs);
    }
    if (cycle % 1000 == 500) {  // an overflowing FIFO now and then
      for (int k = 0; k < 20; ++k) {
        h.fake->drive("mpos-request", k % 2 == 0, now - kMs + k);
      }
    }
    calls += heap_calls_during([&] {
      h.io->read(HandshakeLine::kRequest, level);
      h.io->write(HandshakeLine::kDone, level.high);
      h.io->write(HandshakeLine::kFault, cycle % 3 == 0);
      h.io->write(HandshakeLine::kInTolerance, cycle % 5 == 0);
      h.io->write(HandshakeLine::kCameraTrigger, cycle % 2 == 0);
    });
  }
  EXPECT_EQ(calls, 0U);
  EXPECT_EQ(h.io->health().state, DeviceState::kOpen);

  // A device lost on the RT side costs no heap either; the reopen (non-RT) may allocate.
  h.fake->fail_rt_calls(EIO);
  calls = heap_calls_during([&] {
    h.io->read(HandshakeLine::kRequest, level);
    h.io->write(HandshakeLine::kDone, true);
  });
  EXPECT_EQ(calls, 0U);
  EXPECT_EQ(h.io->health().state, DeviceState::kLost);
  h.fake->fail_rt_calls(0);
  h.io->service(now);
  ASSERT_EQ(h.io->health().state, DeviceState::kOpen);
  calls = heap_calls_during([&] {
    h.io->read(HandshakeLine::kRequest, level);
    h.io->write(HandshakeLine::kDone, false);
  });
  EXPECT_EQ(calls, 0U);
}

}  // namespace
}  // namespace mpos::gpiod::test
