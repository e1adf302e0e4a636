#pragma once
// An integrator's own robot model, plugged into laserseq without touching the library: a gantry with
// three linear axes (x, y, z) carrying a Z-Y-Z wrist (A, B, C), flange pointing down at B = 0. It has a
// closed-form inverse, so it satisfies laserseq::kinematics::RobotModel directly.

#include <array>
#include <cmath>
#include <laserseq/kinematics/concepts.hpp>
#include <numbers>

namespace example {

/// A 6-axis gantry: joints (x, y, z) in m along the base axes, then A about z, B about y, C about z (rad).
/// The flange sits `flange_offset` below the wrist centre along the last axis. Immutable, thread-safe.
class GantryRobot {
 public:
  static constexpr int kDof = 6;
  using Joints = Eigen::Matrix<double, 6, 1>;
  using Solutions = laserseq::kinematics::SolutionSet<6, 16>;  // 2 wrist branches × 2 × 2 copies of A, C

  explicit GantryRobot(double flange_offset = 0.25) : d_(flange_offset) {
    const double deg = std::numbers::pi / 180;
    limits_.lower << 0.0, -1.0, -1.2, -350 * deg, -120 * deg, -350 * deg;
    limits_.upper << 3.0, 1.0, 0.0, 350 * deg, 120 * deg, 350 * deg;
    limits_.max_velocity << 1.0, 1.0, 0.8, 3.0, 3.0, 5.0;
    limits_.validate("GantryRobot");
  }

  const laserseq::kinematics::JointLimits<6>& limits() const noexcept { return limits_; }
  static constexpr bool revolute(int j) noexcept { return j >= 3; }

  template <class D>
  laserseq::Pose forward(const Eigen::MatrixBase<D>& q) const noexcept {
    const Eigen::Matrix3d r =
        down() * (Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(q[4], Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(q[5], Eigen::Vector3d::UnitZ()))
                     .toRotationMatrix();
    laserseq::Pose p = laserseq::Pose::Identity();
    p.linear() = r;
    p.translation() = Eigen::Vector3d(q[0], q[1], q[2]) + d_ * r.col(2);
    return p;
  }

  template <std::size_t Cap>
  int inverse(const laserseq::Pose& pose, laserseq::kinematics::SolutionSet<6, Cap>& out) const noexcept {
    if (!pose.matrix().allFinite()) return 0;
    const Eigen::Matrix3d r = pose.linear();
    const Eigen::Vector3d xyz = pose.translation() - d_ * r.col(2);
    const Eigen::Matrix3d w = down().transpose() * r;  // = Rz(A)·Ry(B)·Rz(C)
    const double sb = std::hypot(w(0, 2), w(1, 2));
    const double a = sb > 1e-300 ? std::atan2(w(1, 2), w(0, 2)) : 0.0;
    const double b = std::atan2(sb, w(2, 2));
    // C from the rotation left after A and B, so that the pose is met even near B = 0.
    const Eigen::Matrix3d rest =
        (Eigen::AngleAxisd(-b, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitZ()))
            .toRotationMatrix() *
        w;
    const double c = std::atan2(rest(1, 0), rest(0, 0));
    int n = 0;
    const std::array<std::array<double, 3>, 2> wrist{{{a, b, c}, {a + std::numbers::pi, -b, c - std::numbers::pi}}};
    for (const auto& abc : wrist) n += append_in_limits(xyz, abc, out);
    return n;
  }

 private:
  static Eigen::Matrix3d down() {
    return Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }

  // Appends (xyz, abc) and the 2π copies of A and C that lie inside the limits.
  template <class Out>
  int append_in_limits(const Eigen::Vector3d& xyz, const std::array<double, 3>& abc, Out& out) const noexcept {
    constexpr double two_pi = 2 * std::numbers::pi, slack = 1e-12;
    Joints q;
    q << xyz, abc[0], abc[1], abc[2];
    for (int j = 0; j < 3; ++j)
      if (!(q[j] >= limits_.lower[j] - slack && q[j] <= limits_.upper[j] + slack)) return 0;
    if (!(q[4] >= limits_.lower[4] - slack && q[4] <= limits_.upper[4] + slack)) return 0;
    int n = 0;
    for (int ka = -2; ka <= 2; ++ka) {
      for (int kc = -2; kc <= 2; ++kc) {
        Joints s = q;
        s[3] += ka * two_pi;
        s[5] += kc * two_pi;
        if (s[3] < limits_.lower[3] - slack || s[3] > limits_.upper[3] + slack) continue;
        if (s[5] < limits_.lower[5] - slack || s[5] > limits_.upper[5] + slack) continue;
        s = s.cwiseMax(limits_.lower).cwiseMin(limits_.upper);
        if (out.push_back(s)) ++n;
      }
    }
    return n;
  }

  double d_;
  laserseq::kinematics::JointLimits<6> limits_;
};

static_assert(laserseq::kinematics::RobotModel<GantryRobot>);

}  // namespace example
