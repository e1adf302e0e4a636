#pragma once
/// @file
/// Basic types. Units are SI everywhere inside laserseq: m, rad, s, m/s, rad/s.

#include <Eigen/Geometry>

namespace laserseq {

/// A rigid transform; `a_T_b` maps coordinates in frame b to frame a.
using Pose = Eigen::Isometry3d;
/// A 3-D point or direction, metres.
using Vec3 = Eigen::Vector3d;
/// A joint vector of run-time size (rad for revolute joints, m for prismatic ones).
using JointVector = Eigen::VectorXd;

/// A pure translation: the pose of a frame at (x, y, z) with its axes parallel to the parent's.
inline Pose translation(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Vec3(x, y, z);
  return p;
}

}  // namespace laserseq
