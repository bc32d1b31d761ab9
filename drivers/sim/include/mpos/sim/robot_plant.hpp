#pragma once
// The robot controller and arm as KUKA RSI sees them: a robot program that moves to program
// poses, an RSI correction that the controller holds (the total, whichever correction mode
// produced it), a dead time and a first-order servo lag before the arm follows it, and the
// mechanics between the pose the controller reports (<RIst>) and where the tool really is.
//
// Timing: step() is one controller cycle of length dt. A correction first passed in call i
// starts to act in call i + delay_cycles; reported_pose() after that call has moved by
// 1 − e^(−dt/lag_s) of the change, and after lag_s/dt such calls by 1 − 1/e ≈ 63 %.
//
// What is simplified: the correction is added per DOF to the program pose (X Y Z in mm, A B C in
// degrees), which is exact for translations and a small-angle approximation for rotations; the
// mechanics (backlash, jitter) and the repeatability error act per Cartesian DOF too.

#include <cstdint>
#include <vector>

#include "mpos/hal/pose.hpp"
#include "mpos/sim/robot_mechanics.hpp"
#include "mpos/training/gaussian_noise.hpp"

namespace mpos::sim {

struct RobotPlantConfig {
  int delay_cycles = 2;            // cycles from receiving an RKorr to it starting to act
  double lag_s = 0.016;            // first-order time constant of the servo response; 0: none
  MechanicsConfig mechanics;       // backlash ~0.15 mm, jitter
  double repeatability_mm = 0.15;  // each move to a program pose lands within ± this (uniform)
  double repeatability_deg = 0.005;
};

class RobotPlant {
 public:
  // Starts at rest at `program_pose` with no correction and a first repeatability draw.
  // Throws std::invalid_argument for a negative or non-finite setting (delay_cycles at most
  // 10000).
  RobotPlant(const RobotPlantConfig& config, const PoseVector& program_pose, std::uint64_t seed);

  // A robot program motion to `program_pose`: the correction is reset to zero (also the one
  // still in the dead time), the arm lands with a new repeatability error, and the backlash is
  // in the middle of its play again.
  void move_to(const PoseVector& program_pose);

  // One controller cycle of dt seconds (> 0): the total RSI correction the controller holds
  // now. Throws std::invalid_argument for dt <= 0 or a non-finite correction.
  void step(const PoseVector& correction_total, double dt);

  // A process force pushes the tool along `push` (RobotMechanics::press) while the arm holds.
  void press(const PoseVector& push);

  // What <RIst> reports: program pose + the delayed, lagged correction.
  PoseVector reported_pose() const { return program_ + applied_; }
  // Where the tool really is: reported + backlash play + jitter + repeatability error.
  const PoseVector& tool_pose() const { return tool_; }

  const PoseVector& program_pose() const { return program_; }  // what <RSol> reports
  const PoseVector& applied_correction() const { return applied_; }
  const PoseVector& repeatability_error() const { return repeat_error_; }
  const RobotPlantConfig& config() const { return config_; }

 private:
  void draw_repeatability();

  RobotPlantConfig config_;
  PoseVector program_;
  PoseVector applied_ = PoseVector::Zero();  // the correction the arm follows (lagged)
  std::vector<PoseVector> dead_time_;        // the last delay_cycles corrections, a ring
  std::size_t dead_time_head_ = 0;
  PoseVector repeat_error_ = PoseVector::Zero();
  GaussianNoise draws_;  // repeatability draws and the mechanics' seeds
  RobotMechanics mechanics_;
  PoseVector tool_;
};

}  // namespace mpos::sim
