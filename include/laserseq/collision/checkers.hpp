#pragma once
/// @file
/// `ValidityChecker`s of the collision world, to drop into sampling::FilterChain: one rejects
/// configurations in collision, the other those whose beam does not see its spot.
///
/// Example:
/// @code
/// const auto world = laserseq::collision::make_world(cell, "examples/plateaus38");
/// const laserseq::sampling::ConfigurationSampler cs(sys, limits, laserseq::sampling::FilterChain(
///     laserseq::sampling::JointLimitFilter<9>{sys.limits()}, laserseq::collision::CollisionChecker(world),
///     laserseq::collision::BeamChecker(world)));
/// @endcode

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <utility>

#include "laserseq/collision/world.hpp"
#include "laserseq/sampling/concepts.hpp"

namespace laserseq::collision {

/// Accepts the configurations that are collision-free: no robot part in another non-adjacent one (except
/// the world's allowed pairs) nor in the environment. Takes any Eigen joint vector of the world's dof()
/// (robot joints, then scanner joints; another size is rejected). Holds the world (shared, immutable); one
/// shared checker is safe from several threads: each uses its own `thread_workspace()`. No allocation per
/// call after a thread's first.
class CollisionChecker {
 public:
  /// The scanner joints move no body (the head housing is fixed to the flange): the connectivity step may
  /// pass them to within a few ulp (see sampling::ignores_scanner_joints).
  static constexpr bool kIgnoresScannerJoints = true;
  /// A checker of `world`.
  explicit CollisionChecker(World world) : world_(std::move(world)) {}
  /// True when q has the world's size, is finite and collision-free.
  template <class Derived>
  bool operator()(const Eigen::MatrixBase<Derived>& q) const noexcept {
    return (*this)(q, thread_workspace());
  }
  /// The same with an explicit workspace (one per thread).
  template <class Derived>
  bool operator()(const Eigen::MatrixBase<Derived>& q, Workspace& ws) const noexcept {
    return detail::with_joints(q, [&](const auto& v) { return !world_.in_collision(v, ws); });
  }
  /// "collision".
  [[nodiscard]] std::string_view name() const noexcept { return "collision"; }
  /// Which bodies touch at q ("collision of link 5 and clamp"), or empty (cold path).
  template <class Derived>
  [[nodiscard]] std::string explain(const Eigen::MatrixBase<Derived>& q) const {
    return detail::with_joints(q, [&](const auto& v) -> std::string {
      const auto c = world_.first_contact(v, thread_workspace());
      if (!c) return {};
      return "collision of " + std::string(c->first) + " and " + std::string(c->second);
    });
  }
  /// The world.
  [[nodiscard]] const World& world() const noexcept { return world_; }

 private:
  World world_;
};

/// Accepts the configurations whose beam reaches its focus through no environment object (see
/// World::beam_obstruction). Takes any Eigen joint vector of the world's dof(). Stateless apart from the
/// shared world: thread-safe, allocation-free.
class BeamChecker {
 public:
  /// Asked with known poses it reads only the flange and the spot, never the joints.
  static constexpr bool kIgnoresScannerJoints = true;
  /// A checker of `world`.
  explicit BeamChecker(World world) : world_(std::move(world)) {}
  /// True when the beam of q is clear.
  template <class Derived>
  bool operator()(const Eigen::MatrixBase<Derived>& q) const noexcept {
    return detail::with_joints(q, [&](const auto& v) { return world_.beam_clear(v); });
  }
  /// True when the beam of q is clear, from its known flange pose and spot (no forward kinematics).
  template <class Derived>
  bool operator()(const Eigen::MatrixBase<Derived>& /*q*/, const sampling::KnownPoses& known) const noexcept {
    return !world_.beam_obstruction(known.flange, known.spot).has_value();
  }
  /// "beam line of sight".
  [[nodiscard]] std::string_view name() const noexcept { return "beam line of sight"; }
  /// What blocks the beam of q ("beam blocked by clamp"), or empty (cold path).
  template <class Derived>
  [[nodiscard]] std::string explain(const Eigen::MatrixBase<Derived>& q) const {
    return detail::with_joints(q, [&](const auto& v) -> std::string {
      const auto b = world_.beam_obstruction(v);
      return b ? "beam blocked by " + std::string(*b) : std::string();
    });
  }
  /// The world.
  [[nodiscard]] const World& world() const noexcept { return world_; }

 private:
  World world_;
};

static_assert(sampling::ValidityChecker<CollisionChecker, Eigen::Matrix<double, 9, 1>>);
static_assert(sampling::ValidityChecker<CollisionChecker, Eigen::Matrix<double, 10, 1>>);
static_assert(sampling::ValidityChecker<BeamChecker, Eigen::Matrix<double, 9, 1>>);
static_assert(sampling::ValidityChecker<BeamChecker, Eigen::Matrix<double, 10, 1>>);
static_assert(sampling::PoseAwareChecker<BeamChecker, Eigen::Matrix<double, 9, 1>>);
static_assert(sampling::PoseAwareChecker<BeamChecker, Eigen::Matrix<double, 10, 1>>);

}  // namespace laserseq::collision
