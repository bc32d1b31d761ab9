#include "mpos/rt/packet_period.hpp"

#include <algorithm>

namespace mpos::rt {

void PacketPeriod::reset() noexcept {
  head_ = 0;
  count_ = 0;
  has_last_ = false;
  period_ns_ = 0;
  off_run_ = 0;
  on_run_ = 0;
  mismatch_ = false;
}

void PacketPeriod::add(std::int64_t received_ns, std::uint64_t steps) noexcept {
  if (has_last_ && steps > 0) {
    intervals_[head_] = (received_ns - last_ns_) / static_cast<std::int64_t>(steps);
    head_ = (head_ + 1) % kIntervals;
    count_ = std::min(count_ + 1, kIntervals);
  }
  last_ns_ = received_ns;
  has_last_ = true;
  if (!ready()) {
    return;
  }
  std::array<std::int64_t, kIntervals> sorted = intervals_;
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(count_ / 2);
  std::nth_element(sorted.begin(), middle, sorted.begin() + static_cast<std::ptrdiff_t>(count_));
  period_ns_ = *middle;
  const bool is_off = off(period_ns_);
  off_run_ = is_off ? off_run_ + 1 : 0;
  on_run_ = is_off ? 0 : on_run_ + 1;
  if (off_run_ >= kIntervals) {
    mismatch_ = true;
  } else if (on_run_ >= kIntervals) {
    mismatch_ = false;
  }
}

}  // namespace mpos::rt
