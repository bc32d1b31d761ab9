#pragma once
// The geometric model of the paper's Fig. 4 cell: a box-shaped work object and a sensor tree of
// point distance sensors on the robot's tool. One model, used by the trace generator and the
// cell simulator alike.
//
// Frames: the robot base frame (mm). The tool frame sits at the tool centre point (TCP) and is
// placed by the robot's pose (X, Y, Z, A, B, C; KUKA convention). The box is a cuboid placed by
// its own pose; in the box frame it fills [−size.x, 0] × [−size.y, 0] × [−size.z, 0], so its
// frame origin is the corner where its +X, +Y and top faces meet.
//
// The default cell (`CellGeometry::paper_fig4`) places four sensors as the paper's results
// imply: signal 1 and signal 4 look at the box's +Y face (Y), signal 2 at its top face (Z),
// signal 3 at its +X face (X); the box stands rotated by about −6° about Z, so signals 1 and 3
// also see a tenth of X and Y respectively, as in eq. 9. All sensors measure a larger distance
// when the robot moves in a positive direction. Their beams pass within a few mm of the TCP's
// Y axis, so a rotation about Y (B) hardly changes them, as in eq. 17.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mpos/hal/pose.hpp"

namespace mpos::sim {

struct Box {
  PoseVector pose = PoseVector::Zero();       // box frame in the base frame
  Eigen::Vector3d size{300.0, 200.0, 160.0};  // extent along −x, −y, −z of its frame, mm
};

struct DistanceSensor {
  std::string name;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();       // in the tool frame, mm
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  // beam, in the tool frame (unit)
  double min_distance = 0.0;  // measuring range, mm; outside it the sensor reports invalid
  double max_distance = 200.0;
  double noise_sigma = 0.0;  // standard deviation of the reading, mm
  int decimals = 4;          // the reading is rounded to this many decimals of a mm
  // An analog output stage that saturates before the measuring range ends, as real sensors'
  // do: above `saturation_start` (mm of true distance) the reading bends smoothly towards
  // saturation_start + saturation_width and never reaches it (width 0: it clips at the start).
  // The slope is continuous at the start and the bend is about u²/(2·width) after u mm, so a
  // linear fit sees nothing at first. Infinity (the default): an ideal, linear sensor.
  double saturation_start = std::numeric_limits<double>::infinity();
  double saturation_width = 0.0;

  // The reading for a true distance inside the measuring range (before noise).
  double output(double distance) const;
};

struct CellGeometry {
  Box box;
  std::vector<DistanceSensor> sensors;
  PoseVector nominal_tool_pose = PoseVector::Zero();  // where training starts, base frame

  // The cell of the paper's Fig. 4 (see the file comment). Deterministic.
  static CellGeometry paper_fig4();
  // A fifth sensor an integrator adds later (paper 5.2), "s5": a second one on the box's +X
  // face, 80 mm from s3 in Y and 60 mm lower, so it sees X (and, as s3 does, a tenth of Y)
  // and can stand in for s3 when s3 fails.
  static DistanceSensor added_x_sensor();

  // Fig. 4 with two non-linearities real cells show, each on one side of one DOF inside a
  // ±5 mm training (see the .cpp for where):
  //   saturating_sensor(): s3 (sees X) saturates 2.5 mm above its nominal distance, so its
  //     response to +X bends from X = +2.5 mm on;
  //   edge_sensor(): s1's beam (tilted) runs off the +X edge of the box's +Y face at
  //     X = +2.5 mm and meets the +X face from there on: its response to X kinks from 0.1 to
  //     about 7 mm/mm.
  static CellGeometry saturating_sensor();
  static CellGeometry edge_sensor();

  // "fig4", "saturating" or "edge" (the apps' --cell option); throws std::invalid_argument
  // naming the choices for anything else.
  static CellGeometry by_name(std::string_view name);

  // The noise-free distance each sensor measures with the tool at `tool_pose`; NaN where the
  // beam misses the box or the distance is outside the sensor's range.
  Eigen::VectorXd ideal_readings(const PoseVector& tool_pose) const;
};

// Distance along a ray (origin, unit direction; box frame) to the first face of the box, or NaN
// when it misses or starts inside.
double ray_box_distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        const Eigen::Vector3d& size);

}  // namespace mpos::sim
