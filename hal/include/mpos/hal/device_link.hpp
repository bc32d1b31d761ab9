#pragma once
// Who may touch a device's handle (a socket, a video fd, a GPIO request) right now, handed
// between a source's RT poll and its non-RT recovery without a lock (ros2_control's hardware
// lifecycle, split so the RT side never blocks on a reopen):
//   kOpen   the RT thread reads the device; nobody else touches the handle.
//   kLost   the RT thread saw it fail, recorded why and stopped touching the handle; the
//           source's signals read kSourceError until it is back.
//   kClosed not open (before start, after stop, or a reopen that failed); the non-RT side owns
//           the handle and retries with back-off.
// The RT side only ever moves kOpen → kLost; the non-RT side moves kLost/kClosed → kOpen with a
// release store once the new handle is ready, so the RT thread's acquire load sees it whole.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <system_error>

namespace mpos {

enum class DeviceState : std::uint8_t { kClosed, kOpen, kLost };

inline const char* to_string(DeviceState s) noexcept {
  switch (s) {
    case DeviceState::kClosed:
      return "closed";
    case DeviceState::kOpen:
      return "open";
    case DeviceState::kLost:
      return "lost";
  }
  return "?";
}

// Why a device stopped working last: `what` is a static string naming the step and the device
// ("read can0", "VIDIOC_DQBUF /dev/video0"), `error` the errno (0: none applies).
struct DeviceProblem {
  const char* what = "";
  int error = 0;
};

// "what (errno text)", for messages and status (non-RT: it allocates).
inline std::string describe(const DeviceProblem& p) {
  std::string text = p.what;
  if (p.error != 0) {
    text += " (" + std::system_category().message(p.error) + ")";
  }
  return text;
}

class DeviceLink {
 public:
  // First retry after this, doubling per failed attempt up to the ceiling: a device that is
  // unplugged for minutes costs one open attempt every few seconds, not a busy loop.
  static constexpr std::int64_t kFirstRetryNs = 100'000'000;
  static constexpr std::int64_t kMaxRetryNs = 5'000'000'000;

  DeviceState state() const noexcept { return state_.load(std::memory_order_acquire); }
  bool open() const noexcept { return state() == DeviceState::kOpen; }

  // RT: the device failed while open. Records why; the handle is the non-RT side's from now.
  void lost(const char* what, int error, std::int64_t now_ns) noexcept {
    note(what, error);
    losses_.fetch_add(1, std::memory_order_relaxed);
    retry_at_ns_.store(now_ns, std::memory_order_relaxed);  // the first reopen is due at once
    state_.store(DeviceState::kLost, std::memory_order_release);
  }

  // Non-RT: the handle is ready (after start or a reopen).
  void opened() noexcept {
    if (losses_.load(std::memory_order_relaxed) > 0 || attempts_ > 0) {
      reopens_.fetch_add(1, std::memory_order_relaxed);
    }
    attempts_ = 0;
    state_.store(DeviceState::kOpen, std::memory_order_release);
  }

  // Non-RT: the handle was closed (at stop, or before a reopen).
  void closed() noexcept { state_.store(DeviceState::kClosed, std::memory_order_release); }

  // Non-RT: is a reopen due now? True once the back-off since the last failure has passed.
  bool retry_due(std::int64_t now_ns) const noexcept {
    const DeviceState s = state();
    return s != DeviceState::kOpen && now_ns >= retry_at_ns_.load(std::memory_order_relaxed);
  }

  // Non-RT: a reopen failed; the next is due after a longer wait.
  void retry_failed(const char* what, int error, std::int64_t now_ns) noexcept {
    note(what, error);
    const std::int64_t wait =
        std::min(kMaxRetryNs, kFirstRetryNs << std::min<std::uint32_t>(attempts_, 6));
    ++attempts_;
    retry_at_ns_.store(now_ns + wait, std::memory_order_relaxed);
    state_.store(DeviceState::kClosed, std::memory_order_release);
  }

  // Any thread: a problem the source saw that does not lose the device (an error frame, a
  // dropped video buffer): counted and remembered as the last error.
  void note(const char* what, int error) noexcept {
    error_.store(error, std::memory_order_relaxed);
    what_.store(what, std::memory_order_relaxed);
    errors_.fetch_add(1, std::memory_order_relaxed);
  }

  DeviceProblem last_problem() const noexcept {
    return {what_.load(std::memory_order_relaxed), error_.load(std::memory_order_relaxed)};
  }
  std::uint64_t errors() const noexcept { return errors_.load(std::memory_order_relaxed); }
  std::uint64_t losses() const noexcept { return losses_.load(std::memory_order_relaxed); }
  std::uint64_t reopens() const noexcept { return reopens_.load(std::memory_order_relaxed); }

 private:
  std::atomic<DeviceState> state_{DeviceState::kClosed};
  std::atomic<const char*> what_{""};
  std::atomic<int> error_{0};
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<std::uint64_t> losses_{0};
  std::atomic<std::uint64_t> reopens_{0};
  std::atomic<std::int64_t> retry_at_ns_{0};
  std::uint32_t attempts_ = 0;  // non-RT only
};

}  // namespace mpos
