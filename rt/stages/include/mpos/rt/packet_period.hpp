#pragma once
// The robot's real packet period, measured from the session's packets: the speed limit holds
// over the time the robot really takes per packet, and a robot that sends every 4 ms against a
// configuration of 12 ms (or the other way round) is found out and named. No heap, no I/O.
//
// The period is the median of the last kIntervals intervals per IPOC step, so a scheduling
// stall that delivers three packets at once moves it by nothing. It counts as wrong when it
// is outside ±30 % of the configured cycle for kIntervals packets in a row (KUKA's cycles are
// 4 and 12 ms: a wrong one is off by a factor of three), and right again after as many in
// tolerance.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mpos::rt {

class PacketPeriod {
 public:
  static constexpr std::size_t kIntervals = 32;
  static constexpr std::size_t kMinIntervals = 8;

  explicit PacketPeriod(std::int64_t cycle_ns) noexcept : cycle_ns_(cycle_ns) {}

  void reset() noexcept;
  // A packet of the session, `steps` IPOC steps after the previous one.
  void add(std::int64_t received_ns, std::uint64_t steps) noexcept;

  bool ready() const noexcept { return count_ >= kMinIntervals; }
  std::int64_t period_ns() const noexcept { return period_ns_; }  // 0 until ready
  bool mismatch() const noexcept { return mismatch_; }

 private:
  std::int64_t cycle_ns_;
  std::array<std::int64_t, kIntervals> intervals_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::int64_t last_ns_ = 0;
  bool has_last_ = false;
  std::int64_t period_ns_ = 0;
  std::size_t off_run_ = 0;  // consecutive medians outside tolerance
  std::size_t on_run_ = 0;   // consecutive medians within it
  bool mismatch_ = false;
};

}  // namespace mpos::rt
