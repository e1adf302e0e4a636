#pragma once
/// @file
/// Extension points of the connectivity module: `LadderSystem` (what the ladder builder needs from a
/// robot-plus-scanner system) and `SeededSampler` (the redundancy-sampling policy it draws layer nodes with).

#include <concepts>
#include <cstdint>

#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/sampling/concepts.hpp"

namespace laserseq::connectivity {

/// A remote laser system the ladder builder can plan on: robot joints followed by the three scanner joints
/// (φ1, φ2, δ) in one `Config`.
///
/// Contract (`kinematics::RemoteLaserSystem` meets it):
/// - `S::kDof`, `S::kRobotDof`, `S::kScannerDof == 3`, `S::Config` (= `Eigen::Matrix<double, kDof, 1>`),
///   `S::RobotSolutions` (what `inverse` appends into) and `S::ScannerJoints`.
/// - `limits()`: the limits of all `kDof` joints, robot first (positions and speeds are enforced).
/// - `base()`: the robot base in the world frame; `robot().forward(r)`: the flange pose in the base frame for
///   robot joints r; `forward(q)`: the focal-spot frame in the world (origin at the focus, z along the beam).
/// - `scanner()`: a `kinematics::ScannerModel` whose `solve(p_head)` puts the focus on a point of the head
///   frame (`mount()` is the head in the flange frame) and whose `beam(u)` is the spot frame in the flange.
/// - `inverse(spot, u, out)` appends every robot solution inside the limits that, with scanner joints u,
///   puts the spot frame on `spot` (world frame).
/// - Everything `const`, reentrant and allocation-free: one system is shared by every thread of a build.
///
/// Example:
/// @code
/// using Sys = laserseq::kinematics::RemoteLaserSystem<laserseq::kinematics::OpwModel,
///                                                     laserseq::kinematics::TwoMirrorScanner>;
/// static_assert(laserseq::connectivity::LadderSystem<Sys>);
/// @endcode
template <class S>
concept LadderSystem =
    requires {
      { S::kDof } -> std::convertible_to<int>;
      { S::kRobotDof } -> std::convertible_to<int>;
      { S::kScannerDof } -> std::convertible_to<int>;
      typename S::Config;
      typename S::RobotSolutions;
      typename S::ScannerJoints;
      requires S::kScannerDof == 3;
      requires S::kRobotDof + S::kScannerDof == S::kDof;
      requires std::same_as<typename S::Config, Eigen::Matrix<double, S::kDof, 1>>;
    } &&
    requires(const S& s, const typename S::Config& q, const Eigen::Matrix<double, S::kRobotDof, 1>& r,
             const Pose& pose, const typename S::ScannerJoints& u, typename S::RobotSolutions& out) {
      { s.limits() } -> std::convertible_to<const kinematics::JointLimits<S::kDof>&>;
      { s.base() } -> std::convertible_to<Pose>;
      { s.robot().forward(r) } -> std::convertible_to<Pose>;
      { s.forward(q) } -> std::convertible_to<Pose>;
      { s.inverse(pose, u, out) } -> std::convertible_to<int>;
      requires kinematics::ScannerModel<std::remove_cvref_t<decltype(s.scanner())>>;
      { out.clear() };
      { out.size() } -> std::convertible_to<std::size_t>;
    };

/// A `sampling::RedundancySampler` policy that can be built from a 64-bit seed: the ladder builder makes
/// one per layer, seeded with `Rng::split(seed, layer)`, so that layer samples do not depend on how the
/// work is scheduled.
///
/// Contract: `S(seed)` fixes the whole sequence of `next(limits)`; construction should be cheap (it runs
/// once per layer) and must not throw.
///
/// Example:
/// @code
/// static_assert(laserseq::connectivity::SeededSampler<laserseq::sampling::UniformSampler>);
/// static_assert(laserseq::connectivity::SeededSampler<laserseq::sampling::HaltonSampler>);
/// @endcode
template <class S>
concept SeededSampler = sampling::RedundancySampler<S> && std::constructible_from<S, std::uint64_t>;

}  // namespace laserseq::connectivity
