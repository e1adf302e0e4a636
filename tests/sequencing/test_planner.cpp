// The planning pipeline end to end on the sheet example (reduced sizes): the plan passes the independent
// checker, every contour appears once, the decoded cost equals the solver's and the intertask times, seeds
// reproduce the plan whatever the thread count, the E-GTSP optimum matches an exact DP on a tiny instance,
// a GTSPLIB export → import round trip gives the same plan, and unreachable contours are reported or skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <laserseq/geometry.hpp>
#include <laserseq/gtsp.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing.hpp>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gtsp/gtsp_oracle.hpp"
#include "sequencing/plan_compare.hpp"
#include "sequencing/sheet_part.hpp"

namespace {

using laserseq::Vec3;
using laserseq::geometry::Contour;
// The template (the tests look inside what prepare found); the compiled facade has a test of its own.
using CellPlanning = laserseq::planning::BasicCellPlanning<>;
using laserseq::sequencing::PlanOptions;
using laserseq::sequencing::PlanResult;
using laserseq::sequencing::PlanStatus;

// Small sizes: a few configurations per point and per layer, a reproducible solver run.
PlanOptions small_options(std::uint64_t seed = 1, unsigned threads = 1) {
  PlanOptions o;
  o.entry_candidates = 12;
  o.samples_per_point = 40;
  o.max_draws_per_point = 20'000;
  o.ladder.samples_per_layer = 30;
  o.ladder.layer_spacing = 0.02;
  o.iteration_limit = 40;
  o.seed = seed;
  o.threads = threads;
  // These tests look inside the prepared E-GTSP (its tour, nodes, export); step 4c, which plans a refined one,
  // has tests of its own (test_refinement.cpp).
  o.refinement.rounds = 0;
  return o;
}

using Sheet = laserseq::testing::SheetPart;
inline const Sheet& sheet() { return laserseq::testing::sheet_part(); }

using laserseq::testing::expect_same_plan;

TEST(Planner, SheetPlanPassesTheCheckerAndIsConsistent) {
  const Sheet& s = sheet();
  CellPlanning planning(s.cell, s.w.contours, small_options());
  const auto prepared = planning.prepare();
  ASSERT_EQ(prepared.status, PlanStatus::kOk) << prepared.message;
  const PlanResult r = planning.solve(prepared);
  ASSERT_TRUE(r.ok()) << r.message;

  // Every contour exactly once.
  std::multiset<std::string> ids;
  for (const auto& t : r.plan.sequence) ids.insert(t.contour);
  ASSERT_EQ(ids.size(), s.w.contours.size());
  for (const auto& c : s.w.contours) EXPECT_EQ(ids.count(c.id()), 1u) << c.id();

  // The independent checker accepts it.
  const auto check = laserseq::sequencing::check_plan(r.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check.ok()) << check.summary();

  // The decoded cost is the solver's, and the sum of the intertask times (the move-time metric; the moves
  // inside a contour and to and from the free node cost 0).
  const auto inst = prepared.instance();
  EXPECT_NEAR(r.tour_cost, laserseq::gtsp::tour_cost(inst, r.tour), 1e-12);
  double inter = 0;
  for (const auto& m : r.plan.intertask) inter += m.time;
  EXPECT_NEAR(r.tour_cost, inter, 1e-9);
  // The objective is the tour's cost under the metric, named; here the metric is the physical time.
  EXPECT_EQ(r.plan.metrics.objective_metric, "per-joint time");
  EXPECT_NEAR(r.plan.metrics.objective, r.tour_cost, 1e-12);
  EXPECT_EQ(r.plan.joints, laserseq::kinematics::reference_joints());
  EXPECT_NEAR(r.plan.metrics.intertask_time, inter, 1e-9);
  EXPECT_LT(r.tour_cost, r.graph.penalty);
  // The penalty's bound (the metric is monotone: the metric across the per-joint bounds) is at least the
  // largest allowed exit → entry metric, found here over every pair.
  {
    const auto& g = *prepared.graph;
    double worst = 0;
    for (int x = 0; x < g.node_count(); ++x) {
      if (g.role[static_cast<std::size_t>(x)] != laserseq::sequencing::NodeRole::kExit) continue;
      for (int e = 0; e < g.node_count(); ++e)
        if (g.role[static_cast<std::size_t>(e)] == laserseq::sequencing::NodeRole::kEntry &&
            g.contour[static_cast<std::size_t>(e)] != g.contour[static_cast<std::size_t>(x)])
          worst = std::max(worst, g.cost(x, e));
    }
    EXPECT_GT(worst, 0);
    EXPECT_GE(g.max_metric, worst);
    EXPECT_DOUBLE_EQ(g.penalty, static_cast<double>(s.w.contours.size() + 1) * g.max_metric + 1.0);
  }
  EXPECT_EQ(r.graph.nodes, static_cast<std::size_t>(inst.node_count()));
  // Nodes: 2K per closed contour, 4K per open one (fewer where a point has fewer valid configurations), +1.
  std::size_t expect_nodes = 1;
  for (const auto& c : r.contours) expect_nodes += c.closed ? c.configs_a + c.configs_b : 2 * (c.configs_a + c.configs_b);
  EXPECT_EQ(r.graph.nodes, expect_nodes);
  EXPECT_EQ(r.graph.clusters, 2 * s.w.contours.size() + 1);

  // Metrics add up.
  const auto& m = r.plan.metrics;
  EXPECT_NEAR(m.cycle_time, m.process_time + m.intertask_time, 1e-12);
  EXPECT_GT(m.process_time, 0);
  EXPECT_GE(m.flange_travel, m.intertask_flange_travel);
  EXPECT_GE(m.reconfiguration_time, m.intertask_time);
  double length = 0;
  for (const auto& c : s.w.contours) length += c.length();
  // The trajectories follow the contours resampled at 1 mm: the same length within a fraction of a mm.
  EXPECT_NEAR(m.process_time, length / s.w.contours.front().process().speed, 1e-4 * m.process_time);

  // Through the file: what is written reads back and still passes.
  const auto file = std::filesystem::temp_directory_path() / "laserseq_test_planner_plan.json";
  laserseq::io::write_plan(file, r.plan);
  const auto back = laserseq::io::read_plan(file);
  std::filesystem::remove(file);
  EXPECT_TRUE(laserseq::sequencing::check_plan(back, s.w.contours, s.cell).ok());

  // The picture draws every task.
  const std::string svg = laserseq::sequencing::plan_svg(planning.system(), r.plan, planning.world_contours());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find(">" + std::to_string(r.plan.sequence.size()) + "<"), std::string::npos);
}

// The intertask moves are checked for collision: a plate put where the head passes halfway through the move
// whose head goes farthest from its ends, in a plan of every third plateaus38 contour, makes that plan
// collide (shown with the move check off), and with the check on the plan avoids it: no move collides,
// sampled 4× finer than the planner's check.
TEST(Planner, IntertaskMovesAvoidAnObstacleOnTheirPath) {
  namespace col = laserseq::collision;
  using Q = Eigen::Matrix<double, 9, 1>;
  // The reference workpiece (longer moves than the sheet's), at reduced sizes.
  struct {
    laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
    laserseq::io::CellDescription cell;
  } s;
  s.w.name = "plateaus38";
  s.cell = laserseq::io::example_cell(s.w);
  {  // every third contour: moves as long as the whole part's, a third of the work (a sixth under the
     // sanitizers, where every step is 25–45× slower)
#ifdef LASERSEQ_SANITIZED
    constexpr std::size_t kEvery = 6;
#else
    constexpr std::size_t kEvery = 3;
#endif
    std::vector<Contour> every;
    for (std::size_t k = 0; k < s.w.contours.size(); k += kEvery) every.push_back(s.w.contours[k]);
    s.w.contours = std::move(every);
  }
  const PlanResult r0 = CellPlanning(s.cell, s.w.contours, small_options()).plan();
  ASSERT_TRUE(r0.ok()) << r0.message;
  // The move whose head passes farthest from both of its ends, halfway.
  const col::World w0 = col::make_world(s.cell, ".", {});
  auto head = [&](const Q& q) -> laserseq::Vec3 { return w0.body_poses(q)[static_cast<std::size_t>(w0.head_body())].translation(); };
  std::size_t longest = 0;
  double away = 0;
  for (std::size_t k = 0; k + 1 < r0.plan.sequence.size(); ++k) {
    const Q a = r0.plan.sequence[k].exit, b = r0.plan.sequence[k + 1].entry;
    const laserseq::Vec3 h = head(Q(0.5 * (a + b)));
    const double d = std::min((h - head(a)).norm(), (h - head(b)).norm());
    if (d > away) {
      away = d;
      longest = k;
    }
  }
  ASSERT_GT(away, 0.14);
  const Q qa = r0.plan.sequence[longest].exit, qb = r0.plan.sequence[longest + 1].entry;
  const Q mid = 0.5 * (qa + qb);
  laserseq::io::CellDescription cell = s.cell;
  // A thin plate across the head's path there (4 mm thick along the path, 12 cm square).
  const laserseq::Vec3 along = (head(Q(mid + 0.01 * (qb - qa))) - head(Q(mid - 0.01 * (qb - qa)))).normalized();
  laserseq::io::CollisionObject plate;
  plate.name = "plate";
  plate.shape = laserseq::io::CollisionObject::Shape::kBox;
  plate.size = laserseq::Vec3(0.004, 0.12, 0.12);
  plate.pose = laserseq::Pose::Identity();
  plate.pose.linear() = Eigen::Quaterniond::FromTwoVectors(laserseq::Vec3::UnitX(), along).toRotationMatrix();
  plate.pose.translation() = head(mid);
  cell.obstacles.push_back(plate);
  const col::CollisionChecker free_of(col::make_world(cell, ".", {}));
  ASSERT_FALSE(free_of(mid));
  auto colliding_moves = [&](const PlanResult& r) {
    std::size_t n = 0;
    for (std::size_t k = 0; k + 1 < r.plan.sequence.size(); ++k) {
      const Q a = r.plan.sequence[k].exit, b = r.plan.sequence[k + 1].entry;
      const auto steps = static_cast<int>(std::ceil((b.head<6>() - a.head<6>()).cwiseAbs().maxCoeff() / 0.0025));
      for (int i = 1; i < steps; ++i)
        if (!free_of(Q(a + (static_cast<double>(i) / steps) * (b - a)))) {
          ++n;
          break;
        }
    }
    return n;
  };
  // Collision while processing too: the processing trajectories near the plate must avoid it in the ladder
  // (their verification alone removes one pair per round), so that only the moves are left to check.
  laserseq::planning::CellPlanningOptions checked;
  checked.collision_while_processing = true;
  laserseq::planning::CellPlanningOptions unchecked = checked;
  unchecked.check_moves = false;
  PlanOptions o = small_options();
  o.skip_unreachable = true;  // the plate shades part of a contour at these small sizes
  const PlanResult blind = CellPlanning(cell, s.w.contours, o, unchecked).plan();
  ASSERT_TRUE(blind.ok()) << to_string(blind.status) << ": " << blind.message;
  EXPECT_GE(colliding_moves(blind), 1u);
  const PlanResult r = CellPlanning(cell, s.w.contours, o, checked).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(colliding_moves(r), 0u);
  EXPECT_GE(r.verification.moves_forbidden, 1u);
  const auto report = laserseq::sequencing::check_plan(r.plan, s.w.contours, cell);
  EXPECT_TRUE(report.ok()) << report.summary();
  laserseq::planning::CellPlanningOptions bad;
  bad.move_step = 0;
  EXPECT_THROW(CellPlanning(cell, s.w.contours, small_options(), bad), laserseq::Error);
}

TEST(Planner, SameSeedSamePlanWhateverTheThreadCount) {
  const Sheet& s = sheet();
  const PlanResult a = CellPlanning(s.cell, s.w.contours, small_options(5, 1)).plan();
  const PlanResult b = CellPlanning(s.cell, s.w.contours, small_options(5, 2)).plan();
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
  expect_same_plan(a.plan, b.plan);
  EXPECT_EQ(a.tour, b.tour);
  const PlanResult c = CellPlanning(s.cell, s.w.contours, small_options(6, 2)).plan();
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a.plan.sequence.front().entry, c.plan.sequence.front().entry);  // another seed, other samples
}

// The built-in stratified sampler through the whole pipeline (the pipeline makes its samplers from a seed
// alone: StratifiedGrid fixes the grid): a checked plan, other draws than the uniform sampler's, the same plan
// on two threads.
TEST(Planner, TheStratifiedSamplerPlansThroughThePipeline) {
  const Sheet& s = sheet();
  using Stratified =
      laserseq::planning::BasicCellPlanning<laserseq::cost::MoveTime<9>, laserseq::sampling::StratifiedGrid<6>>;
  const PlanResult a = Stratified(s.cell, s.w.contours, small_options(5, 1)).plan();
  ASSERT_TRUE(a.ok()) << a.message;
  const auto check = laserseq::sequencing::check_plan(a.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check.ok()) << check.summary();
  const PlanResult b = Stratified(s.cell, s.w.contours, small_options(5, 2)).plan();
  ASSERT_TRUE(b.ok()) << b.message;
  expect_same_plan(a.plan, b.plan);
  const PlanResult u = CellPlanning(s.cell, s.w.contours, small_options(5, 1)).plan();
  ASSERT_TRUE(u.ok()) << u.message;
  EXPECT_NE(a.plan.sequence.front().entry, u.plan.sequence.front().entry);
}

TEST(Planner, SolverFindsTheExactOptimumOfATinyTransform) {
  // Three contours (two closed, one open) with 3 configurations per point: 25 nodes in 7 clusters, small
  // enough for the exact dynamic programme.
  const Sheet& s = sheet();
  std::vector<Contour> three;
  for (const auto& c : s.w.contours)
    if (three.size() < 3 && ((c.closed() && three.size() < 2) || (!c.closed() && three.size() == 2))) three.push_back(c);
  ASSERT_EQ(three.size(), 3u);
  // With so few configurations a contour may have no reachable pair for a seed: take the first seed whose
  // three contours all have one (there is one among the first ten).
  int tried = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    PlanOptions o = small_options(seed);
    o.samples_per_point = 3;
    o.iteration_limit = 100;
    CellPlanning planning(s.cell, three, o);
    const auto prepared = planning.prepare();
    if (prepared.status != PlanStatus::kOk) continue;
    ++tried;
    const auto inst = prepared.instance();
    ASSERT_LE(inst.node_count(), 25);
    const PlanResult r = planning.solve(prepared);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.tour_cost, laserseq::gtsp::testing::exact_optimum(inst), 1e-9) << "seed " << seed;
    if (tried == 3) break;
  }
  EXPECT_GE(tried, 1);
}

TEST(Planner, GtsplibExportImportRoundTripGivesTheSamePlan) {
  const Sheet& s = sheet();
  CellPlanning planning(s.cell, s.w.contours, small_options(3));
  const auto prepared = planning.prepare();
  const PlanResult r = planning.solve(prepared);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto inst = prepared.instance();
  const auto dir = std::filesystem::temp_directory_path();
  const auto gtsp_file = dir / "laserseq_test_planner.gtsp", tour_file = dir / "laserseq_test_planner.tour";
  laserseq::gtsp::GtsplibWriteOptions wo;
  wo.scale = laserseq::gtsp::gtsplib_scale_to_fit(inst);
  laserseq::gtsp::write_gtsplib(gtsp_file, inst, wo);
  // The file is the same instance, scaled to integers.
  const auto read = laserseq::gtsp::read_gtsplib(gtsp_file);
  ASSERT_EQ(read.node_count(), inst.node_count());
  ASSERT_EQ(read.cluster_count(), inst.cluster_count());
  EXPECT_FALSE(read.symmetric());
  for (int i = 0; i < inst.node_count(); i += 7)
    for (int j = 0; j < inst.node_count(); j += 5)
      if (i != j) {
        EXPECT_NEAR(read.cost(i, j), static_cast<double>(std::llround(inst.cost(i, j) * wo.scale)), 0.5) << i << " " << j;
      }
  // The solver's tour through a TOUR file decodes to the same plan.
  laserseq::gtsp::write_tour(tour_file, r.tour, "test", r.tour_cost);
  const PlanResult back = planning.decode(prepared, laserseq::gtsp::read_tour(tour_file));
  std::filesystem::remove(gtsp_file);
  std::filesystem::remove(tour_file);
  ASSERT_TRUE(back.ok()) << back.message;
  expect_same_plan(r.plan, back.plan);
  EXPECT_EQ(back.tour_cost, r.tour_cost);
}

// An imported tour is held to the checks of a solved one, and a run's E-GTSP has an identity that tells a
// tour of another run apart.
TEST(Planner, ImportedTourIsVerifiedAndTheInstanceHasAnIdentity) {
  const Sheet& s = sheet();
  const auto sys = laserseq::io::make_system(s.cell);
  const auto world = laserseq::io::contours_in_world(s.cell, s.w.contours);
  const laserseq::cost::PerJointTime<9> metric(sys.limits());
  const laserseq::sequencing::Planner a(sys, small_options(3), metric);
  const auto pa = a.prepare(world);
  const PlanResult ra = a.solve(pa);
  ASSERT_TRUE(ra.ok()) << ra.message;
  EXPECT_EQ(pa.identity.rfind("fnv1a64:", 0), 0u) << pa.identity;
  EXPECT_EQ(pa.identity.size(), 8u + 16u);
  EXPECT_EQ(a.prepare(world).identity, pa.identity);  // deterministic
  const laserseq::sequencing::Planner other(sys, small_options(4), metric);
  EXPECT_NE(other.prepare(world).identity, pa.identity);  // another seed: another instance
  // The same tour decodes to the same plan; a planner whose move check rejects every move refuses it.
  const PlanResult back = a.decode(pa, ra.tour);
  ASSERT_TRUE(back.ok()) << back.message;
  expect_same_plan(ra.plan, back.plan);
  laserseq::sequencing::Planner strict(sys, small_options(3), metric);
  strict.set_move_check([](const Eigen::VectorXd&, const Eigen::VectorXd&) { return std::string("rejected by the test"); });
  const auto ps = strict.prepare(world);
  EXPECT_EQ(ps.identity, pa.identity);  // the move check is not part of the instance
  const PlanResult refused = strict.decode(ps, ra.tour);
  EXPECT_EQ(refused.status, PlanStatus::kInfeasible);
  EXPECT_NE(refused.message.find("rejected by the test"), std::string::npos) << refused.message;
  EXPECT_TRUE(refused.plan.sequence.empty());
}

TEST(Planner, ForbiddenTourIsInfeasibleAndNamed) {
  const Sheet& s = sheet();
  CellPlanning planning(s.cell, s.w.contours, small_options(4));
  const auto prepared = planning.prepare();
  ASSERT_EQ(prepared.status, PlanStatus::kOk);
  const auto& g = *prepared.graph;
  // Visit every entry cluster first, then every exit cluster: entry → other entry is forbidden.
  std::vector<int> tour;
  const std::size_t m = s.w.contours.size();
  for (std::size_t c = 0; c < m; ++c) tour.push_back(g.clusters[2 * c].front());
  for (std::size_t c = 0; c < m; ++c) tour.push_back(g.clusters[2 * c + 1].front());
  tour.push_back(g.clusters.back().front());
  const PlanResult r = planning.decode(prepared, tour);
  EXPECT_EQ(r.status, PlanStatus::kInfeasible);
  EXPECT_NE(r.message.find("forbidden"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(s.w.contours[0].id()), std::string::npos) << r.message;
  // Not a tour at all: an error.
  tour.pop_back();
  EXPECT_THROW((void)planning.decode(prepared, tour), laserseq::Error);
}

TEST(Planner, UnreachableContourIsNamedOrSkipped) {
  // Move one contour 3 m away from the robot: no configuration reaches it.
  const Sheet& s = sheet();
  std::vector<Contour> cs = s.w.contours;
  laserseq::Pose far = laserseq::Pose::Identity();
  far.translation() = Vec3(0, 0, 3.0);
  cs[1] = cs[1].transformed(far);
  const std::string lost = cs[1].id();
  PlanOptions o = small_options();
  o.max_draws_per_point = 2000;
  const PlanResult r = CellPlanning(s.cell, cs, o).plan();
  EXPECT_EQ(r.status, PlanStatus::kUnreachable);
  EXPECT_NE(r.message.find("\"" + lost + "\""), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("no valid configuration"), std::string::npos) << r.message;

  o.skip_unreachable = true;
  const PlanResult k = CellPlanning(s.cell, cs, o).plan();
  ASSERT_TRUE(k.ok()) << k.message;
  ASSERT_EQ(k.plan.skipped.size(), 1u);
  EXPECT_EQ(k.plan.skipped[0].contour, lost);
  EXPECT_EQ(k.plan.sequence.size(), cs.size() - 1);
  EXPECT_TRUE(laserseq::sequencing::check_plan(k.plan, cs, s.cell).ok());
}

TEST(Planner, InvalidInputIsAnError) {
  const Sheet& s = sheet();
  PlanOptions o = small_options();
  o.samples_per_point = 0;
  EXPECT_THROW(CellPlanning(s.cell, s.w.contours, o), laserseq::Error);
  CellPlanning planning(s.cell, {}, small_options());
  EXPECT_THROW((void)planning.prepare(), laserseq::Error);
  std::vector<Contour> twice{s.w.contours[0], s.w.contours[0]};
  EXPECT_THROW((void)CellPlanning(s.cell, twice, small_options()).prepare(), laserseq::Error);
}

}  // namespace
