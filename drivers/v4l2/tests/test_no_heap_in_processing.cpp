// The camera's processing thread and the RT poll() touch no heap once running: every heap call
// of this binary goes through the counters below, which count only on threads that opted in
// (the processing thread from its loop entry hook; the test thread around poll()). 600 YUYV
// frames with every fault path in between must count 0.

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <memory>

#include "camera_fixtures.hpp"
#include "mpos/v4l2/camera_signal_source.hpp"
#include "mpos/v4l2/fake_frame_source.hpp"
#include "wait_for.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
thread_local bool t_watched = false;
std::atomic<std::uint64_t> g_heap_calls{0};

inline void seen() noexcept {
  if (t_watched) {
    g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  }
}
void watch(const char* /*thread*/) { t_watched = true; }
void unwatch(const char* /*thread*/) { t_watched = false; }
}  // namespace

// Every allocator entry point glibc has, so OpenCV's fastMalloc (posix_memalign) counts too.
extern "C" {
void* malloc(std::size_t n) {
  seen();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  seen();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  seen();
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p != nullptr) {
    seen();
  }
  __libc_free(p);
}
void* memalign(std::size_t a, std::size_t n) {
  seen();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  seen();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  seen();
  *out = __libc_memalign(a, n);
  return *out == nullptr ? ENOMEM : 0;
}
}

namespace mpos::v4l2 {
namespace {

TEST(NoHeapInProcessing, TheCounterSeesAWatchedThreadsAllocations) {
  watch("probe");
  cv::Mat m(8, 8, CV_8UC1);  // OpenCV's allocator: must be seen
  m.release();
  unwatch("probe");
  EXPECT_GE(g_heap_calls.exchange(0), 2U);  // at least the buffer and its release
}

TEST(NoHeapInProcessing, SixHundredFramesWithFaultsAllocateNothing) {
  const CameraConfig config = test::three_feature_config(PixelFormat::kYuyv);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 4; ++i) {
    images.push_back(test::three_feature_scene(30.0 + 3.1 * i, 25.0 + 1.3 * i, 100.0 + 7.7 * i,
                                               40.0 + 2.2 * i, 70.0 + 1.1 * i));
  }
  images.push_back(test::fill(test::kCamWidth, test::kCamHeight, 40));  // nothing found
  auto owned = std::make_unique<FakeFrameSource>(config.capture, images);
  FakeFrameSource& fake = *owned;
  CameraSignalSource source(config, std::move(owned), {&watch, &unwatch});
  source.start();
  SignalFrame frame;
  frame.count = 5;
  g_heap_calls.store(0);

  constexpr std::uint32_t kFrames = 600;
  std::uint32_t sequence = 0;
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    sequence += (i % 50 == 49) ? 3 : 1;  // a drop now and then
    fake.push_frame(i % images.size(), sequence, 1000 * i);
    if (i % 100 == 50) {
      fake.push_timeout();
      fake.push_bad_frame();
    }
    // Poll as the acquisition thread would, watched too, while the frames are processed.
    watch("acquisition");
    source.poll(i, frame);
    unwatch("acquisition");
    if (fake.pending() > 500) {
      ASSERT_TRUE(test::wait_for([&] { return fake.pending() < 100; }));
    }
  }
  ASSERT_TRUE(test::wait_for([&] { return source.counters().processed.load() == kFrames; }));
  watch("acquisition");
  source.poll(kFrames, frame);
  unwatch("acquisition");
  const std::uint64_t calls = g_heap_calls.load();
  source.stop();

  EXPECT_EQ(source.counters().dropped.load(), 2U * (kFrames / 50));
  EXPECT_EQ(source.counters().timeouts.load(), 6U);
  EXPECT_EQ(source.counters().bad_frames.load(), 6U);
  EXPECT_EQ(calls, 0U) << "heap calls on the processing or acquisition thread";
}

}  // namespace
}  // namespace mpos::v4l2
