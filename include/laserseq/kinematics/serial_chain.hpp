#pragma once
/// @file
/// A generic serial chain described the way a URDF describes it: per joint a fixed transform from the
/// parent link and a revolute or prismatic axis, then a fixed tip transform. Forward kinematics and the
/// geometric Jacobian; inverse kinematics is numeric (see numeric_ik.hpp).

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/joint_limits.hpp"

namespace laserseq::kinematics {

/// How a joint moves.
enum class JointType {
  kRevolute,   ///< rotation about the axis, rad
  kPrismatic,  ///< translation along the axis, m
};

/// One joint of a chain: `origin` is the joint frame in the previous link's frame (URDF `<origin>`), `axis`
/// the motion axis in the joint frame (URDF `<axis>`, normalised on construction of the chain).
struct ChainJoint {
  Pose origin = Pose::Identity();         ///< joint frame in the parent link frame
  Vec3 axis = Vec3::UnitZ();              ///< motion axis in the joint frame
  JointType type = JointType::kRevolute;  ///< revolute or prismatic
};

/// An N-joint serial chain. Immutable after construction: share it between threads; every member is
/// `const`, allocation-free and reentrant.
///
/// Example:
/// @code
/// laserseq::kinematics::SerialChain<6> chain = laserseq::kinematics::kr120r2500pro_chain();
/// laserseq::Pose flange = chain.forward(q);
/// laserseq::kinematics::SerialChain<6>::Jacobian j = chain.jacobian(q);  // rows: linear, angular
/// @endcode
template <int N>
class SerialChain {
 public:
  static constexpr int kDof = N;  ///< joints
  static constexpr int kLinks = N + 1;  ///< link frames, the base link included (see link_frames)
  /// A joint vector (rad or m per joint).
  using Joints = Eigen::Matrix<double, N, 1>;
  /// Geometric Jacobian in the base frame at the tip origin: rows 0-2 linear velocity, 3-5 angular velocity.
  using Jacobian = Eigen::Matrix<double, 6, N>;

  /// A chain from its joints, the fixed tip transform (last joint frame → flange) and the limits.
  /// Throws laserseq::Error for a zero or non-finite axis, a non-rigid or non-finite transform, or bad limits.
  SerialChain(const std::array<ChainJoint, N>& joints, const Pose& tip, const JointLimits<N>& limits)
      : joints_(joints), tip_(tip), limits_(limits) {
    limits_.validate("SerialChain limits");
    for (int i = 0; i < N; ++i) {
      auto& jt = joints_[static_cast<std::size_t>(i)];
      check_rigid(jt.origin, "origin of joint " + std::to_string(i + 1));
      const double n = jt.axis.norm();
      if (!std::isfinite(n) || n < 1e-12)
        throw Error("SerialChain: axis of joint " + std::to_string(i + 1) + " is zero or not finite");
      jt.axis /= n;
      if (jt.type == JointType::kRevolute) mask_ |= 1u << i;
      // Fast paths for what URDFs mostly say: an origin without rotation, an axis along ±x, ±y or ±z.
      auto& f = fast_[static_cast<std::size_t>(i)];
      f.translation_only = jt.origin.linear() == Eigen::Matrix3d::Identity();
      for (int k = 0; k < 3; ++k)
        if (std::abs(jt.axis[k]) == 1.0 && jt.axis[(k + 1) % 3] == 0.0 && jt.axis[(k + 2) % 3] == 0.0) {
          f.axis = k;
          f.sign = jt.axis[k];
        }
    }
    check_rigid(tip_, "tip transform");
  }

  /// The joints.
  [[nodiscard]] const std::array<ChainJoint, N>& joints() const noexcept { return joints_; }
  /// The fixed transform from the last joint frame to the tip (flange).
  [[nodiscard]] const Pose& tip() const noexcept { return tip_; }
  /// The joint limits.
  [[nodiscard]] const JointLimits<N>& limits() const noexcept { return limits_; }
  /// True when joint j (0-based) is revolute.
  [[nodiscard]] bool revolute(int j) const noexcept { return (mask_ >> j) & 1u; }
  /// Bit j set when joint j is revolute.
  [[nodiscard]] std::uint32_t revolute_mask() const noexcept { return mask_; }

  /// The tip pose in the base frame.
  template <class Derived>
  [[nodiscard]] Pose forward(const Eigen::MatrixBase<Derived>& q) const noexcept {
    Pose t = Pose::Identity();
    for (int i = 0; i < N; ++i) {
      to_joint(t, i);
      move(t, i, q[i]);
    }
    return t * tip_;
  }

  /// The frames of the N + 1 links in the base frame: [0] the base link (identity), [i] link i, the frame of
  /// joint i moved by q_i (URDF `link_i`). The tip is `link_frames(q)[N] * tip()`.
  template <class Derived>
  [[nodiscard]] std::array<Pose, N + 1> link_frames(const Eigen::MatrixBase<Derived>& q) const noexcept {
    std::array<Pose, N + 1> f;
    f[0] = Pose::Identity();
    for (int i = 0; i < N; ++i) {
      Pose t = f[static_cast<std::size_t>(i)];
      to_joint(t, i);
      move(t, i, q[i]);
      f[static_cast<std::size_t>(i) + 1] = t;
    }
    return f;
  }

  /// The geometric Jacobian (base frame, at the tip origin).
  template <class Derived>
  [[nodiscard]] Jacobian jacobian(const Eigen::MatrixBase<Derived>& q) const noexcept {
    Pose pose;
    Jacobian j;
    forward_jacobian(q, pose, j);
    return j;
  }

  /// Forward kinematics and the Jacobian in one pass.
  template <class Derived>
  void forward_jacobian(const Eigen::MatrixBase<Derived>& q, Pose& pose, Jacobian& jac) const noexcept {
    Vec3 origin[N], axis[N];
    Pose t = Pose::Identity();
    for (int i = 0; i < N; ++i) {
      to_joint(t, i);
      origin[i] = t.translation();
      axis[i] = t.linear() * joints_[static_cast<std::size_t>(i)].axis;
      move(t, i, q[i]);
    }
    pose = t * tip_;
    const Vec3 pe = pose.translation();
    for (int i = 0; i < N; ++i) {
      if (revolute(i)) {
        jac.template block<3, 1>(0, i) = axis[i].cross(pe - origin[i]);
        jac.template block<3, 1>(3, i) = axis[i];
      } else {
        jac.template block<3, 1>(0, i) = axis[i];
        jac.template block<3, 1>(3, i).setZero();
      }
    }
  }

 private:
  struct Fast {
    bool translation_only = false;  // the origin does not rotate
    int axis = -1;                  // the axis is ±e_axis (−1: a general axis)
    double sign = 1.0;
  };
  // t ← t · origin of joint i.
  void to_joint(Pose& t, int i) const noexcept {
    const auto& jt = joints_[static_cast<std::size_t>(i)];
    if (fast_[static_cast<std::size_t>(i)].translation_only)
      t.translation() += t.linear() * jt.origin.translation();
    else
      t = t * jt.origin;
  }
  // t ← t · motion of joint i by q.
  void move(Pose& t, int i, double q) const noexcept {
    const auto& jt = joints_[static_cast<std::size_t>(i)];
    const Fast& f = fast_[static_cast<std::size_t>(i)];
    if (jt.type == JointType::kPrismatic) {
      t.translation() += t.linear() * (q * jt.axis);
    } else if (f.axis < 0) {
      t.linear() = t.linear() * Eigen::AngleAxisd(q, jt.axis).toRotationMatrix();
    } else {
      // A rotation about e_k changes the other two columns only: (c_a, c_b) ← (c·c_a + s·c_b, c·c_b − s·c_a)
      // with (a, b) = (k + 1, k + 2) mod 3.
      const double s = std::sin(f.sign * q), c = std::cos(f.sign * q);
      const int a = (f.axis + 1) % 3, b = (f.axis + 2) % 3;
      const Vec3 ca = t.linear().col(a), cb = t.linear().col(b);
      t.linear().col(a) = c * ca + s * cb;
      t.linear().col(b) = c * cb - s * ca;
    }
  }
  static void check_rigid(const Pose& p, const std::string& what) {
    const Eigen::Matrix3d r = p.linear();
    if (!detail::is_finite(p) || !(r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-9) ||
        !(r.determinant() > 0)) {
      throw Error("SerialChain: " + what + " is not a finite rigid transform");
    }
  }

  std::array<ChainJoint, N> joints_;
  Pose tip_;
  JointLimits<N> limits_;
  std::uint32_t mask_ = 0;
  std::array<Fast, N> fast_{};
};

}  // namespace laserseq::kinematics
