#pragma once
/// @file
/// Robots from URDF files (parsed with urdfdom): the serial chain from a base link to a tip link, the joint
/// limits the file gives, and the collision geometry of the chain's links. A cell file names a URDF with
/// `"robot": {"kind": "urdf", "urdf": FILE, "base_link": …, "tip_link": …}` (docs/file-formats.md);
/// kinematics::fit_opw tells whether the chain is ortho-parallel (then it plans with the closed form).
///
/// What is read: `<joint>` elements of type revolute, continuous or prismatic (the chain's moving joints:
/// exactly six between the two links) and fixed (folded into the next joint's origin, or into the tip);
/// `<limit lower upper velocity>` of the moving joints; the `<collision>` elements of every link whose
/// frame moves with a chain link (the chain's own links and what hangs off them by fixed joints): boxes,
/// cylinders, spheres and STL meshes (binary or ASCII). Other mesh formats (.dae, .obj …) are an error
/// naming the link when the collision geometry is asked for (`UrdfReadOptions::collision`), and are not read
/// otherwise; `<visual>`, `<inertial>`, `<mimic>`, `<dynamics>` and moving joints off the chain are ignored.
///
/// Mesh file names: `package://PKG/REST` is looked up in `UrdfReadOptions::packages` (PKG → folder), then as
/// REST and as each shorter tail of REST (dropping leading folders) relative to the URDF's folder, so that
/// a URDF kept next to its `collision/` folder finds `package://pkg/meshes/robot/collision/link_1.stl`;
/// `file://PATH` is PATH; anything else is relative to the URDF's folder.
///
/// Example:
/// @code
/// const laserseq::io::UrdfRobot r = laserseq::io::read_urdf("kr120r2500pro.urdf", {"base_link", "tool0"});
/// const laserseq::kinematics::SerialChain<6> chain = r.chain(limits);   // or r.chain() with the file's
/// const laserseq::kinematics::OpwFit fit = laserseq::kinematics::fit_opw(chain);
/// @endcode

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/types.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/serial_chain.hpp"

namespace laserseq::io {

/// How to read a URDF.
struct UrdfReadOptions {
  std::string base_link = "base_link";  ///< where the chain starts (the robot's base frame)
  std::string tip_link = "tool0";       ///< where it ends (the flange the scanner head is mounted on)
  /// Read and check the collision geometry (mesh files found, STL only); false: leave it out.
  bool collision = false;
  /// Folders of ROS packages named in `package://` mesh names.
  std::map<std::string, std::filesystem::path> packages;
};

/// One collision element of a link, in the frame of its chain link (see UrdfRobot::links). Named after its
/// URDF link ("link_2"; "link_2 collision 2" for a link's second element).
struct UrdfShape {
  CollisionObject object;  ///< box, sphere, cylinder or mesh (path resolved, as read), pose in the link frame
  double mesh_scale = 1.0; ///< the mesh's uniform `scale` (metres per file unit)
};

/// The collision geometry moving with one link frame of the chain.
struct UrdfLink {
  std::string name;               ///< the URDF link whose frame this is
  std::vector<UrdfShape> shapes;  ///< its collision elements and those of links fixed to it
};

/// A six-joint robot read from a URDF.
struct UrdfRobot {
  std::string name;                          ///< the `<robot name>`
  std::string base_link;                     ///< the chain's first link
  std::string tip_link;                      ///< its last
  std::array<std::string, 6> joint_names;    ///< the moving joints, base first
  std::array<kinematics::ChainJoint, 6> joints;  ///< their origins (fixed joints folded in) and axes
  Pose tip = Pose::Identity();               ///< last joint frame → tip link
  /// The file's limits of the six joints when it gives them all (lower, upper, velocity; no accelerations:
  /// URDF has none), else empty with `limits_problem` saying which joint lacks what.
  std::optional<JointLimitsDescription> limits;
  std::string limits_problem;  ///< why `limits` is empty
  /// Link frames of the chain, base link first: [0] the base link, [i] the child of moving joint i. The
  /// shapes are filled only with UrdfReadOptions::collision.
  std::array<UrdfLink, 7> links;
  std::filesystem::path file;  ///< the file read (empty for parse_urdf)

  /// The chain with `limits`.
  [[nodiscard]] kinematics::SerialChain<6> chain(const kinematics::JointLimits<6>& with) const {
    return kinematics::SerialChain<6>(joints, tip, with);
  }
  /// The chain with the file's limits. Throws laserseq::Error (limits_problem) when it gives none.
  [[nodiscard]] kinematics::SerialChain<6> chain() const;
};

/// The robot of a URDF file. Throws laserseq::Error naming the file and the element for a file that cannot
/// be read or parsed (urdfdom's reason: a malformed element, a cycle, a NaN), a missing base or tip link, a
/// tip that does not descend from the base, a chain with other than six moving joints or with a floating or
/// planar joint, a non-finite or zero axis, a non-finite origin, and (with `collision`) a mesh that is not
/// STL, not found, or scaled unevenly.
UrdfRobot read_urdf(const std::filesystem::path& file, const UrdfReadOptions& options = {});

/// read_urdf from text; `source` names it in messages and `folder` is where relative mesh names start.
UrdfRobot parse_urdf(std::string_view text, std::string_view source, const std::filesystem::path& folder,
                     const UrdfReadOptions& options = {});

/// Reads the URDF of a cell's robot of kind "urdf" (`cell.robot.urdf->file`, relative to `folder`) and
/// fills the description's derived fields: the file read, the OPW parameters of its chain and the tip's
/// rotation in the OPW flange (kinematics::fit_opw), and the file's joint limits. read_cell and parse_cell
/// call it. Throws laserseq::Error naming `source` (the cell) and robot.urdf when the file cannot be read
/// (read_urdf's reasons) or its chain is not ortho-parallel (fit_opw's reason: a cell file plans OPW robots;
/// another chain plans through the library, as kinematics::NumericIkRobot with sequencing::CheckedPlanning).
/// When the cell gives no robot.joint_limits and the URDF's are used, a warning says so in `warnings` (a
/// URDF's limits are often another robot's: the KR 120's file has a KR 16-2's).
void resolve_urdf(CellDescription& cell, const std::filesystem::path& folder, const std::string& source = "cell",
                  Warnings* warnings = nullptr);

}  // namespace laserseq::io
