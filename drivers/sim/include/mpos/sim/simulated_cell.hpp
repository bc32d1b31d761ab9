#pragma once
// The simulated robot cell: the robot plant (robot_plant.hpp), the paper's Fig. 4 geometry
// (cell_geometry.hpp) with a work object that can lie anywhere near its reference position,
// the distance sensors with their noise, rounding and injected faults, and the true positioning
// error — the quantity the positioning system is meant to drive to zero and cannot observe.
//
// A part offset (dx, dy, dz, da, db, dc; mm, deg) is a rigid motion M of the part about the
// nominal TCP point p (the translation of the geometry's nominal_tool_pose):
//   M = Trans(p) · R(da, db, dc) · Trans(−p) · Trans(dx, dy, dz)
//   box transform = M · T_box_nominal,   target tool transform = M · T_tool_nominal.
// So the tool's target is the nominal TCP moved by (dx, dy, dz), then turned by R(da, db, dc)
// about p (translation p + R·d; p + d for a part that is not rotated), and with the tool at its
// target every sensor reads what it reads at the nominal pose of the reference part.
// The true error is the tool relative to that target: the translation difference in the base
// frame (mm) and the ABC of R_target⁻¹ · R_tool (deg; the small-angle rotation error for the
// small errors of interest).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "mpos/hal/pose.hpp"
#include "mpos/sim/cell_geometry.hpp"
#include "mpos/sim/robot_plant.hpp"
#include "mpos/training/gaussian_noise.hpp"

namespace mpos::sim {

enum class SensorFault { kNone, kDead, kFrozen, kNaN };

// "ok", "dead", "freeze", "nan": the words the cell simulator's control commands use.
std::string_view to_string(SensorFault fault) noexcept;

struct SimulatedCellConfig {
  CellGeometry geometry = CellGeometry::paper_fig4();
  RobotPlantConfig robot;
  std::uint64_t seed = 1;
};

class SimulatedCell {
 public:
  // The robot starts at the geometry's nominal tool pose, the part at its reference position.
  // Throws std::invalid_argument for a bad plant configuration.
  explicit SimulatedCell(const SimulatedCellConfig& config);

  // Places the part (see the file comment); the robot does not move.
  void set_part_offset(const PoseVector& offset);
  const PoseVector& part_offset() const { return part_offset_; }

  // The robot program moves to the nominal tool pose (RobotPlant::move_to).
  void home();
  // The set-up: where the tool is now, relative to the part, becomes the reference every later
  // part's target is measured against. The robot lands at its program pose only within its
  // repeatability, and mpos records s0 wherever it landed at training: that pose, not the
  // nominal one, is what positioning reproduces (the paper's "as it did once during setup").
  // Until taught, the reference is the nominal tool pose.
  void teach();
  void step(const PoseVector& correction_total, double dt);
  // The process after positioning: a force pushes the tool along `push` (per DOF −1, 0, +1)
  // across the robot's play (RobotPlant::press).
  void press(const PoseVector& push) { plant_.press(push); }

  PoseVector reported_pose() const { return plant_.reported_pose(); }
  PoseVector tool_pose() const { return plant_.tool_pose(); }
  // Where the tool should be for the current part (see the file comment).
  PoseVector target_pose() const;

  // One sample of every sensor at the current tool pose: ideal distance + noise, rounded to the
  // sensor's decimals, plus its zero offset (NaN where the beam misses or is out of range), then
  // the faults applied: kDead reads 0.0 (a broken analog sensor), kFrozen repeats the last value it
  // gave before it froze, kNaN gives NaN. Every call draws new noise.
  Eigen::VectorXd sensor_readings();

  // Throws std::out_of_range for a sensor index beyond sensor_count().
  void set_sensor_fault(std::size_t sensor, SensorFault fault);
  SensorFault sensor_fault(std::size_t sensor) const { return faults_.at(sensor); }
  // A replaced sensor of the same kind: it measures the same distances offset by `zero_mm`
  // (mounting and calibration differ). Throws std::out_of_range as set_sensor_fault does.
  void set_sensor_zero(std::size_t sensor, double zero_mm);
  double sensor_zero(std::size_t sensor) const { return zero_.at(sensor); }

  // Tool pose minus target (see the file comment): X Y Z in mm, A B C in deg.
  PoseVector true_error() const;

  std::size_t sensor_count() const { return geometry_.sensors.size(); }
  // The cell as it is now: the box stands where the current part is.
  const CellGeometry& geometry() const { return geometry_; }
  const RobotPlant& plant() const { return plant_; }

 private:
  CellGeometry reference_;  // the part at its reference position
  CellGeometry geometry_;   // the part where it is now
  RobotPlant plant_;
  GaussianNoise sensor_noise_;
  PoseVector part_offset_ = PoseVector::Zero();
  Eigen::Isometry3d target_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d motion_ = Eigen::Isometry3d::Identity();  // the current part's offset M
  Eigen::Isometry3d taught_ = Eigen::Isometry3d::Identity();  // reference tool pose (M = I)
  std::vector<SensorFault> faults_;
  std::vector<double> zero_;  // each sensor's zero offset, mm
  Eigen::VectorXd last_;      // the last value each sensor gave while healthy (for kFrozen)
  std::vector<bool> has_last_;
};

}  // namespace mpos::sim
