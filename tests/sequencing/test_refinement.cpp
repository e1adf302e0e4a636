// Step 4c, the refinement of a tour's configurations (sequencing/refinement.hpp): every configuration it
// returns puts the focus on its contour's point inside every limit (the oracle: forward kinematics and the
// incidence recomputed), the refined pairs cost less than the tour's, the result does not depend on the
// thread count; through the pipeline the refined plan passes the independent checker, costs no more than
// the plan without refinement, and reproduces for any thread count; bad options are named.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing.hpp>
#include <laserseq/sequencing/refinement.hpp>
#include <string>
#include <vector>

#include "sequencing/plan_compare.hpp"
#include "sequencing/sheet_part.hpp"

namespace {

namespace ls = laserseq::sequencing;
using CellPlanning = laserseq::planning::BasicCellPlanning<>;

// Small sizes, `rounds` of refinement.
ls::PlanOptions small_options(std::size_t rounds, unsigned threads = 1) {
  ls::PlanOptions o = laserseq::testing::small_sheet_options(threads);
  o.refinement.rounds = rounds;
  return o;
}

using Sheet = laserseq::testing::SheetPart;
inline const Sheet& sheet() { return laserseq::testing::sheet_part(); }

TEST(Refinement, ConfigurationsKeepTheFocusOnTheirPointWithinTheLimits) {
  const Sheet& s = sheet();
  // The tour of the prepared E-GTSP (no refinement in the pipeline), whose moves are refined below.
  CellPlanning planning(s.cell, s.w.contours, small_options(0));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status, ls::PlanStatus::kOk) << p.message;
  const ls::PlanResult r = planning.solve(p);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& sys = planning.system();
  const laserseq::sampling::FilterChain<> accept_all;
  ls::RefinementOptions o;
  o.rounds = 1;
  const auto tour_only = ls::refine_moves(sys, accept_all, p.input, p.processed, *p.graph, r.tour, o, 1);
  // With a window, the adjacencies near the tour too: more configurations, the tour's own moves as before.
  o.window = 2;
  const auto more = ls::refine_moves(sys, accept_all, p.input, p.processed, *p.graph, r.tour, o, 1);
  ASSERT_EQ(more.moves, s.w.contours.size() - 1);
  EXPECT_GT(more.shortened, 0u);
  EXPECT_GT(more.added(), tour_only.added());
  EXPECT_EQ(more.moves, tour_only.moves);
  EXPECT_EQ(more.shortened, tour_only.shortened);
  EXPECT_EQ(more.after, tour_only.after);
  EXPECT_LT(more.after, more.before);
  EXPECT_NEAR(more.before, r.tour_cost, 1e-9);  // every move of the tour, as the tour has them
  for (std::size_t c = 0; c < p.input.size(); ++c) {  // per contour at least what the tour's moves gave
    ASSERT_GE(more.a[c].size(), tour_only.a[c].size());
    ASSERT_GE(more.b[c].size(), tour_only.b[c].size());
  }

  const auto& jl = sys.limits();
  for (std::size_t c = 0; c < p.input.size(); ++c) {
    for (const auto* set : {&more.a[c], &more.b[c]}) {
      const bool at_a = set == &more.a[c];
      const bool closed = p.input[c].closed();
      const auto& k = closed || at_a ? p.processed.forward[c] : p.processed.backward[c];
      const auto limits = laserseq::sampling::RedundancyLimits::from(k.process(), sys.scanner().limits());
      std::vector<laserseq::Pose> frames{k.frame(0)};
      if (closed) {
        frames.push_back(k.side_frame(0, true));
        frames.push_back(k.side_frame(0, false));
      }
      for (const auto& q : *set) {
        EXPECT_LT((sys.forward(q).translation() - k.frame(0).translation()).norm(), 1e-8) << "contour " << c;
        for (int j = 0; j < q.size(); ++j) {
          EXPECT_GE(q[j], jl.lower[j]);
          EXPECT_LE(q[j], jl.upper[j]);
        }
        for (const auto& f : frames) {
          const auto a = sys.incidence(q, f);
          EXPECT_TRUE(limits.admits_incidence(a.travel, a.work, 1e-9)) << "contour " << c;
          EXPECT_TRUE(limits.admits_rotation(a.rotation, 1e-9)) << "contour " << c;
        }
      }
    }
  }

  // The same on two threads.
  const auto two = ls::refine_moves(sys, accept_all, p.input, p.processed, *p.graph, r.tour, o, 2);
  ASSERT_EQ(two.added(), more.added());
  EXPECT_EQ(two.after, more.after);
  for (std::size_t c = 0; c < p.input.size(); ++c) {
    ASSERT_EQ(two.a[c].size(), more.a[c].size());
    for (std::size_t i = 0; i < two.a[c].size(); ++i) EXPECT_EQ(two.a[c][i], more.a[c][i]);
  }

  // A filter that rejects everything: nothing comes out, though the moves could be shortened.
  auto never = [](const auto&) { return false; };
  const auto none = ls::refine_moves(sys, never, p.input, p.processed, *p.graph, r.tour, o, 1);
  EXPECT_EQ(none.added(), 0u);
}

// With acceleration limits every refined configuration can be reached, rest to rest, from its task's other
// end in the tour within the task's processing time at kPairPaceShare of the accelerations.
TEST(Refinement, WithAccelerationsTheTasksStayPaced) {
  const Sheet& s = sheet();
  const auto cell = laserseq::io::with_default_accelerations(s.cell);
  CellPlanning planning(cell, s.w.contours, small_options(0));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status, ls::PlanStatus::kOk) << p.message;
  const ls::PlanResult r = planning.solve(p);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& sys = planning.system();
  const auto& jl = sys.limits();
  ASSERT_TRUE(jl.has_acceleration());
  const laserseq::sampling::FilterChain<> accept_all;
  ls::RefinementOptions o;
  o.rounds = 1;
  const auto more = ls::refine_moves(sys, accept_all, p.input, p.processed, *p.graph, r.tour, o, 2);
  EXPECT_GT(more.added(), 0u);
  const auto& g = *p.graph;
  std::size_t checked = 0;
  for (std::size_t k = 1; k + 1 < r.tour.size(); k += 2) {
    const auto e = static_cast<std::size_t>(r.tour[k]), x = static_cast<std::size_t>(r.tour[k + 1]);
    const auto c = static_cast<std::size_t>(g.contour[e]);
    if (!p.input[c].closed()) continue;  // an open end's set serves both directions: its partner is ambiguous
    const auto& k0 = p.processed.forward[c];
    const double duration = k0.length() / k0.process().speed;
    auto paced = [&](const Eigen::Matrix<double, 9, 1>& a, const Eigen::Matrix<double, 9, 1>& b) {
      double tv = 0, ta = 0;
      for (int j = 0; j < 6; ++j) {
        const double d = std::abs(a[j] - b[j]);
        tv = std::max(tv, d / jl.max_velocity[j]);
        ta = std::max(ta, d / (ls::kPairPaceShare * jl.max_acceleration[j]));
      }
      return laserseq::cost::synchronized_move_time(tv, ta) <= duration * (1 + 1e-12);
    };
    for (const auto& q : more.b[c]) {  // refined exits: from the tour's entry
      EXPECT_TRUE(paced(g.q[e], q)) << "exit of contour " << c;
      ++checked;
    }
    for (const auto& q : more.a[c]) {  // refined entries: to the tour's exit
      EXPECT_TRUE(paced(q, g.q[x])) << "entry of contour " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0u);
}

TEST(Refinement, PipelinePlanIsCheckedNoWorseAndReproducible) {
  const Sheet& s = sheet();
  const ls::PlanResult base = CellPlanning(s.cell, s.w.contours, small_options(0)).plan();
  ASSERT_TRUE(base.ok()) << base.message;
  EXPECT_EQ(base.refinement.rounds, 0u);

  const auto o = small_options(2);
  const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.refinement.rounds, 1u);
  EXPECT_LE(r.refinement.kept, r.refinement.rounds);
  EXPECT_LE(r.tour_cost, base.tour_cost + 1e-12);
  // Its first search is the plain run's (the same instance, seed and budget).
  if (base.verification.rounds == 1) {
    EXPECT_NEAR(r.refinement.before, base.tour_cost, 1e-12);
  }
  if (r.refinement.kept > 0) {
    EXPECT_LT(r.refinement.after, r.refinement.before);
    EXPECT_GT(r.refinement.configurations, 0u);
    // The plan uses the refined instance: more nodes than the prepared one.
    EXPECT_GT(r.graph.nodes, base.graph.nodes);
  }
  const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check.ok()) << check.summary();
  // The bound is the refined instance's, below its tour.
  ASSERT_TRUE(r.bound.computed());
  EXPECT_LE(r.bound.value, r.tour_cost + 1e-9);

  // Two threads: the same plan.
  auto o2 = o;
  o2.threads = 2;
  const ls::PlanResult r2 = CellPlanning(s.cell, s.w.contours, o2).plan();
  ASSERT_TRUE(r2.ok()) << r2.message;
  laserseq::testing::expect_same_plan(r.plan, r2.plan);
  EXPECT_EQ(r.refinement.after, r2.refinement.after);
}

// A metric that throws once armed (a shared flag): the graph is built and solved unarmed, then the
// refinement's evaluations (inside NLopt's callback, on the worker threads) throw.
struct ArmedMetric {
  std::shared_ptr<std::atomic<bool>> armed = std::make_shared<std::atomic<bool>>(false);
  laserseq::cost::PerJointTime<9> inner;
  double operator()(const Eigen::Matrix<double, 9, 1>& a, const Eigen::Matrix<double, 9, 1>& b) const {
    if (armed->load()) throw std::runtime_error("the test's metric refuses");
    return inner(a, b);
  }
};

TEST(Refinement, AMetricsExceptionCrossesTheThreads) {
  const Sheet& s = sheet();
  CellPlanning planning(s.cell, s.w.contours, small_options(0));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status, ls::PlanStatus::kOk) << p.message;
  ArmedMetric metric{std::make_shared<std::atomic<bool>>(false),
                     laserseq::cost::PerJointTime<9>(planning.system().limits())};
  const auto g = ls::build_config_graph(metric, p.input, p.planned, p.configurations, p.connectivity, 2);
  ASSERT_TRUE(g);
  ls::ContourSearchOptions co;
  co.limits.stall = 20;
  const auto sol = ls::contour_search(*g, co);
  ASSERT_LT(sol.cost, g->penalty);
  metric.armed->store(true);
  const laserseq::sampling::FilterChain<> accept_all;
  ls::RefinementOptions o;
  o.rounds = 1;
  for (const unsigned threads : {1u, 2u}) {
    try {
      (void)ls::refine_moves(planning.system(), accept_all, p.input, p.processed, *g, sol.tour, o, threads);
      FAIL() << "no exception on " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "the test's metric refuses") << threads << " threads";
    }
  }
}

TEST(Refinement, BadOptionsAreNamed) {
  ls::PlanOptions o;
  o.refinement.window = 65;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("refinement: window"), std::string::npos) << e.what();
  }
  o = {};
  o.refinement.evaluations = 1;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("refinement: evaluations"), std::string::npos) << e.what();
  }
  o = {};
  o.refinement.margin = 0.7;
  EXPECT_THROW(o.validate(), laserseq::Error);
  o = {};
  o.refinement.reach = std::nan("");
  EXPECT_THROW(o.validate(), laserseq::Error);
  o = {};
  o.refinement.rounds = 65;
  EXPECT_THROW(o.validate(), laserseq::Error);
}

}  // namespace
