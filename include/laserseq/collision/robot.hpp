#pragma once
/// @file
/// The robot side of a collision world: the links' geometry as meshes or as simplified capsules, placed by a
/// serial chain's link frames (for an OPW robot, kinematics::opw_chain, with the URDF's frames for the
/// KR 120 R2500 pro), and the scanner head's housing.
///
/// Link frames (URDF convention): link 0 is the base link (robot base frame), link i the frame of joint i
/// moved by q_i; every link frame is parallel to the base frame at q = 0; the flange (tool0) is
/// `link_frames(q)[6] * chain.tip()`. The scanner head frame is flange · mount.

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/collision/shapes.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/opw_chain.hpp"
#include "laserseq/kinematics/serial_chain.hpp"

namespace laserseq::collision {

/// Robot links: the base link and the links of joints 1…6.
inline constexpr int kLinks = 7;

/// The names of the links, as in the KR 120 URDF: "base_link", "link_1" … "link_6".
inline constexpr std::array<std::string_view, kLinks> kLinkNames{"base_link", "link_1", "link_2", "link_3",
                                                                 "link_4",    "link_5", "link_6"};

/// The geometry of the robot's links, each a list of shapes in its link frame.
struct RobotGeometry {
  std::array<std::vector<Shape>, kLinks> links;  ///< [0] base link, [i] link i
};

/// The link meshes of a folder holding `base_link.stl`, `link_1.stl` … `link_6.stl` (the layout of the
/// KR 120 R2500 pro collision meshes), each in its link frame, coordinates in `metres_per_unit`. Shapes are
/// named after the links. Throws laserseq::Error naming the file when one is missing or invalid.
RobotGeometry robot_meshes(const std::filesystem::path& folder, double metres_per_unit = 1.0);

/// Capsule radii per link (m), base link first: sized for the KR 120 R2500 pro.
inline constexpr std::array<double, kLinks> kKr120CapsuleRadii{0.40, 0.30, 0.22, 0.17, 0.13, 0.12, 0.08};

/// The simplified geometry: per link one capsule along the segment from its frame's origin to the next
/// joint's origin (the base link: from the base origin to joint 1; link 6: to the flange), a sphere where
/// that segment is shorter than 1 mm, with `radii[i]` (m, all > 0). Coarser (and more conservative) than
/// the meshes, but checked without FCL: about as fast where everything is apart, an order of magnitude
/// faster where parts come close; any robot (e.g. from kinematics::opw_chain) gets one. Throws laserseq::Error for a
/// radius that is not positive.
RobotGeometry robot_capsules(const kinematics::SerialChain<6>& chain,
                             const std::array<double, kLinks>& radii = kKr120CapsuleRadii);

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
