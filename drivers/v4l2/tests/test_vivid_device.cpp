// The camera against a real kernel: the vivid virtual capture driver (modprobe vivid), in the
// PREEMPT_RT VM tier. MPOS_V4L2_DEVICE=/dev/videoN names its capture node (vivid's input 0, a
// webcam); without it every test skips, saying so. Written against the V4L2 uAPI and vivid's
// documented controls (Documentation/admin-guide/media/vivid.rst) and its test-pattern source;
// untested until the VM tier runs it.
//
// vivid's "Ten Pixels Wide Cross" pattern is black bars on white: columns x with
// (x + 10) / 20 == width / 40 and rows y with (y + 10) / 20 == height / 40 (integer division),
// i.e. 20 px wide bars around the image centre — at 640x480 columns 310..329, rows 230..249.
// Controls are looked up by name (VIDIOC_QUERYCTRL), never by vivid's private ids.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "mpos/hal/clock.hpp"
#include "mpos/v4l2/camera_signal_source.hpp"
#include "mpos/v4l2/v4l2_capture.hpp"
#include "mpos/v4l2/v4l2_controls.hpp"
#include "wait_for.hpp"

namespace mpos::v4l2 {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kTolerance = 0.5;  // px

// The first and last column (row) of the cross's bar across an image `size` px wide (high).
constexpr int bar_first(int size) { return 20 * (size / 40) - 10; }
constexpr int bar_last(int size) { return bar_first(size) + 19; }

// A control fd on the device (vivid allows several opens: controls beside a stream).
class VividTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* device = std::getenv("MPOS_V4L2_DEVICE");
    if (device == nullptr || *device == '\0') {
      GTEST_SKIP() << "MPOS_V4L2_DEVICE is not set: no vivid device to test against "
                      "(the PREEMPT_RT VM tier sets it after modprobe vivid)";
    }
    device_ = device;
    fd_ = ::open(device, O_RDWR | O_CLOEXEC);
    ASSERT_GE(fd_, 0) << device_ << ": " << std::strerror(errno);
    set_menu("Test Pattern", "Ten Pixels Wide Cross");
    set_menu("OSD Text Mode", "None");
    set_menu("Horizontal Movement", "No Movement");
    set_menu("Vertical Movement", "No Movement");
    set("Show Border", 0);
    set("Show Square", 0);
    set("Percentage of Dropped Buffers", 0);
  }
  void TearDown() override {
    if (fd_ >= 0) {
      // Leave the device as the next test expects it, also after a failure (a lost device
      // refuses: nothing to restore then).
      try {
        set("Percentage of Dropped Buffers", 0);
        set_menu("Horizontal Movement", "No Movement");
      } catch (const CaptureError&) {
      }
      ::close(fd_);
    }
  }

  void set(const char* name, std::int64_t value) { set_control(fd_, device_, name, value); }
  void set_menu(const char* name, const char* item) { set_menu_control(fd_, device_, name, item); }

  CaptureConfig capture() const {
    CaptureConfig c;
    c.device = device_;
    c.format = PixelFormat::kYuyv;
    c.width = kWidth;
    c.height = kHeight;
    c.fps = 25.0;  // vivid's webcam input at 640x480 (S_PARM answers 25 for 30)
    c.buffers = 4;
    c.frame_timeout_ms = 300;
    return c;
  }

  // Features on the cross: the vertical bar as a dark gap along x and its left edge; the
  // horizontal bar as a dark gap along y; the crossing as a dark blob.
  CameraConfig cross_config() const {
    CameraConfig c;
    c.name = "vivid";
    c.capture = capture();
    FeatureConfig vbar;
    vbar.name = "vertical bar";
    vbar.kind = FeatureKind::kGap;
    vbar.polarity = Polarity::kFalling;
    vbar.roi = {200, 100, 240, 60};
    vbar.min_contrast = 20;
    vbar.outputs = {SignalOutput{true, 0, 1, 0}, SignalOutput{true, 1, 1, 0}};
    FeatureConfig edge = vbar;
    edge.name = "left edge";
    edge.kind = FeatureKind::kEdge;
    edge.roi = {bar_first(kWidth) - 30, 100, 40, 60};  // holds the falling edge only
    edge.outputs = {SignalOutput{true, 2, 1, 0}, SignalOutput{}};
    FeatureConfig hbar = vbar;
    hbar.name = "horizontal bar";
    hbar.axis = ScanAxis::kY;
    hbar.roi = {100, 180, 60, 120};
    hbar.outputs = {SignalOutput{true, 3, 1, 0}, SignalOutput{true, 4, 1, 0}};
    FeatureConfig blob;
    blob.name = "crossing";
    blob.kind = FeatureKind::kBlob;
    blob.polarity = Polarity::kFalling;
    blob.threshold = 128;
    blob.roi = {290, 210, 60, 60};
    blob.outputs = {SignalOutput{true, 5, 1, 0}, SignalOutput{true, 6, 1, 0}};
    c.features = {vbar, edge, hbar, blob};
    return c;
  }

  std::string device_;
  int fd_ = -1;
};

TEST_F(VividTest, FindsTheCrossWhereThePatternPutsIt) {
  CameraSignalSource source(cross_config());
  source.start();
  ASSERT_TRUE(test::wait_for([&] { return source.counters().processed.load() >= 5; }))
      << "no frames from " << device_;
  SignalFrame frame;
  frame.count = 7;
  frame.state.fill(SignalState::kNoData);
  source.poll(monotonic_ns(), frame);
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(frame.state[i], SignalState::kValid) << "signal " << i << ": "
                                                   << to_string(source.feature_status(i < 2   ? 0
                                                                                      : i < 3 ? 1
                                                                                      : i < 5 ? 2
                                                                                              : 3));
  }
  const double x_centre = 0.5 * (bar_first(kWidth) + bar_last(kWidth));    // 319.5
  const double y_centre = 0.5 * (bar_first(kHeight) + bar_last(kHeight));  // 239.5
  EXPECT_NEAR(frame.values[0], 20.0, kTolerance);                          // width
  EXPECT_NEAR(frame.values[1], x_centre, kTolerance);
  EXPECT_NEAR(frame.values[2], bar_first(kWidth) - 0.5, kTolerance);  // white → black
  EXPECT_NEAR(frame.values[3], 20.0, kTolerance);
  EXPECT_NEAR(frame.values[4], y_centre, kTolerance);
  EXPECT_NEAR(frame.values[5], x_centre, kTolerance);
  EXPECT_NEAR(frame.values[6], y_centre, kTolerance);
  // The capture time is the driver's CLOCK_MONOTONIC stamp: recent, not in the future.
  const std::int64_t now = monotonic_ns();
  EXPECT_LE(frame.sample_ns[0], now);
  EXPECT_GT(frame.sample_ns[0], now - 2'000'000'000);
  EXPECT_EQ(source.health().state, DeviceState::kOpen);
}

TEST_F(VividTest, TracksAMovingPattern) {
  // "Move Right Slow" shifts the pattern 2 px per frame (v4l2-tpg: mv_hor_step = 2).
  set_menu("Horizontal Movement", "Move Right Slow");
  const CameraConfig config = cross_config();
  V4l2Capture capture(config.capture);
  capture.open();
  EXPECT_TRUE(capture.fps() > 0.0);
  cv::Mat gray(kHeight, kWidth, CV_8UC1);
  FeatureScratch scratch(kWidth, kHeight);
  FrameInfo info;
  DeviceProblem problem;
  bool have = false;
  std::uint32_t last_seq = 0;
  double last_x = 0;
  int pairs = 0;
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(capture.next(1'000'000'000, gray, info, problem), FrameStatus::kFrame)
        << problem.what;
    EXPECT_TRUE(capture.monotonic_timestamps());
    const FeatureValue v = measure(gray, config.features[0], scratch);
    if (v.status != FeatureStatus::kFound) {
      have = false;  // the bar left the ROI
      continue;
    }
    if (have) {
      const double frames = static_cast<double>(info.sequence - last_seq);
      const double step = (v.b - last_x) / frames;
      EXPECT_NEAR(std::abs(step), 2.0, kTolerance / frames)
          << "sequence " << last_seq << " → " << info.sequence << ": " << last_x << " → " << v.b;
      ++pairs;
    }
    have = true;
    last_seq = info.sequence;
    last_x = v.b;
  }
  EXPECT_GE(pairs, 20) << "the bar was out of its ROI too often to track";
}

TEST_F(VividTest, DetectsAStoppedStreamDropsAndFlaggedFrames) {
  CameraSignalSource source(cross_config());
  source.start();
  ASSERT_TRUE(test::wait_for([&] { return source.counters().processed.load() >= 3; }));
  // All buffers dropped: vivid keeps its sequence counting but hands nothing back.
  set("Percentage of Dropped Buffers", 100);
  ASSERT_TRUE(test::wait_for([&] { return source.counters().timeouts.load() >= 2; }));
  const DeviceHealth h = source.health();
  EXPECT_EQ(h.state, DeviceState::kOpen);
  EXPECT_EQ(std::string(h.last_problem.what), "no frame within frame_timeout_ms from " + device_);
  // The stream comes back; the frames it dropped meanwhile show as a sequence gap.
  set("Percentage of Dropped Buffers", 0);
  const std::uint64_t processed = source.counters().processed.load();
  ASSERT_TRUE(test::wait_for([&] { return source.counters().processed.load() > processed + 2; }));
  EXPECT_GE(source.counters().dropped.load(), 10U);  // 2 timeouts of 300 ms at 25 fps
  // A buffer the driver flags with V4L2_BUF_FLAG_ERROR is skipped and counted.
  press_button(fd_, device_, "Inject V4L2_BUF_FLAG_ERROR");
  ASSERT_TRUE(test::wait_for([&] { return source.counters().bad_frames.load() >= 1; }));
  EXPECT_EQ(source.health().state, DeviceState::kOpen);
}

// Destructive: vivid's "Disconnect" unregisters the device until the module is reloaded, so
// this runs only where the VM asks for it, last.
TEST_F(VividTest, ZzADisconnectedDeviceIsLostAndRetried) {
  if (std::getenv("MPOS_V4L2_ALLOW_DISCONNECT") == nullptr) {
    GTEST_SKIP() << "MPOS_V4L2_ALLOW_DISCONNECT is not set: Disconnect needs a vivid reload";
  }
  CameraSignalSource source(cross_config());
  source.start();
  ASSERT_TRUE(test::wait_for([&] { return source.counters().processed.load() >= 3; }));
  press_button(fd_, device_, "Disconnect");
  ASSERT_TRUE(test::wait_for([&] { return source.health().state == DeviceState::kLost; }));
  const DeviceHealth lost = source.health();
  EXPECT_EQ(lost.last_problem.error, ENODEV) << lost.last_problem.what;
  SignalFrame frame;
  source.poll(monotonic_ns(), frame);
  EXPECT_EQ(frame.state[0], SignalState::kSourceError);
  source.service(monotonic_ns());  // the node is gone: the reopen fails and backs off
  EXPECT_EQ(source.health().state, DeviceState::kClosed);
  EXPECT_EQ(std::string(source.health().last_problem.what), "reopen " + device_);
}

}  // namespace
}  // namespace mpos::v4l2
