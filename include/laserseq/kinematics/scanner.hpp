#pragma once
/// @file
/// A two-mirror (galvanometer) scanner head with a focus shifter, modelled by exact reflection.
///
/// Head frame H (its pose on the flange is the mounting pose): origin at the pivot of mirror 2, z along the
/// undeflected output beam (towards the workpiece). The laser arrives along +x on the line y = −e, z = 0 and
/// hits mirror 1 at its pivot P1 = (0, −e, 0). Mirror 1 turns about −z through P1 (at φ1 = 0 it folds the beam
/// to +y); mirror 2 turns about −x through the origin (at φ2 = 0 it folds the beam to +z). Both rotation axes
/// lie in their mirror surfaces. The optical deflection is twice the mechanical angle, θi = 2φi: +φ1 moves the
/// spot towards +x, +φ2 towards +y. The focusing optics sit before the mirrors, so the focus lies at the
/// fixed optical path length e + w + δ from P1 (w the working distance, δ the focus offset).
///
/// On the plane z = h this gives exactly the closed form of the data README:
/// `y = h·tan θ2, x = (h / cos θ2 + e)·tan θ1`, and its inverse is closed too (see `solve`).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/detail/fast_math.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/joint_limits.hpp"

namespace laserseq::kinematics {

/// Geometry and limits of a two-mirror head. The defaults describe a generic remote cutting head.
struct TwoMirrorScannerParameters {
  /// The head frame in the flange frame. Default: head axes parallel to the flange's, mirror 2 0.2 m in
  /// front of the flange on its axis.
  Pose mount = Pose(Eigen::Translation3d(0.0, 0.0, 0.2));
  double mirror_spacing = 0.040;  ///< e, m: mirror 1 pivot to mirror 2 pivot
  double working_distance = 0.5;  ///< w, m: mirror 2 pivot to the focus at u = 0
  /// Joint limits of (φ1, φ2, δ): mechanical angles (rad) and focus offset (m).
  JointLimits<3> limits = default_limits();

  /// ±10° mechanical on both mirrors, ±50 mm of focus shift; 600 rad/s per mirror and 600 m/s of focus
  /// shift. The speeds are chosen so that a scanner jump is two orders of magnitude faster than a robot
  /// move of the same spot displacement: at the defaults mirror 1 moves the spot by 2·(e + w) = 1.08 m per
  /// rad (648 m/s), mirror 2 by 2·w = 1 m per rad (600 m/s) and the focus shifter along the beam at 600 m/s,
  /// where each joint of a KR 120 R2500 pro moves the focus at most ≈ 5.4 m/s (a1 at 136 °/s, 2.3 m from
  /// the axis at the home pose). These are planning figures for a cost model, not a datasheet's. No
  /// acceleration limits (see default_accelerations).
  static JointLimits<3> default_limits() {
    JointLimits<3> l;
    const double range = 10.0 * std::numbers::pi / 180.0;
    l.lower = Eigen::Vector3d(-range, -range, -0.05);
    l.upper = Eigen::Vector3d(range, range, 0.05);
    l.max_velocity = Eigen::Vector3d(600.0, 600.0, 600.0);
    return l;
  }

  /// Acceleration limits of (φ1, φ2, δ) to give the default head: 10⁵ rad/s² per mirror (a galvanometer of
  /// 20–30 mm aperture: a 1° mechanical step in under 1 ms) and 10³ m/s² of focus shift (a voice-coil focus
  /// shifter, ≈ 100 g). Planning figures, not a datasheet's.
  static Eigen::Vector3d default_accelerations() { return Eigen::Vector3d(1e5, 1e5, 1e3); }

  /// Throws laserseq::Error for a non-positive spacing or distance, a mirror range beyond ±22.5°
  /// mechanical (where the fold geometry breaks down), a focus range that would put the focus before
  /// mirror 2, bad limits, or a mount that is not a rigid transform.
  void validate() const {
    limits.validate("TwoMirrorScannerParameters limits");
    if (!(mirror_spacing > 0) || !std::isfinite(mirror_spacing))
      throw Error("TwoMirrorScannerParameters: mirror_spacing must be positive (value " + num(mirror_spacing) + ")");
    if (!(working_distance > 0) || !std::isfinite(working_distance))
      throw Error("TwoMirrorScannerParameters: working_distance must be positive (value " + num(working_distance) +
                  ")");
    constexpr double max_mech = std::numbers::pi / 8;
    for (int j = 0; j < 2; ++j) {
      if (!(limits.lower[j] > -max_mech && limits.upper[j] < max_mech))
        throw Error("TwoMirrorScannerParameters: mirror " + std::to_string(j + 1) +
                    " range must lie inside ±22.5° mechanical");
    }
    const double worst = std::max(std::abs(limits.lower[0]), std::abs(limits.upper[0]));
    if (!(working_distance + limits.lower[2] > mirror_spacing * (1.0 / std::cos(2 * worst) - 1.0)))
      throw Error("TwoMirrorScannerParameters: the lowest focus offset (" + num(limits.lower[2]) +
                  " m) puts the focus before mirror 2");
    const Eigen::Matrix3d r = mount.linear();
    if (!mount.matrix().allFinite() || !(r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-9) ||
        !(r.determinant() > 0))
      throw Error("TwoMirrorScannerParameters: mount is not a finite rigid transform");
  }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
};

/// The two-mirror head with focus shifter; joints u = (φ1, φ2, δ). Immutable: share it between threads.
///
/// Example:
/// @code
/// laserseq::kinematics::TwoMirrorScanner head;                      // generic cutting head
/// laserseq::Pose spot = head.beam(Eigen::Vector3d(0.05, -0.02, 0.01)); // focal frame in the flange frame
/// auto s = head.solve(head.mount().inverse() * spot.translation());    // back to (0.05, -0.02, 0.01)
/// if (!s) std::puts(laserseq::kinematics::to_string(s.status).data());
/// @endcode
class TwoMirrorScanner {
 public:
  static constexpr int kDof = 3;  ///< φ1, φ2 (mechanical, rad), δ (m)
  /// Scanner joints (φ1, φ2, δ).
  using Joints = Eigen::Vector3d;

  /// A head from its parameters; throws laserseq::Error if they are invalid.
  explicit TwoMirrorScanner(const TwoMirrorScannerParameters& p = {}) : p_(p) {
    p_.validate();
    mount_inv_ = p_.mount.inverse(Eigen::Isometry);
    path0_ = p_.mirror_spacing + p_.working_distance;
    for (int j = 0; j < 2; ++j) {  // the mirror limits as `solve` compares them, on the tangent of θ = 2φ
      tan_lower_[j] = std::tan(2.0 * (p_.limits.lower[j] - kSlack));
      tan_upper_[j] = std::tan(2.0 * (p_.limits.upper[j] + kSlack));
    }
  }

  /// The parameters.
  [[nodiscard]] const TwoMirrorScannerParameters& parameters() const noexcept { return p_; }
  /// The joint limits of (φ1, φ2, δ).
  [[nodiscard]] const JointLimits<3>& limits() const noexcept { return p_.limits; }
  /// The head frame in the flange frame.
  [[nodiscard]] const Pose& mount() const noexcept { return p_.mount; }
  /// Mirror spacing e, m.
  [[nodiscard]] double mirror_spacing() const noexcept { return p_.mirror_spacing; }
  /// Working distance w, m.
  [[nodiscard]] double working_distance() const noexcept { return p_.working_distance; }

  /// The focal-spot frame in the head frame: origin at the focus, z along the beam, x the head x axis
  /// projected onto the plane normal to the beam (so that u = 0 gives the head axes).
  template <class Derived>
  [[nodiscard]] Pose head_beam(const Eigen::MatrixBase<Derived>& u) const noexcept {
    Vec3 h2, d2;
    const double travelled = trace(u[0], u[1], h2, d2);  // P1 → mirror 2
    const Vec3 f = h2 + (path0_ + u[2] - travelled) * d2;
    // Head x projected onto the plane normal to the beam: |e_x − d_x·d| = sqrt(1 − d_x²).
    const Vec3 x = (Vec3::UnitX() - d2.x() * d2) * (1.0 / std::sqrt(1.0 - d2.x() * d2.x()));
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = d2.cross(x);
    r.col(2) = d2;
    return detail::make_pose(r, f);
  }

  /// The beam direction after mirror 2 in the head frame: the z axis of `head_beam(u)`, to the bit, without
  /// the focus point or the rest of the frame (two sines and cosines, no division). What an incidence test
  /// needs.
  template <class Derived>
  [[nodiscard]] Vec3 head_beam_direction(const Eigen::MatrixBase<Derived>& u) const noexcept {
    return direction(u[0], u[1]);
  }

  /// The focal-spot frame in the flange frame (mount · head_beam(u)).
  template <class Derived>
  [[nodiscard]] Pose beam(const Eigen::MatrixBase<Derived>& u) const noexcept {
    return p_.mount * head_beam(u);
  }

  /// Where the beam for mirror angles (φ1, φ2) crosses the plane z = h of the head frame (whatever the focus).
  [[nodiscard]] Vec3 spot_on_plane(double phi1, double phi2, double h) const noexcept {
    Vec3 h2, d2;
    (void)trace(phi1, phi2, h2, d2);
    return h2 + ((h - h2.z()) / d2.z()) * d2;
  }

  /// The focus offset that puts the focus on the plane z = h for mirror angles (φ1, φ2) (closed form).
  [[nodiscard]] double focus_offset_for_plane(double phi1, double phi2, double h) const noexcept {
    const double c1 = std::cos(2 * phi1), c2 = std::cos(2 * phi2);
    return p_.mirror_spacing / c1 + h / (c1 * c2) - path0_;
  }

  /// The joints that put the focus on p (head frame), in closed form: θ2 = atan2(y, z),
  /// θ1 = atan2(x, ρ + e) with ρ = hypot(y, z), and the path length hypot(x, ρ + e) = e + w + δ.
  /// Reports which limit stops it when p is out of range. Never throws.
  [[nodiscard]] ScanSolution<3> solve(const Vec3& p) const noexcept {
    ScanSolution<3> s;
    if (!p.allFinite()) return s;  // kInvalidInput
    if (!(p.z() > 0)) {
      s.status = ScanStatus::kBehindHead;
      return s;
    }
    const double rho = std::sqrt(p.y() * p.y() + p.z() * p.z());
    const double a = rho + p_.mirror_spacing;
    double u[3] = {0.5 * std::atan2(p.x(), a), 0.5 * std::atan2(p.y(), p.z()),
                   std::sqrt(p.x() * p.x() + a * a) - path0_};
    constexpr ScanStatus why[3] = {ScanStatus::kMirror1OutOfRange, ScanStatus::kMirror2OutOfRange,
                                   ScanStatus::kFocusOutOfRange};
    for (int j = 0; j < 3; ++j) {
      const double lo = p_.limits.lower[j], hi = p_.limits.upper[j];
      if (u[j] < lo - kSlack || u[j] > hi + kSlack) {
        s.status = why[j];
        return s;
      }
      u[j] = u[j] < lo ? lo : (u[j] > hi ? hi : u[j]);
    }
    s.u = Joints(u[0], u[1], u[2]);
    s.status = ScanStatus::kOk;
    return s;
  }

  /// The joints `solve(p)` would give without the scanner's limits — the same closed form, unclamped — and
  /// false when no joints put the focus on p (p not finite, or not in front of the head). How far a point is
  /// outside the range, for a caller that moves the head back into it (ContourConnectivity::smooth).
  [[nodiscard]] bool solve_unlimited(const Vec3& p, Joints& u) const noexcept {
    if (!p.allFinite() || !(p.z() > 0)) return false;
    const double rho = std::sqrt(p.y() * p.y() + p.z() * p.z());
    const double a = rho + p_.mirror_spacing;
    u = Joints(0.5 * std::atan2(p.x(), a), 0.5 * std::atan2(p.y(), p.z()), std::sqrt(p.x() * p.x() + a * a) - path0_);
    return true;
  }

  /// What `quick_solve` tells.
  struct QuickSolution {
    /// kOk: `solve(p)` succeeds; kOut: it fails; kUnsure: p is too close to a mirror limit to tell
    /// without `solve` (about 1e-12 relative to the point's distance: hardly ever).
    enum class Kind : std::uint8_t { kOk, kOut, kUnsure };
    Kind kind = Kind::kUnsure;      ///< the answer
    Vec3 direction = Vec3::Zero();  ///< kOk: the beam direction times `scale` (not normalised)
    double scale = 0;               ///< kOk: the length of `direction`, about
  };
  /// Bound on each coordinate of `direction / scale` − `head_beam_direction(solve(p).u)` (the latter is
  /// computed from rounded angles that `solve` may also have moved onto a limit, by up to its 1e-12 rad
  /// slack).
  static constexpr double kQuickDirectionError = 1e-11;

  /// Whether `solve(p)` succeeds — told for certain, without its atan2 calls, except for a point within
  /// about 1e-12 (relative) of a mirror limit — and, when it does, the beam direction in the head frame
  /// from p itself, without a division: (x·ρ, a·y, a·z) = L·ρ·(x/L, a·y/(L·ρ), a·z/(L·ρ)) with
  /// ρ = hypot(y, z), a = ρ + e, L = hypot(x, a); the unit vector is head_beam_direction(solve(p).u) in
  /// real arithmetic (θ1 = atan2(x, a), θ2 = atan2(y, z)), within kQuickDirectionError in floating point.
  /// The focus limit is tested on solve's own focus offset (the same operations) with a 1e-12 m margin;
  /// the mirror limits on the tangents, with a margin that covers atan2's rounding. For a caller that needs only a verdict and the
  /// direction: a test within the limits with a margin above kQuickDirectionError · scale gives the verdict
  /// `solve` and `head_beam_direction` would give.
  [[nodiscard]] [[gnu::always_inline]] QuickSolution quick_solve(const Vec3& p) const noexcept {
    // Computed through, then told: no branch before the verdict, so that a caller's next point can overlap
    // this one's square roots.
    using Kind = QuickSolution::Kind;
    const double x = p.x(), y = p.y(), z = p.z();
    const double rho = std::sqrt(y * y + z * z);
    const double a = rho + p_.mirror_spacing;
    const double len = std::sqrt(x * x + a * a);
    const double focus = len - path0_;  // solve's δ, to the bit
    // φ = atan2(n, d)/2 (d > 0) against [lower − slack, upper + slack]: n against d·tan(2·limit), which
    // tan preserves (|2·limit| < π/4). The margin: 1e-12 of the magnitudes, far above atan2's rounding.
    const auto side = [&](double n, double d, int j) {  // 0 inside, 1 outside, 2 unsure
      constexpr double kMargin = 1e-12;
      const double gl = n - d * tan_lower_[j], tl = kMargin * (std::abs(n) + d * (std::abs(tan_lower_[j]) + 1.0));
      const double gh = n - d * tan_upper_[j], th = kMargin * (std::abs(n) + d * (std::abs(tan_upper_[j]) + 1.0));
      const bool out = (gl < -tl) | (gh > th), unsure = (gl <= tl) | (gh >= -th);
      return out ? 1 : (unsure ? 2 : 0);
    };
    const int m1 = side(x, a, 0), m2 = side(y, z, 1);
    QuickSolution s;
    s.direction = Vec3(x * rho, a * y, a * z);
    s.scale = len * rho;
    // solve's failures: kInvalidInput, kBehindHead, a limit. z and the focus are solve's to the bit where the
    // compiler contracts no multiply-add; margins keep the answer certain where it may.
    const double flo = p_.limits.lower[2] - kSlack, fhi = p_.limits.upper[2] + kSlack;
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
    const bool out = !finite || !(z > -kQuickZ) || focus < flo - kQuickFocus || focus > fhi + kQuickFocus ||
                     m1 == 1 || m2 == 1;
    const bool unsure = !(z > kQuickZ) || !(focus > flo + kQuickFocus && focus < fhi - kQuickFocus) || m1 == 2 ||
                        m2 == 2;
    s.kind = out ? Kind::kOut : (unsure ? Kind::kUnsure : Kind::kOk);
    return s;
  }

#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
  /// `quick_solve` of two points at once, lane by lane.
  struct QuickSolution2 {
    QuickSolution::Kind kind[2];     ///< each point's answer
    detail::Double2 dx, dy, dz;      ///< kOk: the direction (times scale), lane by lane
    detail::Double2 scale;           ///< kOk: its length, about
  };
  /// `quick_solve` of the points (x[0], y[0], z[0]) and (x[1], y[1], z[1]): the same operations on the two
  /// lanes of a vector (the same answers, the same bits where they are exact), in about half the time of
  /// two calls.
  [[nodiscard]] [[gnu::always_inline]] QuickSolution2 quick_solve2(detail::Double2 x, detail::Double2 y,
                                                                   detail::Double2 z) const noexcept {
    using Kind = QuickSolution::Kind;
    using V = detail::Double2;
    const V rho = detail::sqrt_lanes(y * y + z * z);
    const V a = rho + p_.mirror_spacing;
    const V len = detail::sqrt_lanes(x * x + a * a);
    const V focus = len - path0_;  // solve's δ, to the bit, lane by lane
    constexpr double kMargin = 1e-12;
    const V ax = detail::abs_lanes(x), ay = detail::abs_lanes(y);
    const V gl1 = x - a * tan_lower_[0], tl1 = kMargin * (ax + a * (std::abs(tan_lower_[0]) + 1.0));
    const V gh1 = x - a * tan_upper_[0], th1 = kMargin * (ax + a * (std::abs(tan_upper_[0]) + 1.0));
    const V gl2 = y - z * tan_lower_[1], tl2 = kMargin * (ay + z * (std::abs(tan_lower_[1]) + 1.0));
    const V gh2 = y - z * tan_upper_[1], th2 = kMargin * (ay + z * (std::abs(tan_upper_[1]) + 1.0));
    QuickSolution2 s;
    s.dx = x * rho;
    s.dy = a * y;
    s.dz = a * z;
    s.scale = len * rho;
    const double flo = p_.limits.lower[2] - kSlack, fhi = p_.limits.upper[2] + kSlack;
    for (int i = 0; i < 2; ++i) {  // as in quick_solve
      const bool finite = std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]);
      const bool out = !finite || !(z[i] > -kQuickZ) || focus[i] < flo - kQuickFocus ||
                       focus[i] > fhi + kQuickFocus || gl1[i] < -tl1[i] || gh1[i] > th1[i] || gl2[i] < -tl2[i] ||
                       gh2[i] > th2[i];
      const bool unsure = !(z[i] > kQuickZ) || !(focus[i] > flo + kQuickFocus && focus[i] < fhi - kQuickFocus) ||
                          gl1[i] <= tl1[i] || gh1[i] >= -th1[i] || gl2[i] <= tl2[i] || gh2[i] >= -th2[i];
      s.kind[i] = out ? Kind::kOut : (unsure ? Kind::kUnsure : Kind::kOk);
    }
    return s;
  }
#endif

  /// The joints `solve(p)` gives, within a few ulp (detail::fast_atan2 for its std::atan2 calls, the same
  /// clamping), for a point `quick_solve` found in range. For a caller whose use of them does not depend
  /// on their last bits.
  [[nodiscard]] Joints quick_joints(const Vec3& p) const noexcept {
    const double rho = std::sqrt(p.y() * p.y() + p.z() * p.z());
    const double a = rho + p_.mirror_spacing;
    double u[3] = {0.5 * detail::fast_atan2(p.x(), a), 0.5 * detail::fast_atan2(p.y(), p.z()),
                   std::sqrt(p.x() * p.x() + a * a) - path0_};
    for (int j = 0; j < 3; ++j) u[j] = std::clamp(u[j], p_.limits.lower[j], p_.limits.upper[j]);
    return Joints(u[0], u[1], u[2]);
  }

  /// `solve` for a point given in the flange frame.
  [[nodiscard]] ScanSolution<3> solve_flange(const Vec3& p_flange) const noexcept {
    return solve(mount_inv_ * p_flange);
  }

 private:
  static constexpr double kSlack = 1e-12;
  static constexpr double kQuickZ = 1e-9;       // m: quick_solve's margin on z > 0
  static constexpr double kQuickFocus = 1e-12;  // m: quick_solve's margin on the focus limits

  // Traces the ray through both mirrors: h2 is the hit point on mirror 2, d2 the output direction; returns
  // the path length from P1 to h2. The incoming beam meets mirror 1 on its rotation axis, at P1, whatever
  // φ1; mirror 2 is intersected exactly.
  double trace(double phi1, double phi2, Vec3& h2, Vec3& d2) const noexcept {
    constexpr double r = std::numbers::sqrt2 / 2;
    double c1, s1, c2, s2;
    detail::fast_sincos(phi1, s1, c1);
    detail::fast_sincos(phi2, s2, c2);
    // Mirror normals: Rz(−φ1)·(−1, 1, 0)/√2 and Rx(−φ2)·(0, −1, 1)/√2.
    const Vec3 n1(r * (s1 - c1), r * (s1 + c1), 0.0);
    const Vec3 n2(0.0, r * (s2 - c2), r * (s2 + c2));
    const Vec3 p1(0, -p_.mirror_spacing, 0);
    const Vec3 d0 = Vec3::UnitX();
    const Vec3 d1 = d0 - 2.0 * d0.dot(n1) * n1;  // reflection on mirror 1
    const double t2 = -n2.dot(p1) / n2.dot(d1);  // mirror 2 passes through the origin; |d1| = 1
    h2 = p1 + t2 * d1;
    d2 = d1 - 2.0 * d1.dot(n2) * n2;  // reflection on mirror 2
    return t2;
  }

  // The output direction of `trace` alone, written out in scalars: the same operations in the same order
  // as trace's Eigen expressions (each dot product summed left to right, 2·x·n as (2·x)·n, the zeros of
  // d0 = e_x and of the normals' third and first coordinates included), so the same bits, without the
  // round trip through memory that the small vector temporaries cost there.
  [[nodiscard]] Vec3 direction(double phi1, double phi2) const noexcept {
    constexpr double r = std::numbers::sqrt2 / 2;
    double c1, s1, c2, s2;
    detail::fast_sincos2(phi1, phi2, s1, c1, s2, c2);
    const double n1x = r * (s1 - c1), n1y = r * (s1 + c1), n1z = 0.0;
    const double n2x = 0.0, n2y = r * (s2 - c2), n2z = r * (s2 + c2);
    const double k1 = 2.0 * ((1.0 * n1x + 0.0 * n1y) + 0.0 * n1z);
    const double d1x = 1.0 - k1 * n1x, d1y = 0.0 - k1 * n1y, d1z = 0.0 - k1 * n1z;
    const double k2 = 2.0 * ((d1x * n2x + d1y * n2y) + d1z * n2z);
    return Vec3(d1x - k2 * n2x, d1y - k2 * n2y, d1z - k2 * n2z);
  }

  TwoMirrorScannerParameters p_;
  Pose mount_inv_;
  double path0_ = 0;
  double tan_lower_[2] = {0, 0}, tan_upper_[2] = {0, 0};  // tan(2·(limit ∓ slack)) of each mirror
};

static_assert(ScannerModel<TwoMirrorScanner>);

}  // namespace laserseq::kinematics
