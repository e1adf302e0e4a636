#pragma once
/// @file
/// The robot side of a collision world: the links' geometry as meshes or as simplified capsules, placed by
/// the robot's link frames (any kinematics::LinkFrameModel, wrapped as a RobotLinks: an OpwModel, whose
/// frames for the KR 120 R2500 pro are its URDF's, a SerialChain, an arm on a linear track …), and the
/// scanner head's housing.
///
/// Link frames: link 0 is the base link (robot base frame), link i the frame that joint i moves; the flange
/// (tool0) is `link_frames(q).back() * tip()`. The scanner head frame is flange · mount.

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/collision/frames.hpp"
#include "laserseq/collision/shapes.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"

namespace laserseq::collision {

/// The link names of the KR 120 R2500 pro (its URDF's, and those of every kinematics::OpwModel):
/// "base_link", "link_1" … "link_6".
inline constexpr std::array<std::string_view, 7> kKr120LinkNames{"base_link", "link_1", "link_2", "link_3",
                                                                 "link_4",    "link_5", "link_6"};

/// The geometry of the robot's links, each a list of shapes in its link frame: one list per link frame of
/// the robot, base link first.
struct RobotGeometry {
  std::vector<std::vector<Shape>> links;  ///< [0] base link, [i] link i
};

/// The link meshes of a folder holding `<name>.stl` for each of `link_names` (base link first), each in its
/// link frame, coordinates in `metres_per_unit`. Shapes are named after the links. Throws laserseq::Error
/// naming the file when one is missing or invalid; read_stl's warnings go to `warnings`.
RobotGeometry robot_meshes(const std::filesystem::path& folder, const std::vector<std::string>& link_names,
                           double metres_per_unit = 1.0, std::vector<std::string>* warnings = nullptr);

/// robot_meshes for the layout of the KR 120 R2500 pro collision meshes: `base_link.stl`, `link_1.stl` …
/// `link_6.stl` (kKr120LinkNames).
RobotGeometry robot_meshes(const std::filesystem::path& folder, double metres_per_unit = 1.0);

/// Capsule radii per link (m), base link first: sized for the KR 120 R2500 pro.
inline constexpr std::array<double, 7> kKr120CapsuleRadii{0.40, 0.30, 0.22, 0.17, 0.13, 0.12, 0.08};

/// The simplified geometry of any robot: per link one capsule, fixed in the link's frame, along the segment
/// from the link frame's origin to the next link frame's origin with every joint at 0 (for a prismatic next
/// joint: that joint's origin, where the next link starts at q = 0; the base link: to joint 1's origin),
/// the last link to the flange — RobotLinks::rest_offsets — and a sphere where that segment is shorter than
/// 1 mm. `radii[i]` (m, all > 0) is link i's, one per link (the default: the KR 120's, for 7 links).
/// Shapes are named after the links. Coarser (and more conservative) than the meshes, but checked without
/// FCL: about as fast where everything is apart, an order of magnitude faster where parts come close.
/// Throws laserseq::Error naming the link for a radius that is not positive and finite, or for a count of
/// radii other than the robot's links.
RobotGeometry robot_capsules(const RobotLinks& robot, std::span<const double> radii = kKr120CapsuleRadii);

/// robot_capsules for a robot model (wrapped as a RobotLinks: its link names when it has them).
template <kinematics::LinkFrameModel R>
RobotGeometry robot_capsules(const R& robot, std::span<const double> radii = kKr120CapsuleRadii) {
  return robot_capsules(RobotLinks(robot), radii);
}

/// The scanner head's housing: a box in the head frame, centred on the head's z axis (the undeflected
/// beam), its lower face (towards the workpiece) in the plane z = 0 of the beam exit (mirror 2's pivot) and
/// reaching `size.z` back towards the flange. The default 0.25 × 0.2 × 0.2 m encloses the mirrors and, with
/// the default mount (head 0.2 m in front of the flange), ends at the flange plane.
struct HeadHousing {
  Vec3 size = Vec3(0.25, 0.20, 0.20);  ///< along the head's x, y, z, m (all > 0)
  Vec3 offset = Vec3::Zero();          ///< shift of the box in the head frame, m

  /// The housing as a shape named "head" in the head frame. Throws laserseq::Error for a side that is
  /// not positive and finite.
  [[nodiscard]] Shape shape() const;
};

}  // namespace laserseq::collision
