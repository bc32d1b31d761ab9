// read() and write() run on the RT thread, so after start() they must never touch the heap:
// not while edges arrive and outputs toggle, not while the FIFO overflows, not when the device
// is lost. This binary replaces the global operator new with one that counts the calls made
// while a test has opened a counting window (the C++ code under test allocates only through
// operator new; the libgpiod backend's RT calls are plain syscalls, see its comments).

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#include "handshake_fixture.hpp"

namespace {

std::atomic<bool> g_window_open{false};
std::atomic<std::uint64_t> g_heap_calls_in_window{0};

// Counted, then served by malloc (so operator delete's free() matches it).
void* allocate_counted(std::size_t bytes) {
  if (g_window_open.load(std::memory_order_relaxed)) {
    g_heap_calls_in_window.fetch_add(1, std::memory_order_relaxed);
  }
  void* p = std::malloc(bytes > 0 ? bytes : 1);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}

// Runs `rt_work` with the window open and returns how many heap calls it made.
template <typename F>
std::uint64_t heap_calls_during(F&& rt_work) {
  g_heap_calls_in_window.store(0);
  g_window_open.store(true);
  rt_work();
  g_window_open.store(false);
  return g_heap_calls_in_window.load();
}

}  // namespace

// The unaligned forms only: nothing here asks for over-aligned memory.
void* operator new(std::size_t bytes) { return allocate_counted(bytes); }
void* operator new[](std::size_t bytes) { return allocate_counted(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*bytes*/) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t /*bytes*/) noexcept { std::free(p); }

namespace mpos::gpiod::test {
namespace {

TEST(GpioHandshakeNoHeap, TheCounterSeesAnAllocation) {
  // Without this, a 0 below would prove nothing.
  const std::uint64_t calls = heap_calls_during([] {
    auto* volatile p = new int(7);
    delete p;
  });
  EXPECT_EQ(calls, 1U);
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
