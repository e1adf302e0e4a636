#pragma once
/// @file
/// The collision world of a remote laser cell: the robot's links and the scanner head's housing, placed
/// by the kinematics for a configuration, against each other (self-collision between non-adjacent
/// bodies) and against the workpiece and fixtures; and the laser beam's line of sight from the head to
/// the spot. Built on FCL in the compiled target `laserseq::collision`; this header does not include FCL.
///
/// Any robot that exposes its link frames (kinematics::LinkFrameModel: the OPW robots, SerialChain<N>, an arm
/// on a linear track …) and any scanner head (kinematics::ScannerModel) fit: the world holds them type-erased
/// (RobotLinks, ScannerFrames, frames.hpp) and takes joint vectors of the system's size, robot joints first.
/// Its bodies are the robot's links (base link first), then the scanner head.
///
/// A query runs: link frames by the robot model → per object a world-placed oriented bounding box → for each
/// checked pair a bounding-sphere, then an OBB separating-axis test → FCL only for pairs whose boxes
/// overlap. Meshes are FCL BVHs of oriented boxes (OBBRSS), built once per world and shared by its copies.
/// Narrow phase: mesh–mesh by FCL's triangle tests; a box against a mesh as its 12-triangle surface plus a
/// containment test (so a box stays solid: a mesh part wholly inside it collides); other primitives
/// against a mesh by FCL's shape–mesh test plus the same containment test; spheres and capsules against
/// each other and against boxes exactly by segment distances (the capsule robot's hot path); other pairs
/// of primitives by FCL's GJK distance (≤ 0 is a contact). The beam is a segment, tested exactly (see
/// `beam_obstruction`).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "laserseq/collision/frames.hpp"
#include "laserseq/collision/robot.hpp"
#include "laserseq/collision/shapes.hpp"
#include "laserseq/core/types.hpp"

namespace laserseq::collision {

/// The world poses of the moving bodies: the robot's links (link frames, base link first), then the head
/// frame (World::head_body()).
using BodyPoses = std::vector<Pose>;

/// A joint vector as the world's queries take it: robot joints, then scanner joints, of the world's
/// dof(). Binds any contiguous Eigen column vector — `Eigen::Matrix<double, 9, 1>`, `<10, 1>`,
/// `Eigen::VectorXd`, a `head<n>()` — without a copy.
using JointsRef = Eigen::Ref<const Eigen::VectorXd>;

/// Two bodies, a < b: robot links 0 … links − 1 (base link first), then the head (World::head_body()).
struct BodyPair {
  int a = 0;  ///< lower body index
  int b = 0;  ///< higher body index
  /// Same bodies.
  bool operator==(const BodyPair&) const = default;
};

/// How a world is built.
struct WorldOptions {
  /// Disable the self-collision pairs that collide in (nearly) every configuration, as MoveIt's setup
  /// assistant does: `allowed_samples` configurations drawn uniformly within the robot's joint limits
  /// (scanner joints at 0; seed `allowed_seed`: deterministic), a pair colliding in at least
  /// `always_fraction` of them is allowed (not checked). Adjacent bodies (link i and i + 1; the last link
  /// and the head) are never checked.
  bool compute_allowed_pairs = true;
  int allowed_samples = 500;       ///< configurations drawn to find the always-colliding pairs
  double always_fraction = 0.95;   ///< in (0, 1]
  std::uint64_t allowed_seed = 1;  ///< seed of those draws
  std::vector<BodyPair> allowed_pairs;  ///< more pairs not to check, given by the user
  /// The beam segment ends this far (m) before the focus, so that the surface at the spot itself does not
  /// block it.
  double beam_margin = 1e-3;

  /// Throws laserseq::Error for a sample count below 1, a fraction outside (0, 1], a negative or
  /// non-finite margin, or a pair that is not 0 ≤ a < b (the world checks b against its body count).
  void validate() const;
};

/// The two objects that touch, by name (views into the world, valid while it lives). A configuration the
/// world cannot place is a contact too: ("configuration", "not finite") or ("configuration", "wrong number
/// of joints").
struct Contact {
  std::string_view first;   ///< a robot part (a link's shape, "head") or "configuration"
  std::string_view second;  ///< the other robot part, the environment object, or what is wrong
};

/// Per-thread scratch of a world's queries (body poses, world-placed objects, FCL's result). Not
/// thread-safe: one per thread. Default-constructed empty; it grows on first use with a world and then
/// allocates no more. One workspace may serve several worlds.
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  /// Private state.
  struct Impl;
  /// Private state.
  [[nodiscard]] Impl& impl() noexcept { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// The workspace of the calling thread (`thread_local`), grown on first use and reused by every later
/// query of that thread: what the checkers use when no workspace is passed.
Workspace& thread_workspace() noexcept;

/// The collision world. Immutable after construction and cheap to copy (copies share the geometry);
/// every query is `const` and may run from several threads at once on one world, each thread with its own
/// `Workspace`. Queries do not allocate once their workspace has grown, except FCL's penetration step
/// when a capsule or cylinder actually touches a mesh (and the calls documented as allocating).
///
/// Example (a KR 120 on a 4 m linear track: 7 robot joints + 3 scanner joints):
/// @code
/// using namespace laserseq;
/// const kinematics::SerialChain<7> robot = /* a prismatic joint along x, then the OPW arm's joints */;
/// collision::World world(robot, Pose::Identity(), kinematics::TwoMirrorScanner{},
///                        collision::robot_capsules(robot, std::array{0.3, 0.4, 0.3, 0.22, 0.17, 0.13, 0.12, 0.08}),
///                        {collision::HeadHousing{}.shape()},
///                        {collision::make_shape("table", collision::Box{Vec3(0.9, 1.5, 0.3)},
///                                               Pose(Eigen::Translation3d(1.4, 0, 0.15)))});
/// collision::Workspace ws;
/// Eigen::Matrix<double, 10, 1> q = /* track, a1 … a6, φ1, φ2, δ */;
/// if (auto c = world.first_contact(q, ws)) std::printf("%s hits %s\n", c->first.data(), c->second.data());
/// @endcode
class World {
 public:
  /// A world: `robot` places its links in the robot base frame, `base` is world_T_base, the head frame is
  /// flange · `scanner.mount()` (flange = last link frame · robot.tip()) and the focus is
  /// `base · flange · scanner.beam(u)`. A configuration is the robot's joints followed by the scanner's.
  /// `geometry` holds one shape list per robot link, `head` shapes in the head frame, `environment` shapes
  /// in the world frame. Shapes without a name take their body's. Throws laserseq::Error for invalid
  /// options (an allowed pair beyond the bodies), a geometry whose link count is not the robot's, a shape
  /// with a non-positive or non-finite size, an empty or null mesh, or a non-rigid pose.
  World(RobotLinks robot, const Pose& base, ScannerFrames scanner, const RobotGeometry& geometry,
        const std::vector<Shape>& head, const std::vector<Shape>& environment, const WorldOptions& options = {});

  /// The joints of a configuration: the robot's, then the scanner's.
  [[nodiscard]] int dof() const noexcept;
  /// The moving bodies: the robot's links, then the head.
  [[nodiscard]] int bodies() const noexcept;
  /// The body index of the scanner head (the last; adjacent to the robot's last link).
  [[nodiscard]] int head_body() const noexcept;

  /// The world poses of the links and the head for configuration q. Allocates: for reports and tests.
  /// Throws laserseq::Error for a q of the wrong size.
  [[nodiscard]] BodyPoses body_poses(JointsRef q) const;
  /// The world pose of the flange for q (all NaN for a q of the wrong size).
  [[nodiscard]] Pose flange(JointsRef q) const noexcept;
  /// The world pose of the focal spot (origin at the focus, z along the beam; all NaN for a q of the wrong
  /// size).
  [[nodiscard]] Pose focus(JointsRef q) const noexcept;

  /// True when q puts a robot part into another (non-adjacent, not allowed) or into the environment, or
  /// cannot be placed (see first_contact).
  [[nodiscard]] bool in_collision(JointsRef q, Workspace& ws) const noexcept {
    return first_contact(q, ws).has_value();
  }
  /// The first contact found for q (robot/head against the environment first, then self-collision), or
  /// none. A q that is not finite gives the contact ("configuration", "not finite"), one whose size is not
  /// dof() ("configuration", "wrong number of joints").
  [[nodiscard]] std::optional<Contact> first_contact(JointsRef q, Workspace& ws) const noexcept;
  /// first_contact for given body poses (world frame, bodies() of them: links, then the head); another
  /// count gives the contact ("body poses", "wrong number of bodies").
  [[nodiscard]] std::optional<Contact> first_contact(std::span<const Pose> poses, Workspace& ws) const noexcept;
  /// Every contact for q (every checked pair of objects that touch), in checking order; for a q that
  /// cannot be placed, that one contact. Allocates: for reports and tests.
  [[nodiscard]] std::vector<Contact> contacts(JointsRef q) const;

  /// True when the beam of q reaches its focus unobstructed by the environment.
  [[nodiscard]] bool beam_clear(JointsRef q) const noexcept { return !beam_obstruction(q).has_value(); }
  /// The first environment object that the beam of q passes through, or none. The beam is the segment
  /// from its exit (the head frame's origin: mirror 2's pivot) towards the focus, ending `beam_margin`
  /// before it. Exact segment tests: a slab test against boxes, closest points against spheres and
  /// capsules, a clipped quadratic against cylinders, and a walk down a mesh's OBB tree to exact
  /// segment–triangle tests. Needs no workspace. A q that is not finite gives "configuration not finite",
  /// one of the wrong size "configuration with the wrong number of joints".
  [[nodiscard]] std::optional<std::string_view> beam_obstruction(JointsRef q) const noexcept;
  /// beam_obstruction for a configuration whose flange pose (world frame) and focal spot are known: the
  /// same segment, without forward kinematics.
  [[nodiscard]] std::optional<std::string_view> beam_obstruction(const Pose& flange, const Vec3& spot) const noexcept;
  /// The first environment object (in the order given) that the segment from `from` to `to` (world frame)
  /// passes through.
  [[nodiscard]] std::optional<std::string_view> segment_obstruction(const Vec3& from, const Vec3& to) const noexcept;

  /// The self-collision pairs not checked besides the adjacent ones: the user's and the computed ones,
  /// sorted.
  [[nodiscard]] const std::vector<BodyPair>& allowed_pairs() const noexcept;
  /// The self-collision pairs that are checked, sorted.
  [[nodiscard]] const std::vector<BodyPair>& checked_pairs() const noexcept;
  /// The name of a body: the robot's link names (RobotLinks::link_names), then "head"; empty for an index
  /// that is not a body.
  [[nodiscard]] std::string_view body_name(int body) const noexcept;
  /// The number of environment objects.
  [[nodiscard]] std::size_t environment_size() const noexcept;
  /// The options the world was built with.
  [[nodiscard]] const WorldOptions& options() const noexcept;
  /// The robot that places the links.
  [[nodiscard]] const RobotLinks& robot() const noexcept;
  /// The scanner head.
  [[nodiscard]] const ScannerFrames& scanner() const noexcept;
  /// The robot base in the world frame.
  [[nodiscard]] const Pose& base() const noexcept;

  /// Private state.
  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

/// The world of a system with `robot()` (a kinematics::LinkFrameModel), `scanner()` (a
/// kinematics::ScannerModel) and `base()` (world_T_base), e.g. kinematics::RemoteLaserSystem<R, S>: see
/// World's constructor for the rest.
template <class System>
  requires requires(const System& s) {
    { s.base() } -> std::convertible_to<Pose>;
    requires kinematics::LinkFrameModel<std::remove_cvref_t<decltype(s.robot())>>;
    requires kinematics::ScannerModel<std::remove_cvref_t<decltype(s.scanner())>>;
  }
World make_world(const System& system, const RobotGeometry& geometry, const std::vector<Shape>& head,
                 const std::vector<Shape>& environment, const WorldOptions& options = {}) {
  return World(RobotLinks(system.robot()), system.base(), ScannerFrames(system.scanner()), geometry, head,
               environment, options);
}

namespace detail {

/// Longest joint vector an expression is evaluated into on the stack (see with_joints).
inline constexpr int kMaxJoints = 64;

/// Calls `f(v)` with `v` the joint vector q in a form JointsRef binds without a copy and without a heap
/// allocation: q itself when it is a contiguous column, else an evaluated copy on the stack (a
/// dynamic-size expression longer than kMaxJoints becomes an empty vector: the wrong number of joints).
template <class Derived, class F>
decltype(auto) with_joints(const Eigen::MatrixBase<Derived>& q, F&& f) {
  constexpr bool contiguous = (static_cast<unsigned>(Derived::Flags) & Eigen::DirectAccessBit) != 0 &&
                              static_cast<int>(Derived::InnerStrideAtCompileTime) == 1 &&
                              static_cast<int>(Derived::ColsAtCompileTime) == 1;
  if constexpr (contiguous) {
    return f(q.derived());
  } else if constexpr (static_cast<int>(Derived::SizeAtCompileTime) != Eigen::Dynamic) {
    const Eigen::Matrix<double, Derived::SizeAtCompileTime, 1> v = q.reshaped();
    return f(v);
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1> v(q.size() <= kMaxJoints ? q.size() : 0);
    if (q.size() <= kMaxJoints) v = q.reshaped();
    return f(v);
  }
}

}  // namespace detail

}  // namespace laserseq::collision
