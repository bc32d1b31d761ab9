#include "log_throttle.hpp"

namespace mpos::daemon {

namespace {
constexpr std::int64_t kSecondNs = 1'000'000'000;
}  // namespace

void LogThrottle::event(Kind kind, std::int64_t now_ns, const std::string& line, const char* what) {
  Window& w = windows_[kind];
  if (w.open && now_ns - w.started_ns >= kSecondNs) {
    flush(now_ns);
  }
  if (!w.open) {
    sink_(line);
    w = Window{now_ns, 0, what, true};
    return;
  }
  ++w.suppressed;
}

void LogThrottle::flush(std::int64_t now_ns, bool all) {
  for (Window& w : windows_) {
    if (!w.open || (!all && now_ns - w.started_ns < kSecondNs)) {
      continue;
    }
    if (w.suppressed > 0) {
      sink_(std::to_string(w.suppressed) + " more " + w.what + " in the last second");
    }
    w.open = false;
  }
}

}  // namespace mpos::daemon
