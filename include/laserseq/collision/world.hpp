#pragma once
/// @file
/// The collision world of a remote laser cell: the robot's links and the scanner head's housing, placed
/// by the kinematics for a configuration, against each other (self-collision between non-adjacent
/// bodies) and against the workpiece and fixtures; and the laser beam's line of sight from the head to
/// the spot. Built on FCL in the compiled target `laserseq::collision`; this header does not include FCL.
///
/// A query runs: link frames by the chain → per object a world-placed oriented bounding box → for each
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
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/collision/robot.hpp"
#include "laserseq/collision/shapes.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/scanner.hpp"
#include "laserseq/kinematics/serial_chain.hpp"

namespace laserseq::collision {

/// Bodies that move with the robot: the links 0…6, then the scanner head.
inline constexpr int kBodies = kLinks + 1;
/// The body index of the scanner head (attached to the flange, adjacent to link 6).
inline constexpr int kHead = kLinks;
/// The world poses of the moving bodies: links 0…6 (link frames), then the head frame.
using BodyPoses = std::array<Pose, kBodies>;
/// A whole configuration: a1…a6 (rad), φ1, φ2 (mechanical, rad), δ (m) — io::CellSystem::Config.
using Config = Eigen::Matrix<double, 9, 1>;

/// Two bodies (0…6 links, 7 head), a < b.
struct BodyPair {
  int a = 0;  ///< lower body index
  int b = 0;  ///< higher body index
  /// Same bodies.
  bool operator==(const BodyPair&) const = default;
};

/// How a world is built.
struct WorldOptions {
  /// Disable the self-collision pairs that collide in (nearly) every configuration, as MoveIt's setup
  /// assistant does: `allowed_samples` configurations drawn uniformly within the chain's joint limits
  /// (seed `allowed_seed`: deterministic), a pair colliding in at least `always_fraction` of them is
  /// allowed (not checked). Adjacent bodies (i, i + 1; link 6 and the head) are never checked.
  bool compute_allowed_pairs = true;
  int allowed_samples = 500;       ///< configurations drawn to find the always-colliding pairs
  double always_fraction = 0.95;   ///< in (0, 1]
  std::uint64_t allowed_seed = 1;  ///< seed of those draws
  std::vector<BodyPair> allowed_pairs;  ///< more pairs not to check, given by the user
  /// The beam segment ends this far (m) before the focus, so that the surface at the spot itself does not
  /// block it.
  double beam_margin = 1e-3;

  /// Throws laserseq::Error for a sample count below 1, a fraction outside (0, 1], a negative or
  /// non-finite margin, or a pair whose bodies are not 0 ≤ a < b < kBodies.
  void validate() const;
};

/// The two objects that touch, by name (views into the world, valid while it lives).
struct Contact {
  std::string_view first;   ///< a robot part ("base_link", "link_1" … "link_6", "head", or the shape's name)
  std::string_view second;  ///< the other robot part, or the environment object
};

/// Per-thread scratch of a world's queries (world-placed objects, FCL's result). Not thread-safe: one per
/// thread. Default-constructed empty; it grows on first use with a world and then allocates no more.
/// One workspace may serve several worlds.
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
/// when a capsule or cylinder actually touches a mesh.
///
/// Example:
/// @code
/// using namespace laserseq::collision;
/// World world(kinematics::kr120r2500pro_chain(), Pose::Identity(), kinematics::TwoMirrorScanner{},
///             robot_meshes("kr120/collision"), {HeadHousing{}.shape()},
///             {make_shape("table", Box{Vec3(0.9, 1.5, 0.3)}, Pose(Eigen::Translation3d(1.4, 0, 0.15)))});
/// Workspace ws;
/// if (auto c = world.first_contact(q, ws)) std::printf("%s hits %s\n", c->first.data(), c->second.data());
/// @endcode
class World {
 public:
  /// A world: `chain` places the links in the robot base frame, `base` is world_T_base, the head frame is
  /// flange · `scanner.mount()` and the focus is `base · chain.forward(q) · scanner.beam(u)`. `head`
  /// holds shapes in the head frame, `environment` shapes in the world frame. Throws laserseq::Error for
  /// invalid options, a shape with a non-positive or non-finite size, an empty or null mesh, or a
  /// non-rigid pose.
  World(const kinematics::SerialChain<6>& chain, const Pose& base, const kinematics::TwoMirrorScanner& scanner,
        const RobotGeometry& robot, const std::vector<Shape>& head, const std::vector<Shape>& environment,
        const WorldOptions& options = {});

  /// The world poses of the links and the head for configuration q.
  [[nodiscard]] BodyPoses body_poses(const Config& q) const noexcept;
  /// The world pose of the focal spot (origin at the focus, z along the beam).
  [[nodiscard]] Pose focus(const Config& q) const noexcept;

  /// True when q puts a robot part into another (non-adjacent, not allowed) or into the environment.
  [[nodiscard]] bool in_collision(const Config& q, Workspace& ws) const noexcept {
    return first_contact(q, ws).has_value();
  }
  /// The first contact found for q (robot/head against the environment first, then self-collision), or
  /// none. A q that is not finite gives the contact ("configuration", "not finite").
  [[nodiscard]] std::optional<Contact> first_contact(const Config& q, Workspace& ws) const noexcept;
  /// first_contact for given body poses (world frame).
  [[nodiscard]] std::optional<Contact> first_contact(const BodyPoses& poses, Workspace& ws) const noexcept;
  /// Every contact for q (every checked pair of objects that touch), in checking order. Allocates: for
  /// reports and tests.
  [[nodiscard]] std::vector<Contact> contacts(const Config& q) const;

  /// True when the beam of q reaches its focus unobstructed by the environment.
  [[nodiscard]] bool beam_clear(const Config& q) const noexcept { return !beam_obstruction(q).has_value(); }
  /// The first environment object that the beam of q passes through, or none. The beam is the segment
  /// from its exit (mirror 2's pivot, the head frame's origin) towards the focus, ending `beam_margin`
  /// before it. Exact segment tests: a slab test against boxes, closest points against spheres and
  /// capsules, a clipped quadratic against cylinders, and a walk down a mesh's OBB tree to exact
  /// segment–triangle tests. Needs no workspace. A q that is not finite gives "configuration not finite".
  [[nodiscard]] std::optional<std::string_view> beam_obstruction(const Config& q) const noexcept;
  /// beam_obstruction for a configuration whose flange pose (world frame) and focal spot are known: the
  /// same segment, without forward kinematics.
  [[nodiscard]] std::optional<std::string_view> beam_obstruction(const Pose& flange, const Vec3& spot) const noexcept;
  /// The first environment object that the segment from `from` to `to` (world frame) passes through.
  [[nodiscard]] std::optional<std::string_view> segment_obstruction(const Vec3& from, const Vec3& to) const noexcept;

  /// The self-collision pairs not checked besides the adjacent ones: the user's and the computed ones,
  /// sorted.
  [[nodiscard]] const std::vector<BodyPair>& allowed_pairs() const noexcept;
  /// The self-collision pairs that are checked, sorted.
  [[nodiscard]] const std::vector<BodyPair>& checked_pairs() const noexcept;
  /// The name of a body: "base_link", "link_1" … "link_6", "head".
  [[nodiscard]] static std::string_view body_name(int body) noexcept;
  /// The number of environment objects.
  [[nodiscard]] std::size_t environment_size() const noexcept;
  /// The options the world was built with.
  [[nodiscard]] const WorldOptions& options() const noexcept;
  /// The chain that places the links.
  [[nodiscard]] const kinematics::SerialChain<6>& chain() const noexcept;

  /// Private state.
  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace laserseq::collision
