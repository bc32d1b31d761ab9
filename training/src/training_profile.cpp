#include "mpos/training/training_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mpos/hal/training_plan.hpp"

namespace mpos {

TrainingProfile::TrainingProfile(std::vector<DofSweep> sweeps) : sweeps_(std::move(sweeps)) {
  if (sweeps_.empty()) {
    throw std::invalid_argument("a training profile needs at least one DOF");
  }
  for (std::size_t i = 0; i < sweeps_.size(); ++i) {
    const DofSweep& s = sweeps_[i];
    const std::string name(dof_name(s.dof));
    if (!(s.range > 0.0) || !std::isfinite(s.range)) {
      throw std::invalid_argument("training range of " + name + " must be a positive number");
    }
    if (!(s.duration > 0.0) || !std::isfinite(s.duration)) {
      throw std::invalid_argument("training duration of " + name + " must be positive");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (sweeps_[j].dof == s.dof) {
        throw std::invalid_argument("DOF " + name + " is in the training profile twice");
      }
    }
    total_ += s.duration;
  }
}

TrainingProfile TrainingProfile::at_speeds(const std::vector<DofSweep>& ranges,
                                           double translation_speed, double rotation_speed) {
  if (!(translation_speed > 0.0) || !(rotation_speed > 0.0)) {
    throw std::invalid_argument("training speeds must be positive");
  }
  std::vector<DofSweep> sweeps = ranges;
  for (DofSweep& s : sweeps) {
    s.duration = 4.0 * s.range / (is_rotational(s.dof) ? rotation_speed : translation_speed);
  }
  return TrainingProfile(std::move(sweeps));
}

Eigen::VectorXd TrainingProfile::offset_at(double t) const {
  Eigen::VectorXd offset = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sweeps_.size()));
  double start = 0.0;
  for (std::size_t i = 0; i < sweeps_.size(); ++i) {
    const DofSweep& s = sweeps_[i];
    if (t >= start && t < start + s.duration) {
      offset[static_cast<Eigen::Index>(i)] = s.range * sweep_shape((t - start) / s.duration);
      break;
    }
    start += s.duration;
  }
  return offset;
}

}  // namespace mpos
