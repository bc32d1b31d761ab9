#pragma once
// Positioning that ends with a motion in one configured direction per DOF (issue 14, 2c), so
// that the robot's play is always taken up on the same flank of its gears when it stops.
//
// Why: the sensors see the tool, so the loop puts the tool at its target whatever the play.
// But where the drive holds the tool then depends on the last direction of motion: coming from
// below, the tool rests on the flank that pushed it up; from above, on the other. A process
// force after positioning (pressing, screwing, a gripper closing, a cable pulling) pushes it
// across the play to the other flank, up to the full backlash (about 0.15 mm on the paper's
// robot). A tool that last moved against that force is held by the flank the force presses on,
// and stays. This is the unidirectional positioning of machine tools; its direction
// (LoopParams::approach_side) is the one the process itself then pushes in, against the
// reaction it puts on the tool (a press-fit going −Z: approach −Z).
//
// How: at the start of every positioning each configured DOF first aims past its target by
// the overshoot, on the far side (the deviation the loop drives to is −side·overshoot instead
// of zero). Once every configured DOF is within a quarter of the overshoot of that far point,
// all aim at zero together. The loop's controllers are linear with one gain for every DOF and
// scale speed uniformly, so that last leg is a straight line along the approach vector: every
// joint of a real arm (whose play is in its joints, not per Cartesian DOF) then also moves in
// the same direction at the end every time, since a few millimetres of correction leave the
// arm's Jacobian unchanged. The far point is always visited, even when the target lies
// ahead in the approach direction (the loop then goes to it and on without turning): coming
// straight from the program pose, the last leg's direction would depend on where the part is.
// Should the tool still overshoot its target in the approach direction on the last leg (by
// more than the stop tolerance, as a smoothed deviation), bringing it back would turn the play
// over; the approach starts again from the far point instead, at most kMaxApproaches times per
// positioning, then the loop converges as it would without one.
//
// Fixed-size state, noexcept: it runs on the compute thread.

#include <array>
#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/rt/active_model.hpp"

namespace mpos::rt {

class OneSideApproach {
 public:
  static constexpr std::uint8_t kMaxApproaches = 3;

  // A new positioning (or none): the far point is visited first again.
  void reset() noexcept;

  // The deviation the loop should drive to this cycle (zero on DOFs without an approach
  // side), given this cycle's measured deviation Δr. Measured, not predicted: the far point
  // must really have been reached (the predictor's model of the robot may be off), and
  // whatever is still in flight then only takes the tool a little further.
  const PoseVector& aim(const PoseVector& delta_r, const LoopParams& p) noexcept;

  // Some DOF is still on its way to the far point: positioning is not done.
  bool pending() const noexcept { return phase_ == Phase::kFar; }
  // Far points visited in this positioning (0 without an approach side).
  std::uint8_t approaches() const noexcept { return approaches_; }

 private:
  // kPlain: aims at the target itself (no side configured, or the approaches given up).
  enum class Phase : std::uint8_t { kStart, kFar, kLastLeg, kPlain };

  void go_far(const LoopParams& p) noexcept;
  bool reached_far_point(const PoseVector& delta_r, const LoopParams& p) const noexcept;
  bool overshot(const LoopParams& p) const noexcept;

  Phase phase_ = Phase::kStart;
  std::uint8_t approaches_ = 0;
  PoseVector aim_ = PoseVector::Zero();
  // Δr smoothed over about the stop criterion's hold time, so that sensor noise is not taken
  // for an overshoot.
  PoseVector smoothed_ = PoseVector::Zero();
};

}  // namespace mpos::rt
