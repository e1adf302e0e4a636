#pragma once
/// @file
/// `LinearTrack<Arm>`: a robot arm on a linear track (an external axis), as one robot model — the track's
/// position (m) first, then the arm's joints. With a 6-axis arm and the scanner head that is 10 joints.
///
/// The track makes the arm redundant: a flange pose is reached from a whole interval of track positions.
/// `inverse` covers that interval at `TrackOptions::positions` evenly spaced track positions (the track's
/// limits included), appending every arm solution at each — so "every solution" means every solution at
/// that resolution along the track. The planner's samplers and ladders choose among them; more positions
/// cost proportionally more IK per draw.
///
/// Example (an ABB IRB 6640-class arm on a 4 m track along the world x axis):
/// @code
/// using namespace laserseq::kinematics;
/// const OpwModel arm(abb_irb6640_parameters(), abb_irb6640_limits());
/// TrackOptions track;                         // along +x of the track frame, 0 … 4 m, 1.2 m/s
/// track.upper = 4.0;
/// const LinearTrack robot(arm, track);        // 7 joints: track, a1 … a6
/// RemoteLaserSystem system(robot, TwoMirrorScanner{}, world_T_track);   // 10 joints
/// @endcode

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/joint_info.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/solution_set.hpp"

namespace laserseq::kinematics {

/// The track of a LinearTrack.
struct TrackOptions {
  Vec3 axis = Vec3::UnitX();          ///< direction of travel in the track frame (normalised)
  double lower = 0.0;                 ///< m
  double upper = 3.0;                 ///< m
  double max_velocity = 1.2;          ///< m/s
  double max_acceleration = 0.0;      ///< m/s², 0 when not given
  /// The arm's base frame on the carriage, in the track frame at track position 0.
  Pose mount = Pose::Identity();
  /// Track positions `inverse` solves the arm at (evenly spaced over [lower, upper]; 1: the middle).
  std::size_t positions = 9;
  std::string name = "track";  ///< the track joint's name
};

/// An `Arm` (a RobotModel) on a linear track: joints (track position, arm joints…). The base frame is the
/// track frame; forward(q) = Translation(axis · q_0) · mount · arm.forward(q_1…). Immutable, thread-safe,
/// allocation-free (as the arm's inverse). Models RobotModel, and LinkFrameModel when the arm does
/// (link 0 the rail — the track frame —, then the arm's links carried by the carriage).
template <RobotModel Arm>
class LinearTrack {
 public:
  static constexpr int kArmDof = Arm::kDof;   ///< the arm's joints
  static constexpr int kDof = Arm::kDof + 1;  ///< the track, then the arm
  using Joints = Eigen::Matrix<double, kDof, 1>;  ///< a joint vector
  /// What inverse appends into: every arm solution at every track position.
  using Solutions = SolutionSet<kDof, 9 * Arm::Solutions::capacity()>;

  /// The arm on the track; throws laserseq::Error for an axis that is zero or not finite, a range that is
  /// empty or not finite, a speed that is not positive, a mount that is not rigid, or no track position.
  LinearTrack(Arm arm, TrackOptions track) : arm_(std::move(arm)), track_(std::move(track)) {
    const double n = track_.axis.norm();
    if (!(n > 1e-12) || !std::isfinite(n)) throw Error("LinearTrack: the track axis is zero or not finite");
    track_.axis /= n;
    if (!(track_.lower <= track_.upper) || !std::isfinite(track_.lower) || !std::isfinite(track_.upper))
      throw Error("LinearTrack: the track range [lower, upper] is empty or not finite");
    if (!(track_.max_velocity > 0) || !std::isfinite(track_.max_velocity))
      throw Error("LinearTrack: the track speed must be positive and finite");
    if (!detail::is_finite(track_.mount) ||
        !(track_.mount.linear().transpose() * track_.mount.linear() - Eigen::Matrix3d::Identity()).isZero(1e-9))
      throw Error("LinearTrack: the mount is not a finite rigid transform");
    if (track_.positions == 0 || track_.positions > 9)
      throw Error("LinearTrack: positions must lie in [1, 9] (value " + std::to_string(track_.positions) + ")");
    const auto& a = arm_.limits();
    limits_.lower << track_.lower, a.lower;
    limits_.upper << track_.upper, a.upper;
    limits_.max_velocity << track_.max_velocity, a.max_velocity;
    if (a.has_acceleration() && track_.max_acceleration > 0)
      limits_.max_acceleration << track_.max_acceleration, a.max_acceleration;
    limits_.validate("LinearTrack limits");
  }

  /// The arm.
  [[nodiscard]] const Arm& arm() const noexcept { return arm_; }
  /// The track.
  [[nodiscard]] const TrackOptions& track() const noexcept { return track_; }
  /// The limits of all joints, the track first.
  [[nodiscard]] const JointLimits<kDof>& limits() const noexcept { return limits_; }
  /// The joints: the track (prismatic), then the arm's.
  [[nodiscard]] std::vector<JointInfo> joint_info() const {
    std::vector<JointInfo> j{{track_.name, JointType::kPrismatic}};
    for (auto& a : kinematics::joint_info(arm_)) j.push_back(std::move(a));
    return j;
  }

  /// The arm's base frame (the carriage) in the track frame at track position s.
  [[nodiscard]] Pose carriage(double s) const noexcept {
    Pose p = track_.mount;
    p.translation() += s * track_.axis;
    return p;
  }

  /// The flange in the track frame.
  template <class D>
  [[nodiscard]] Pose forward(const Eigen::MatrixBase<D>& q) const {
    return carriage(q[0]) * arm_.forward(q.template tail<kArmDof>());
  }

  /// Appends every solution at the track positions (see the file comment); returns how many.
  template <std::size_t Cap>
  int inverse(const Pose& pose, SolutionSet<kDof, Cap>& out) const {
    if (!detail::is_finite(pose)) return 0;
    typename Arm::Solutions arm_solutions;
    int n = 0;
    const std::size_t k = track_.positions;
    for (std::size_t i = 0; i < k; ++i) {
      const double f = k == 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(k - 1);
      const double s = track_.lower + f * (track_.upper - track_.lower);
      arm_solutions.clear();
      arm_.inverse(carriage(s).inverse(Eigen::Isometry) * pose, arm_solutions);
      for (const auto& a : arm_solutions) {
        Joints q;
        q << s, a;
        if (out.push_back(q)) ++n;
      }
    }
    return n;
  }

  /// Link frames (when the arm has them): [0] the rail (the track frame), then the arm's links on the
  /// carriage.
  static constexpr int kLinks = [] {
    if constexpr (requires { Arm::kLinks; })
      return Arm::kLinks + 1;
    else
      return 0;
  }();
  /// The link frames in the track frame.
  template <class D>
  [[nodiscard]] std::array<Pose, static_cast<std::size_t>(kLinks)> link_frames(const Eigen::MatrixBase<D>& q) const
    requires(kLinks > 0)
  {
    std::array<Pose, static_cast<std::size_t>(kLinks)> f;
    f[0] = Pose::Identity();
    const Pose c = carriage(q[0]);
    const auto arm_frames = arm_.link_frames(q.template tail<kArmDof>());
    for (std::size_t i = 0; i < arm_frames.size(); ++i) f[i + 1] = c * arm_frames[i];
    return f;
  }
  /// The flange in the last link's frame (the arm's).
  [[nodiscard]] Pose tip() const
    requires(kLinks > 0)
  {
    return arm_.tip();
  }
  /// The links' names (when the arm names its links): "rail", then the arm's.
  [[nodiscard]] std::array<std::string_view, static_cast<std::size_t>(kLinks)> link_names() const
    requires NamedLinkFrameModel<Arm>
  {
    std::array<std::string_view, static_cast<std::size_t>(kLinks)> n;
    n[0] = "rail";
    const auto arm_names = arm_.link_names();
    for (std::size_t i = 0; i < arm_names.size(); ++i) n[i + 1] = arm_names[i];
    return n;
  }

 private:
  Arm arm_;
  TrackOptions track_;
  JointLimits<kDof> limits_;
};

}  // namespace laserseq::kinematics
