#include "mpos/sim/robot_plant.hpp"

#include <cmath>
#include <stdexcept>

namespace mpos::sim {

namespace {

constexpr int kMaxDelayCycles = 10000;
// Mixed into the plant seed so the mechanics' jitter is not the repeatability sequence.
constexpr std::uint64_t kMechanicsSalt = 0x6d65636861726d31ULL;

const RobotPlantConfig& checked(const RobotPlantConfig& c) {
  const auto bad = [](const char* what) {
    throw std::invalid_argument(std::string("robot plant: ") + what);
  };
  if (c.delay_cycles < 0 || c.delay_cycles > kMaxDelayCycles) {
    bad("delay_cycles must be within 0..10000");
  }
  if (!std::isfinite(c.lag_s) || c.lag_s < 0.0) {
    bad("lag_s must be finite and >= 0");
  }
  if (!std::isfinite(c.repeatability_mm) || c.repeatability_mm < 0.0 ||
      !std::isfinite(c.repeatability_deg) || c.repeatability_deg < 0.0) {
    bad("repeatability must be finite and >= 0");
  }
  if (!c.mechanics.backlash.allFinite() || (c.mechanics.backlash.array() < 0.0).any() ||
      !c.mechanics.jitter_sigma.allFinite() || (c.mechanics.jitter_sigma.array() < 0.0).any()) {
    bad("backlash and jitter must be finite and >= 0");
  }
  return c;
}

}  // namespace

RobotPlant::RobotPlant(const RobotPlantConfig& config, const PoseVector& program_pose,
                       std::uint64_t seed)
    : config_(checked(config)),
      program_(program_pose),
      dead_time_(static_cast<std::size_t>(config.delay_cycles), PoseVector::Zero()),
      draws_(seed),
      mechanics_(config.mechanics, program_pose, seed ^ kMechanicsSalt),
      tool_(program_pose) {
  if (!program_pose.allFinite()) {
    throw std::invalid_argument("robot plant: the program pose must be finite");
  }
  draw_repeatability();
  tool_ = program_ + repeat_error_;
}

void RobotPlant::draw_repeatability() {
  for (Eigen::Index d = 0; d < 6; ++d) {
    const double half_width = d < 3 ? config_.repeatability_mm : config_.repeatability_deg;
    repeat_error_[d] = half_width * (2.0 * draws_.uniform() - 1.0);
  }
}

void RobotPlant::move_to(const PoseVector& program_pose) {
  if (!program_pose.allFinite()) {
    throw std::invalid_argument("robot plant: the program pose must be finite");
  }
  program_ = program_pose;
  applied_.setZero();
  for (PoseVector& c : dead_time_) {
    c.setZero();
  }
  dead_time_head_ = 0;
  draw_repeatability();
  // A fresh seed from the plant's own sequence keeps a run reproducible from its seed.
  const auto seed = static_cast<std::uint64_t>(draws_.uniform() * 0x1.0p53);
  mechanics_ = RobotMechanics(config_.mechanics, program_, seed ^ kMechanicsSalt);
  tool_ = program_ + repeat_error_;
}

void RobotPlant::step(const PoseVector& correction_total, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("robot plant: dt must be > 0");
  }
  if (!correction_total.allFinite()) {
    throw std::invalid_argument("robot plant: the correction must be finite");
  }
  // The dead time: what comes out now went in delay_cycles calls ago.
  PoseVector acting = correction_total;
  if (!dead_time_.empty()) {
    acting = dead_time_[dead_time_head_];
    dead_time_[dead_time_head_] = correction_total;
    dead_time_head_ = (dead_time_head_ + 1) % dead_time_.size();
  }
  // The servo lag, discretised exactly for a correction held over the cycle.
  const double follow = config_.lag_s > 0.0 ? 1.0 - std::exp(-dt / config_.lag_s) : 1.0;
  applied_ += follow * (acting - applied_);
  tool_ = mechanics_.step(reported_pose()) + repeat_error_;
}

void RobotPlant::press(const PoseVector& push) {
  if (!push.allFinite()) {
    throw std::invalid_argument("robot plant: the process force's direction must be finite");
  }
  tool_ += mechanics_.press(push, reported_pose());
}

}  // namespace mpos::sim
