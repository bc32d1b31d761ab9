#pragma once
// The last N positions of something that moves (a tracked part), each with its time, and the
// straight line through them by least squares: its slope is the velocity, its standard error
// says whether that velocity stands out of the positions' scatter. Fixed size, no heap, for the
// compute thread: the controller's own estimate of the part's velocity and a conveyor
// encoder's both use it.

#include <array>
#include <cmath>
#include <cstddef>

#include "mpos/hal/pose.hpp"

namespace mpos::rt {

template <std::size_t N>
class LineFitWindow {
  static_assert(N >= 3, "a line and its scatter need three points");

 public:
  void reset() noexcept { count_ = 0; }

  // A position at time t (seconds; increasing).
  void push(double t, const PoseVector& x) noexcept {
    head_ = (head_ + 1) % N;
    t_[head_] = t;
    x_[head_] = x;
    count_ = count_ < N ? count_ + 1 : N;
  }

  bool full() const noexcept { return count_ == N; }
  std::size_t count() const noexcept { return count_; }
  double newest_time() const noexcept { return t_[head_]; }

  // The fitted slope (per second) and its standard error, per DOF, over a full window. Times
  // that all coincide give a zero slope with an infinite error.
  void fit(PoseVector& slope, PoseVector& slope_se) const noexcept {
    double mean_t = 0.0;
    PoseVector mean_x = PoseVector::Zero();
    for (std::size_t i = 0; i < N; ++i) {
      mean_t += t_[i];
      mean_x += x_[i];
    }
    mean_t /= static_cast<double>(N);
    mean_x /= static_cast<double>(N);
    double den = 0.0;
    PoseVector num = PoseVector::Zero();
    for (std::size_t i = 0; i < N; ++i) {
      den += (t_[i] - mean_t) * (t_[i] - mean_t);
      num += (t_[i] - mean_t) * (x_[i] - mean_x);
    }
    if (!(den > 0.0)) {
      slope.setZero();
      slope_se.setConstant(INFINITY);
      return;
    }
    slope = num / den;
    PoseVector scatter = PoseVector::Zero();
    for (std::size_t i = 0; i < N; ++i) {
      scatter += (x_[i] - mean_x - slope * (t_[i] - mean_t)).cwiseAbs2();
    }
    slope_se = (scatter / ((static_cast<double>(N) - 2.0) * den)).cwiseSqrt();
  }

 private:
  std::array<double, N> t_{};
  std::array<PoseVector, N> x_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace mpos::rt
