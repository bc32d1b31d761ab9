#pragma once
// The last gate before the wire: from the correction the robot holds (the books) and the
// offset the compute stage wants, the correction the robot will hold after this answer, within
// every configured limit as the robot will see it:
//   step    at most max_step per packet,
//   speed   at most max_speed over the period the robot's packets are judged to come at
//           (packet_period.hpp: the configured cycle, or less when the robot is faster),
//   rate    at most max_rate of correction within any one second (every answer sent counts,
//           taken or not, so a resent correction is never under-counted),
//   offset  never beyond ±max_offset in total.
// A backlog (a late answer, a silence, two commands between packets) is paced out at these
// limits from where the robot is, never sent as one step. Everything is in whole wire digits,
// rounded towards zero where a limit cuts, so what the robot parses is what was judged.
// No heap, no I/O.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/rt/robot_books.hpp"
#include "mpos/rt/window_sum.hpp"

namespace mpos::rt {

struct GovernorLimits {
  double resolution = 1e-4;      // mm or deg per wire digit
  std::uint8_t dof_mask = 0x07;  // bit d: DOF d is driven (X = bit 0 … C = bit 5)
  double max_step_mm = 0.5;
  double max_step_deg = 0.05;
  double max_speed_mm_s = 10.0;
  double max_speed_deg_s = 1.0;
  double max_rate_mm_s = 25.0;
  double max_rate_deg_s = 2.5;
  double max_offset_mm = 10.0;
  double max_offset_deg = 2.0;
};

class AnswerGovernor {
 public:
  // Answers a robot may send in one second at the fastest cycle mposd accepts (4 ms), with
  // room to spare; when the window is full of answers under a second old, nothing new is sent.
  static constexpr std::size_t kRateWindow = 512;

  explicit AnswerGovernor(const GovernorLimits& limits) noexcept;

  // The correction the robot should hold after this answer (digits), moving from `held`
  // towards `target` (mm, deg), over a packet period of period_ns.
  Digits next(const Digits& held, const PoseVector& target, std::int64_t period_ns,
              std::int64_t now_ns) noexcept;

  // Converts between digits and mm/deg.
  PoseVector to_units(const Digits& d) const noexcept;
  Digits to_digits(const PoseVector& v) const noexcept;  // nearest digit

 private:
  GovernorLimits limits_;
  Digits step_cap_;
  Digits offset_cap_;
  Digits rate_cap_;
  WindowSum<Digits, kRateWindow> recent_{1'000'000'000};  // |change| of every answer sent
};

}  // namespace mpos::rt
