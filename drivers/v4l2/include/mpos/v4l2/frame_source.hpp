#pragma once
// The seam between capture and processing: something that hands over one 8-bit luma image at a
// time. V4l2Capture is the kernel device; FakeFrameSource (tests) plays frames from memory or
// PNG files, with drops, timeouts and a lost device on cue. The processing thread is the only
// caller of next(); open() and close() are called while it is not (start/stop, or service()
// while the DeviceLink says the device is not open).

#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>

#include "mpos/hal/device_lifecycle.hpp"
#include "mpos/v4l2/camera_config.hpp"

namespace mpos::v4l2 {

// A device that failed to open or set up; `error` is the errno where one applies (0 when the
// device works but does not do what the config asks).
class CaptureError : public DeviceError {
 public:
  CaptureError(const std::string& message, int error) : DeviceError(message), error_(error) {}
  int error() const noexcept { return error_; }

 private:
  int error_;
};

struct FrameInfo {
  std::uint32_t sequence = 0;   // the driver's frame counter: a gap is frames it dropped
  std::int64_t capture_ns = 0;  // CLOCK_MONOTONIC, when the frame was taken
};

enum class FrameStatus : std::uint8_t {
  kFrame,     // `gray` holds a new image, `info` says which and when
  kTimeout,   // no frame within the timeout; nothing is wrong with the handle
  kBadFrame,  // a frame came but is unusable (the driver flagged it, or it is short): skipped
  kLost,      // the device failed (unplugged, I/O error): `problem` says where; reopen it
  kWoken,     // wake() was called: the caller is stopping
};

class FrameSource {
 public:
  FrameSource() = default;
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;
  virtual ~FrameSource() = default;

  // Opens and starts streaming; throws CaptureError naming the device and the step.
  virtual void open() = 0;
  // Stops streaming and releases the device; safe to call when not open.
  virtual void close() noexcept = 0;

  // Waits up to timeout_ns for the next frame and copies its luma plane into `gray` (CV_8UC1,
  // width x height, allocated by the caller: this does not allocate). On kBadFrame and kLost
  // `problem` names the step and the errno.
  virtual FrameStatus next(std::int64_t timeout_ns, cv::Mat& gray, FrameInfo& info,
                           DeviceProblem& problem) noexcept = 0;

  // Any thread: makes a next() that is waiting return kWoken soon.
  virtual void wake() noexcept = 0;
};

// Copies the Y plane of one frame in `format` (`bytes_per_line` per row, at least the image)
// into `gray` without allocating. Returns false when `bytes` is too short for the image.
bool copy_luma(const std::uint8_t* data, std::size_t bytes, std::size_t bytes_per_line,
               PixelFormat format, cv::Mat& gray) noexcept;

}  // namespace mpos::v4l2
