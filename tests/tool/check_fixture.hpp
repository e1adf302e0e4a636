#pragma once
// A valid plan made without any planner code, for the plan checker's tests (tests/sequencing/test_check.cpp)
// and the `laserseq check` CLI tests (check_fixture_writer.cpp): the reference cell with a small workpiece
// 1.5 m in front of the robot at z = 0.3 m, five contours on it (two closed, two open, one skipped), and per
// task the robot joints fixed at one IK solution for a perpendicular beam at the contour's centre while
// the scanner alone tracks the contour at every ≤ 1 mm of arc length, timed at the process speed.

#include <cmath>
#include <cstddef>
#include <laserseq/core/error.hpp>
#include <laserseq/geometry/contour.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/io/plan_file.hpp>
#include <laserseq/kinematics.hpp>
#include <laserseq/sequencing/check.hpp>
#include <numbers>
#include <string>
#include <vector>

namespace laserseq::test {

/// The inputs of a check and a plan that passes it.
struct CheckFixture {
  io::CellDescription cell;                 ///< with the workpiece pose
  std::vector<geometry::Contour> contours;  ///< workpiece frame
  io::PlanDescription plan;                 ///< valid, cell embedded
};

/// The minimal per-joint time max_j |Δq_j| / v_j, written out by hand (not the cost module's).
inline double hand_min_time(const kinematics::JointLimits<9>& l, const io::PlanConfig& a, const io::PlanConfig& b) {
  double t = 0;
  for (int j = 0; j < 9; ++j) t = std::max(t, std::abs(b[j] - a[j]) / l.max_velocity[j]);
  return t;
}

/// The contours of the fixture, in the workpiece frame (normal +z).
inline std::vector<geometry::Contour> check_fixture_contours() {
  using geometry::Closure;
  std::vector<geometry::Contour> out;
  std::vector<Vec3> circle;
  for (int k = 0; k < 48; ++k) {
    const double a = 2 * std::numbers::pi * k / 48.0;
    circle.emplace_back(0.02 * std::cos(a), -0.08 + 0.02 * std::sin(a), 0.0);
  }
  out.emplace_back("circle", circle, std::vector<Vec3>{Vec3::UnitZ()}, Closure::kClosed);
  out.emplace_back(
      "rect",
      std::vector<Vec3>{Vec3(-0.02, -0.0125, 0), Vec3(0.02, -0.0125, 0), Vec3(0.02, 0.0125, 0), Vec3(-0.02, 0.0125, 0)},
      std::vector<Vec3>{Vec3::UnitZ()}, Closure::kClosed);
  out.emplace_back("slot", std::vector<Vec3>{Vec3(-0.03, 0.05, 0), Vec3(0.0, 0.06, 0), Vec3(0.03, 0.05, 0)},
                   std::vector<Vec3>{Vec3::UnitZ()}, Closure::kOpen);
  out.emplace_back("line", std::vector<Vec3>{Vec3(0.06, -0.03, 0), Vec3(0.06, 0.01, 0)},
                   std::vector<Vec3>{Vec3::UnitZ()}, Closure::kOpen);
  out.emplace_back("blocked", std::vector<Vec3>{Vec3(-0.07, -0.03, 0), Vec3(-0.07, 0.01, 0)},
                   std::vector<Vec3>{Vec3::UnitZ()}, Closure::kOpen);
  return out;
}

/// A task on `contour` (world frame): robot joints fixed, the scanner tracking every ≤ 1 mm point.
inline io::PlanTask fixture_task(const io::CellSystem& sys, const geometry::Contour& contour,
                                 geometry::Direction direction, double entry_sigma) {
  io::PlanTask task;
  task.contour = contour.id();
  task.direction = direction;
  task.entry_sigma = entry_sigma;
  // The robot: a perpendicular beam on the contour's centre with the scanner at rest.
  Pose kerf = Pose::Identity();
  kerf.translation() = contour.bounding_box().center();
  const Vec3 z = contour.normal(0);
  const Vec3 x = (Vec3::UnitX() - Vec3::UnitX().dot(z) * z).normalized();
  kerf.linear().col(0) = x;
  kerf.linear().col(1) = z.cross(x);
  kerf.linear().col(2) = z;
  io::CellSystem::RobotSolutions sols;
  if (sys.inverse(kinematics::beam_frame(kerf, {}), Eigen::Vector3d::Zero(), sols) == 0)
    throw Error("check fixture: no IK solution at the centre of \"" + contour.id() + "\"");
  // The solution with the smallest wrist and base motion from the zero pose (any would do: deterministic).
  std::size_t best = 0;
  for (std::size_t k = 1; k < sols.size(); ++k)
    if (sols[k].cwiseAbs().sum() < sols[best].cwiseAbs().sum()) best = k;
  const kinematics::OpwModel::Joints robot = sols[best];
  const Pose head_in_world =
      sys.flange(io::CellSystem::compose(robot, Eigen::Vector3d::Zero())) * sys.scanner().mount();
  const Pose world_to_head = head_in_world.inverse(Eigen::Isometry);

  const double length = contour.length();
  const auto steps = static_cast<std::size_t>(std::ceil(length / 0.001));
  const double speed = contour.process().speed;
  const bool forward = direction == geometry::Direction::kForward;
  for (std::size_t k = 0; k <= steps; ++k) {
    const double s = k == steps ? length : length * static_cast<double>(k) / static_cast<double>(steps);
    double sigma = forward ? entry_sigma + s / length : entry_sigma - s / length;
    if (contour.closed()) sigma -= std::floor(sigma);
    // The closing sample of a closed contour is its entry point again.
    if (contour.closed() && k == steps) sigma = entry_sigma;
    const Vec3 p = contour.point_at(sigma);
    const auto u = sys.scanner().solve(world_to_head * p);
    if (!u) throw Error("check fixture: the scanner cannot reach a point of \"" + contour.id() + "\"");
    task.trajectory.push_back({s / speed, io::CellSystem::compose(robot, u.u)});
  }
  task.entry = task.trajectory.front().q;
  task.exit = task.trajectory.back().q;
  return task;
}

/// The whole fixture: cell, contours and a valid plan (cell embedded).
inline CheckFixture make_check_fixture() {
  CheckFixture f;
  f.cell = io::default_cell();
  f.cell.name = "check fixture";
  f.cell.workpiece.pose = Pose::Identity();
  f.cell.workpiece.pose.translation() = Vec3(1.5, 0.1, 0.3);
  f.cell.workpiece.pose.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  // Speed limits only (the moves are timed by the per-joint time, the tasks move at constant speed from
  // their first sample): the reference cell's accelerations taken out; make_accelerated_fixture gives them back.
  f.cell.robot.limits->max_acceleration.clear();
  f.cell.scanner.limits.max_acceleration.clear();
  f.contours = check_fixture_contours();
  const auto sys = io::make_system(f.cell);
  const auto world = io::contours_in_world(f.cell, f.contours);
  using geometry::Direction;
  io::PlanDescription& p = f.plan;
  p.sequence.push_back(fixture_task(sys, world[0], Direction::kForward, 0.3));  // circle, from inside
  p.sequence.push_back(fixture_task(sys, world[1], Direction::kReverse, 0.6));  // rect, the other way round
  p.sequence.push_back(fixture_task(sys, world[2], Direction::kReverse, 1.0));  // slot, from its end
  p.sequence.push_back(fixture_task(sys, world[3], Direction::kForward, 0.0));  // line
  p.skipped.push_back({"blocked", "no collision-free configuration at σ 0.5 (fixture)"});
  // Sampled every millimetre of arc, not at the corners, and not refined (docs/file-formats.md).
  p.metrics.extra[sequencing::kInterpolationToleranceKey] = 0;
  double process = 0, inter = 0;
  for (const auto& t : p.sequence) process += t.trajectory.back().t - t.trajectory.front().t;
  for (std::size_t i = 0; i + 1 < p.sequence.size(); ++i) {
    io::IntertaskMove m;
    m.from = p.sequence[i].contour;
    m.to = p.sequence[i + 1].contour;
    const io::PlanConfig& a = p.sequence[i].exit;
    const io::PlanConfig& b = p.sequence[i + 1].entry;
    m.time = 1.02 * hand_min_time(sys.limits(), a, b);
    if (i == 1) {  // one move with samples: joint-linear, evenly timed
      for (int k = 0; k <= 4; ++k) {
        const double s = k / 4.0;
        m.trajectory.push_back({k == 4 ? m.time : s * m.time, k == 4 ? b : io::PlanConfig(a + s * (b - a))});
      }
    }
    inter += m.time;
    p.intertask.push_back(std::move(m));
  }
  p.metrics.process_time = process;
  p.metrics.intertask_time = inter;
  p.metrics.cycle_time = process + inter;
  p.metrics.reconfiguration_time = inter;
  p.metrics.intertask_share = 1.0;
  p.solver.name = "fixture";
  p.cell.cell = f.cell;
  return f;
}

/// The synchronised rest-to-rest time along the joint-space line, written out by hand: a triangle
/// 2·sqrt(τ_a) or a trapezoid τ_v + τ_a / τ_v (not the cost module's).
inline double hand_synchronised_time(const kinematics::JointLimits<9>& l, const io::PlanConfig& a,
                                     const io::PlanConfig& b) {
  double tv = 0, ta = 0;
  for (int j = 0; j < 9; ++j) {
    tv = std::max(tv, std::abs(b[j] - a[j]) / l.max_velocity[j]);
    ta = std::max(ta, std::abs(b[j] - a[j]) / l.max_acceleration[j]);
  }
  return tv * tv <= ta ? 2 * std::sqrt(ta) : tv + ta / tv;
}

/// The fixture with the reference cell's acceleration limits: every move 1.02 × its synchronised time (the
/// sampled one time-stamped by the trapezoid of its path fraction), the tasks unchanged (the robot joints
/// are fixed in them, so they accelerate only from and to rest: nothing).
inline CheckFixture make_accelerated_fixture() {
  CheckFixture f = make_check_fixture();
  const io::CellDescription reference = io::with_default_accelerations(io::default_cell());
  f.cell.robot.limits->max_acceleration = reference.robot.limits->max_acceleration;
  f.cell.scanner.limits.max_acceleration = reference.scanner.limits.max_acceleration;
  const auto sys = io::make_system(f.cell);
  io::PlanDescription& p = f.plan;
  double inter = 0;
  for (std::size_t i = 0; i < p.intertask.size(); ++i) {
    io::IntertaskMove& m = p.intertask[i];
    const io::PlanConfig& a = p.sequence[i].exit;
    const io::PlanConfig& b = p.sequence[i + 1].entry;
    m.time = 1.02 * hand_synchronised_time(sys.limits(), a, b);
    m.trajectory.clear();
    inter += m.time;
  }
  p.metrics.intertask_time = inter;
  p.metrics.cycle_time = p.metrics.process_time + inter;
  p.metrics.reconfiguration_time = inter;
  p.cell.cell = f.cell;
  return f;
}

}  // namespace laserseq::test
