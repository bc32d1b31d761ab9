#pragma once
// What the robot has applied: the correction it holds, in wire digits (one RKorr digit is the
// formatter's resolution), as the controller itself confirms it. Every limit is judged against
// these books, not against what mposd sent. No heap, no I/O.
//
// The controller counts the answers it did not take (late, lost, or never sent) in Delay.D,
// which it sends in every packet. Between two packets of the session, k − 1 lost in between,
// Delay.D must rise by k − 1 (the answer to the first was taken) or by k (it was not): the
// lost ones were never answered. Anything else means the books cannot be trusted. This reads
// Delay.D as a controller that judges an answer before it sends the next packet would write
// it (docs/rsi-protocol.md §3; mpos-cellsim does so).
// What an answer not taken does to the correction depends on the RKorr channel's HOLDON:
//   relative, HOLDON=0: nothing is added        absolute, HOLDON=0: the correction falls to 0
//   relative, HOLDON=1: the last one is added   absolute, HOLDON=1: the correction stays
// Without Delay.D nothing is confirmed: the books then assume every answer was taken, and say
// so (kNoDelay); motion is refused, since a lost answer would go unnoticed.

#include <Eigen/Core>
#include <cstdint>

#include "mpos/hal/robot_link.hpp"

namespace mpos::rt {

using Digits = Eigen::Matrix<std::int64_t, 6, 1>;

enum class BooksProblem : std::uint8_t {
  kNone,
  kNoDelay,            // the robot's packets carry no Delay.D
  kDelayUnreadable,    // a packet's Delay.D was not an integer
  kDelayInconsistent,  // Delay.D rose by other than the lost packets (+1 for a late answer)
};

const char* to_string(BooksProblem p) noexcept;

class RobotBooks {
 public:
  RobotBooks(bool relative, bool holdon) noexcept : relative_(relative), holdon_(holdon) {}

  // A new RSI session: the robot holds no correction.
  void reset() noexcept;
  // The next packet of the session came, `missing` lost before it: settles the answer still
  // pending and the lost packets, from the packet's Delay.D.
  void settle(std::uint64_t missing, const RobotInput& in) noexcept;
  // By how much `in`'s Delay.D rose since the last packet settled (negative when it fell;
  // RsiSession::kAnyMissing when either carried none). A packet that continues the session
  // k − 1 packets on shows a rise of k − 1 or k; after a silence that is how a robot still in
  // its session is told from one that started RSI again (it sent nothing in between).
  std::int64_t delay_rise(const RobotInput& in) const noexcept;
  // The answer just sent: its RKorr, in digits (relative: the increment; absolute: the value).
  void sent(const Digits& rkorr) noexcept;

  // The robot's correction before the pending answer (after the last settled packet).
  const Digits& applied() const noexcept { return applied_; }
  // What it holds once it takes the pending answer (applied() when none is pending).
  Digits expected() const noexcept;
  BooksProblem problem() const noexcept { return problem_; }
  bool trusted() const noexcept { return problem_ == BooksProblem::kNone; }
  std::int64_t delay() const noexcept { return last_delay_; }

 private:
  void taken() noexcept;
  void not_taken(std::uint64_t count) noexcept;

  Digits applied_ = Digits::Zero();
  Digits pending_ = Digits::Zero();     // RKorr of the answer sent and not yet settled
  Digits last_taken_ = Digits::Zero();  // RKorr of the last answer taken (what HOLDON repeats)
  std::int64_t last_delay_ = 0;
  bool relative_;
  bool holdon_;
  bool has_pending_ = false;
  bool has_delay_ = false;
  BooksProblem problem_ = BooksProblem::kNone;
};

}  // namespace mpos::rt
