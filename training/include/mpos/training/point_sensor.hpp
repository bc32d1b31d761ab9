#pragma once
// A point distance sensor on the tool as rigid-body kinematics sees it, for the observability
// advisor (observability_advice.hpp) and the simulated cell's --extra-sensor: where it sits and
// where its beam points, and the row of the forward model ∂s/∂r it would give.
//
// Frames: the tool frame at the TCP (mm), axes as the robot's base frame at the nominal pose.
// The reading is the distance along the beam to a surface square to it, so it grows as the tool
// backs away (the sign of the simulated cell's sensors): for a translation t it changes by −d·t,
// for a small rotation ω (rad) about the TCP by −ω·(p × d), with d the unit beam and p the
// origin. A, B, C rotate about Z, Y, X (KUKA); per degree the rotation row is × π/180. A surface
// not square to the beam scales the row by 1/cos of the angle; the advisor cannot know it.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "mpos/hal/dof.hpp"

namespace mpos {

struct PointSensor {
  std::string name;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();       // tool frame, mm, from the TCP
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  // beam, tool frame (unit)
  double noise_sigma = 0.006;                             // reading's standard deviation, mm
};

// The tool-frame axis DOF `d` moves along (X, Y, Z) or rotates about (A: Z, B: Y, C: X).
Eigen::Vector3d dof_axis(Dof d);

// ∂s/∂r per DOF of `dofs`: mm per mm, mm per degree.
Eigen::VectorXd point_sensor_sensitivity(const PointSensor& sensor, const std::vector<Dof>& dofs);

// "NAME:X,Y,Z:DX,DY,DZ[:SIGMA]": origin and beam in the tool frame (mm; the beam is normalised),
// the noise σ in mm (default PointSensor's). Throws std::invalid_argument naming the part that
// is wrong and quoting the spec: a bad signal name, not three numbers, a zero beam, a σ that is
// negative or not finite.
PointSensor parse_point_sensor(std::string_view spec);

// The same spec back, with numbers in their shortest exact form.
std::string format_point_sensor(const PointSensor& sensor);

}  // namespace mpos
