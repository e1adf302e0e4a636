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

/// a · b for rigid transforms, without Eigen's general transform product: the same sums in the same order
/// as Eigen 3.4 evaluates `a * b` for two Isometry3d with 128-bit SIMD (rows 0 and 1 of each 3 × 3 product
/// summed left to right, row 2 as x0 + (x1 + x2)), so the same bits; about a third of the instructions.
[[gnu::always_inline]] inline Pose compose(const Pose& a, const Pose& b) noexcept {
  const auto& A = a.matrix();
  const auto& B = b.matrix();
  Pose p;
  auto& P = p.matrix();
  for (int j = 0; j < 4; ++j) {
    P(0, j) = A(0, 0) * B(0, j) + A(0, 1) * B(1, j) + A(0, 2) * B(2, j);
    P(1, j) = A(1, 0) * B(0, j) + A(1, 1) * B(1, j) + A(1, 2) * B(2, j);
    P(2, j) = A(2, 0) * B(0, j) + (A(2, 1) * B(1, j) + A(2, 2) * B(2, j));
  }
  for (int i = 0; i < 3; ++i) P(i, 3) += A(i, 3);
  P(3, 0) = P(3, 1) = P(3, 2) = 0.0;
  P(3, 3) = 1.0;
  return p;
}

// Matrix–vector products written out in scalars, each with the summation order Eigen 3.4 uses (with
// 128-bit SIMD) for the expression named, so the same bits without Eigen's small temporaries (whose
// element-wise stores and packed reloads stall store forwarding in hot loops).

/// `m * v` for a Matrix3d m: rows 0 and 1 summed left to right, row 2 as x0 + (x1 + x2).
[[gnu::always_inline]] inline Vec3 mul_eigen3(const Eigen::Matrix3d& m, const Vec3& v) noexcept {
  return Vec3(m(0, 0) * v[0] + m(0, 1) * v[1] + m(0, 2) * v[2], m(1, 0) * v[0] + m(1, 1) * v[1] + m(1, 2) * v[2],
              m(2, 0) * v[0] + (m(2, 1) * v[1] + m(2, 2) * v[2]));
}
/// `m * v` for the rotation m of a pose, copied to a Matrix3d (`Eigen::Matrix3d(p.linear()) * v`).
[[gnu::always_inline]] inline Vec3 rotate_eigen3(const Pose& p, const Vec3& v) noexcept {
  const auto& m = p.matrix();
  return Vec3(m(0, 0) * v[0] + m(0, 1) * v[1] + m(0, 2) * v[2], m(1, 0) * v[0] + m(1, 1) * v[1] + m(1, 2) * v[2],
              m(2, 0) * v[0] + (m(2, 1) * v[1] + m(2, 2) * v[2]));
}
/// `m.transpose() * v` for a Matrix3d m: every row summed left to right.
[[gnu::always_inline]] inline Vec3 mul_transposed_eigen3(const Eigen::Matrix3d& m, const Vec3& v) noexcept {
  return Vec3(m(0, 0) * v[0] + m(1, 0) * v[1] + m(2, 0) * v[2], m(0, 1) * v[0] + m(1, 1) * v[1] + m(2, 1) * v[2],
              m(0, 2) * v[0] + m(1, 2) * v[1] + m(2, 2) * v[2]);
}
/// `p * v` for an Isometry3d p: p.translation() + (each row summed left to right).
[[gnu::always_inline]] inline Vec3 transform_eigen3(const Pose& p, const Vec3& v) noexcept {
  const auto& m = p.matrix();
  return Vec3(m(0, 3) + (m(0, 0) * v[0] + m(0, 1) * v[1] + m(0, 2) * v[2]),
              m(1, 3) + (m(1, 0) * v[0] + m(1, 1) * v[1] + m(1, 2) * v[2]),
              m(2, 3) + (m(2, 0) * v[0] + m(2, 1) * v[1] + m(2, 2) * v[2]));
}
/// `p.linear().transpose() * (v - p.translation())` for an Isometry3d p (every row left to right): v in
/// the frame of p.
[[gnu::always_inline]] inline Vec3 inverse_transform_eigen3(const Pose& p, const Vec3& v) noexcept {
  const auto& m = p.matrix();
  const double x = v[0] - m(0, 3), y = v[1] - m(1, 3), z = v[2] - m(2, 3);
  return Vec3(m(0, 0) * x + m(1, 0) * y + m(2, 0) * z, m(0, 1) * x + m(1, 1) * y + m(2, 1) * z,
              m(0, 2) * x + m(1, 2) * y + m(2, 2) * z);
}

/// The rotation vector (axis·angle) of `r`, accurate near 0 and near π.
inline Vec3 log_rotation(const Eigen::Matrix3d& r) noexcept {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

/// True when every entry of the pose is finite.
inline bool is_finite(const Pose& p) noexcept { return p.matrix().allFinite(); }

}  // namespace laserseq::kinematics::detail
