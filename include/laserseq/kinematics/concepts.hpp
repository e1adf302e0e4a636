#pragma once
/// @file
/// Extension points of the kinematics module: `RobotModel` and `ScannerModel`.

#include <Eigen/Core>
#include <concepts>
#include <cstddef>
#include <string_view>

#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/solution_set.hpp"

namespace laserseq::kinematics {

/// A robot arm: `kDof` joints with limits, forward kinematics to the flange and a complete inverse.
///
/// Contract:
/// - `R::kDof` is the (compile-time) number of joints; `R::Joints` is `Eigen::Matrix<double, kDof, 1>`.
/// - `limits()` returns the `JointLimits<kDof>` (positions, speeds, optional accelerations).
/// - `forward(q)` returns the flange pose in the robot base frame (flange z out of the flange).
/// - `inverse(pose, out)` *appends* to `out` (an `R::Solutions`, typically a `SolutionSet`) every joint
///   vector inside the limits whose forward kinematics is `pose`, including the ±2π copies of joints whose
///   range is wider than 2π, and returns how many it appended. It never clears `out`, never throws for an
///   unreachable or NaN pose (it appends nothing), and should not allocate: it runs in the sampler's loop.
/// - All three are `const` and safe to call from several threads at once on one shared model.
///
/// Example (a one-joint model, to show the shape):
/// @code
/// struct Turntable {
///   static constexpr int kDof = 1;
///   using Joints = Eigen::Matrix<double, 1, 1>;
///   using Solutions = laserseq::kinematics::SolutionSet<1, 2>;
///   laserseq::kinematics::JointLimits<1> lim;
///   const laserseq::kinematics::JointLimits<1>& limits() const noexcept { return lim; }
///   laserseq::Pose forward(const Joints& q) const noexcept {
///     return laserseq::Pose(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()));
///   }
///   int inverse(const laserseq::Pose& p, Solutions& out) const noexcept {
///     const Eigen::Matrix3d r = p.linear();
///     if (!p.translation().isZero(1e-12) || !r.col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) return 0;
///     Joints q{std::atan2(r(1, 0), r(0, 0))};
///     return lim.contains(q) && out.push_back(q) ? 1 : 0;
///   }
/// };
/// static_assert(laserseq::kinematics::RobotModel<Turntable>);
/// @endcode
template <class R>
concept RobotModel = requires {
  { R::kDof } -> std::convertible_to<int>;
  typename R::Joints;
  typename R::Solutions;
  requires R::kDof >
  0;
  requires std::same_as<typename R::Joints, Eigen::Matrix<double, R::kDof, 1>>;
}
&&requires(const R& r, const typename R::Joints& q, const Pose& pose, typename R::Solutions& out) {
  { r.limits() } -> std::convertible_to<const JointLimits<R::kDof>&>;
  { r.forward(q) } -> std::convertible_to<Pose>;
  { r.inverse(pose, out) } -> std::convertible_to<int>;
};

/// Why a scanner could not put its focus on a point.
enum class ScanStatus {
  kOk,                 ///< the point is reachable; `u` holds the joints
  kBehindHead,         ///< the point is not in front of the head (beam cannot turn that far)
  kMirror1OutOfRange,  ///< mirror 1 would have to leave its mechanical range
  kMirror2OutOfRange,  ///< mirror 2 would have to leave its mechanical range
  kFocusOutOfRange,    ///< the focus shifter would have to leave its range
  kInvalidInput,       ///< the point is NaN or infinite
};

/// A human-readable reason for a status, e.g. for a report.
constexpr std::string_view to_string(ScanStatus s) noexcept {
  switch (s) {
    case ScanStatus::kOk:
      return "ok";
    case ScanStatus::kBehindHead:
      return "point is not in front of the scanner head";
    case ScanStatus::kMirror1OutOfRange:
      return "mirror 1 out of range";
    case ScanStatus::kMirror2OutOfRange:
      return "mirror 2 out of range";
    case ScanStatus::kFocusOutOfRange:
      return "focus shift out of range";
    case ScanStatus::kInvalidInput:
      return "point is not finite";
  }
  return "unknown";
}

/// The answer of `ScannerModel::solve`: the joints when `status == kOk`, otherwise the reason.
template <int N>
struct ScanSolution {
  ScanStatus status = ScanStatus::kInvalidInput;                        ///< kOk or why not
  Eigen::Matrix<double, N, 1> u = Eigen::Matrix<double, N, 1>::Zero();  ///< scanner joints when ok
  /// True when the point is reachable.
  [[nodiscard]] bool ok() const noexcept { return status == ScanStatus::kOk; }
  /// Same as ok().
  explicit operator bool() const noexcept { return ok(); }
};

/// A scanner head on the robot flange: `kDof` joints (for the two-mirror head: φ1, φ2 mechanical, δ).
///
/// Contract:
/// - `S::kDof`, `S::Joints` (= `Eigen::Matrix<double, kDof, 1>`) and `limits()` as for `RobotModel`.
/// - `mount()` is the head frame in the flange frame (flange_T_head).
/// - `beam(u)` is the focal-spot frame in the *flange* frame: origin at the focus, z along the beam.
/// - `solve(p)` returns the joints that put the focus on the point p given in the *head* frame, in closed
///   form where possible, or a status saying which limit stops it. It never throws.
/// - `beam` and `solve` are `const`, allocation-free and safe to call from several threads at once.
///
/// Example:
/// @code
/// template <laserseq::kinematics::ScannerModel S>
/// bool reaches(const S& s, const laserseq::Vec3& p_head) { return s.solve(p_head).ok(); }
/// static_assert(laserseq::kinematics::ScannerModel<laserseq::kinematics::TwoMirrorScanner>);
/// @endcode
template <class S>
concept ScannerModel = requires {
  { S::kDof } -> std::convertible_to<int>;
  typename S::Joints;
  requires S::kDof >
  0;
  requires std::same_as<typename S::Joints, Eigen::Matrix<double, S::kDof, 1>>;
}
&&requires(const S& s, const typename S::Joints& u, const Vec3& p) {
  { s.limits() } -> std::convertible_to<const JointLimits<S::kDof>&>;
  { s.mount() } -> std::convertible_to<Pose>;
  { s.beam(u) } -> std::convertible_to<Pose>;
  { s.solve(p) } -> std::convertible_to<ScanSolution<S::kDof>>;
};

}  // namespace laserseq::kinematics
