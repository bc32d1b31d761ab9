#include "mpos/rt/robot_books.hpp"

#include "mpos/rt/rsi_session.hpp"

namespace mpos::rt {

const char* to_string(BooksProblem p) noexcept {
  switch (p) {
    case BooksProblem::kNone:
      return "none";
    case BooksProblem::kNoDelay:
      return "no_delay";
    case BooksProblem::kDelayUnreadable:
      return "delay_unreadable";
    case BooksProblem::kDelayInconsistent:
      return "delay_inconsistent";
  }
  return "unknown";
}

void RobotBooks::reset() noexcept {
  applied_.setZero();
  pending_.setZero();
  last_taken_.setZero();
  has_pending_ = false;
  has_delay_ = false;
  last_delay_ = 0;
  problem_ = BooksProblem::kNone;
}

Digits RobotBooks::expected() const noexcept {
  if (!has_pending_) {
    return applied_;
  }
  return relative_ ? Digits(applied_ + pending_) : pending_;
}

void RobotBooks::taken() noexcept {
  applied_ = relative_ ? Digits(applied_ + pending_) : pending_;
  last_taken_ = pending_;
}

void RobotBooks::not_taken(std::uint64_t count) noexcept {
  if (count == 0) {
    return;
  }
  if (relative_) {
    if (holdon_) {
      applied_ += last_taken_ * static_cast<std::int64_t>(count);  // each repeats the last
    }
  } else if (!holdon_) {
    applied_.setZero();
  }
}

std::int64_t RobotBooks::delay_rise(const RobotInput& in) const noexcept {
  if (!in.has_delay || !has_delay_) {
    return RsiSession::kAnyMissing;
  }
  return in.delay - last_delay_;
}

void RobotBooks::settle(std::uint64_t missing, const RobotInput& in) noexcept {
  const auto lost = static_cast<std::int64_t>(missing);
  bool was_taken = true;  // assumed where nothing says otherwise
  bool confirmed = false;
  if (in.has_delay && has_delay_) {
    const std::int64_t rise = in.delay - last_delay_;
    if (rise == lost || rise == lost + 1) {
      was_taken = rise == lost;
      confirmed = true;
    } else {
      problem_ = BooksProblem::kDelayInconsistent;
      was_taken = rise <= lost;
    }
  } else if (!in.has_delay) {
    problem_ = in.delay_invalid ? BooksProblem::kDelayUnreadable : BooksProblem::kNoDelay;
  }
  if (has_pending_) {
    if (was_taken) {
      taken();
    } else {
      not_taken(1);
    }
    // An absolute correction taken on confirmation is known whatever came before it.
    if (!relative_ && confirmed && was_taken) {
      problem_ = BooksProblem::kNone;
    }
  }
  not_taken(missing);
  has_pending_ = false;
  if (in.has_delay) {
    has_delay_ = true;
    last_delay_ = in.delay;
  }
}

void RobotBooks::sent(const Digits& rkorr) noexcept {
  pending_ = rkorr;
  has_pending_ = true;
}

}  // namespace mpos::rt
