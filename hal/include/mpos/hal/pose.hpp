#pragma once
// A Cartesian pose in the KUKA convention: position in mm, orientation as A, B, C in degrees,
// rotating about Z, then the new Y, then the new X (R = Rz(A)·Ry(B)·Rx(C)).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "mpos/hal/dof.hpp"

namespace mpos {

// Indexed by Dof: X, Y, Z (mm), A, B, C (deg).
using PoseVector = Eigen::Matrix<double, 6, 1>;

// `value` along one DOF, zero along the others.
inline PoseVector along(Dof d, double value) {
  PoseVector v = PoseVector::Zero();
  v[static_cast<Eigen::Index>(d)] = value;
  return v;
}

inline double deg_to_rad(double deg) { return deg * (M_PI / 180.0); }

inline Eigen::Matrix3d rotation_abc(double a_deg, double b_deg, double c_deg) {
  return (Eigen::AngleAxisd(deg_to_rad(a_deg), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg_to_rad(b_deg), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg_to_rad(c_deg), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The rigid transform a pose stands for: a point in the pose's frame → the parent frame.
inline Eigen::Isometry3d pose_transform(const PoseVector& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_abc(p[3], p[4], p[5]);
  t.translation() = p.head<3>();
  return t;
}

}  // namespace mpos
