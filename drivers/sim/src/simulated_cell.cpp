#include "mpos/sim/simulated_cell.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "mpos/sim/pose_math.hpp"

namespace mpos::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Mixed into the cell seed so the sensor noise is not the plant's sequence.
constexpr std::uint64_t kSensorSalt = 0x73656e736f72734eULL;

double rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

}  // namespace

std::string_view to_string(SensorFault fault) noexcept {
  switch (fault) {
    case SensorFault::kNone:
      return "ok";
    case SensorFault::kDead:
      return "dead";
    case SensorFault::kFrozen:
      return "freeze";
    case SensorFault::kNaN:
      return "nan";
  }
  return "unknown";
}

SimulatedCell::SimulatedCell(const SimulatedCellConfig& config)
    : reference_(config.geometry),
      geometry_(config.geometry),
      plant_(config.robot, config.geometry.nominal_tool_pose, config.seed),
      sensor_noise_(config.seed ^ kSensorSalt),
      target_(pose_transform(config.geometry.nominal_tool_pose)),
      taught_(target_),
      faults_(config.geometry.sensors.size(), SensorFault::kNone),
      zero_(config.geometry.sensors.size(), 0.0),
      last_(Eigen::VectorXd::Constant(static_cast<Eigen::Index>(config.geometry.sensors.size()),
                                      kNaN)),
      has_last_(config.geometry.sensors.size(), false) {}

void SimulatedCell::set_part_offset(const PoseVector& offset) {
  if (!offset.allFinite()) {
    throw std::invalid_argument("simulated cell: the part offset must be finite");
  }
  const Eigen::Vector3d p = reference_.nominal_tool_pose.head<3>();
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translate(p);
  motion.rotate(rotation_abc(offset[3], offset[4], offset[5]));
  motion.translate(-p);
  motion.translate(Eigen::Vector3d(offset.head<3>()));
  geometry_.box.pose = pose_from_transform(motion * pose_transform(reference_.box.pose));
  motion_ = motion;
  target_ = motion * taught_;
  part_offset_ = offset;
}

void SimulatedCell::teach() {
  taught_ = motion_.inverse() * pose_transform(plant_.tool_pose());
  target_ = motion_ * taught_;
}

void SimulatedCell::home() { plant_.move_to(reference_.nominal_tool_pose); }

void SimulatedCell::step(const PoseVector& correction_total, double dt) {
  plant_.step(correction_total, dt);
}

PoseVector SimulatedCell::target_pose() const { return pose_from_transform(target_); }

Eigen::VectorXd SimulatedCell::sensor_readings() {
  Eigen::VectorXd out = geometry_.ideal_readings(plant_.tool_pose());
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const DistanceSensor& sensor = geometry_.sensors[i];
    // Noise is drawn for every sensor every time, so a fault does not shift the others' noise.
    const double noise = sensor_noise_.normal(sensor.noise_sigma);
    const double healthy =
        std::isfinite(out[k]) ? rounded(out[k] + zero_[i] + noise, sensor.decimals) : kNaN;
    switch (faults_[i]) {
      case SensorFault::kNone:
        out[k] = healthy;
        last_[k] = healthy;
        has_last_[i] = true;
        break;
      case SensorFault::kDead:
        out[k] = 0.0;
        break;
      case SensorFault::kFrozen:
        if (!has_last_[i]) {  // frozen before it ever gave a value: it sticks at this one
          last_[k] = healthy;
          has_last_[i] = true;
        }
        out[k] = last_[k];
        break;
      case SensorFault::kNaN:
        out[k] = kNaN;
        break;
    }
  }
  return out;
}

void SimulatedCell::set_sensor_fault(std::size_t sensor, SensorFault fault) {
  if (sensor >= faults_.size()) {
    throw std::out_of_range("simulated cell: no sensor " + std::to_string(sensor));
  }
  faults_[sensor] = fault;
}

void SimulatedCell::set_sensor_zero(std::size_t sensor, double zero_mm) {
  if (sensor >= zero_.size()) {
    throw std::out_of_range("simulated cell: no sensor " + std::to_string(sensor));
  }
  zero_[sensor] = zero_mm;
}

PoseVector SimulatedCell::true_error() const {
  const Eigen::Isometry3d tool = pose_transform(plant_.tool_pose());
  PoseVector e;
  e.head<3>() = tool.translation() - target_.translation();
  e.tail<3>() = abc_from_rotation(target_.linear().transpose() * tool.linear());
  return e;
}

}  // namespace mpos::sim
