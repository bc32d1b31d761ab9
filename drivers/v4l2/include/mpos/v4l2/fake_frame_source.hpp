#pragma once
// A FrameSource without a device, beside the real one (as Zephyr keeps an emulator next to a
// driver): it plays images held in memory (or read from PNG files) on cue, and the faults a
// camera has — dropped frames (a sequence gap), silence (a timeout), a flagged frame, a lost
// device, opens that fail. The script is pushed from any thread; next() plays it in order and
// waits, without a clock, while it is empty, so a test decides every event and none comes from
// timing. next() does not allocate (a fixed ring of events, images copied into the caller's).

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <vector>

#include "mpos/v4l2/frame_source.hpp"

namespace mpos::v4l2 {

class FakeFrameSource final : public FrameSource {
 public:
  // `images` are width x height 8-bit grey; they are delivered in `format`'s layout (YUYV
  // carries them as its Y bytes), so the same luma copy as the device's runs.
  FakeFrameSource(const CaptureConfig& config, const std::vector<cv::Mat>& images);

  // A grey PNG (or any image imread reads, turned grey); throws std::runtime_error naming the
  // file when it cannot be read.
  static cv::Mat read_image(const std::filesystem::path& file);

  // The script. push_frame: image `image` with the driver's `sequence` and capture time.
  void push_frame(std::size_t image, std::uint32_t sequence, std::int64_t capture_ns);
  void push_timeout();
  void push_bad_frame();
  // next() reports the device lost with `error` (ENODEV: unplugged, EIO: I/O error).
  void push_loss(int error);
  // The next `count` open() calls fail with `error`.
  void fail_opens(int count, int error);

  std::size_t opens() const;    // successful open() calls
  std::size_t pending() const;  // events not yet played

  void open() override;
  void close() noexcept override;
  FrameStatus next(std::int64_t timeout_ns, cv::Mat& gray, FrameInfo& info,
                   DeviceProblem& problem) noexcept override;
  void wake() noexcept override;

 private:
  enum class Kind : std::uint8_t { kFrame, kTimeout, kBadFrame, kLoss };
  struct Event {
    Kind kind = Kind::kFrame;
    std::size_t image = 0;
    std::uint32_t sequence = 0;
    std::int64_t capture_ns = 0;
    int error = 0;
  };
  static constexpr std::size_t kMaxEvents = 1024;

  void push(const Event& e);

  CaptureConfig config_;
  std::vector<cv::Mat> frames_;  // in the wire layout of config_.format
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::array<Event, kMaxEvents> events_{};
  std::size_t head_ = 0;  // next to play
  std::size_t tail_ = 0;  // next free
  bool woken_ = false;
  bool open_ = false;
  int failing_opens_ = 0;
  int open_error_ = 0;
  std::size_t opens_ = 0;
};

}  // namespace mpos::v4l2
