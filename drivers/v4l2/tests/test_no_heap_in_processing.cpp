// The camera's processing thread and the RT poll() touch no heap once running: every heap call
// of this binary goes through tests/support/heap_counter.hpp, which counts only on threads that
// opted in (the processing thread from its loop entry hook; the test thread around poll()). 600
// YUYV frames with every fault path in between must count 0.

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <memory>

#include "camera_fixtures.hpp"
#include "heap_counter.hpp"
#include "mpos/v4l2/camera_signal_source.hpp"
#include "mpos/v4l2/fake_frame_source.hpp"
#include "wait_for.hpp"

namespace {
// Counting per thread (tests/support/heap_counter.hpp interposes malloc in this binary).
void watch(const char* thread) { mpos::test::start_heap_counting(thread); }
void unwatch(const char* thread) { mpos::test::stop_heap_counting(thread); }
}  // namespace

namespace mpos::v4l2 {
namespace {

TEST(NoHeapInProcessing, TheCounterSeesAWatchedThreadsAllocations) {
  watch("probe");
  cv::Mat m(8, 8, CV_8UC1);  // OpenCV's allocator: must be seen
  m.release();
  unwatch("probe");
  EXPECT_GE(mpos::test::heap_calls(), 2U);  // at least the buffer and its release
  mpos::test::reset_heap_counter();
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
  mpos::test::reset_heap_counter();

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
  const std::uint64_t calls = mpos::test::heap_calls();
  source.stop();

  EXPECT_EQ(source.counters().dropped.load(), 2U * (kFrames / 50));
  EXPECT_EQ(source.counters().timeouts.load(), 6U);
  EXPECT_EQ(source.counters().bad_frames.load(), 6U);
  EXPECT_EQ(calls, 0U) << "heap calls on the processing or acquisition thread";
}

}  // namespace
}  // namespace mpos::v4l2
