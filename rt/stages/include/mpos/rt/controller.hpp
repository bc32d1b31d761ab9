#pragma once
// The controllers that turn the measured deviation Δr into this cycle's correction increment.
// Both run on the compute thread: fixed-size state, no heap, noexcept.
//
// - Proportional (the paper's, 4.3): increment = −Kp·Δr.
// - Predictive (the default): the same law on the deviation the robot will have once the
//   corrections already sent have acted. The robot answers a correction only after a dead time
//   (the RSI answer, the controller's interpolation, the sensor's sampling) and with a lag, so
//   Δr still contains corrections that are on their way; a P controller that ignores them must
//   keep Kp small or it overshoots. The predictor keeps a model of that response (dead time in
//   cycles and a first-order lag, both measured by the training) and subtracts what is still in
//   flight — a Smith predictor — which lets the gain be high without overshoot.
// Both scale the increment down uniformly (translation and rotation each) to the configured
// speed.

#include <array>
#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/rt/active_model.hpp"

namespace mpos::rt {

// Scales `inc` so that no translation exceeds max_speed_mm_s·cycle and no rotation
// max_speed_deg_s·cycle, keeping its direction.
PoseVector limit_speed(const PoseVector& inc, const LoopParams& p) noexcept;

// The proportional controller on its own (no state): −Kp·Δr, speed-limited.
PoseVector controller_increment(const PoseVector& delta_r, const LoopParams& p) noexcept;

class Controller {
 public:
  // Forget the history: a new motion, or the robot's offset was reset.
  void reset() noexcept;

  // The increment for this cycle, given Δr and the correction offset commanded so far in this
  // motion (what the robot has been told, whether or not it has acted on it yet).
  // The kind, gains and response model come from p.
  PoseVector increment(const PoseVector& delta_r, const PoseVector& commanded,
                       const LoopParams& p) noexcept;

  // What has been commanded but, by the response model, not carried out yet (either kind of
  // controller): the robot is still moving while this is not small.
  const PoseVector& in_flight() const noexcept { return in_flight_; }

  static constexpr int kMaxDelayCycles = 63;

 private:
  // Commanded offsets of the last cycles, newest at head_: the dead-time line.
  std::array<PoseVector, kMaxDelayCycles + 1> history_{};
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
  PoseVector base_ = PoseVector::Zero();      // commanded offset when the motion began
  PoseVector response_ = PoseVector::Zero();  // modelled robot offset (relative to base_)
  PoseVector in_flight_ = PoseVector::Zero();
  bool started_ = false;
};

}  // namespace mpos::rt
