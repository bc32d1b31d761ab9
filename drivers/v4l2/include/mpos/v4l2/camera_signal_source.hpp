#pragma once
// A camera as a signal source. Two threads of its own side, one hand-off between them:
//   processing thread (non-RT, normal priority, slower than the loop): waits for a frame from
//     the FrameSource, measures every feature on it, publishes the result into a triple buffer;
//   acquisition thread (RT): poll() takes the newest result, wait-free, and writes each signal
//     stamped with the frame's capture time, or invalid (kSourceError) with the feature's reason.
// No per-frame heap: the image, the scratch profile and the result are allocated here, at
// construction. A device that fails while streaming is marked lost on the DeviceLink (the
// processing thread then parks) and reopened by service() with the link's back-off.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "mpos/hal/signal_source.hpp"
#include "mpos/rt/triple_buffer.hpp"
#include "mpos/v4l2/camera_config.hpp"
#include "mpos/v4l2/features.hpp"
#include "mpos/v4l2/frame_source.hpp"

namespace mpos::v4l2 {

// The newest measurements, as they cross from the processing thread to poll().
struct CameraResult {
  std::uint32_t sequence = 0;
  std::int64_t capture_ns = 0;
  std::array<FeatureValue, kMaxFeatures> features{};
};

struct CameraCounters {
  std::atomic<std::uint64_t> frames{0};      // frames taken from the device
  std::atomic<std::uint64_t> dropped{0};     // frames the driver's sequence skipped
  std::atomic<std::uint64_t> timeouts{0};    // waits of frame_timeout_ms that saw no frame
  std::atomic<std::uint64_t> bad_frames{0};  // flagged by the driver, or short: skipped
  std::atomic<std::uint64_t> processed{0};   // results published
};

// For tests that watch the processing thread (the allocation count): called on it once after
// its warm-up, before its loop, and once after the loop. Production passes none.
struct ProcessingHooks {
  void (*loop_entry)(const char* thread_name) = nullptr;
  void (*loop_exit)(const char* thread_name) = nullptr;
};

class CameraSignalSource final : public SignalSource {
 public:
  // Checks `config` (CameraConfigError) and allocates; opens nothing.
  CameraSignalSource(CameraConfig config, std::unique_ptr<FrameSource> frames,
                     ProcessingHooks hooks = {});
  // The daemon's constructor: frames from the V4L2 device config.capture names.
  explicit CameraSignalSource(const CameraConfig& config);
  ~CameraSignalSource() override;

  std::string_view kind() const noexcept override { return "camera"; }
  // Opens the device and starts the processing thread; throws CaptureError (a DeviceError).
  void start() override;
  void stop() noexcept override;
  void service(std::int64_t now_ns) noexcept override;
  DeviceHealth health() const noexcept override { return DeviceHealth::of(link_); }

  void poll(std::int64_t now_ns, SignalFrame& frame) noexcept override;
  // received: frames; lost: dropped frames; malformed: bad frames.
  SourceCounters source_counters() const noexcept override;

  const CameraCounters& counters() const noexcept { return counters_; }
  // Any thread: why feature i had no value at the last poll (kFound when it had one).
  FeatureStatus feature_status(std::size_t feature) const noexcept;
  const CameraConfig& config() const noexcept { return config_; }

 private:
  // One signal: which feature, which of its two values, where it goes, how it is scaled.
  struct Route {
    std::size_t feature = 0;
    std::size_t value = 0;  // 0: FeatureValue::a, 1: FeatureValue::b
    SignalOutput output;
  };

  void run() noexcept;
  void process_frame(const FrameInfo& info) noexcept;
  void count_sequence(std::uint32_t sequence) noexcept;

  CameraConfig config_;
  std::unique_ptr<FrameSource> frames_;
  ProcessingHooks hooks_;
  std::array<Route, kMaxCameraSignals> routes_{};
  std::size_t route_count_ = 0;
  // Problem texts the DeviceLink points at: they live as long as the source.
  std::string timeout_text_;
  std::string reopen_text_;

  // Processing thread only.
  cv::Mat gray_;
  FeatureScratch scratch_;
  CameraResult result_;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;

  rt::TripleBuffer<CameraResult> results_;
  DeviceLink link_;
  CameraCounters counters_;
  std::array<std::atomic<FeatureStatus>, kMaxFeatures> feature_status_{};

  std::atomic<bool> running_{false};
  std::mutex park_mutex_;  // the processing thread waits here while the device is not open
  std::condition_variable park_;
  std::thread thread_;
};

}  // namespace mpos::v4l2
