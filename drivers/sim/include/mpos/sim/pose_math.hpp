#pragma once
// The inverse of mpos::pose_transform: a rigid transform back to X Y Z A B C (KUKA ZYX, degrees),
// for the simulated cell, which moves parts and compares tool frames as transforms.

#include <Eigen/Geometry>

#include "mpos/hal/pose.hpp"

namespace mpos::sim {

inline double rad_to_deg(double rad) { return rad * (180.0 / M_PI); }

// A, B, C in degrees with R = Rz(A)·Ry(B)·Rx(C); B in [−90°, 90°], A and C in (−180°, 180°].
// At B = ±90° (gimbal lock) C is set to 0 and the whole rotation about Z goes into A.
inline Eigen::Vector3d abc_from_rotation(const Eigen::Matrix3d& r) {
  const double cos_b = std::hypot(r(0, 0), r(1, 0));
  const double b = std::atan2(-r(2, 0), cos_b);
  double a = 0.0;
  double c = 0.0;
  if (cos_b > 1e-12) {
    a = std::atan2(r(1, 0), r(0, 0));
    c = std::atan2(r(2, 1), r(2, 2));
  } else {
    a = std::atan2(-r(0, 1), r(1, 1));
  }
  return {rad_to_deg(a), rad_to_deg(b), rad_to_deg(c)};
}

inline PoseVector pose_from_transform(const Eigen::Isometry3d& t) {
  PoseVector p;
  p.head<3>() = t.translation();
  p.tail<3>() = abc_from_rotation(t.linear());
  return p;
}

}  // namespace mpos::sim
