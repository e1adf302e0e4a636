#pragma once
// Private: small pose helpers shared by the kinematics headers.

#include <Eigen/Geometry>
#include <cmath>

#include "laserseq/core/types.hpp"

namespace laserseq::kinematics::detail {

/// A pose from a rotation and a translation, with the affine bottom row set.
inline Pose make_pose(const Eigen::Matrix3d& r, const Vec3& t) noexcept {
  Pose p;
  p.linear() = r;
  p.translation() = t;
  p.makeAffine();
  return p;
}

/// The rotation vector (axis·angle) of `r`, accurate near 0 and near π.
inline Vec3 log_rotation(const Eigen::Matrix3d& r) noexcept {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

/// True when every entry of the pose is finite.
inline bool is_finite(const Pose& p) noexcept { return p.matrix().allFinite(); }

}  // namespace laserseq::kinematics::detail
