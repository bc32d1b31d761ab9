#include "mpos/rt/answer_governor.hpp"

#include <algorithm>
#include <cmath>

namespace mpos::rt {

namespace {

// Whole digits within `value`: a limit of 0.5 mm is 5000 digits, not 4999 by rounding error.
std::int64_t digits_within(double value, double resolution) {
  return static_cast<std::int64_t>(std::floor(value / resolution + 1e-6));
}

bool rotational(Eigen::Index d) { return d >= 3; }

}  // namespace

AnswerGovernor::AnswerGovernor(const GovernorLimits& limits) noexcept : limits_(limits) {
  for (Eigen::Index d = 0; d < 6; ++d) {
    const bool rot = rotational(d);
    step_cap_[d] = digits_within(rot ? limits.max_step_deg : limits.max_step_mm, limits.resolution);
    offset_cap_[d] =
        digits_within(rot ? limits.max_offset_deg : limits.max_offset_mm, limits.resolution);
    rate_cap_[d] =
        digits_within(rot ? limits.max_rate_deg_s : limits.max_rate_mm_s, limits.resolution);
  }
}

PoseVector AnswerGovernor::to_units(const Digits& d) const noexcept {
  return d.cast<double>() * limits_.resolution;
}

Digits AnswerGovernor::to_digits(const PoseVector& v) const noexcept {
  Digits out;
  for (Eigen::Index d = 0; d < 6; ++d) {
    out[d] = std::isfinite(v[d])
                 ? static_cast<std::int64_t>(std::llround(v[d] / limits_.resolution))
                 : 0;
  }
  return out;
}

Digits AnswerGovernor::next(const Digits& held, const PoseVector& target, std::int64_t period_ns,
                            std::int64_t now_ns) noexcept {
  recent_.forget_before(now_ns);
  if (recent_.full()) {
    return held;  // a second's worth of answers and more: the robot sends faster than allowed
  }
  const double seconds = static_cast<double>(period_ns) * 1e-9;
  Digits next = held;
  Digits moved = Digits::Zero();
  for (Eigen::Index d = 0; d < 6; ++d) {
    if ((limits_.dof_mask & (1U << static_cast<unsigned>(d))) == 0 || !std::isfinite(target[d])) {
      continue;
    }
    const bool rot = rotational(d);
    const std::int64_t speed_cap = digits_within(
        (rot ? limits_.max_speed_deg_s : limits_.max_speed_mm_s) * seconds, limits_.resolution);
    const std::int64_t cap = std::max<std::int64_t>(
        0, std::min({step_cap_[d], speed_cap, rate_cap_[d] - recent_.sum()[d]}));
    const std::int64_t wanted = std::clamp<std::int64_t>(
        std::llround(target[d] / limits_.resolution), -offset_cap_[d], offset_cap_[d]);
    const std::int64_t step = std::clamp(wanted - held[d], -cap, cap);
    next[d] = held[d] + step;
    moved[d] = step < 0 ? -step : step;
  }
  recent_.add(moved, now_ns);
  return next;
}

}  // namespace mpos::rt
