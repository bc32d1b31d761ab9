#include "mpos/v4l2/v4l2_capture.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "mpos/hal/clock.hpp"

namespace mpos::v4l2 {

namespace {

// ioctl, retried when a signal interrupts it.
int xioctl(int fd, unsigned long request, void* arg) noexcept {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

std::uint32_t fourcc_of(PixelFormat format) noexcept {
  return format == PixelFormat::kGrey ? V4L2_PIX_FMT_GREY : V4L2_PIX_FMT_YUYV;
}

std::string fourcc_text(std::uint32_t f) {
  std::string s(4, ' ');
  for (std::size_t i = 0; i < 4; ++i) {
    s[i] = static_cast<char>((f >> (8 * i)) & 0xFF);
  }
  return s;
}

std::string size_text(std::uint32_t w, std::uint32_t h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

}  // namespace

V4l2Capture::V4l2Capture(CaptureConfig config)
    : config_(std::move(config)),
      poll_text_("poll " + config_.device),
      dqbuf_text_("VIDIOC_DQBUF " + config_.device),
      qbuf_text_("VIDIOC_QBUF " + config_.device),
      flagged_text_("V4L2_BUF_FLAG_ERROR " + config_.device),
      short_text_("short frame " + config_.device) {}

V4l2Capture::~V4l2Capture() { close(); }

void V4l2Capture::fail(const std::string& step, int error) {
  std::string message = "camera " + config_.device + ": " + step;
  if (error != 0) {
    message += ": " + std::string(std::strerror(error));
  }
  close();
  throw CaptureError(message, error);
}

void V4l2Capture::open() {
  close();
  fd_ = ::open(config_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    fail("open", errno);
  }
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    fail("eventfd", errno);
  }
  check_capabilities();
  set_format();
  set_frame_rate();
  map_buffers();
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
    fail("VIDIOC_STREAMON", errno);
  }
  streaming_ = true;
}

void V4l2Capture::check_capabilities() {
  v4l2_capability cap{};
  if (xioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
    fail(errno == ENOTTY ? "VIDIOC_QUERYCAP: not a V4L2 device" : "VIDIOC_QUERYCAP", errno);
  }
  // device_caps describes this node; capabilities the whole physical device.
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
    fail(std::string("is not a single-planar video capture device (no V4L2_CAP_VIDEO_CAPTURE") +
             ((caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) != 0 ? "; it is multi-planar" : "") + ")",
         0);
  }
  if ((caps & V4L2_CAP_STREAMING) == 0) {
    fail("cannot stream through buffers (no V4L2_CAP_STREAMING)", 0);
  }
}

void V4l2Capture::set_format() {
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(config_.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(config_.height);
  fmt.fmt.pix.pixelformat = fourcc_of(config_.format);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) {
    fail("VIDIOC_S_FMT", errno);
  }
  // S_FMT answers with what the driver will deliver; anything else than asked is a config the
  // features were not set up for.
  const std::uint32_t asked = fourcc_of(config_.format);
  if (fmt.fmt.pix.pixelformat != asked) {
    fail("pixel format: asked " + fourcc_text(asked) + ", got " +
             fourcc_text(fmt.fmt.pix.pixelformat),
         0);
  }
  const auto w = static_cast<std::uint32_t>(config_.width);
  const auto h = static_cast<std::uint32_t>(config_.height);
  if (fmt.fmt.pix.width != w || fmt.fmt.pix.height != h) {
    fail("image size: asked " + size_text(w, h) + ", got " +
             size_text(fmt.fmt.pix.width, fmt.fmt.pix.height),
         0);
  }
  const std::size_t min_line = std::size_t{config_.format == PixelFormat::kGrey ? 1U : 2U} * w;
  bytes_per_line_ = std::max<std::size_t>(fmt.fmt.pix.bytesperline, min_line);
}

void V4l2Capture::set_frame_rate() {
  fps_ = 0.0;
  if (config_.fps <= 0.0) {
    return;
  }
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) < 0 ||
      (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) == 0) {
    fail("cannot set the frame rate (no V4L2_CAP_TIMEPERFRAME); configure fps 0", 0);
  }
  // A frame period of 1000 / (fps * 1000) s keeps fractional rates such as 29.97.
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator =
      static_cast<std::uint32_t>(std::lround(config_.fps * 1000.0));
  if (xioctl(fd_, VIDIOC_S_PARM, &parm) < 0) {
    fail("VIDIOC_S_PARM", errno);
  }
  const v4l2_fract got = parm.parm.capture.timeperframe;
  fps_ = got.numerator == 0 ? 0.0 : static_cast<double>(got.denominator) / got.numerator;
  if (std::abs(fps_ - config_.fps) > 0.01 * config_.fps) {
    fail("frame rate: asked " + std::to_string(config_.fps) + " fps, got " + std::to_string(fps_),
         0);
  }
}

void V4l2Capture::map_buffers() {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(config_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) {
    fail(errno == EINVAL ? "VIDIOC_REQBUFS: no mmap streaming" : "VIDIOC_REQBUFS", errno);
  }
  if (req.count < 2 || req.count > kMaxBuffers) {
    fail("VIDIOC_REQBUFS: asked " + std::to_string(config_.buffers) + " buffers, got " +
             std::to_string(req.count) + " (2.." + std::to_string(kMaxBuffers) + " work)",
         0);
  }
  buffer_count_ = req.count;
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) < 0) {
      fail("VIDIOC_QUERYBUF " + std::to_string(i), errno);
    }
    void* start = ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                         static_cast<off_t>(buf.m.offset));
    if (start == MAP_FAILED) {
      fail("mmap buffer " + std::to_string(i), errno);
    }
    buffers_[i] = {start, buf.length};
    if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) {
      fail("VIDIOC_QBUF " + std::to_string(i), errno);
    }
  }
}

void V4l2Capture::close() noexcept {
  if (fd_ >= 0 && streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  streaming_ = false;
  for (std::size_t i = 0; i < buffer_count_; ++i) {
    if (buffers_[i].start != nullptr) {
      ::munmap(buffers_[i].start, buffers_[i].length);
    }
    buffers_[i] = {};
  }
  buffer_count_ = 0;
  if (fd_ >= 0) {
    // Frees the driver's buffers too (REQBUFS 0 is implied by the last close).
    ::close(fd_);
    fd_ = -1;
  }
  if (wake_fd_ >= 0) {
    ::close(wake_fd_);
    wake_fd_ = -1;
  }
}

void V4l2Capture::wake() noexcept {
  if (wake_fd_ >= 0) {
    const std::uint64_t one = 1;
    (void)!::write(wake_fd_, &one, sizeof one);
  }
}

FrameStatus V4l2Capture::next(std::int64_t timeout_ns, cv::Mat& gray, FrameInfo& info,
                              DeviceProblem& problem) noexcept {
  const std::int64_t deadline = monotonic_ns() + timeout_ns;
  for (;;) {
    const std::int64_t left = deadline - monotonic_ns();
    if (left <= 0) {
      return FrameStatus::kTimeout;
    }
    std::array<pollfd, 2> fds{{{fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}}};
    const int n = ::poll(fds.data(), fds.size(), static_cast<int>((left + 999'999) / 1'000'000));
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      problem = {poll_text_.c_str(), errno};
      return FrameStatus::kLost;
    }
    if (n == 0) {
      return FrameStatus::kTimeout;
    }
    if ((fds[1].revents & POLLIN) != 0) {
      std::uint64_t count = 0;
      (void)!::read(wake_fd_, &count, sizeof count);
      return FrameStatus::kWoken;
    }
    if ((fds[0].revents & (POLLIN | POLLERR | POLLHUP | POLLNVAL)) != 0) {
      // On POLLERR/POLLHUP (unplugged, a queue error) DQBUF tells why.
      const FrameStatus s = dequeue(gray, info, problem);
      if (s == FrameStatus::kTimeout) {
        continue;  // a spurious wake-up (EAGAIN): wait for the rest of the timeout
      }
      return s;
    }
  }
}

FrameStatus V4l2Capture::dequeue(cv::Mat& gray, FrameInfo& info, DeviceProblem& problem) noexcept {
  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &buf) < 0) {
    const int error = errno;
    if (error == EAGAIN) {
      return FrameStatus::kTimeout;
    }
    // ENODEV, EIO and the rest: the stream cannot go on; service() reopens the device.
    problem = {dqbuf_text_.c_str(), error};
    return FrameStatus::kLost;
  }
  FrameStatus status = FrameStatus::kFrame;
  if (buf.index >= buffer_count_) {
    problem = {dqbuf_text_.c_str(), EINVAL};
    return FrameStatus::kLost;
  }
  if ((buf.flags & V4L2_BUF_FLAG_ERROR) != 0) {
    problem = {flagged_text_.c_str(), 0};
    status = FrameStatus::kBadFrame;
  } else if (!copy_luma(static_cast<const std::uint8_t*>(buffers_[buf.index].start), buf.bytesused,
                        bytes_per_line_, config_.format, gray)) {
    problem = {short_text_.c_str(), 0};
    status = FrameStatus::kBadFrame;
  } else {
    info.sequence = buf.sequence;
    monotonic_ = (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    const std::int64_t dequeued = monotonic_ns();
    const std::int64_t stamped = static_cast<std::int64_t>(buf.timestamp.tv_sec) * 1'000'000'000 +
                                 static_cast<std::int64_t>(buf.timestamp.tv_usec) * 1000;
    // A stamp after the dequeue cannot be a capture time: vivid stamps frames on its own
    // schedule, ahead of real time on a slow (emulated) machine. The dequeue time bounds it.
    info.capture_ns = monotonic_ ? std::min(stamped, dequeued) : dequeued;
  }
  // Back to the driver at once: the image is copied out.
  if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) {
    problem = {qbuf_text_.c_str(), errno};
    return FrameStatus::kLost;
  }
  return status;
}

}  // namespace mpos::v4l2
