#pragma once
// What lies between the pose a robot controller reports and where its tool really is: gear
// backlash (play), a little servo jitter, and the repeatability with which it reaches a
// commanded pose. Per Cartesian DOF, which is a simplification of joint-space effects that
// shows the same hysteresis in a trace (paper 4.2, Fig. 3).

#include <cstdint>

#include "mpos/hal/pose.hpp"
#include "mpos/training/gaussian_noise.hpp"

namespace mpos::sim {

struct MechanicsConfig {
  // Full width of the play per DOF (mm, deg): reversing the motion leaves the tool behind by
  // this much until the play is taken up. The paper's robot showed about 0.15 mm.
  PoseVector backlash = (PoseVector() << 0.15, 0.15, 0.15, 0.01, 0.01, 0.01).finished();
  // Standard deviation of the servo jitter on the actual pose, per DOF.
  PoseVector jitter_sigma =
      (PoseVector() << 0.002, 0.002, 0.002, 0.0002, 0.0002, 0.0002).finished();
};

class RobotMechanics {
 public:
  // Starts at rest at `pose`, in the middle of the play on every DOF: how the play was last
  // taken up is not known, and the middle is the expectation over approach directions.
  RobotMechanics(const MechanicsConfig& config, const PoseVector& pose, std::uint64_t seed);

  // Advances to a new commanded pose and returns the actual tool pose.
  PoseVector step(const PoseVector& commanded);

  // A process force after positioning pushes the tool along `push` (per DOF −1, 0 or +1), with
  // the arm held at `commanded`: across the play to the flank it presses the tool against.
  // Returns how far the tool moved; it stays there (friction) until the drive moves it again.
  PoseVector press(const PoseVector& push, const PoseVector& commanded);

 private:
  MechanicsConfig config_;
  PoseVector engaged_;  // the position the play leaves the tool at, per DOF
  GaussianNoise noise_;
};

}  // namespace mpos::sim
