#include "mpos/v4l2/camera_signal_source.hpp"

#include <cerrno>
#include <chrono>
#include <utility>

#include "mpos/hal/clock.hpp"
#include "mpos/v4l2/v4l2_capture.hpp"

namespace mpos::v4l2 {

namespace {
// How long the parked processing thread sleeps between looks at the link, should a wake-up be
// missed; service() wakes it at once when the device is back.
constexpr auto kParkCheck = std::chrono::milliseconds(50);
// A sequence that jumps back or this far ahead is a restarted counter, not dropped frames.
constexpr std::uint32_t kRestartJump = 1U << 31;

CameraConfig validated(CameraConfig config) {
  validate_camera_config(config);
  return config;
}
}  // namespace

CameraSignalSource::CameraSignalSource(CameraConfig config, std::unique_ptr<FrameSource> frames,
                                       ProcessingHooks hooks)
    : config_(validated(std::move(config))),
      frames_(std::move(frames)),
      hooks_(hooks),
      scratch_(config_.capture.width, config_.capture.height) {
  if (!frames_) {
    throw CameraConfigError("camera '" + config_.name + "': no frame source");
  }
  const CaptureConfig& c = config_.capture;
  gray_ = cv::Mat(c.height, c.width, CV_8UC1, cv::Scalar(0));
  for (std::size_t f = 0; f < config_.features.size(); ++f) {
    for (std::size_t v = 0; v < 2; ++v) {
      if (config_.features[f].outputs[v].used) {
        routes_[route_count_++] = {f, v, config_.features[f].outputs[v]};
      }
    }
  }
  for (auto& s : feature_status_) {
    s.store(FeatureStatus::kNoFrame, std::memory_order_relaxed);
  }
  timeout_text_ = "no frame within frame_timeout_ms from " + c.device;
  reopen_text_ = "reopen " + c.device;
}

CameraSignalSource::CameraSignalSource(const CameraConfig& config)
    : CameraSignalSource(config, std::make_unique<V4l2Capture>(config.capture)) {}

CameraSignalSource::~CameraSignalSource() { stop(); }

void CameraSignalSource::start() {
  if (running_.load(std::memory_order_acquire)) {
    return;
  }
  frames_->open();
  link_.opened();
  have_sequence_ = false;
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
}

void CameraSignalSource::stop() noexcept {
  if (!running_.exchange(false, std::memory_order_acq_rel)) {
    return;
  }
  frames_->wake();
  {
    const std::lock_guard<std::mutex> lock(park_mutex_);
    park_.notify_all();
  }
  if (thread_.joinable()) {
    thread_.join();
  }
  frames_->close();
  link_.closed();
}

void CameraSignalSource::service(std::int64_t now_ns) noexcept {
  if (!running_.load(std::memory_order_acquire) || !link_.retry_due(now_ns)) {
    return;
  }
  // The processing thread does not touch the source while the link is not open.
  frames_->close();
  try {
    frames_->open();
  } catch (const CaptureError& e) {
    link_.retry_failed(reopen_text_.c_str(), e.error(), now_ns);
    return;
  } catch (const std::exception&) {
    link_.retry_failed(reopen_text_.c_str(), 0, now_ns);
    return;
  }
  const std::lock_guard<std::mutex> lock(park_mutex_);
  link_.opened();
  park_.notify_all();
}

void CameraSignalSource::run() noexcept {
  // Warm-up: one pass over the blank image touches every code path a frame takes, so nothing
  // lazily allocated is left for the loop.
  for (std::size_t f = 0; f < config_.features.size(); ++f) {
    (void)measure(gray_, config_.features[f], scratch_);
  }
  if (hooks_.loop_entry != nullptr) {
    hooks_.loop_entry("camera");
  }
  FrameInfo info;
  DeviceProblem problem;
  const std::int64_t timeout_ns =
      static_cast<std::int64_t>(config_.capture.frame_timeout_ms) * 1'000'000;
  while (running_.load(std::memory_order_acquire)) {
    if (!link_.open()) {
      std::unique_lock<std::mutex> lock(park_mutex_);
      park_.wait_for(lock, kParkCheck,
                     [this] { return !running_.load(std::memory_order_acquire) || link_.open(); });
      continue;
    }
    switch (frames_->next(timeout_ns, gray_, info, problem)) {
      case FrameStatus::kFrame:
        process_frame(info);
        break;
      case FrameStatus::kTimeout:
        counters_.timeouts.fetch_add(1, std::memory_order_relaxed);
        link_.note(timeout_text_.c_str(), ETIMEDOUT);
        break;
      case FrameStatus::kBadFrame:
        counters_.bad_frames.fetch_add(1, std::memory_order_relaxed);
        link_.note(problem.what, problem.error);
        break;
      case FrameStatus::kLost:
        have_sequence_ = false;  // a reopened device counts from anew
        link_.lost(problem.what, problem.error, monotonic_ns());
        break;
      case FrameStatus::kWoken:
        break;
    }
  }
  if (hooks_.loop_exit != nullptr) {
    hooks_.loop_exit("camera");
  }
}

void CameraSignalSource::count_sequence(std::uint32_t sequence) noexcept {
  if (have_sequence_) {
    const std::uint32_t step = sequence - last_sequence_;  // modulo 2^32: wraps count right
    if (step > 1 && step < kRestartJump) {
      counters_.dropped.fetch_add(step - 1, std::memory_order_relaxed);
    }
  }
  have_sequence_ = true;
  last_sequence_ = sequence;
}

void CameraSignalSource::process_frame(const FrameInfo& info) noexcept {
  counters_.frames.fetch_add(1, std::memory_order_relaxed);
  count_sequence(info.sequence);
  result_.sequence = info.sequence;
  result_.capture_ns = info.capture_ns;
  for (std::size_t f = 0; f < config_.features.size(); ++f) {
    result_.features[f] = measure(gray_, config_.features[f], scratch_);
  }
  results_.publish(result_);
  counters_.processed.fetch_add(1, std::memory_order_relaxed);
}

void CameraSignalSource::poll(std::int64_t /*now_ns*/, SignalFrame& frame) noexcept {
  const bool open = link_.open();
  const CameraResult& r = results_.latest();
  const bool have = results_.version() != 0;
  for (std::size_t i = 0; i < route_count_; ++i) {
    const Route& route = routes_[i];
    const std::size_t slot = route.output.frame_index;
    if (!open) {
      frame.state[slot] = SignalState::kSourceError;
      continue;
    }
    if (!have) {
      continue;  // nothing measured yet: the slot keeps kNoData
    }
    const FeatureValue& v = r.features[route.feature];
    frame.sample_ns[slot] = r.capture_ns;
    if (v.status != FeatureStatus::kFound) {
      frame.state[slot] = SignalState::kSourceError;
      continue;
    }
    const double px = route.value == 0 ? v.a : v.b;
    frame.values[static_cast<Eigen::Index>(slot)] = route.output.scale * px + route.output.offset;
    frame.state[slot] = SignalState::kValid;
  }
  if (have) {
    for (std::size_t f = 0; f < config_.features.size(); ++f) {
      feature_status_[f].store(r.features[f].status, std::memory_order_relaxed);
    }
  }
}

SourceCounters CameraSignalSource::source_counters() const noexcept {
  return {counters_.frames.load(std::memory_order_relaxed),
          counters_.bad_frames.load(std::memory_order_relaxed),
          counters_.dropped.load(std::memory_order_relaxed), 0, 0};
}

FeatureStatus CameraSignalSource::feature_status(std::size_t feature) const noexcept {
  if (feature >= kMaxFeatures) {
    return FeatureStatus::kNoFrame;
  }
  return feature_status_[feature].load(std::memory_order_relaxed);
}

}  // namespace mpos::v4l2
