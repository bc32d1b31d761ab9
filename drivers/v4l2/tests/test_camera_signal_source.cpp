// The camera signal source end to end on the fake camera: frames → processing thread →
// triple buffer → poll(), and the faults: dropped frames, a timeout, a flagged frame, a lost
// device and its reopen with back-off.

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>

#include "camera_fixtures.hpp"
#include "mpos/hal/clock.hpp"
#include "mpos/v4l2/camera_signal_source.hpp"
#include "mpos/v4l2/fake_frame_source.hpp"
#include "wait_for.hpp"

namespace mpos::v4l2 {
namespace {

constexpr double kTolerance = 0.05;
constexpr double kBx = 37.3, kBy = 28.6, kEx = 121.4, kG1 = 50.2, kG2 = 71.7;

class CameraSourceTest : public ::testing::TestWithParam<PixelFormat> {
 protected:
  CameraSourceTest() {
    const CameraConfig config = test::three_feature_config(GetParam());
    std::vector<cv::Mat> images = {test::three_feature_scene(kBx, kBy, kEx, kG1, kG2),
                                   test::fill(test::kCamWidth, test::kCamHeight, 40)};
    auto fake = std::make_unique<FakeFrameSource>(config.capture, images);
    fake_ = fake.get();
    source_ = std::make_unique<CameraSignalSource>(config, std::move(fake));
    frame_.count = 5;
    frame_.state.fill(SignalState::kNoData);
  }

  // Plays one frame and waits until its result is published.
  void play(std::size_t image, std::uint32_t sequence, std::int64_t capture_ns) {
    const std::uint64_t before = source_->counters().processed.load();
    fake_->push_frame(image, sequence, capture_ns);
    ASSERT_TRUE(test::wait_for([&] { return source_->counters().processed.load() > before; }));
  }

  FakeFrameSource* fake_ = nullptr;
  std::unique_ptr<CameraSignalSource> source_;
  SignalFrame frame_;
};

TEST_P(CameraSourceTest, FramesBecomeSignalsStampedWithCaptureTime) {
  source_->start();
  source_->poll(1, frame_);
  EXPECT_EQ(frame_.state[0], SignalState::kNoData);  // nothing measured yet

  play(0, 7, 123'456);
  source_->poll(2, frame_);
  for (std::size_t i = 0; i < 5; ++i) {
    ASSERT_EQ(frame_.state[i], SignalState::kValid) << i;
    EXPECT_EQ(frame_.sample_ns[i], 123'456) << i;
  }
  EXPECT_NEAR(frame_.values[0], 0.1 * kBx + 5.0, 0.1 * kTolerance);  // mm
  EXPECT_NEAR(frame_.values[1], 0.1 * kBy + 5.0, 0.1 * kTolerance);
  EXPECT_NEAR(frame_.values[2], kEx, kTolerance);
  EXPECT_NEAR(frame_.values[3], kG2 - kG1, kTolerance);
  EXPECT_NEAR(frame_.values[4], 0.5 * (kG1 + kG2), kTolerance);
  EXPECT_EQ(source_->feature_status(0), FeatureStatus::kFound);
  EXPECT_EQ(source_->source_counters().received, 1U);
  EXPECT_EQ(source_->health().state, DeviceState::kOpen);
}

TEST_P(CameraSourceTest, AFeatureNotFoundIsInvalidWithItsReason) {
  source_->start();
  play(1, 1, 10);  // a flat image: no blob, no edge, no gap
  source_->poll(2, frame_);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(frame_.state[i], SignalState::kSourceError) << i;
  }
  EXPECT_EQ(source_->feature_status(0), FeatureStatus::kNoBlob);
  EXPECT_EQ(source_->feature_status(1), FeatureStatus::kLowContrast);
  EXPECT_EQ(source_->feature_status(2), FeatureStatus::kLowContrast);
  play(0, 2, 20);  // and back
  source_->poll(3, frame_);
  EXPECT_EQ(frame_.state[0], SignalState::kValid);
}

TEST_P(CameraSourceTest, SequenceGapsCountAsDroppedFrames) {
  source_->start();
  play(0, 1, 1);
  play(0, 2, 2);
  play(0, 5, 5);  // 3 and 4 dropped by the driver
  EXPECT_EQ(source_->counters().dropped.load(), 2U);
  EXPECT_EQ(source_->source_counters().lost, 2U);
  EXPECT_EQ(source_->source_counters().received, 3U);
}

TEST_P(CameraSourceTest, TimeoutsAndFlaggedFramesAreCountedAndReported) {
  source_->start();
  play(0, 1, 1);
  fake_->push_timeout();
  ASSERT_TRUE(test::wait_for([&] { return source_->counters().timeouts.load() == 1; }));
  DeviceHealth h = source_->health();
  EXPECT_EQ(h.state, DeviceState::kOpen);  // silence is not a lost device
  EXPECT_STREQ(h.last_problem.what, "no frame within frame_timeout_ms from fake");
  EXPECT_EQ(h.last_problem.error, ETIMEDOUT);
  EXPECT_EQ(h.errors, 1U);

  fake_->push_bad_frame();
  ASSERT_TRUE(test::wait_for([&] { return source_->counters().bad_frames.load() == 1; }));
  EXPECT_EQ(source_->source_counters().malformed, 1U);
  EXPECT_EQ(source_->health().errors, 2U);
  // The last good result still stands; the acquisition stage judges its age.
  source_->poll(3, frame_);
  EXPECT_EQ(frame_.state[2], SignalState::kValid);
  EXPECT_EQ(frame_.sample_ns[2], 1);
}

TEST_P(CameraSourceTest, ALostDeviceIsReopenedByServiceWithBackOff) {
  source_->start();
  play(0, 100, 1);
  fake_->push_loss(ENODEV);
  ASSERT_TRUE(test::wait_for([&] { return source_->health().state == DeviceState::kLost; }));
  DeviceHealth h = source_->health();
  EXPECT_STREQ(h.last_problem.what, "VIDIOC_DQBUF fake camera");
  EXPECT_EQ(h.last_problem.error, ENODEV);
  source_->poll(2, frame_);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(frame_.state[i], SignalState::kSourceError) << i;
  }

  // Still unplugged: the first reopen fails, the next waits for the back-off.
  fake_->fail_opens(1, ENODEV);
  const std::int64_t t0 = monotonic_ns();
  source_->service(t0);
  h = source_->health();
  EXPECT_EQ(h.state, DeviceState::kClosed);
  EXPECT_STREQ(h.last_problem.what, "reopen fake");
  EXPECT_EQ(h.last_problem.error, ENODEV);
  const std::size_t opens = fake_->opens();
  source_->service(t0 + DeviceLink::kFirstRetryNs / 2);
  EXPECT_EQ(fake_->opens(), opens);  // not due yet

  source_->service(t0 + DeviceLink::kFirstRetryNs);
  EXPECT_EQ(fake_->opens(), opens + 1);
  h = source_->health();
  EXPECT_EQ(h.state, DeviceState::kOpen);
  EXPECT_EQ(h.reopens, 1U);

  // The reopened device counts its frames from anew: no drops for that.
  play(0, 0, 50);
  play(0, 1, 60);
  EXPECT_EQ(source_->counters().dropped.load(), 0U);
  source_->poll(3, frame_);
  EXPECT_EQ(frame_.state[0], SignalState::kValid);
  EXPECT_EQ(frame_.sample_ns[0], 60);
}

TEST_P(CameraSourceTest, StopsWhileWaitingForAFrame) {
  source_->start();
  source_->stop();
  EXPECT_EQ(source_->health().state, DeviceState::kClosed);
  source_->start();  // and starts again
  play(0, 1, 1);
}

INSTANTIATE_TEST_SUITE_P(Formats, CameraSourceTest,
                         ::testing::Values(PixelFormat::kGrey, PixelFormat::kYuyv),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(CameraSource, AFailedStartIsADeviceErrorNamingTheDevice) {
  const CameraConfig config = test::three_feature_config();
  auto fake = std::make_unique<FakeFrameSource>(config.capture, std::vector<cv::Mat>{});
  fake->fail_opens(1, ENOENT);
  CameraSignalSource source(config, std::move(fake));
  try {
    source.start();
    FAIL() << "started";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("camera fake"), std::string::npos) << e.what();
  }
}

TEST(CameraSource, AMissingV4l2DeviceIsADeviceError) {
  CameraConfig config = test::three_feature_config();
  config.capture.device = "/nonexistent/video9";
  CameraSignalSource source(config);
  try {
    source.start();
    FAIL() << "started";
  } catch (const CaptureError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("camera /nonexistent/video9: open"), std::string::npos) << m;
    EXPECT_EQ(e.error(), ENOENT);
  }
}

TEST(CameraSource, ANodeThatIsNotAV4l2DeviceIsRefused) {
  CameraConfig config = test::three_feature_config();
  config.capture.device = "/dev/null";
  CameraSignalSource source(config);
  try {
    source.start();
    FAIL() << "started";
  } catch (const CaptureError& e) {
    EXPECT_NE(std::string(e.what()).find("VIDIOC_QUERYCAP"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpos::v4l2
