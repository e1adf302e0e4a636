// Helpers shared by the collision tests: the KR 120 mesh folder, configurations in degrees, and a world
// built once per test program.
#pragma once

#include <array>
#include <filesystem>
#include <laserseq/collision.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <numbers>
#include <string>

namespace laserseq::collision::testing {

// The KR 120 R2500 pro collision meshes of the shared data folder.
inline std::filesystem::path kr120_mesh_folder() {
  return std::filesystem::path(LASERSEQ_SHARED_DATA_DIR) / "robots" / "kuka_kr120r2500pro" / "collision";
}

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

// The KR 120 on the world origin with the default head, the given robot geometry and environment.
inline World kr120_world(const RobotGeometry& robot, const std::vector<Shape>& environment,
                         const WorldOptions& options = {}) {
  return World(kinematics::kr120r2500pro_chain(), Pose::Identity(), kinematics::TwoMirrorScanner{}, robot,
               {HeadHousing{}.shape()}, environment, options);
}

// The KR 120 meshes, read once per test program.
inline const RobotGeometry& kr120_meshes() {
  static const RobotGeometry g = robot_meshes(kr120_mesh_folder());
  return g;
}

// The KR 120 as capsules.
inline RobotGeometry kr120_capsules() { return robot_capsules(kinematics::kr120r2500pro_chain()); }

}  // namespace laserseq::collision::testing
