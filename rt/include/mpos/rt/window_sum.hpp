#pragma once
// A running sum over a sliding window of time, in a fixed ring (no heap): what every rate limit
// needs, how much correction went out within any one second. What is older than the span is
// forgotten on forget_before(); a full ring is the caller's to judge (a limit must not
// under-count, so it holds rather than dropping the oldest early).
// Value is a fixed-size Eigen vector (PoseVector, Digits): it has Zero() and + and −.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mpos::rt {

template <typename Value, std::size_t Capacity>
class WindowSum {
 public:
  explicit WindowSum(std::int64_t span_ns) noexcept : span_ns_(span_ns) {}

  void forget_before(std::int64_t now_ns) noexcept {
    while (count_ > 0 && now_ns - at_[oldest()] >= span_ns_) {
      drop_oldest();
    }
  }
  bool full() const noexcept { return count_ == Capacity; }
  void drop_oldest() noexcept {
    sum_ -= values_[oldest()];
    --count_;
  }
  // Adds `v` at `at_ns`; when the ring is full the oldest value goes first.
  void add(const Value& v, std::int64_t at_ns) noexcept {
    if (full()) {
      drop_oldest();
    }
    values_[head_] = v;
    at_[head_] = at_ns;
    sum_ += v;
    head_ = (head_ + 1) % Capacity;
    ++count_;
  }
  const Value& sum() const noexcept { return sum_; }

 private:
  std::size_t oldest() const noexcept { return (head_ + Capacity - count_) % Capacity; }

  std::int64_t span_ns_;
  std::array<Value, Capacity> values_{};
  std::array<std::int64_t, Capacity> at_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  Value sum_ = Value::Zero();
};

}  // namespace mpos::rt
