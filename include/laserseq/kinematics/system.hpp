#pragma once
/// @file
/// The remote laser system: a robot carrying a scanner head, 6 + 3 = 9 joints for the reference cell.

#include <Eigen/Core>
#include <cstddef>
#include <utility>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/kinematics/joint_limits.hpp"

namespace laserseq::kinematics {

/// A `RobotModel` carrying a `ScannerModel`. A configuration is the robot joints followed by the scanner
/// joints: for the reference cell a1…a6 (rad), φ1, φ2 (mechanical, rad), δ (m).
///
/// Immutable after construction (robot, scanner and base pose are held by value): share one instance
/// between threads; every member is `const` and reentrant, and as allocation-free as the robot's `inverse`.
///
/// Example:
/// @code
/// using namespace laserseq::kinematics;
/// RemoteLaserSystem sys(kuka_kr120r2500pro(), TwoMirrorScanner{}, world_T_base);
/// OpwModel::Solutions sols;
/// sys.inverse(beam_frame(kerf, {0.05, 0.0, 0.0}), Eigen::Vector3d(0.02, 0.0, 0.0), sols);
/// for (const auto& q : sols) { auto q9 = sys.compose(q, Eigen::Vector3d(0.02, 0.0, 0.0)); /* ... */ }
/// @endcode
template <RobotModel Robot, ScannerModel Scanner>
class RemoteLaserSystem {
 public:
  static constexpr int kRobotDof = Robot::kDof;             ///< robot joints
  static constexpr int kScannerDof = Scanner::kDof;         ///< scanner joints
  static constexpr int kDof = Robot::kDof + Scanner::kDof;  ///< all joints
  using RobotJoints = typename Robot::Joints;               ///< robot joint vector
  using ScannerJoints = typename Scanner::Joints;           ///< scanner joint vector
  using Config = Eigen::Matrix<double, kDof, 1>;            ///< a whole configuration
  using RobotSolutions = typename Robot::Solutions;         ///< what `inverse` appends into

  /// A system; `base` is the robot base frame in the world frame (world_T_base). Throws laserseq::Error
  /// when the base pose is not a finite rigid transform.
  RemoteLaserSystem(Robot robot, Scanner scanner, const Pose& base = Pose::Identity())
      : robot_(std::move(robot)), scanner_(std::move(scanner)), base_(base), base_inv_(base.inverse(Eigen::Isometry)) {
    const Eigen::Matrix3d r = base.linear();
    if (!detail::is_finite(base) || !(r.transpose() * r - Eigen::Matrix3d::Identity()).isZero(1e-9) ||
        !(r.determinant() > 0))
      throw Error("RemoteLaserSystem: the robot base pose is not a finite rigid transform");
    limits_ = concatenate(robot_.limits(), scanner_.limits());
  }

  /// The robot.
  [[nodiscard]] const Robot& robot() const noexcept { return robot_; }
  /// The scanner head.
  [[nodiscard]] const Scanner& scanner() const noexcept { return scanner_; }
  /// The robot base in the world frame.
  [[nodiscard]] const Pose& base() const noexcept { return base_; }
  /// The limits of all joints, robot first.
  [[nodiscard]] const JointLimits<kDof>& limits() const noexcept { return limits_; }

  /// A configuration from robot and scanner joints.
  template <class A, class B>
  [[nodiscard]] static Config compose(const Eigen::MatrixBase<A>& robot_q,
                                      const Eigen::MatrixBase<B>& scanner_u) noexcept {
    Config q;
    q << robot_q, scanner_u;
    return q;
  }
  /// The robot part of a configuration.
  template <class D>
  [[nodiscard]] static RobotJoints robot_joints(const Eigen::MatrixBase<D>& q) noexcept {
    return q.template head<kRobotDof>();
  }
  /// The scanner part of a configuration.
  template <class D>
  [[nodiscard]] static ScannerJoints scanner_joints(const Eigen::MatrixBase<D>& q) noexcept {
    return q.template tail<kScannerDof>();
  }

  /// The flange pose in the world frame.
  template <class D>
  [[nodiscard]] Pose flange(const Eigen::MatrixBase<D>& q) const {
    return base_ * robot_.forward(robot_joints(q));
  }

  /// The world pose of the focal spot: origin at the focus, z along the beam.
  template <class D>
  [[nodiscard]] Pose forward(const Eigen::MatrixBase<D>& q) const {
    return base_ * robot_.forward(robot_joints(q)) * scanner_.beam(scanner_joints(q));
  }

  /// The flange pose in the robot base frame that puts the focal-spot frame of scanner joints u on
  /// `spot` (world frame): the full frame, so the spot's x axis fixes the rotation about the beam.
  template <class D>
  [[nodiscard]] Pose flange_for_spot(const Pose& spot, const Eigen::MatrixBase<D>& u) const noexcept {
    const Pose b = scanner_.beam(u);
    return base_inv_ * spot * b.inverse(Eigen::Isometry);
  }

  /// Appends every robot solution that, with scanner joints u, puts the focus on the origin of `spot`
  /// (world frame) with the beam along its z axis and the beam frame's x along its x; returns how many.
  /// u is not checked against the scanner limits (see `limits()`).
  template <class D, class Out>
  int inverse(const Pose& spot, const Eigen::MatrixBase<D>& u, Out& out) const
      noexcept(noexcept(std::declval<const Robot&>().inverse(std::declval<const Pose&>(), out))) {
    return robot_.inverse(flange_for_spot(spot, u), out);
  }

  /// The incidence angles of configuration q relative to a kerf frame (world frame).
  template <class D>
  [[nodiscard]] Incidence incidence(const Eigen::MatrixBase<D>& q, const Pose& kerf) const {
    return incidence_angles(kerf, forward(q));
  }

 private:
  Robot robot_;
  Scanner scanner_;
  Pose base_, base_inv_;
  JointLimits<kDof> limits_;
};

}  // namespace laserseq::kinematics
