#include "mpos/sim/cell_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mpos::sim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Tool-frame x of s1 in edge_sensor(): puts the +Y face's +X edge at X = +2.5 mm from nominal
// (found by a scan of the geometry; test_cell_geometry checks it).
constexpr double kEdgeSensorX = 42.612;
}  // namespace

double ray_box_distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        const Eigen::Vector3d& size) {
  // Slab method: intersect the ray with the three pairs of parallel planes.
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = -size[axis];
    const double hi = 0.0;
    const double o = origin[axis];
    const double d = direction[axis];
    if (std::abs(d) < 1e-15) {
      if (o < lo || o > hi) {
        return kNaN;
      }
      continue;
    }
    double t1 = (lo - o) / d;
    double t2 = (hi - o) / d;
    if (t1 > t2) {
      std::swap(t1, t2);
    }
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_near <= 0.0) {
    return kNaN;
  }
  return t_near;
}

double DistanceSensor::output(double distance) const {
  if (!(distance > saturation_start)) {
    return distance;
  }
  if (saturation_width <= 0.0) {
    return saturation_start;
  }
  return saturation_start +
         saturation_width * -std::expm1(-(distance - saturation_start) / saturation_width);
}

Eigen::VectorXd CellGeometry::ideal_readings(const PoseVector& tool_pose) const {
  const Eigen::Isometry3d base_from_tool = pose_transform(tool_pose);
  const Eigen::Isometry3d box_from_base = pose_transform(box.pose).inverse();
  const Eigen::Isometry3d box_from_tool = box_from_base * base_from_tool;
  Eigen::VectorXd out(static_cast<Eigen::Index>(sensors.size()));
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const DistanceSensor& s = sensors[i];
    const Eigen::Vector3d o = box_from_tool * s.origin;
    const Eigen::Vector3d d = box_from_tool.linear() * s.direction.normalized();
    const double dist = ray_box_distance(o, d, box.size);
    out[static_cast<Eigen::Index>(i)] =
        (std::isfinite(dist) && dist >= s.min_distance && dist <= s.max_distance) ? s.output(dist)
                                                                                  : kNaN;
  }
  return out;
}

namespace {

DistanceSensor distance_sensor(const char* name, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& dir, double sigma) {
  DistanceSensor s;
  s.name = name;
  s.origin = origin;
  s.direction = dir;
  s.min_distance = 20.0;
  s.max_distance = 150.0;
  s.noise_sigma = sigma;
  return s;
}

}  // namespace

CellGeometry CellGeometry::paper_fig4() {
  CellGeometry cell;
  cell.nominal_tool_pose << 1000.0, 0.0, 800.0, 0.0, 0.0, 0.0;
  // The box's +X/+Y/top corner just beyond the TCP, turned −5.8° about Z and tilted slightly,
  // which gives the cross-sensitivities of eq. 9.
  cell.box.pose << 1030.0, 30.0, 830.0, -5.8, 0.15, 0.75;
  cell.box.size = {300.0, 200.0, 160.0};
  // Signal 1 is the noisier of the two that see the +Y face, so the solve favours signal 4.
  cell.sensors = {
      distance_sensor("s1", {-20.0, 91.0, 0.0}, -Eigen::Vector3d::UnitY(), 0.012),
      distance_sensor("s2", {0.0, 0.0, 80.0}, -Eigen::Vector3d::UnitZ(), 0.006),
      distance_sensor("s3", {100.0, -20.0, -1.5}, -Eigen::Vector3d::UnitX(), 0.006),
      distance_sensor("s4", {-150.0, 120.0, -40.0}, -Eigen::Vector3d::UnitY(), 0.008),
  };
  return cell;
}

DistanceSensor CellGeometry::added_x_sensor() {
  return distance_sensor("s5", {100.0, -100.0, -60.0}, -Eigen::Vector3d::UnitX(), 0.006);
}

CellGeometry CellGeometry::saturating_sensor() {
  CellGeometry cell = paper_fig4();
  // s3 reads +1 mm per mm of X; its output stage bends from 2.5 mm above its nominal
  // distance (X = +2.5 mm) towards a ceiling 1 mm higher still.
  const double nominal = cell.ideal_readings(cell.nominal_tool_pose)[2];
  DistanceSensor& s3 = cell.sensors[2];
  s3.saturation_start = nominal + 2.5;
  s3.saturation_width = 1.0;
  return cell;
}

CellGeometry CellGeometry::edge_sensor() {
  CellGeometry cell = paper_fig4();
  // s1's beam tilted towards −X by 14° (more than the box is turned, so it leans into the +X
  // face) and moved along the tool's X until it meets the +X edge of the +Y face at X = +2.5 mm:
  // from there on it enters through the +X face, about 7 mm deeper per mm of X. Its response
  // to Y, Z and to X below the edge is the paper cell's.
  DistanceSensor& s1 = cell.sensors[0];
  s1.direction = Eigen::Vector3d(-0.25, -1.0, 0.0).normalized();
  s1.origin.x() = kEdgeSensorX;
  return cell;
}

CellGeometry CellGeometry::by_name(std::string_view name) {
  if (name == "fig4") {
    return paper_fig4();
  }
  if (name == "saturating") {
    return saturating_sensor();
  }
  if (name == "edge") {
    return edge_sensor();
  }
  throw std::invalid_argument("unknown cell '" + std::string(name) +
                              "' (expected fig4, saturating or edge)");
}

}  // namespace mpos::sim
