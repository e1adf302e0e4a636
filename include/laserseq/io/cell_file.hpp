#pragma once
/// @file
/// Cell files (`"format": "laserseq/cell"`, version 1): the robot, the scanner head on its flange, the
/// workpiece pose and the collision geometry. `CellDescription` is plain data in SI units (m, rad, s); it
/// does not depend on the kinematics module (see io/cell_system.hpp for building the models from it).

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/core/input_file.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/io/common.hpp"

namespace laserseq::io {

/// Position, speed and optional acceleration limits of n joints (rad, rad/s, rad/s²; m for the focus).
struct JointLimitsDescription {
  std::vector<double> lower;             ///< lowest position of each joint
  std::vector<double> upper;             ///< highest position of each joint
  std::vector<double> max_velocity;      ///< speed limit of each joint
  std::vector<double> max_acceleration;  ///< acceleration limit of each joint, or empty when unknown
};

/// The seven lengths (m) and the joint conventions of an ortho-parallel robot; see kinematics::OpwParameters.
struct OpwDescription {
  double a1 = 0;                                  ///< shoulder offset, m
  double a2 = 0;                                  ///< elbow offset, m
  double b = 0;                                   ///< lateral offset, m
  double c1 = 0;                                  ///< height of axis 2, m
  double c2 = 0;                                  ///< upper arm, m
  double c3 = 0;                                  ///< forearm, m
  double c4 = 0;                                  ///< wrist centre to flange, m
  std::array<double, 6> offsets{};                ///< joint zero offsets, rad
  std::array<double, 6> signs{1, 1, 1, 1, 1, 1};  ///< joint directions, ±1
};

/// The collision geometry of the robot's links (optional field `robot.collision`): the meshes of a folder,
/// a URDF robot's own collision elements, or capsules derived from the kinematic chain (see
/// collision/cell_world.hpp).
struct RobotCollisionDescription {
  /// A folder holding base_link.stl, link_1.stl … link_6.stl, as written (relative to the cell file's
  /// folder); empty for capsules and for the URDF's geometry.
  std::string meshes;
  LengthUnit mesh_unit = LengthUnit::kMetre;  ///< unit of the meshes' coordinates
  /// Capsule radii of the 7 links (base link first), m; empty for the defaults. Only with capsules.
  std::vector<double> capsule_radii;
  /// True for the `<collision>` elements of a URDF robot's links (`"urdf": true`; kind "urdf" only).
  bool urdf = false;
  /// True for capsules (neither `meshes` nor `urdf`).
  [[nodiscard]] bool capsules() const noexcept { return meshes.empty() && !urdf; }
};

/// A robot described by a URDF file (robot kind "urdf"; see io/urdf.hpp): the file and the chain's ends as
/// written, and what resolve_urdf derived from the file. read_cell and parse_cell resolve it; a description
/// made in memory is resolved by io::resolve_urdf (cell_system.hpp) before its robot can be built.
struct UrdfRobotDescription {
  std::string file;                     ///< the URDF, as written (relative to the cell file's folder)
  std::string base_link = "base_link";  ///< the chain's base link
  std::string tip_link = "tool0";       ///< its tip link: the flange the scanner head is mounted on

  // Derived by resolve_urdf:
  std::string resolved;  ///< the file read (absolute); empty until resolved
  /// The chain's OPW parameters (kinematics::fit_opw): a cell plans ortho-parallel robots only.
  std::optional<OpwDescription> opw;
  /// The tip link's frame in the OPW flange frame (a rotation: identity for a tip with z out of the
  /// flange, as ROS-Industrial's tool0).
  Pose flange_T_tip = Pose::Identity();
  /// The file's joint limits (lower, upper, velocity), when it gives all six.
  std::optional<JointLimitsDescription> limits;
};

/// The robot of a cell.
struct RobotDescription {
  std::string kind = "opw";                      ///< robot model kind: "opw" or "urdf"
  std::string model;                             ///< a named parameter set, e.g. "KUKA KR 120 R2500 pro"
  std::optional<OpwDescription> opw;             ///< explicit parameters (instead of `model`)
  std::optional<UrdfRobotDescription> urdf;      ///< kind "urdf": the URDF file and its chain
  Pose base = Pose::Identity();                  ///< world_T_base
  std::optional<JointLimitsDescription> limits;  ///< 6 joints; when absent, the named model's (or URDF's) own
  std::optional<RobotCollisionDescription> collision;  ///< link geometry; when absent, the application's choice
};

/// The two-mirror scanner head (see kinematics::TwoMirrorScannerParameters). The defaults are the generic
/// head of the kinematics module.
struct ScannerDescription {
  std::string kind = "two_mirror";                         ///< scanner model kind; "two_mirror" is the only one so far
  Pose mount = Pose(Eigen::Translation3d(0.0, 0.0, 0.2));  ///< flange_T_head
  double mirror_spacing = 0.040;                           ///< e, m
  double working_distance = 0.5;                           ///< w, m
  /// φ1, φ2 (mechanical, rad) and δ (m): ±10°, ±50 mm, 600 rad/s and 600 m/s.
  JointLimitsDescription limits{{-0.17453292519943295, -0.17453292519943295, -0.05},
                                {0.17453292519943295, 0.17453292519943295, 0.05},
                                {600.0, 600.0, 600.0},
                                {}};
  /// Full sides of the head's housing box (optional field `scanner.housing`), m; when absent the collision
  /// module's default (0.25 × 0.2 × 0.2 m).
  std::optional<Vec3> housing;
};

/// A collision object: a primitive or a mesh, placed in its parent's frame.
struct CollisionObject {
  /// The geometry.
  enum class Shape {
    kBox,       ///< `size` (full side lengths), centred on the pose
    kSphere,    ///< `radius`
    kCylinder,  ///< `radius` and `length` along the pose's z axis, centred on the pose
    kMesh,      ///< the STL file `path`, its coordinates in `mesh_unit`
  };
  std::string name;                           ///< optional, for messages
  Shape shape = Shape::kBox;                  ///< which geometry
  Pose pose = Pose::Identity();               ///< parent_T_object
  Vec3 size = Vec3::Zero();                   ///< box sides, m
  double radius = 0;                          ///< sphere or cylinder radius, m
  double length = 0;                          ///< cylinder length, m
  std::string path;                           ///< mesh file as written (relative to the cell file's folder)
  LengthUnit mesh_unit = LengthUnit::kMetre;  ///< unit of the mesh's coordinates

  /// A box of full side lengths `size` centred on `pose`.
  static CollisionObject box(std::string name, const Pose& pose, const Vec3& size) {
    CollisionObject o;
    o.name = std::move(name);
    o.shape = Shape::kBox;
    o.pose = pose;
    o.size = size;
    return o;
  }
  /// A sphere of `radius` centred on `pose`.
  static CollisionObject sphere(std::string name, const Pose& pose, double radius) {
    CollisionObject o;
    o.name = std::move(name);
    o.shape = Shape::kSphere;
    o.pose = pose;
    o.radius = radius;
    return o;
  }
  /// A cylinder of `radius` and `length` along the pose's z axis, centred on `pose`.
  static CollisionObject cylinder(std::string name, const Pose& pose, double radius, double length) {
    CollisionObject o;
    o.name = std::move(name);
    o.shape = Shape::kCylinder;
    o.pose = pose;
    o.radius = radius;
    o.length = length;
    return o;
  }
};

/// The workpiece: where it is and what it is made of.
struct WorkpieceDescription {
  Pose pose = Pose::Identity();            ///< world_T_workpiece: contours are given in the workpiece frame
  std::string contours;                    ///< optional contour file, as written (relative to the cell file)
  std::vector<CollisionObject> collision;  ///< in the workpiece frame
};

/// The start and end configuration of a cell's program (optional field `home`): the robot's six joints and
/// the scanner's φ1, φ2 (mechanical) and δ. When a cell gives none, io::home_configuration uses KUKA's home
/// (a2 = −90°, a3 = +90°, the other axes 0) and the scanner centred (the middle of each of its ranges).
struct HomeDescription {
  std::array<double, 6> robot{};    ///< a1…a6, rad
  std::array<double, 3> scanner{};  ///< φ1, φ2 (rad), δ (m)
};

/// A whole cell, SI units. Plain data; validated by read_cell and format_cell.
struct CellDescription {
  std::string name;                        ///< optional
  RobotDescription robot;                  ///< the robot and its base
  ScannerDescription scanner;              ///< the head on the flange
  WorkpieceDescription workpiece;          ///< pose, contour file, collision geometry
  std::vector<CollisionObject> obstacles;  ///< fixed cell geometry (table, fence), in the world frame
  /// Where the program starts and ends (field `home`); absent: the default (see HomeDescription).
  std::optional<HomeDescription> home;
};

/// The cell of a cell file. Throws laserseq::Error naming the file and JSON path for malformed JSON, a wrong
/// format or version, a missing or mistyped field, or a value out of range (lower > upper, a non-positive
/// speed or length, a sign other than ±1, a pose that is not a rotation, a value outside the ranges of
/// docs/file-formats.md, "Value ranges"), a file that is not a regular file or is larger than `limits.cell`;
/// unknown fields as in common.hpp.
CellDescription read_cell(const std::filesystem::path& file, Warnings* warnings = nullptr,
                          const ReadLimits& limits = {});

/// read_cell from text; `source` names it in messages, and a URDF robot's file is relative to `folder`
/// (the current directory when empty).
CellDescription parse_cell(std::string_view text, std::string_view source = "<cell>", Warnings* warnings = nullptr,
                           const std::filesystem::path& folder = {});

/// The text of a cell file. Throws laserseq::Error for a description that read_cell would reject.
std::string format_cell(const CellDescription& cell, const WriteOptions& options = {});

/// Writes format_cell to `file`; throws laserseq::Error when it cannot be written.
void write_cell(const std::filesystem::path& file, const CellDescription& cell, const WriteOptions& options = {});

}  // namespace laserseq::io
