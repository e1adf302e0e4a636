// Helpers shared by the collision tests: the KR 120 mesh folder, configurations in degrees, and a world
// built once per test program.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <laserseq/collision.hpp>
#include <laserseq/kinematics/opw_chain.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <laserseq/kinematics/scanner.hpp>
#include <numbers>
#include <string>
#include <vector>

namespace laserseq::collision::testing {

// The KR 120 R2500 pro collision meshes of the shared data folder.
inline std::filesystem::path kr120_mesh_folder() {
  return std::filesystem::path(LASERSEQ_SHARED_DATA_DIR) / "robots" / "kuka_kr120r2500pro" / "collision";
}

// A configuration of the KR 120 cell: a1…a6, φ1, φ2, δ.
using Config = Eigen::Matrix<double, 9, 1>;

// A configuration from robot joints in degrees and scanner joints (φ1, φ2 in degrees, δ in m).
inline Config config_deg(const std::array<double, 6>& a, double phi1 = 0, double phi2 = 0, double delta = 0) {
  Config q;
  constexpr double k = std::numbers::pi / 180;
  for (int j = 0; j < 6; ++j) q[j] = a[static_cast<std::size_t>(j)] * k;
  q[6] = phi1 * k;
  q[7] = phi2 * k;
  q[8] = delta;
  return q;
}

// The KUKA home pose: a2 = -90°, a3 = +90°.
inline Config home() { return config_deg({0, -90, 90, 0, 0, 0}); }

// A pose from a translation and roll-pitch-yaw (rad).
inline Pose pose(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3::UnitX()))
                   .toRotationMatrix();
  p.translation() = Vec3(x, y, z);
  return p;
}

// The KR 120 as its URDF's chain, with the URDF's link names ("base_link", "link_1" … "link_6").
inline RobotLinks kr120_links() {
  return RobotLinks(kinematics::kr120r2500pro_chain(),
                    std::vector<std::string>(kKr120LinkNames.begin(), kKr120LinkNames.end()));
}

// The KR 120 on the world origin with the default head, the given robot geometry and environment.
inline World kr120_world(const RobotGeometry& robot, const std::vector<Shape>& environment,
                         const WorldOptions& options = {}) {
  return World(kr120_links(), Pose::Identity(), kinematics::TwoMirrorScanner{}, robot, {HeadHousing{}.shape()},
               environment, options);
}

// The KR 120 meshes, read once per test program.
inline const RobotGeometry& kr120_meshes() {
  static const RobotGeometry g = robot_meshes(kr120_mesh_folder());
  return g;
}

// The KR 120 as capsules.
inline RobotGeometry kr120_capsules() { return robot_capsules(kr120_links()); }

// The KR 120's equivalent chain (kinematics::opw_chain).
inline kinematics::SerialChain<6> kr120_arm() {
  return kinematics::opw_chain(kinematics::kr120r2500pro_parameters(), kinematics::kr120r2500pro_limits());
}

// How high the track's carriage carries the arm's base above the rail (m).
inline constexpr double kCarriageHeight = 0.3;

// A KR 120 on a linear track along the world x axis: a prismatic joint (-1 … 4 m) whose carriage carries the
// arm's base kCarriageHeight above the rail, then the joints of the arm's equivalent chain. 7 joints, 8
// links: the rail, the carriage (the arm's base link), links 1 … 6.
inline kinematics::SerialChain<7> kr120_on_track() {
  const auto arm = kr120_arm();
  std::array<kinematics::ChainJoint, 7> joints;
  joints[0].origin = Pose(Eigen::Translation3d(0, 0, kCarriageHeight));
  joints[0].axis = Vec3::UnitX();
  joints[0].type = kinematics::JointType::kPrismatic;
  for (std::size_t i = 0; i < 6; ++i) joints[i + 1] = arm.joints()[i];
  kinematics::JointLimits<7> limits;
  limits.lower << -1.0, arm.limits().lower;
  limits.upper << 4.0, arm.limits().upper;
  limits.max_velocity << 1.0, arm.limits().max_velocity;
  return kinematics::SerialChain<7>(joints, arm.tip(), limits);
}

// The track robot's link names.
inline std::vector<std::string> track_link_names() {
  return {"rail", "carriage", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"};
}

// Capsule radii of the track robot: the rail's, then the KR 120's.
inline std::vector<double> track_radii() { return {0.15, 0.40, 0.30, 0.22, 0.17, 0.13, 0.12, 0.08}; }

// A configuration of the track robot's cell: track (m), a1…a6 (deg), φ1, φ2 (deg), δ (m).
using Config10 = Eigen::Matrix<double, 10, 1>;
inline Config10 track_config(double track, const std::array<double, 6>& a, double phi1 = 0, double phi2 = 0,
                             double delta = 0) {
  Config10 q;
  q[0] = track;
  q.tail<9>() = config_deg(a, phi1, phi2, delta);
  return q;
}

}  // namespace laserseq::collision::testing
