#pragma once
// The tracked-robot cell of examples/tracked_robot, shared with its test (tests/planning): an ABB IRB
// 6640-class arm on a 3 m linear track carrying the scanner head — 10 joints (track, a1 … a6, φ1, φ2, δ) —
// and the reference workpiece on a table beside the track, its long side along it.

#include <cstddef>
#include <laserseq/collision.hpp>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/kinematics.hpp>
#include <vector>

namespace tracked {

using Robot = laserseq::kinematics::LinearTrack<laserseq::kinematics::OpwModel>;
using System = laserseq::kinematics::RemoteLaserSystem<Robot, laserseq::kinematics::TwoMirrorScanner>;

/// The arm on a carriage 0.55 m above the floor, travelling 0 … 3 m along the world x axis at up to
/// 1.2 m/s; its inverse solves the arm at 5 track positions (0, 0.75, … 3 m).
inline laserseq::kinematics::TrackOptions track_options() {
  laserseq::kinematics::TrackOptions track;
  track.upper = 3.0;
  track.max_velocity = 1.2;
  track.mount = laserseq::translation(0, 0, 0.55);
  track.positions = 5;
  return track;
}

inline System make_system() {
  using namespace laserseq::kinematics;
  const Robot robot(OpwModel(abb_irb6640_parameters(), abb_irb6640_limits()), track_options());
  return System(robot, TwoMirrorScanner{}, laserseq::Pose::Identity());
}

/// The cell around the robot: the workpiece's plates (from the example cell description), a table under
/// the workpiece and the rail.
inline laserseq::io::CellDescription environment(const laserseq::geometry::Workpiece& w) {
  using laserseq::translation;
  using laserseq::Vec3;
  using laserseq::io::CollisionObject;
  laserseq::io::CellDescription env = laserseq::io::example_cell(w);
  env.workpiece.pose = translation(0.8, 1.1, 0.3);
  env.obstacles.clear();
  env.obstacles.push_back(CollisionObject::box("table",
                                               translation(0.8 + w.footprint_x / 2, 1.1 + w.footprint_y / 2, 0.15),
                                               Vec3(w.footprint_x + 0.1, w.footprint_y + 0.1, 0.3)));
  env.obstacles.push_back(CollisionObject::box("rail", translation(1.5, 0, 0.05), Vec3(4.6, 0.5, 0.1)));
  return env;
}

/// The collision world: capsules along the links (none for the rail's own link: the rail is the "rail"
/// obstacle), the default head housing, the environment.
inline laserseq::collision::World make_world(const System& system, const laserseq::io::CellDescription& env) {
  using namespace laserseq::collision;
  const std::vector<double> radii{0.02, 0.42, 0.32, 0.24, 0.18, 0.14, 0.12, 0.08};
  RobotGeometry links = robot_capsules(system.robot(), radii);
  links.links[0].clear();
  return laserseq::collision::make_world(system, links, {HeadHousing{}.shape()}, environment_shapes(env, "."));
}

/// The reference workpiece's contours in this cell: every `stride`-th one.
inline std::vector<laserseq::geometry::Contour> contours(const laserseq::io::CellDescription& env,
                                                         const laserseq::geometry::Workpiece& w,
                                                         std::size_t stride = 1) {
  const std::vector<laserseq::geometry::Contour> all = laserseq::io::contours_in_world(env, w.contours);
  std::vector<laserseq::geometry::Contour> picked;
  for (std::size_t i = 0; i < all.size(); i += stride) picked.push_back(all[i]);
  return picked;
}

}  // namespace tracked
