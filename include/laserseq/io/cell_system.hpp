#pragma once
/// @file
/// From a cell description to the kinematic models: the OPW robot, the two-mirror scanner and the 9-DOF
/// remote laser system (kinematics module), and back from those models to a description.
///
/// Example:
/// @code
/// const laserseq::io::CellDescription cell = laserseq::io::read_cell("examples/plateaus38/cell.json");
/// const laserseq::io::CellSystem sys = laserseq::io::make_system(cell);
/// const laserseq::Pose world_T_workpiece = cell.workpiece.pose;
/// @endcode

#include <array>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/example_cell.hpp"  // default_cell()
// The kinematics headers this needs, not the module's umbrella: the umbrella also brings the numeric
// inverse, the OPW fit and the linear track, whose inline code cost every includer ~1.4 s of g++ (47 of
// the 109 translation units of a full build include this header).
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/opw.hpp"
#include "laserseq/kinematics/robots.hpp"
#include "laserseq/kinematics/scanner.hpp"
#include "laserseq/kinematics/system.hpp"

namespace laserseq::io {

/// The remote laser system of a cell: an OPW robot carrying a two-mirror scanner, 9 joints.
using CellSystem = kinematics::RemoteLaserSystem<kinematics::OpwModel, kinematics::TwoMirrorScanner>;

/// The name of the default robot's parameter set.
inline constexpr const char* kDefaultRobotModel = "KUKA KR 120 R2500 pro";

/// The description of N joints' limits.
template <int N>
JointLimitsDescription describe_limits(const kinematics::JointLimits<N>& l) {
  JointLimitsDescription d;
  for (int j = 0; j < N; ++j) {
    d.lower.push_back(l.lower[j]);
    d.upper.push_back(l.upper[j]);
    d.max_velocity.push_back(l.max_velocity[j]);
    if (l.has_acceleration()) d.max_acceleration.push_back(l.max_acceleration[j]);
  }
  return d;
}

/// N joints' limits from their description; throws laserseq::Error naming `where` for a wrong joint count
/// or invalid limits.
template <int N>
kinematics::JointLimits<N> joint_limits(const JointLimitsDescription& d, const std::string& where) {
  const auto n = static_cast<std::size_t>(N);
  if (d.lower.size() != n || d.upper.size() != n || d.max_velocity.size() != n ||
      !(d.max_acceleration.empty() || d.max_acceleration.size() == n))
    throw Error(where + ": expected limits of " + std::to_string(N) + " joints");
  kinematics::JointLimits<N> l;
  for (std::size_t j = 0; j < n; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    l.lower[i] = d.lower[j];
    l.upper[i] = d.upper[j];
    l.max_velocity[i] = d.max_velocity[j];
  }
  for (std::size_t j = 0; j < d.max_acceleration.size(); ++j)
    l.max_acceleration[static_cast<Eigen::Index>(j)] = d.max_acceleration[j];
  l.validate(where);
  return l;
}

/// The OPW parameters of a cell's robot: its explicit parameters, or the named set. Throws laserseq::Error
/// for a kind other than "opw" or an unknown name (the message lists the known ones).
inline kinematics::OpwParameters opw_parameters(const CellDescription& cell) {
  const RobotDescription& r = cell.robot;
  if (r.kind != "opw" && r.kind != "urdf")
    throw Error("cell robot.kind: \"" + r.kind + "\" cannot be built; only \"opw\" and \"urdf\" can");
  const OpwDescription* described = r.opw ? &*r.opw : nullptr;
  if (r.kind == "urdf") {
    if (!r.urdf || !r.urdf->opw)
      throw Error("cell robot.urdf: the URDF robot is not resolved (read the cell with read_cell or parse_cell, or "
                  "call io::resolve_urdf)");
    described = &*r.urdf->opw;
  }
  if (described) {
    kinematics::OpwParameters p;
    p.a1 = described->a1;
    p.a2 = described->a2;
    p.b = described->b;
    p.c1 = described->c1;
    p.c2 = described->c2;
    p.c3 = described->c3;
    p.c4 = described->c4;
    p.offsets = described->offsets;
    p.signs = described->signs;
    p.validate();
    return p;
  }
  std::string known;
  for (const auto& s : kinematics::opw_parameter_sets()) {
    if (s.name == r.model) return s.parameters;
    if (!known.empty()) known += ", ";
    known += '"';
    known += s.name;
    known += '"';
  }
  throw Error("cell robot.model: unknown parameter set \"" + r.model + "\" (known: " + known + ")");
}

/// The robot's joint limits: as described, or the named model's own (only the KR 120 R2500 pro has them).
inline kinematics::JointLimits<6> robot_limits(const CellDescription& cell) {
  if (cell.robot.limits) return joint_limits<6>(*cell.robot.limits, "cell robot.joint_limits");
  if (cell.robot.kind == "urdf" && cell.robot.urdf) {
    if (cell.robot.urdf->limits) return joint_limits<6>(*cell.robot.urdf->limits, "cell robot.urdf's joint limits");
    throw Error("cell robot.joint_limits: required: the URDF " + cell.robot.urdf->file +
                " does not give finite limits and speeds for all six joints");
  }
  if (!cell.robot.opw && cell.robot.model == kDefaultRobotModel) return kinematics::kr120r2500pro_limits();
  throw Error("cell robot.joint_limits: required for \"" +
              (cell.robot.opw ? std::string("explicit parameters") : cell.robot.model) +
              "\" (laserseq knows the limits of the " + kDefaultRobotModel + " only)");
}

/// The cell's robot as an OPW model with its limits.
inline kinematics::OpwModel make_robot(const CellDescription& cell) {
  return kinematics::OpwModel(opw_parameters(cell), robot_limits(cell));
}

/// The cell's scanner head (for a URDF robot its mount moved from the tip link's frame into the OPW
/// flange's). Throws laserseq::Error for a kind other than "two_mirror" or invalid parameters.
inline kinematics::TwoMirrorScanner make_scanner(const CellDescription& cell) {
  const ScannerDescription& s = cell.scanner;
  if (s.kind != "two_mirror")
    throw Error("cell scanner.kind: \"" + s.kind + "\" cannot be built; only \"two_mirror\" can");
  kinematics::TwoMirrorScannerParameters p;
  // A URDF robot's mount is given on its tip link, whose frame may turn against the OPW flange's.
  p.mount = cell.robot.kind == "urdf" && cell.robot.urdf ? Pose(cell.robot.urdf->flange_T_tip * s.mount) : s.mount;
  p.mirror_spacing = s.mirror_spacing;
  p.working_distance = s.working_distance;
  p.limits = joint_limits<3>(s.limits, "cell scanner limits");
  return kinematics::TwoMirrorScanner(p);
}

/// The cell's 9-DOF system, the robot on its base pose.
inline CellSystem make_system(const CellDescription& cell) {
  return CellSystem(make_robot(cell), make_scanner(cell), cell.robot.base);
}

/// KUKA's home posture of a six-axis arm, rad: a2 = −90°, a3 = +90°, the other axes 0.
inline constexpr std::array<double, 6> kKukaHome{0.0, -std::numbers::pi / 2, std::numbers::pi / 2, 0.0, 0.0, 0.0};

/// Where the cell's program starts and ends, one value per joint of make_system(cell): the cell's `home`,
/// or KUKA's home (kKukaHome) with the scanner centred (the middle of each of its ranges). Throws
/// laserseq::Error when the default home lies outside the robot's joint limits (give `home` then) or the
/// robot's limits are unknown.
inline CellSystem::Config home_configuration(const CellDescription& cell) {
  CellSystem::Config q;
  if (cell.home) {
    for (int j = 0; j < 6; ++j) q[j] = cell.home->robot[static_cast<std::size_t>(j)];
    for (int j = 0; j < 3; ++j) q[6 + j] = cell.home->scanner[static_cast<std::size_t>(j)];
    return q;
  }
  const kinematics::JointLimits<6> robot = robot_limits(cell);
  for (int j = 0; j < 6; ++j) {
    q[j] = kKukaHome[static_cast<std::size_t>(j)];
    if (q[j] < robot.lower[j] || q[j] > robot.upper[j])
      throw Error("cell home: the default home (a2 = -90°, a3 = 90°, the other axes 0) puts a" + std::to_string(j + 1) +
                  " outside robot.joint_limits; give \"home\": {\"robot_deg\": [...]} in the cell");
  }
  const auto& s = cell.scanner.limits;
  if (s.lower.size() != 3 || s.upper.size() != 3) throw Error("cell scanner limits: expected limits of 3 joints");
  for (std::size_t j = 0; j < 3; ++j) q[static_cast<Eigen::Index>(6 + j)] = 0.5 * (s.lower[j] + s.upper[j]);
  return q;
}

/// The contours in the world frame (they are given in the workpiece frame).
inline std::vector<geometry::Contour> contours_in_world(const CellDescription& cell,
                                                        const std::vector<geometry::Contour>& contours) {
  std::vector<geometry::Contour> out;
  out.reserve(contours.size());
  for (const auto& c : contours) out.push_back(c.transformed(cell.workpiece.pose));
  return out;
}

}  // namespace laserseq::io
