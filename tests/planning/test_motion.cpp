// Acceleration-limited motion through the whole pipeline (docs/design.md, "Motion"): with the reference
// cell's accelerations every intertask move takes its synchronised rest-to-rest time (the closed form of
// sequencing/motion.hpp), the E-GTSP minimises exactly that time, every processing trajectory passes the
// checker's acceleration limits; the per-joint objective stays an option; a contour too fast for the robot's
// accelerations is named with that reason and the rest is planned; a contour step 4b moved to a point where it
// fails is planned at its first point.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <laserseq/sampling/filters.hpp>
#include <laserseq/sampling/samplers.hpp>
#include <laserseq/sequencing/configurations.hpp>
#include <laserseq/sequencing/decode.hpp>
#include <laserseq/sequencing/entry_points.hpp>
#include <laserseq/sequencing/motion.hpp>
#include <laserseq/sequencing/program.hpp>
#include <laserseq/sequencing/program_check.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "sequencing/plan_compare.hpp"

namespace {

namespace sq = laserseq::sequencing;
using laserseq::planning::CellPlanning;

sq::PlanOptions small() {
  sq::PlanOptions o;
  o.entry_candidates = 12;
  o.samples_per_point = 30;
  o.ladder.samples_per_layer = 20;
  o.threads = 2;
  return o;
}

struct Sheet {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  laserseq::io::CellDescription cell = laserseq::io::with_default_accelerations(laserseq::io::example_cell(w));
};

TEST(MotionPlan, MovesAreSynchronisedTrapezoidsAndTasksKeepTheAccelerationLimits) {
  const Sheet s;
  const auto sys = laserseq::io::make_system(s.cell);
  ASSERT_TRUE(sys.limits().has_acceleration());
  const CellPlanning planning(s.cell, s.w.contours, small());
  const sq::PlanResult r = planning.plan();
  ASSERT_TRUE(r.ok()) << r.message;
  const auto report = sq::check_plan(r.plan, s.w.contours, s.cell);
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_TRUE(report.accelerations_checked);
  EXPECT_LE(report.max_acceleration_ratio, 1.0);
  EXPECT_GT(report.max_acceleration_ratio, 0.0);
  EXPECT_EQ(r.plan.metrics.objective_metric, "synchronised trapezoidal time");
  // The objective is the intertask time: the metric is the move time.
  EXPECT_NEAR(r.plan.metrics.objective, r.plan.metrics.intertask_time, 1e-9 * r.plan.metrics.intertask_time);
  for (std::size_t k = 0; k < r.plan.intertask.size(); ++k) {
    const auto& mv = r.plan.intertask[k];
    const auto profile =
        sq::MoveProfile::rest_to_rest(r.plan.sequence[k].exit, r.plan.sequence[k + 1].entry, sys.limits());
    EXPECT_NEAR(mv.time, profile.duration(), 1e-12);
    ASSERT_FALSE(mv.trajectory.empty());
    for (const auto& p : mv.trajectory) EXPECT_LE((p.q - profile.position(p.t)).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Every task's robot joints start and end at rest (within the acceleration limit over the first step).
  for (const auto& t : r.plan.sequence) {
    const auto acc = sq::sample_accelerations(t.trajectory);
    for (int j = 0; j < 6; ++j) {
      EXPECT_LE(std::abs(acc(j, 0)), sys.limits().max_acceleration[j] * (1 + 1e-6)) << t.contour;
      EXPECT_LE(std::abs(acc(j, acc.cols() - 1)), sys.limits().max_acceleration[j] * (1 + 1e-6)) << t.contour;
    }
  }
  // Its program on a 4 ms and a 12 ms cycle keeps the acceleration limits at every cycle, where the laser
  // switches too (the robot joints' splines clamped at rest at the tasks' ends, as the moves are).
  for (const double cycle : {0.004, 0.012}) {
    sq::ProgramOptions po;
    po.cycle = cycle;
    const auto program = sq::make_program(r.plan, s.cell, s.w.contours, po);
    const auto pr = sq::check_program(program.program, s.w.contours, s.cell);
    EXPECT_TRUE(pr.ok()) << "cycle " << cycle << ": " << pr.summary();
    EXPECT_TRUE(pr.accelerations_checked);
    EXPECT_LE(pr.max_acceleration_ratio, 1.0) << "cycle " << cycle;
    EXPECT_GT(pr.max_acceleration_ratio, 0.05) << "cycle " << cycle;
  }
  // What the speed-only figure hid: the same part without accelerations has far shorter moves.
  auto speed_only = s.cell;
  speed_only.robot.limits->max_acceleration.clear();
  speed_only.scanner.limits.max_acceleration.clear();
  const sq::PlanResult fast = CellPlanning(speed_only, s.w.contours, small()).plan();
  ASSERT_TRUE(fast.ok()) << fast.message;
  EXPECT_EQ(fast.plan.metrics.objective_metric, "per-joint time");
  EXPECT_LT(2 * fast.plan.metrics.intertask_time, r.plan.metrics.intertask_time);
  EXPECT_FALSE(sq::check_plan(fast.plan, s.w.contours, s.cell).ok());  // too fast for the accelerations
}

TEST(MotionPlan, ThePerJointObjectiveIsAnOptionAndTheTimesStayPhysical) {
  const Sheet s;
  laserseq::planning::CellPlanningOptions checks;
  checks.timing = laserseq::cost::MoveTiming::kSpeed;
  const sq::PlanResult r = CellPlanning(s.cell, s.w.contours, small(), checks).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.plan.metrics.objective_metric, "per-joint time");
  EXPECT_LT(r.plan.metrics.objective, r.plan.metrics.intertask_time);
  EXPECT_TRUE(sq::check_plan(r.plan, s.w.contours, s.cell).ok());
}

TEST(MotionPlan, EntryAndExitSetsShareRobotPosesWithAccelerations) {
  // Step 2 on its own: with acceleration limits the last half of each end's set is the other end's first
  // half with the robot joints kept (the scanner solved for this end); the first halves are the sampled
  // ones, as without sharing.
  const Sheet s;
  const auto sys = laserseq::io::make_system(s.cell);
  const auto world = laserseq::io::contours_in_world(s.cell, s.w.contours);
  laserseq::gtsp::SolverOptions so;
  so.stall_limit = 5;
  const auto entries = sq::choose_entry_points(world, 12, 0.5, so);
  const auto processed = sq::process_contours(world, entries, 0.001);
  auto options = small();
  options.samples_per_point = 10;
  const laserseq::sampling::FilterChain<> none;
  const auto shared = sq::sample_configurations<laserseq::sampling::HaltonSampler>(
      sys, none, world, processed, options, sq::middle_posture(sys));
  options.shared_poses = sq::SharedPoses::kNever;
  const auto apart = sq::sample_configurations<laserseq::sampling::HaltonSampler>(
      sys, none, world, processed, options, sq::middle_posture(sys));
  std::size_t twins = 0, slots = 0;
  for (std::size_t c = 0; c < world.size(); ++c) {
    const auto& a = shared.a[c];
    const auto& b = shared.b[c];
    ASSERT_EQ(a.size(), apart.a[c].size());
    ASSERT_EQ(b.size(), apart.b[c].size());
    const std::size_t h = std::min(a.size(), b.size()) / 2;
    const bool closed = world[c].closed();
    const laserseq::Vec3 pa = processed.forward[c].point(0);
    const laserseq::Vec3 pb = closed ? pa : processed.forward[c].point(processed.forward[c].size() - 1);
    for (std::size_t i = 0; i < a.size() - h; ++i) EXPECT_EQ(a[i], apart.a[c][i]);
    for (std::size_t i = 0; i < b.size() - h; ++i) EXPECT_EQ(b[i], apart.b[c][i]);
    for (std::size_t i = 0; i < h; ++i) {
      slots += 2;
      const auto& ta = a[a.size() - h + i];  // b[i]'s twin at end A, or the sample left there
      const auto& tb = b[b.size() - h + i];  // a[i]'s twin at end B
      if (ta != apart.a[c][a.size() - h + i]) {
        ++twins;
        EXPECT_EQ(ta.head<6>(), b[i].head<6>());
        EXPECT_LT((sys.forward(ta).translation() - pa).norm(), 1e-9);
      }
      if (tb != apart.b[c][b.size() - h + i]) {
        ++twins;
        EXPECT_EQ(tb.head<6>(), a[i].head<6>());
        EXPECT_LT((sys.forward(tb).translation() - pb).norm(), 1e-9);
      }
      if (closed) {  // one point: every twin is valid, and is the configuration itself (the scanner solved again)
        EXPECT_LT((ta - b[i]).norm(), 1e-12);
        EXPECT_LT((tb - a[i]).norm(), 1e-12);
      }
    }
  }
  EXPECT_GT(slots, 0u);
  EXPECT_GT(twins, slots / 2);
}

// Step 2 at a corner: a closed contour entered at a vertex where its direction turns is processed from there
// along its first segment and comes back along its last. Every entry and exit configuration holds the
// incidence limits in the frames the checker uses just after and just before the vertex, not only in the
// vertex's own (whose cutting direction is the bisector): else the trajectory samples on either side of it
// leave the limits (at a 90° corner by up to 0.4°, seen on plateaus38), in every pair with that entry.
TEST(MotionPlan, ClosedContoursEnteredAtACornerHoldTheIncidenceOnBothSegments) {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  w.name = "plateaus38";
  const auto cell = laserseq::io::example_cell(w);
  const auto sys = laserseq::io::make_system(cell);
  const auto world = laserseq::io::contours_in_world(cell, w.contours);
  sq::EntryPoints entries;
  for (std::size_t c = 0; c < world.size(); ++c) {
    entries.sigma.push_back(world[c].closed() ? world[c].sigma(1) : 0.0);  // a vertex
    entries.order.push_back(c);
  }
  const auto processed = sq::process_contours(world, entries, 0.001);
  auto options = small();
  options.samples_per_point = 10;
  const laserseq::sampling::FilterChain<> none;
  const auto sets = sq::sample_configurations<laserseq::sampling::UniformSampler>(sys, none, world, processed, options,
                                                                                  sq::middle_posture(sys));
  std::size_t corners = 0, checked = 0;
  for (std::size_t c = 0; c < world.size(); ++c) {
    if (!world[c].closed()) continue;
    const laserseq::geometry::Contour& k = processed.forward[c];
    const laserseq::Vec3 first = (k.point(1) - k.point(0)).normalized();
    const laserseq::Vec3 last = (k.point(0) - k.point(k.size() - 1)).normalized();
    if (first.dot(last) > std::cos(10.0 * std::numbers::pi / 180)) continue;  // no corner at the entry
    ++corners;
    const auto limits = laserseq::sampling::RedundancyLimits::from(k.process(), sys.scanner().limits());
    const double just = 1e-5 / k.length();  // 10 µm along the contour
    for (const auto* set : {&sets.a[c], &sets.b[c]})
      for (const auto& q : *set)
        for (const double sigma : {just, 1 - just}) {
          const laserseq::kinematics::Incidence a = sys.incidence(q, k.frame_at(sigma));
          EXPECT_TRUE(limits.admits_incidence(a.travel, a.work, 1e-9))
              << k.id() << " at σ = " << sigma << ": travel " << a.travel * 180 / std::numbers::pi << "°, work "
              << a.work * 180 / std::numbers::pi << "°";
          ++checked;
        }
  }
  EXPECT_GE(corners, 6u);  // the squares and rectangles of plateaus38
  EXPECT_GT(checked, 20 * corners);
}

TEST(MotionPlan, AContourTooFastForTheAccelerationsIsNamedAndTheRestPlanned) {
  Sheet s;
  s.w.contours.erase(s.w.contours.begin() + 3, s.w.contours.end());  // three of the sheet's contours, and the dash
  // A 0.5 m cut at 2 m/s: 0.25 s. Longer than the scanner's field, so that the robot must move (a short one
  // is processed with the robot held still: its entry and exit sets share robot poses); its speeds let it go
  // from many a configuration at one end to many at the other, but its accelerations (2.3 rad/s² for a2)
  // would let it move about a degree at most in that time.
  auto& c = s.w.contours.front();
  const laserseq::Vec3 a = c.point_at(0.0);
  const laserseq::Vec3 n = c.frame_at(0.0).linear().col(2);
  const laserseq::Vec3 along = c.frame_at(0.0).linear().col(0);
  laserseq::geometry::ProcessData fast = c.process();
  fast.speed = 2.0;
  const laserseq::Vec3 start = a + 0.002 * along.cross(n);
  s.w.contours.push_back(laserseq::geometry::Contour("dash", {start, start + 0.5 * along}, {n},
                                                     laserseq::geometry::Closure::kOpen, fast));
  auto options = small();
  options.skip_unreachable = true;
  const sq::PlanResult r = CellPlanning(s.cell, s.w.contours, options).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.plan.skipped.size(), 1u);
  EXPECT_EQ(r.plan.skipped[0].contour, "dash");
  EXPECT_NE(r.plan.skipped[0].reason.find("cannot be processed at its speed"), std::string::npos)
      << r.plan.skipped[0].reason;
  EXPECT_EQ(r.plan.sequence.size(), s.w.contours.size() - 1);
  EXPECT_TRUE(sq::check_plan(r.plan, s.w.contours, s.cell).ok());
  options.skip_unreachable = false;
  const sq::PlanResult no = CellPlanning(s.cell, s.w.contours, options).plan();
  EXPECT_EQ(no.status, sq::PlanStatus::kUnreachable);
  EXPECT_NE(no.message.find("\"dash\": cannot be processed at its speed"), std::string::npos) << no.message;
  // A 30 mm cut at 0.3 m/s (0.1 s) is planned: the scanner processes it with the robot held still, from an
  // entry to its twin exit.
  laserseq::geometry::ProcessData slower = fast;  // (c may have moved with the push_back)
  slower.speed = 0.3;
  s.w.contours.back() = laserseq::geometry::Contour("dash", {start, start + 0.03 * along}, {n},
                                                    laserseq::geometry::Closure::kOpen, slower);
  // (Without step 4c, which may give it a refined pair with a small robot motion that the checks pass.)
  auto unrefined = options;
  unrefined.refinement.rounds = 0;
  const sq::PlanResult held = CellPlanning(s.cell, s.w.contours, unrefined).plan();
  ASSERT_TRUE(held.ok()) << held.message;
  const auto dash = std::find_if(held.plan.sequence.begin(), held.plan.sequence.end(),
                                 [](const auto& t) { return t.contour == "dash"; });
  ASSERT_NE(dash, held.plan.sequence.end());
  EXPECT_LT((dash->entry - dash->exit).head<6>().cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_TRUE(sq::check_plan(held.plan, s.w.contours, s.cell).ok());
}

TEST(MotionPlan, AContourWhoseSmoothedPathsKeepFailingIsLeftOutAndTheRestPlanned) {
  // The pipe with accelerations: on its curved contours the smoothed robot paths keep leaving the incidence
  // limits or the scanner's range; each such contour is left out after kFailureStrikes failing rounds,
  // named with the smoothing's reason, and the rest is planned and checked — not 32 rounds and no plan.
  const auto w = laserseq::geometry::make_pipe_workpiece();
  const auto cell = laserseq::io::with_default_accelerations(laserseq::io::example_cell(w));
  auto options = small();
  options.skip_unreachable = true;
  const sq::PlanResult r = CellPlanning(cell, w.contours, options).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.verification.rounds, options.verify_rounds);
  ASSERT_FALSE(r.plan.sequence.empty());
  std::size_t struck = 0;
  for (const auto& k : r.plan.skipped)
    if (k.reason.find("cannot be processed at its speed") != std::string::npos &&
        k.reason.find("the smoothed paths of " + std::to_string(sq::kFailureStrikes)) != std::string::npos)
      ++struck;
  EXPECT_GE(struck, 1u);
  EXPECT_EQ(r.plan.sequence.size() + r.plan.skipped.size(), w.contours.size());
  EXPECT_TRUE(sq::check_plan(r.plan, w.contours, cell).ok());
}

TEST(MotionPlan, AContourTheEntryChoiceMovedAndLostThereIsPlannedAtItsFirstPoint) {
  // The pipe with accelerations and step 4b: a contour moved to another entry point whose smoothed paths
  // fail there would be left out; the run without 4b plans it, so that plan is the result (undone).
  const auto w = laserseq::geometry::make_pipe_workpiece();
  const auto cell = laserseq::io::with_default_accelerations(laserseq::io::example_cell(w));
  auto options = small();
  options.skip_unreachable = true;
  const sq::PlanResult plain = CellPlanning(cell, w.contours, options).plan();
  ASSERT_TRUE(plain.ok()) << plain.message;
  options.entry_choice.rounds = 1;
  const sq::PlanResult r = CellPlanning(cell, w.contours, options).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.plan.sequence.size(), plain.plan.sequence.size());
  ASSERT_TRUE(r.entry_choice.undone);  // on this part the moved contour fails there
  EXPECT_GE(r.entry_choice.moved, 1u);
  laserseq::testing::expect_same_plan(r.plan, plain.plan);
  EXPECT_EQ(r.plan.solver.stats.at("entry_choice_undone"), 1.0);
  EXPECT_TRUE(sq::check_plan(r.plan, w.contours, cell).ok());
}

}  // namespace
