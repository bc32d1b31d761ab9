#pragma once
// A V4L2 video capture device, streaming through mmap buffers (single-planar API):
//   open(): open the node, VIDIOC_QUERYCAP (video capture + streaming), S_FMT (pixel format,
//   width, height: a driver that adjusts any of them is an error naming asked vs got), S_PARM
//   (frame rate, likewise), REQBUFS + QUERYBUF + mmap + QBUF of every buffer, STREAMON.
//   next(): poll() with the timeout, DQBUF, copy the Y plane out, QBUF the buffer back at once
//   (so the driver never runs dry while features are measured).
// Capture time: the buffer's timestamp when the driver stamps it from CLOCK_MONOTONIC
// (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC, what every vb2 driver does); otherwise the
// CLOCK_MONOTONIC time of the dequeue, later than the exposure by the transfer, and
// monotonic_timestamps() says false.

#include <array>
#include <cstddef>
#include <string>

#include "mpos/v4l2/frame_source.hpp"

namespace mpos::v4l2 {

class V4l2Capture final : public FrameSource {
 public:
  explicit V4l2Capture(CaptureConfig config);
  ~V4l2Capture() override;

  void open() override;
  void close() noexcept override;
  FrameStatus next(std::int64_t timeout_ns, cv::Mat& gray, FrameInfo& info,
                   DeviceProblem& problem) noexcept override;
  void wake() noexcept override;

  // After open: the buffers the driver gave (it may give more or fewer than asked, at least 2),
  // and the frame rate S_PARM set (0 when the config kept the device's rate).
  std::size_t buffer_count() const noexcept { return buffer_count_; }
  double fps() const noexcept { return fps_; }
  // Whether the last frame's capture time is the driver's monotonic timestamp.
  bool monotonic_timestamps() const noexcept { return monotonic_; }

  static constexpr std::size_t kMaxBuffers = 32;

 private:
  struct Mapping {
    void* start = nullptr;
    std::size_t length = 0;
  };

  [[noreturn]] void fail(const std::string& step, int error);
  void check_capabilities();
  void set_format();
  void set_frame_rate();
  void map_buffers();
  FrameStatus dequeue(cv::Mat& gray, FrameInfo& info, DeviceProblem& problem) noexcept;

  CaptureConfig config_;
  int fd_ = -1;
  int wake_fd_ = -1;  // an eventfd: wake() makes a waiting poll() return
  std::array<Mapping, kMaxBuffers> buffers_{};
  std::size_t buffer_count_ = 0;
  std::size_t bytes_per_line_ = 0;
  bool streaming_ = false;
  bool monotonic_ = false;
  double fps_ = 0.0;
  // Problem texts for the DeviceLink: built once, live as long as the capture.
  std::string poll_text_;
  std::string dqbuf_text_;
  std::string qbuf_text_;
  std::string flagged_text_;
  std::string short_text_;
};

}  // namespace mpos::v4l2
