#include "mpos/rt/one_side_approach.hpp"

#include <cmath>

#include "mpos/hal/dof.hpp"

namespace mpos::rt {

namespace {

// The far point counts as reached within this fraction of the overshoot, on either side: the
// last leg is then at least three quarters of it, which takes up a play smaller than the
// overshoot, and starts from about the same point every time.
constexpr double kReachedFraction = 0.25;

double side(const LoopParams& p, Eigen::Index d) {
  return static_cast<double>(p.approach_side[static_cast<std::size_t>(d)]);
}

}  // namespace

void OneSideApproach::reset() noexcept {
  phase_ = Phase::kStart;
  approaches_ = 0;
  aim_.setZero();
  smoothed_.setZero();
}

void OneSideApproach::go_far(const LoopParams& p) noexcept {
  phase_ = Phase::kFar;
  ++approaches_;
  for (Eigen::Index d = 0; d < 6; ++d) {
    aim_[d] = -side(p, d) * p.approach_overshoot[d];
  }
}

bool OneSideApproach::reached_far_point(const PoseVector& delta_r,
                                        const LoopParams& p) const noexcept {
  for (Eigen::Index d = 0; d < 6; ++d) {
    const double s = side(p, d);
    const double o = p.approach_overshoot[d];
    if (s != 0.0 && !(std::abs(s * delta_r[d] + o) <= kReachedFraction * o)) {
      return false;
    }
  }
  return true;
}

bool OneSideApproach::overshot(const LoopParams& p) const noexcept {
  for (Eigen::Index d = 0; d < 6; ++d) {
    const double tol = is_rotational(static_cast<Dof>(d)) ? p.tolerance_deg : p.tolerance_mm;
    if (side(p, d) * smoothed_[d] > tol) {
      return true;
    }
  }
  return false;
}

const PoseVector& OneSideApproach::aim(const PoseVector& delta_r, const LoopParams& p) noexcept {
  // An exponential average with half the hold time as its time constant.
  const double half_hold = 0.5 * p.hold_s;
  const double k = half_hold > p.cycle_s ? 1.0 - std::exp(-p.cycle_s / half_hold) : 1.0;
  smoothed_ = phase_ == Phase::kStart ? delta_r : (smoothed_ + k * (delta_r - smoothed_)).eval();
  switch (phase_) {
    case Phase::kStart: {
      bool any = false;
      for (const std::int8_t s : p.approach_side) {
        any = any || s != 0;
      }
      if (any) {
        go_far(p);
      } else {
        phase_ = Phase::kPlain;  // nothing configured
      }
      break;
    }
    case Phase::kFar:
      if (reached_far_point(delta_r, p)) {
        phase_ = Phase::kLastLeg;
        aim_.setZero();
        smoothed_ = delta_r;  // the way to the far point is no overshoot
      }
      break;
    case Phase::kLastLeg:
      if (overshot(p)) {
        if (approaches_ < kMaxApproaches) {
          go_far(p);
        } else {
          phase_ = Phase::kPlain;
        }
      }
      break;
    case Phase::kPlain:
      break;
  }
  return aim_;
}

}  // namespace mpos::rt
