#pragma once
// The robot's real packet period, measured from the session's packets: the speed limit holds
// over the time the robot really takes per packet, and a robot that sends every 4 ms against a
// configuration of 12 ms (or the other way round) is found out and named. No heap, no I/O.
//
// The period is the median of the last kIntervals intervals per IPOC step, from the kernel's
// arrival stamps, so a scheduling stall that delivers three packets at once moves it by
// nothing. It counts as wrong when it is more than 10 % off the configured cycle for
// kIntervals packets in a row (KUKA's cycles are 4 and 12 ms: a wrong one is off by a factor
// of three; the median on a loaded development VM is within 1 %), and right again after as many
// within.
// What corrections are paced by: the configured cycle while the period agrees with it (a
// controller's cycle is exact; the median only carries timing noise), else 90 % of the median
// when that is shorter, so a robot faster than configured is never driven faster than the
// limits, even before the mismatch is declared. Never longer than the cycle: packets that
// arrive slower (held back, lost on the way) do not make the robot apply answers slower, and
// pacing by their spacing let one answer carry two cycles' worth of motion (seen in the hostile
// e2e: 0.215 mm in one 12 ms answer against 10 mm/s).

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
  // The period a correction per packet is judged over (see above).
  std::int64_t pacing_ns() const noexcept {
    const std::int64_t faster = period_ns_ * 9 / 10;
    return ready() && off(period_ns_) && faster < cycle_ns_ ? faster : cycle_ns_;
  }

 private:
  bool off(std::int64_t period) const noexcept {
    return period * 10 < cycle_ns_ * 9 || period * 10 > cycle_ns_ * 11;
  }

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
