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
//
// Tracking a moving part (a conveyor), the predictive controller also feeds the part's velocity
// forward: the target's position in this motion's frame is the modelled robot offset less its
// deviation (response − Δr), its velocity v the slope of a straight line fitted to the last
// kVelocityWindow of those, and the command aims where the target will be once it has acted
// (the dead time and the lag a first-order servo adds to a ramp) and moves by v·cycle besides.
// Without it the robot lags the part by about v × (dead time + lag) plus what the gain leaves (0.06
// mm at 1 mm/s, 6 mm at 100 mm/s at 12 ms on the simulated cell). Only along the configured
// conveyor DOFs (LoopParams::conveyor_mask), and with the robot's play (measured by the training)
// in the model of where the tool is: see estimate_velocity.

#include <array>
#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/rt/active_model.hpp"
#include "mpos/rt/line_fit_window.hpp"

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
  // `feed_forward`: the target moves; estimate its velocity and feed it forward (predictive
  // only; see the file comment). `measured_velocity` (per second; a conveyor encoder's), when
  // given, is fed forward instead of the estimate.
  // `robot_applied`: what the robot holds by the RSI stage's books, when known. The response
  // model then starts each command's dead time when it really went out: a command that missed
  // its answer (compute overran, the answer was late) reaches the robot a cycle later, and a
  // model that took it as sent on time would see the part jump by a cycle's travel (1.2 mm at
  // 100 mm/s) and feed that forward for a whole velocity window.
  PoseVector increment(const PoseVector& delta_r, const PoseVector& commanded, const LoopParams& p,
                       bool feed_forward = false, const PoseVector* measured_velocity = nullptr,
                       const PoseVector* robot_applied = nullptr) noexcept;

  // The target's velocity the last feed-forward step used (per second; zero until the window
  // is full): the estimate, or the measured velocity it was given.
  const PoseVector& target_velocity() const noexcept { return velocity_; }

  // What has been commanded but, by the response model, not carried out yet (either kind of
  // controller): the robot is still moving while this is not small.
  const PoseVector& in_flight() const noexcept { return in_flight_; }

  static constexpr int kMaxDelayCycles = 63;
  static constexpr std::size_t kVelocityWindow = 32;
  // A velocity is fed forward only where its slope is this many standard errors from zero.
  static constexpr double kSignificance = 4.0;

 private:
  // Offsets sent to the robot in the last cycles, newest at head_: the dead-time line.
  std::array<PoseVector, kMaxDelayCycles + 1> history_{};
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
  PoseVector base_ = PoseVector::Zero();      // commanded offset when the motion began
  PoseVector response_ = PoseVector::Zero();  // modelled robot offset (relative to base_)
  PoseVector in_flight_ = PoseVector::Zero();
  bool started_ = false;
  // The target's last positions (response − Δr), for its velocity; timed by step count.
  LineFitWindow<kVelocityWindow> target_;
  std::uint64_t target_steps_ = 0;
  PoseVector velocity_ = PoseVector::Zero();
  // Where the response model puts the tool itself: response_ through the play (LoopParams::
  // backlash), so that a command reversing within the play is not taken for the target moving.
  PoseVector tool_ = PoseVector::Zero();
  void estimate_velocity(const PoseVector& target, double cycle_s, std::uint8_t dofs) noexcept;
};

}  // namespace mpos::rt
