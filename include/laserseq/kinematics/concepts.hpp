#pragma once
/// @file
/// Extension points of the kinematics module: `RobotModel`, `LinkFrameModel` and `ScannerModel`.

#include <Eigen/Core>
#include <array>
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

/// A robot whose link frames are known: what a collision model needs to place link geometry. It asks for
/// the forward-kinematics half of `RobotModel` only (no `inverse`), so that a bare `SerialChain` models it
/// as well as `OpwModel`.
///
/// Contract:
/// - `R::kDof`, `R::Joints` (= `Eigen::Matrix<double, kDof, 1>`), `limits()` and `forward(q)` as for
///   `RobotModel`.
/// - `R::kLinks` is the (compile-time) number of link frames, the base link included (a serial arm of N
///   joints has N + 1).
/// - `link_frames(q)` returns, convertible to `std::array<Pose, kLinks>`, the link frames in the robot base
///   frame; [0] is the base link. A link's geometry is fixed in its frame.
/// - `tip()` is the flange in the last link's frame, so that `forward(q) == link_frames(q).back() * tip()`
///   (to rounding).
/// - Optionally `link_names()`: kLinks names (e.g. the URDF's), convertible to
///   `std::array<std::string_view, kLinks>`; see `NamedLinkFrameModel`.
/// - `link_frames` and `tip` are `const`, never throw, should not allocate (they run per collision query)
///   and are safe to call from several threads at once.
///
/// Example (a linear axis carrying a turntable: two joints, three links):
/// @code
/// struct TrackAndTurntable {
///   static constexpr int kDof = 2, kLinks = 3;
///   using Joints = Eigen::Matrix<double, 2, 1>;
///   laserseq::kinematics::JointLimits<2> lim;
///   const laserseq::kinematics::JointLimits<2>& limits() const noexcept { return lim; }
///   std::array<laserseq::Pose, 3> link_frames(const Joints& q) const noexcept {
///     std::array<laserseq::Pose, 3> f;
///     f[0] = laserseq::Pose::Identity();                                   // the rail
///     f[1] = laserseq::Pose(Eigen::Translation3d(q[0], 0, 0.5));           // the carriage
///     f[2] = f[1] * Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitZ());     // the table
///     return f;
///   }
///   laserseq::Pose tip() const noexcept { return laserseq::Pose(Eigen::Translation3d(0, 0, 0.1)); }
///   laserseq::Pose forward(const Joints& q) const noexcept { return link_frames(q).back() * tip(); }
/// };
/// static_assert(laserseq::kinematics::LinkFrameModel<TrackAndTurntable>);
/// @endcode
template <class R>
concept LinkFrameModel = requires {
  { R::kDof } -> std::convertible_to<int>;
  { R::kLinks } -> std::convertible_to<int>;
  typename R::Joints;
  requires R::kDof > 0;
  requires R::kLinks > 0;
  requires std::same_as<typename R::Joints, Eigen::Matrix<double, R::kDof, 1>>;
} && requires(const R& r, const typename R::Joints& q) {
  { r.limits() } -> std::convertible_to<const JointLimits<R::kDof>&>;
  { r.forward(q) } -> std::convertible_to<Pose>;
  { r.link_frames(q) } -> std::convertible_to<std::array<Pose, static_cast<std::size_t>(R::kLinks)>>;
  { r.tip() } -> std::convertible_to<Pose>;
};

/// A `LinkFrameModel` that names its links: `link_names()` gives kLinks names, base link first.
template <class R>
concept NamedLinkFrameModel = LinkFrameModel<R> && requires(const R& r) {
  { r.link_names() } -> std::convertible_to<std::array<std::string_view, static_cast<std::size_t>(R::kLinks)>>;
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
