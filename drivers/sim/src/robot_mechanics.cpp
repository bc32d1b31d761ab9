#include "mpos/sim/robot_mechanics.hpp"

namespace mpos::sim {

RobotMechanics::RobotMechanics(const MechanicsConfig& config, const PoseVector& pose,
                               std::uint64_t seed)
    : config_(config), engaged_(pose), noise_(seed) {}

PoseVector RobotMechanics::step(const PoseVector& commanded) {
  PoseVector actual;
  for (Eigen::Index d = 0; d < 6; ++d) {
    const double half = 0.5 * config_.backlash[d];
    // Inside the play the tool stays where it is; beyond it, it is dragged along.
    if (commanded[d] - engaged_[d] > half) {
      engaged_[d] = commanded[d] - half;
    } else if (commanded[d] - engaged_[d] < -half) {
      engaged_[d] = commanded[d] + half;
    }
    actual[d] = engaged_[d] + noise_.normal(config_.jitter_sigma[d]);
  }
  return actual;
}

PoseVector RobotMechanics::press(const PoseVector& push, const PoseVector& commanded) {
  PoseVector moved = PoseVector::Zero();
  for (Eigen::Index d = 0; d < 6; ++d) {
    if (push[d] != 0.0) {
      const double pressed = commanded[d] + (push[d] > 0.0 ? 0.5 : -0.5) * config_.backlash[d];
      moved[d] = pressed - engaged_[d];
      engaged_[d] = pressed;
    }
  }
  return moved;
}

}  // namespace mpos::sim
