#pragma once
/// @file
/// Whether a six-joint serial chain is an ortho-parallel robot, and if so its OPW parameters: read off the
/// chain's axes at q = 0 (axis 1 vertical through the base origin, axes 2 and 3 parallel and horizontal, a
/// spherical wrist, the flange on axis 6), then checked numerically, forward kinematics of the chain against
/// the closed form over random joint vectors. A robot read from a URDF (io/urdf.hpp) plans with the closed
/// form when it passes, and needs the numeric inverse (NumericIkRobot) otherwise.
///
/// Example:
/// @code
/// const laserseq::kinematics::OpwFit fit = laserseq::kinematics::fit_opw(chain);
/// if (fit.parameters) {
///   laserseq::kinematics::OpwModel robot(*fit.parameters, chain.limits());
///   // chain.forward(q) == robot.forward(q) * fit.flange_T_tip, to fit.max_position_error
/// } else {
///   std::cerr << fit.reason << "\n";
/// }
/// @endcode

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include "laserseq/core/random.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/opw.hpp"
#include "laserseq/kinematics/serial_chain.hpp"

namespace laserseq::kinematics {

/// What fit_opw found.
struct OpwFit {
  /// The parameters when the chain is ortho-parallel, else empty (`reason` says why).
  std::optional<OpwParameters> parameters;
  /// The chain's tip frame in the OPW flange frame (z along axis 6, out of the flange): a rotation only,
  /// the identity when the tip's z axis is axis 6 (ROS-Industrial's tool0; the KR 120's). For a tip with
  /// x out of the flange (older ABB URDFs' tool0) a quarter turn about y.
  Pose flange_T_tip = Pose::Identity();
  /// Largest difference between the chain's tip and the closed form's (times flange_T_tip) over the
  /// random joint vectors of the check: position (m) and rotation (the Frobenius norm of the difference of
  /// the rotation matrices, about √2 × the angle). Set when the check ran.
  double max_position_error = 0;
  double max_rotation_error = 0;  ///< see max_position_error
  /// Why the chain is not ortho-parallel (empty when it is).
  std::string reason;
};

/// Tolerances of fit_opw.
struct OpwFitOptions {
  double geometry_tolerance = 1e-9;  ///< on the axes' directions (rad) and positions (m) at q = 0
  double check_tolerance = 1e-9;     ///< of the numeric check, m and rad
  int check_samples = 2000;          ///< random joint vectors of the check (each joint within ±π)
  std::uint64_t seed = 1;            ///< of those vectors
};

namespace detail {

// A value within 1e-12 of a whole nanometre is that value (lengths read from a URDF are decimals; the
// geometry's sums and differences leave rounding in the last bits).
inline double snap_length(double x) noexcept {
  const double r = std::round(x * 1e9) / 1e9;
  return std::abs(x - r) < 1e-12 ? r + 0.0 : x;
}
// An angle within 1e-12 of a multiple of π/2 is that multiple (in [−π, π]; never −0).
inline double snap_angle(double a) noexcept {
  constexpr double h = std::numbers::pi / 2;
  const double k = std::round(a / h);
  if (std::abs(a - k * h) >= 1e-12) return a;
  switch (static_cast<int>(k)) {
    case 0: return 0.0;
    case 1: return h;
    case -1: return -h;
    case 2: return std::numbers::pi;
    case -2: return -std::numbers::pi;
    default: return a;
  }
}
inline double sign_of(double x) noexcept { return x < 0 ? -1.0 : 1.0; }

}  // namespace detail

/// The OPW parameters of `chain` when it is ortho-parallel (see the file comment and OpwFit). Never throws
/// for a chain that is not: `reason` names the first property that fails (a joint and what of it).
inline OpwFit fit_opw(const SerialChain<6>& chain, const OpwFitOptions& options = {}) {
  OpwFit fit;
  const double tol = options.geometry_tolerance;
  auto fail = [&](const std::string& why) {
    fit.reason = why;
    return fit;
  };
  for (int j = 0; j < 6; ++j)
    if (!chain.revolute(j)) return fail("joint " + std::to_string(j + 1) + " is prismatic");
  // Axes (unit) and points on them at q = 0, in the base frame.
  std::array<Vec3, 6> u, o;
  Pose t = Pose::Identity();
  for (std::size_t i = 0; i < 6; ++i) {
    t = t * chain.joints()[i].origin;
    o[i] = t.translation();
    u[i] = (t.linear() * chain.joints()[i].axis).normalized();
  }
  const Pose tip = t * chain.tip();
  const Vec3 ez = Vec3::UnitZ();
  auto parallel = [&](const Vec3& a, const Vec3& b) { return a.cross(b).norm() < tol; };
  auto line_distance = [](const Vec3& p, const Vec3& dir, const Vec3& x) { return (x - p).cross(dir).norm(); };

  if (!parallel(u[0], ez)) return fail("axis 1 is not the base z axis");
  if (std::hypot(o[0].x(), o[0].y()) > tol) return fail("axis 1 does not pass through the base origin");
  if (std::abs(u[1].dot(ez)) > tol) return fail("axis 2 is not perpendicular to axis 1");
  if (!parallel(u[1], u[2])) return fail("axes 2 and 3 are not parallel");
  // The wrist centre: where axes 4 and 5 meet; axis 6 must pass through it.
  const Vec3 n45 = u[3].cross(u[4]);
  if (n45.norm() < tol) return fail("axes 4 and 5 are parallel");
  if (std::abs((o[4] - o[3]).dot(n45.normalized())) > tol) return fail("axes 4 and 5 do not intersect (no spherical wrist)");
  // Closest point of axis 4 to axis 5: o4 + s·u4 with s from the 2 × 2 normal equations.
  const double b45 = u[3].dot(u[4]);
  const Vec3 w0 = o[3] - o[4];
  const double s4 = (b45 * u[4].dot(w0) - u[3].dot(w0)) / (1 - b45 * b45);
  const Vec3 c = o[3] + s4 * u[3];
  if (line_distance(o[5], u[5], c) > tol) return fail("axis 6 does not pass through the wrist centre");
  if (std::abs(u[3].dot(u[2])) > tol) return fail("axis 4 is not perpendicular to axis 3");
  if (std::abs(u[4].dot(u[3])) > tol) return fail("axis 5 is not perpendicular to axis 4");
  if (std::abs(u[5].dot(u[4])) > tol) return fail("axis 6 is not perpendicular to axis 5");

  OpwParameters p;
  // The arm plane: e horizontal, perpendicular to axis 2; y' = ez × e. e's sign: a1 ≥ 0 (or, for a1 = 0,
  // the wrist centre in front).
  Vec3 e = u[1].cross(ez).normalized();
  {
    const double a1 = Vec3(o[1].x(), o[1].y(), 0).dot(e);
    if (a1 < -tol || (std::abs(a1) <= tol && Vec3(c.x(), c.y(), 0).dot(e) < 0)) e = -e;
  }
  const Vec3 y = ez.cross(e);
  const double th1 = std::atan2(e.y(), e.x());
  p.signs[0] = detail::sign_of(u[0].dot(ez));
  p.signs[1] = detail::sign_of(u[1].dot(y));
  p.signs[2] = detail::sign_of(u[2].dot(y));
  // Arm-plane coordinates (x' along e, z up) of axis 2, axis 3 and the wrist centre.
  auto plane = [&](const Vec3& x) { return Eigen::Vector2d(x.dot(e), x.z()); };
  const Eigen::Vector2d p2 = plane(o[1]), p3 = plane(o[2]), cw = plane(c);
  p.a1 = p2.x();
  p.c1 = p2.y();
  p.b = c.dot(y);
  const Eigen::Vector2d d23 = p3 - p2;
  p.c2 = d23.norm();
  if (!(p.c2 > tol)) return fail("axes 2 and 3 coincide (no upper arm)");
  const double th2 = std::atan2(d23.x(), d23.y());
  // The forearm: axis 4 in the arm plane, pointing from axis 3 towards the wrist centre.
  if (std::abs(u[3].dot(y)) > tol) return fail("axis 4 is not in the arm plane");
  Eigen::Vector2d d4(u[3].dot(e), u[3].z());
  d4.normalize();
  if ((cw - p3).dot(d4) < 0) d4 = -d4;
  p.signs[3] = detail::sign_of(Eigen::Vector2d(u[3].dot(e), u[3].z()).dot(d4));
  const double th23 = std::atan2(d4.x(), d4.y());
  const Eigen::Vector2d n4(std::cos(th23), -std::sin(th23));
  p.c3 = (cw - p3).dot(d4);
  p.a2 = (cw - p3).dot(n4);
  // The forearm frame R_F = Rz(θ1)·Ry(θ2 + θ3) in the base frame.
  const Eigen::Matrix3d rf =
      (Eigen::AngleAxisd(th1, ez) * Eigen::AngleAxisd(th23, Vec3::UnitY())).toRotationMatrix();
  // Axis 5 = s5 · R_F · Rz(θ4) · y: θ4 and s5 (s5 = +1 where that keeps |θ4| ≤ π/2).
  const Vec3 v5 = rf.transpose() * u[4];
  double th4 = std::atan2(-v5.x(), v5.y());
  p.signs[4] = 1.0;
  if (std::abs(th4) > std::numbers::pi / 2 + 1e-12) {
    p.signs[4] = -1.0;
    th4 = std::atan2(v5.x(), -v5.y());
  }
  const Eigen::Matrix3d g = rf * Eigen::AngleAxisd(th4, Vec3::UnitZ()).toRotationMatrix();
  // Axis 6 = s6 · G · Ry(θ5) · z, the flange on it at c4 ≥ 0 from the wrist centre.
  const Vec3 to_tip = tip.translation() - c;
  Vec3 d6 = u[5];
  if (to_tip.dot(d6) < 0) d6 = -d6;
  if (to_tip.norm() <= tol) {
    // The flange at the wrist centre: either direction; keep |θ5| ≤ π/2.
    const Vec3 w = g.transpose() * d6;
    if (w.z() < 0) d6 = -d6;
  }
  p.c4 = to_tip.dot(d6);
  if ((to_tip - p.c4 * d6).norm() > tol) return fail("the tip's origin is not on axis 6");
  p.signs[5] = detail::sign_of(u[5].dot(d6));
  const Vec3 w6 = g.transpose() * d6;
  const double th5 = std::atan2(w6.x(), w6.z());
  const Eigen::Matrix3d r5 = g * Eigen::AngleAxisd(th5, Vec3::UnitY()).toRotationMatrix();
  // The tip's rotation after θ6: a turn about z folds into θ6's offset; anything else is flange_T_tip.
  const Eigen::Matrix3d m = r5.transpose() * tip.linear();
  double th6 = 0;
  Eigen::Matrix3d rest = m;
  if (std::abs(m(2, 2) - 1.0) < tol) {
    th6 = std::atan2(m(1, 0), m(0, 0));
    rest = Eigen::Matrix3d::Identity();
  }
  const std::array<double, 6> th{th1, th2, th23 - th2, th4, th5, th6};
  // θ_i = q_i·s_i − offset_i, and q = 0 here.
  for (std::size_t i = 0; i < 6; ++i) p.offsets[i] = detail::snap_angle(-th[i]);
  for (double* v : {&p.a1, &p.a2, &p.b, &p.c1, &p.c2, &p.c3, &p.c4}) *v = detail::snap_length(*v);
  // Entries within rounding of 0 or ±1 are those (a quarter turn's cosines).
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      const double x = rest(r, k), snapped = std::round(x);
      if (std::abs(x - snapped) < 1e-12) rest(r, k) = snapped + 0.0;
    }
  fit.flange_T_tip = Pose::Identity();
  fit.flange_T_tip.linear() = rest;
  try {
    p.validate();
  } catch (const Error& err) {
    return fail(err.what());
  }
  // The numeric check.
  const OpwModel model(p, chain.limits());
  Rng rng(options.seed);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int k = 0; k < options.check_samples; ++k) {
    Eigen::Matrix<double, 6, 1> q;
    for (int j = 0; j < 6; ++j) q[j] = k == 0 ? 0.0 : angle(rng);
    const Pose a = chain.forward(q), b = model.forward(q) * fit.flange_T_tip;
    fit.max_position_error = std::max(fit.max_position_error, (a.translation() - b.translation()).norm());
    // The Frobenius norm of the difference: about √2 × the angle, without acos's rounding near 0.
    fit.max_rotation_error = std::max(fit.max_rotation_error, (a.linear() - b.linear()).norm());
  }
  if (!(fit.max_position_error <= options.check_tolerance) || !(fit.max_rotation_error <= options.check_tolerance)) {
    std::ostringstream s;
    s << "the closed form derived from the axes misses the chain by up to " << fit.max_position_error << " m and "
      << fit.max_rotation_error << " rad";
    return fail(s.str());
  }
  fit.parameters = p;
  return fit;
}

}  // namespace laserseq::kinematics
