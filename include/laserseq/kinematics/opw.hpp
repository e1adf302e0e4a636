#pragma once
/// @file
/// Analytic inverse kinematics of ortho-parallel 6R robots with a spherical wrist (OPW; Brandstötter,
/// Angerer, Hofbaur, "An analytical solution of the inverse kinematics problem of industrial serial
/// manipulators with an ortho-parallel basis and a spherical wrist", 2014). Own implementation.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/detail/fast_math.hpp"
#include "laserseq/kinematics/detail/periodic.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/serial_chain.hpp"
#include "laserseq/kinematics/solution_set.hpp"

namespace laserseq::kinematics {

/// The seven lengths of an OPW robot (m) and the map between its joint angles and the OPW angles:
/// θ_i = q_i·sign_i − offset_i (forward), q_i = (θ_i + offset_i)·sign_i (inverse).
/// In the OPW zero pose the arm points straight up and the flange z axis is the base z axis.
struct OpwParameters {
  double a1 = 0;                    ///< shoulder offset along x from axis 1 to axis 2
  double a2 = 0;                    ///< elbow offset from axis 3 to the wrist, perpendicular to c3 (sign matters)
  double b = 0;                     ///< lateral offset of the arm plane from axis 1
  double c1 = 0;                    ///< height of axis 2 above the base
  double c2 = 0;                    ///< length of the upper arm (axis 2 to axis 3)
  double c3 = 0;                    ///< length of the forearm (axis 3 to the wrist centre)
  double c4 = 0;                    ///< wrist centre to flange
  std::array<double, 6> offsets{};  ///< joint zero offsets, rad
  std::array<double, 6> signs{1, 1, 1, 1, 1, 1};  ///< joint direction, ±1

  /// Throws laserseq::Error when a length is not finite, c2, c3 or c4 is not positive, or a sign is not ±1.
  void validate() const {
    const double v[7] = {a1, a2, b, c1, c2, c3, c4};
    const char* names[7] = {"a1", "a2", "b", "c1", "c2", "c3", "c4"};
    for (int i = 0; i < 7; ++i) {
      if (!std::isfinite(v[i])) throw Error(std::string("OpwParameters: ") + names[i] + " is not finite");
    }
    if (!(c2 > 0) || !(c3 * c3 + a2 * a2 > 0) || !(c4 >= 0))
      throw Error("OpwParameters: c2 and hypot(a2, c3) must be positive and c4 >= 0");
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(offsets[i])) {
        std::ostringstream s;
        s << "OpwParameters: offset of joint " << (i + 1) << " is not finite";
        throw Error(s.str());
      }
      if (signs[i] != 1.0 && signs[i] != -1.0) {
        std::ostringstream s;
        s << "OpwParameters: sign of joint " << (i + 1) << " must be +1 or -1 (value " << signs[i] << ")";
        throw Error(s.str());
      }
    }
  }
};

/// An ortho-parallel 6R robot with closed-form inverse kinematics.
///
/// `inverse` computes the 8 branches (shoulder front/back × elbow up/down × wrist flip) in closed form,
/// drops those that do not exist (pose out of reach), keeps those inside the joint limits and appends their
/// ±2π copies that are inside the limits as well. At the wrist singularity (θ5 = 0) the solution with θ4 = 0
/// is returned (and its flip); near it, θ6 is computed from θ4 so that the pose is still met to rounding.
/// No allocation, `noexcept`. Immutable after construction: share one instance between threads.
///
/// Example:
/// @code
/// const auto robot = laserseq::kinematics::kuka_kr120r2500pro();
/// laserseq::kinematics::OpwModel::Solutions sols;
/// const int n = robot.inverse(robot.forward(q), sols);   // q is among sols[0..n)
/// @endcode
class OpwModel {
 public:
  static constexpr int kDof = 6;  ///< joints
  /// A joint vector, rad.
  using Joints = Eigen::Matrix<double, 6, 1>;
  /// Capacity enough for 8 branches × 2 copies on three joints wider than 2π (a1, a4, a6 of a KUKA).
  static constexpr std::size_t kMaxSolutions = 64;
  /// The container `inverse` appends into.
  using Solutions = SolutionSet<6, kMaxSolutions>;
  /// The 8 raw branches, joint space, NaN where a branch does not exist; limits not applied.
  using Branches = std::array<Joints, 8>;

  /// A model from its parameters and limits; throws laserseq::Error if either is invalid.
  OpwModel(const OpwParameters& parameters, const JointLimits<6>& limits) : p_(parameters), limits_(limits) {
    p_.validate();
    limits_.validate("OpwModel limits");
    k_ = std::sqrt(p_.a2 * p_.a2 + p_.c3 * p_.c3);
    cpsi_ = p_.c3 / k_;
    spsi_ = p_.a2 / k_;
  }

  /// The OPW parameters.
  [[nodiscard]] const OpwParameters& parameters() const noexcept { return p_; }
  /// The joint limits.
  [[nodiscard]] const JointLimits<6>& limits() const noexcept { return limits_; }
  /// Every joint is revolute.
  [[nodiscard]] static constexpr bool revolute(int /*joint*/) noexcept { return true; }
  /// An upper bound of the number of solutions `inverse` can append, from the joint ranges.
  [[nodiscard]] std::size_t max_solutions() const noexcept {
    std::size_t n = 8;
    for (int j = 0; j < 6; ++j) n *= static_cast<std::size_t>(detail::max_copies(limits_.lower[j], limits_.upper[j]));
    return n;
  }

  /// The flange pose in the base frame for joints q (rad).
  template <class Derived>
  [[nodiscard]] Pose forward(const Eigen::MatrixBase<Derived>& q) const noexcept {
    double t[6];
    for (int i = 0; i < 6; ++i) t[i] = q[i] * p_.signs[i] - p_.offsets[i];
    double s1, c1, s2, c2, s23, c23, s4, c4, s5, c5, s6, c6;
    detail::fast_sincos2(t[0], t[1], s1, c1, s2, c2);
    detail::fast_sincos2(t[1] + t[2], t[3], s23, c23, s4, c4);
    detail::fast_sincos2(t[4], t[5], s5, c5, s6, c6);
    // Wrist centre in the arm plane, then rotated by θ1.
    const double cx1 = p_.c2 * s2 + p_.c3 * s23 + p_.a2 * c23 + p_.a1;
    const double cz1 = p_.c2 * c2 + p_.c3 * c23 - p_.a2 * s23;
    // R = R_0c · R_ce, written out: R_0c = Rz(θ1)·Ry(θ2+θ3), R_ce = Rz(θ4)·Ry(θ5)·Rz(θ6) (row-major a, b).
    // Each entry is summed as Eigen 3.4 sums a 3 × 3 product with 128-bit SIMD (rows 0 and 1 left to right,
    // row 2 as x0 + (x1 + x2), the zero of R_0c included), so these are the bits of `r0c * rce`.
    const double a[9] = {c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, 0.0, c23};
    const double b[9] = {c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5,
                         s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6, s4 * s5,
                         -s5 * c6,               s5 * s6,                 c5};
    Pose pose;
    auto& m = pose.matrix();
    for (int j = 0; j < 3; ++j) {
      m(0, j) = a[0] * b[j] + a[1] * b[3 + j] + a[2] * b[6 + j];
      m(1, j) = a[3] * b[j] + a[4] * b[3 + j] + a[5] * b[6 + j];
      m(2, j) = a[6] * b[j] + (a[7] * b[3 + j] + a[8] * b[6 + j]);
    }
    m(0, 3) = (cx1 * c1 - p_.b * s1) + p_.c4 * m(0, 2);
    m(1, 3) = (cx1 * s1 + p_.b * c1) + p_.c4 * m(1, 2);
    m(2, 3) = (cz1 + p_.c1) + p_.c4 * m(2, 2);
    m(3, 0) = m(3, 1) = m(3, 2) = 0.0;
    m(3, 3) = 1.0;
    return pose;
  }

  /// `forward` of two joint vectors at once, written to pa and pb: the same operations on the two lanes of
  /// a vector (detail::Double2), so the same bits as two calls, in about two thirds of the time. For a
  /// caller with many poses to compute (the ladder's motion checks).
  template <class D0, class D1>
  void forward2(const Eigen::MatrixBase<D0>& qa, const Eigen::MatrixBase<D1>& qb, Pose& pa, Pose& pb) const noexcept {
#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
    using V = detail::Double2;
    V t[6];
    bool small = true;
    for (int i = 0; i < 6; ++i) {
      t[i] = V{qa[i], qb[i]} * p_.signs[i] - p_.offsets[i];
      small = small && std::abs(t[i][0]) < 1e5 && std::abs(t[i][1]) < 1e5;
    }
    const V t23 = t[1] + t[2];
    small = small && std::abs(t23[0]) < 1e5 && std::abs(t23[1]) < 1e5;
    if (!small) {  // fast_sincos's own fallback, one pose at a time
      pa = forward(qa);
      pb = forward(qb);
      return;
    }
    V s1, c1, s2, c2, s23, c23, s4, c4, s5, c5, s6, c6;
    detail::fast_sincos_lanes(t[0], s1, c1);
    detail::fast_sincos_lanes(t[1], s2, c2);
    detail::fast_sincos_lanes(t23, s23, c23);
    detail::fast_sincos_lanes(t[3], s4, c4);
    detail::fast_sincos_lanes(t[4], s5, c5);
    detail::fast_sincos_lanes(t[5], s6, c6);
    // As in `forward`, lane by lane.
    const V cx1 = p_.c2 * s2 + p_.c3 * s23 + p_.a2 * c23 + p_.a1;
    const V cz1 = p_.c2 * c2 + p_.c3 * c23 - p_.a2 * s23;
    const V zero = {0.0, 0.0};
    const V a[9] = {c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, zero, c23};
    const V b[9] = {c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5,
                    s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6, s4 * s5,
                    -s5 * c6,               s5 * s6,                 c5};
    V m[3][4];
    for (int j = 0; j < 3; ++j) {
      m[0][j] = a[0] * b[j] + a[1] * b[3 + j] + a[2] * b[6 + j];
      m[1][j] = a[3] * b[j] + a[4] * b[3 + j] + a[5] * b[6 + j];
      m[2][j] = a[6] * b[j] + (a[7] * b[3 + j] + a[8] * b[6 + j]);
    }
    m[0][3] = (cx1 * c1 - p_.b * s1) + p_.c4 * m[0][2];
    m[1][3] = (cx1 * s1 + p_.b * c1) + p_.c4 * m[1][2];
    m[2][3] = (cz1 + p_.c1) + p_.c4 * m[2][2];
    auto& ma = pa.matrix();
    auto& mb = pb.matrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) {
        ma(i, j) = m[i][j][0];
        mb(i, j) = m[i][j][1];
      }
    ma(3, 0) = ma(3, 1) = ma(3, 2) = mb(3, 0) = mb(3, 1) = mb(3, 2) = 0.0;
    ma(3, 3) = mb(3, 3) = 1.0;
#else
    pa = forward(qa);
    pb = forward(qb);
#endif
  }

  /// The 8 branches for `pose`, in joint space, without limits or 2π copies; a branch that does not exist
  /// is all NaN. Returns a bit mask of the branches that exist. Branch index: 4·back + 2·elbow + flip.
  unsigned branches(const Pose& pose, Branches& out) const noexcept {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto& b : out) b.setConstant(nan);
    unsigned mask = 0;
    visit(
        pose, [](int, const double*) { return true; },
        [&](int i, const double* th) {
          for (int j = 0; j < 6; ++j) out[static_cast<std::size_t>(i)][j] = (th[j] + p_.offsets[j]) * p_.signs[j];
          mask |= 1u << i;
        });
    return mask;
  }

  /// Appends every solution for `pose` inside the limits, ±2π copies included; returns how many.
  template <std::size_t Cap>
  int inverse(const Pose& pose, SolutionSet<6, Cap>& out) const noexcept {
    int n = 0;
    // The arm's joints (a1…a3) are shared by both wrist solutions: their copies are found once, and an
    // arm outside the limits is dropped before its wrist is computed.
    detail::CopyCandidates<6> cc;
    auto arm_ok = [&](int, const double* th) {
      for (int j = 0; j < 3; ++j) {
        if (!cc.set_revolute(j, (th[j] + p_.offsets[j]) * p_.signs[j], limits_.lower[j], limits_.upper[j]))
          return false;
      }
      return true;
    };
    auto emit = [&](int, const double* th) {
      for (int j = 3; j < 6; ++j) {
        if (!cc.set_revolute(j, (th[j] + p_.offsets[j]) * p_.signs[j], limits_.lower[j], limits_.upper[j])) return;
      }
      n += cc.append_all(out);
    };
    visit(pose, arm_ok, emit);
    return n;
  }

 private:
  // Computes the branches that exist: for each arm (θ1, θ2, θ3) it asks `arm_ok(index, θ)` whether to
  // go on, then calls `emit(index, θ)` with the 6 OPW angles of both wrist solutions (index = branch).
  template <class ArmOk, class Emit>
  void visit(const Pose& pose, ArmOk&& arm_ok, Emit&& emit) const noexcept {
    const auto& r = pose.linear();
    const Vec3 p = pose.translation();
    const Vec3 z = r.col(2), x = r.col(0);
    const double cx = p.x() - p_.c4 * z.x(), cy = p.y() - p_.c4 * z.y(), cz = p.z() - p_.c4 * z.z();
    const double r2 = cx * cx + cy * cy;
    const double d2 = r2 - p_.b * p_.b;
    if (!(d2 >= -1e-12) || !std::isfinite(cz)) return;  // inside the b-cylinder, or NaN
    const double d = d2 > 0 ? std::sqrt(d2) : 0.0;
    // cos/sin of θ1 for the front (shoulder towards the wrist centre) and the back branch.
    double ct1[2], st1[2];
    if (r2 > 1e-300) {
      const double inv = 1.0 / r2;
      ct1[0] = (d * cx + p_.b * cy) * inv;
      st1[0] = (d * cy - p_.b * cx) * inv;
      ct1[1] = (-d * cx + p_.b * cy) * inv;
      st1[1] = (-d * cy - p_.b * cx) * inv;
    } else {  // wrist centre on axis 1 (shoulder singularity): any θ1 works, take 0 and π
      ct1[0] = 1;
      st1[0] = 0;
      ct1[1] = -1;
      st1[1] = 0;
    }
    const double zc = cz - p_.c1;
    const double c2sq = p_.c2 * p_.c2, ksq = k_ * k_;
    const double inv2ck = 1.0 / (2.0 * p_.c2 * k_);
    for (int side = 0; side < 2; ++side) {
      const double xc = (side == 0 ? d : -d) - p_.a1;
      const double pp2 = xc * xc + zc * zc;
      double cb = (pp2 - c2sq - ksq) * inv2ck;       // cos(θ3 + ψ3), law of cosines
      if (!(std::abs(cb) <= 1.0 + 1e-10)) continue;  // out of reach (or NaN)
      cb = cb > 1.0 ? 1.0 : (cb < -1.0 ? -1.0 : cb);
      const double sbabs = std::sqrt(1.0 - cb * cb);
      const double theta1 = detail::fast_atan2(st1[side], ct1[side]);
      const double pl = std::sqrt(pp2);
      double cg = 1.0, sg = 0.0;  // direction of the wrist centre from axis 2, angle from z towards x
      if (pl > 1e-300) {
        cg = zc / pl;
        sg = xc / pl;
      }
      for (int elbow = 0; elbow < 2; ++elbow) {
        const double sb = elbow == 0 ? sbabs : -sbabs;
        // θ2 = γ − δ, δ the angle of c2 + k·e^{iβ}; |c2 + k·e^{iβ}| = pl.
        double cd = p_.c2 + k_ * cb, sd = k_ * sb;
        const double nd = std::sqrt(cd * cd + sd * sd);
        if (nd > 1e-300) {
          cd /= nd;
          sd /= nd;
        } else {
          cd = 1.0;
          sd = 0.0;
        }
        const double c2t = cg * cd + sg * sd, s2t = sg * cd - cg * sd;
        // θ3 = β − ψ3.
        const double c3t = cb * cpsi_ + sb * spsi_, s3t = sb * cpsi_ - cb * spsi_;
        const int i = side * 4 + elbow * 2;
        double a[6], f[6];
        a[0] = f[0] = theta1;
        a[1] = f[1] = detail::fast_atan2(s2t, c2t);
        a[2] = f[2] = detail::fast_atan2(s3t, c3t);
        if (!arm_ok(i, a)) continue;
        const double c23 = c2t * c3t - s2t * s3t, s23 = s2t * c3t + c2t * s3t;
        const double c1 = ct1[side], s1 = st1[side];
        // Columns of R_0c (Rz(θ1)·Ry(θ2+θ3)); R_ce = R_0c^T·R restricted to what the wrist needs.
        const double u0x = c1 * c23, u0y = s1 * c23, u0z = -s23;
        const double u1x = -s1, u1y = c1;
        const double u2x = c1 * s23, u2y = s1 * s23, u2z = c23;
        const double m02 = u0x * z.x() + u0y * z.y() + u0z * z.z();
        const double m12 = u1x * z.x() + u1y * z.y();
        const double m22 = u2x * z.x() + u2y * z.y() + u2z * z.z();
        const double m00 = u0x * x.x() + u0y * x.y() + u0z * x.z();
        const double m10 = u1x * x.x() + u1y * x.y();
        const double m20 = u2x * x.x() + u2y * x.y() + u2z * x.z();
        const double rho = std::sqrt(m02 * m02 + m12 * m12);  // sin θ5, accurate even near 0
        double c4 = 1.0, s4 = 0.0, theta4 = 0.0;
        if (rho > 1e-300) {
          c4 = m02 / rho;
          s4 = m12 / rho;
          theta4 = detail::fast_atan2(m12, m02);
        }
        const double theta5 = detail::fast_atan2(rho, m22);
        // θ6 from Rz(θ6) = Ry(−θ5)·Rz(−θ4)·R_ce: consistent with the θ4 just taken, so that near the
        // singularity the pose is still met even though θ4 itself is poorly conditioned.
        const double e10 = -s4 * m00 + c4 * m10;
        const double e00 = m22 * (c4 * m00 + s4 * m10) - rho * m20;
        const double theta6 = detail::fast_atan2(e10, e00);
        a[3] = theta4;
        a[4] = theta5;
        a[5] = theta6;
        f[3] = theta4 + std::numbers::pi;
        f[4] = -theta5;
        f[5] = theta6 - std::numbers::pi;
        emit(i, a);
        emit(i + 1, f);
      }
    }
  }

  OpwParameters p_;
  JointLimits<6> limits_;
  double k_ = 0, cpsi_ = 1, spsi_ = 0;  // k = |(a2, c3)|, ψ3 = atan2(a2, c3)

  // Link frames (LinkFrameModel), for collision models: declared after the IK's state, which keeps its
  // layout.
 public:
  static constexpr int kLinks = 7;  ///< link frames: the base link and links 1…6

  /// The serial chain equivalent to an OPW robot (what kinematics::opw_chain returns): the same forward
  /// kinematics as OpwModel(p, limits), with every link frame parallel to the base frame at q = 0 — for the
  /// KR 120 R2500 pro its URDF's frames. Throws laserseq::Error for invalid parameters or limits.
  [[nodiscard]] static SerialChain<6> equivalent_chain(const OpwParameters& p, const JointLimits<6>& limits) {
    p.validate();
    // The OPW zero pose (θ = 0): joint axes z, y, y, z, y, z; joint 2 at (a1, b, c1), joint 3 c2 above it,
    // the wrist centre at (a2, 0, c3) from joint 3, the flange c4 beyond it. With θ_i = s_i·q_i − o_i, the
    // frame of link i at q = 0 is turned by R0_i = Π_{k≤i} Rot(a_k, −o_k) from the OPW frame; taking every
    // link frame parallel to the base at q = 0 moves that rotation into the joint origins (R0_{i−1}·p_i) and
    // axes (R0_{i−1}·s_i·a_i), and leaves R0_6 in the tip. Joint 1 is moved up to c1 along its own axis.
    const std::array<Vec3, 6> axes{Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitY(),
                                   Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ()};
    const std::array<Vec3, 6> origins{Vec3(0, 0, p.c1), Vec3(p.a1, p.b, 0), Vec3(0, 0, p.c2),
                                      Vec3(p.a2, 0, p.c3), Vec3::Zero(),     Vec3::Zero()};
    std::array<ChainJoint, 6> joints;
    Eigen::Matrix3d r0 = Eigen::Matrix3d::Identity();  // R0_{i−1}
    for (std::size_t i = 0; i < 6; ++i) {
      joints[i].origin = Pose::Identity();
      joints[i].origin.translation() = r0 * origins[i];
      joints[i].axis = r0 * (p.signs[i] * axes[i]);
      joints[i].type = JointType::kRevolute;
      r0 = r0 * Eigen::AngleAxisd(-p.offsets[i], axes[i]).toRotationMatrix();
    }
    Pose tip = Pose::Identity();
    tip.linear() = r0;
    tip.translation() = r0 * Vec3(0, 0, p.c4);
    return SerialChain<6>(joints, tip, limits);
  }

  /// The equivalent chain the link frames come from.
  [[nodiscard]] const SerialChain<6>& chain() const noexcept { return chain_; }
  /// The frames of the base link and links 1…6 in the base frame (those of chain()); the flange is
  /// `link_frames(q)[6] * tip()`, forward(q) to rounding (forward is the closed form, not this product).
  template <class Derived>
  [[nodiscard]] std::array<Pose, 7> link_frames(const Eigen::MatrixBase<Derived>& q) const noexcept {
    return chain_.link_frames(q);
  }
  /// The flange in link 6's frame.
  [[nodiscard]] const Pose& tip() const noexcept { return chain_.tip(); }
  /// The links' names, as in the KR 120 URDF: "base_link", "link_1" … "link_6".
  [[nodiscard]] static constexpr std::array<std::string_view, 7> link_names() noexcept {
    return {"base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"};
  }

 private:
  // Validates as the constructor does (parameters, then limits) before building the chain: this
  // initialiser runs before the constructor's body.
  static SerialChain<6> checked_chain(const OpwParameters& p, const JointLimits<6>& limits) {
    p.validate();
    limits.validate("OpwModel limits");
    return equivalent_chain(p, limits);
  }
  SerialChain<6> chain_ = checked_chain(p_, limits_);
};

static_assert(RobotModel<OpwModel>);
static_assert(NamedLinkFrameModel<OpwModel>);

}  // namespace laserseq::kinematics
