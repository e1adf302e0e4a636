// Step 4b, the entry points chosen again (sequencing/entry_choice.hpp and Planner::choose_entries): its parts
// against oracles — `local_cost` against every pair by brute force, `tour_neighbours` against the tour's
// own cost, `held_configurations` against forward kinematics and the incidence recomputed, the alternatives'
// σ spread and new in every round — and through the pipeline: the plan passes the independent checker at
// the entry points it chose, costs no more than step 1's points give, and is the same on 1 and 2 threads;
// bad options are named. The joint choice (EntryChoiceOptions::joint): its block-diagonal reachability by
// brute force, its graph builder against the connectivity's, and its plan checked and the same on 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <laserseq/core/random.hpp>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing.hpp>
#include <laserseq/sequencing/entry_choice.hpp>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sequencing/plan_compare.hpp"
#include "sequencing/sheet_part.hpp"

namespace {

namespace ls = laserseq::sequencing;
using CellPlanning = laserseq::planning::BasicCellPlanning<>;
using Q = Eigen::Matrix<double, 9, 1>;

// Small sizes, `rounds` of entry choice and no refinement (its rounds would hide what the choice gives).
ls::PlanOptions small_options(std::size_t rounds, unsigned threads = 1) {
  ls::PlanOptions o = laserseq::testing::small_sheet_options(threads);
  o.entry_choice.rounds = rounds;
  o.entry_choice.alternatives = 4;
  return o;
}

using Sheet = laserseq::testing::SheetPart;
inline const Sheet& sheet() { return laserseq::testing::sheet_part(); }

TEST(EntryChoice, AlternativesAreSpreadAndNewInEveryRound) {
  std::set<long> seen;
  for (std::size_t round = 0; round < 4; ++round) {
    std::vector<double> s;
    for (std::size_t k = 0; k < 3; ++k) {
      const double v = ls::alternative_sigma(0.25, round, 3, k);
      ASSERT_GE(v, 0.0);
      ASSERT_LT(v, 1.0);
      EXPECT_GT(std::abs(v - 0.25), 1e-6);  // never the present point
      EXPECT_TRUE(seen.insert(std::lround(v * 1e9)).second) << "round " << round << " alternative " << k;
      s.push_back(v);
    }
    // Within a round, no two closer than a tenth of the contour (the golden ratio's three-gap property).
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        const double d = std::abs(s[i] - s[j]);
        EXPECT_GT(std::min(d, 1 - d), 0.1);
      }
  }
}

TEST(EntryChoice, LocalCostIsTheBestReachablePairByBruteForce) {
  laserseq::Rng rng(11);
  auto random_q = [&] {
    Q q;
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(-1, 1);
    return q;
  };
  auto metric = [](const Q& a, const Q& b) { return (a - b).cwiseAbs().maxCoeff(); };
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t na = 1 + rng.below(12), nb = 1 + rng.below(12);
    std::vector<Q> a(na), b(nb);
    for (auto& q : a) q = random_q();
    for (auto& q : b) q = random_q();
    std::vector<char> bits(na * nb);
    for (auto& x : bits) x = rng.below(4) == 0 ? 1 : 0;  // sparse: some instances have no pair
    auto reach = [&](std::size_t e, std::size_t x) { return bits[e * nb + x] != 0; };
    std::optional<Q> before, after;
    if (trial % 3 != 1) before = random_q();
    if (trial % 3 != 2) after = random_q();
    double brute = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < na; ++e)
      for (std::size_t x = 0; x < nb; ++x)
        if (reach(e, x))
          brute = std::min(brute, (before ? metric(*before, a[e]) : 0.0) + (after ? metric(b[x], *after) : 0.0));
    const double got = ls::local_cost(metric, std::span<const Q>(a), std::span<const Q>(b), reach, before, after);
    if (std::isinf(brute)) {
      EXPECT_TRUE(std::isinf(got)) << "trial " << trial;
    } else {
      EXPECT_DOUBLE_EQ(got, brute) << "trial " << trial;
    }
  }
}

TEST(EntryChoice, NeighboursAndHeldPosesOfASolvedTour) {
  const Sheet& s = sheet();
  CellPlanning planning(s.cell, s.w.contours, small_options(0));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status, ls::PlanStatus::kOk) << p.message;
  const ls::PlanResult r = planning.solve(p);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& g = *p.graph;
  const std::size_t m = p.input.size();
  const auto nb = ls::tour_neighbours(g, r.tour, m);
  ASSERT_EQ(nb.order.size(), p.planned.size());
  // Every move is counted once as a contour's move in and once as the one before's move out.
  double sum = 0;
  for (std::size_t c = 0; c < m; ++c) sum += nb.cost[c];
  EXPECT_NEAR(sum, 2 * r.tour_cost, 1e-9 * (1 + r.tour_cost));
  EXPECT_FALSE(nb.before[static_cast<std::size_t>(nb.order.front())]);
  EXPECT_FALSE(nb.after[static_cast<std::size_t>(nb.order.back())]);
  for (std::size_t k = 0; k < nb.order.size(); ++k) EXPECT_EQ(nb.position[static_cast<std::size_t>(nb.order[k])], static_cast<int>(k));

  // The neighbours' robot poses held at each closed contour's entry point: the focus on the point, inside
  // every limit and the incidence limits in the three frames, the robot joints as given.
  const auto& sys = planning.system();
  const auto& jl = sys.limits();
  const laserseq::sampling::FilterChain<> accept_all;
  std::size_t held_any = 0;
  for (std::size_t c = 0; c < m; ++c) {
    if (!p.input[c].closed() || nb.position[c] < 0) continue;
    std::vector<Q> robots;
    for (const auto* o : {&nb.before[c], &nb.after[c]})
      if (*o) robots.push_back(**o);
    for (const auto& q : p.configurations.a[c]) robots.push_back(q);  // its own: valid there by construction
    const auto& k = p.processed.forward[c];
    const auto held = ls::held_configurations(sys, accept_all, k, std::span<const Q>(robots));
    EXPECT_GE(held.size(), p.configurations.a[c].size() / 2) << "contour " << c;  // most of its own hold
    const auto limits = laserseq::sampling::RedundancyLimits::from(k.process(), sys.scanner().limits());
    for (const auto& q : held) {
      bool from_given = false;
      for (const auto& r0 : robots) from_given = from_given || q.head<6>() == r0.head<6>();
      EXPECT_TRUE(from_given) << "contour " << c;
      EXPECT_LT((sys.forward(q).translation() - k.frame(0).translation()).norm(), 1e-8) << "contour " << c;
      for (int j = 0; j < 9; ++j) {
        EXPECT_GE(q[j], jl.lower[j]);
        EXPECT_LE(q[j], jl.upper[j]);
      }
      for (const auto& f : {k.frame(0), k.side_frame(0, true), k.side_frame(0, false)}) {
        const auto a = sys.incidence(q, f);
        EXPECT_TRUE(limits.admits_incidence(a.travel, a.work, 1e-9)) << "contour " << c;
        EXPECT_TRUE(limits.admits_rotation(a.rotation, 1e-9)) << "contour " << c;
      }
    }
    held_any += held.size();
    // A filter that rejects everything: nothing is held.
    auto never = [](const auto&) { return false; };
    EXPECT_TRUE(ls::held_configurations(sys, never, k, std::span<const Q>(robots)).empty());
  }
  EXPECT_GT(held_any, 0u);
}

// What every plan of step 4b must be: each closed contour of the plan started at the result's entry point
// (`entry_points.sigma` and `contours[c].entry_sigma`), the plan passing the independent checker from those
// points (the spot on the contour, every limit), its bound below it, and the same plan on two threads (`o`
// on one). Returns how many closed contours the plan has.
std::size_t expect_checked_at_its_points_and_reproducible(const ls::PlanOptions& o, const ls::PlanResult& r) {
  const Sheet& s = sheet();
  std::size_t closed = 0;
  for (const auto& t : r.plan.sequence) {
    std::size_t c = 0;
    while (c < s.w.contours.size() && s.w.contours[c].id() != t.contour) ++c;
    EXPECT_LT(c, s.w.contours.size()) << t.contour;
    if (c >= s.w.contours.size() || !s.w.contours[c].closed()) continue;
    ++closed;
    EXPECT_EQ(t.entry_sigma, r.entry_points.sigma[c]) << t.contour;
    EXPECT_EQ(t.entry_sigma, r.contours[c].entry_sigma) << t.contour;
  }
  const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check.ok()) << check.summary();
  EXPECT_TRUE(r.bound.computed());
  EXPECT_LE(r.bound.value, r.tour_cost + 1e-9);
  auto o2 = o;
  o2.threads = 2;
  const ls::PlanResult r2 = CellPlanning(s.cell, s.w.contours, o2).plan();
  EXPECT_TRUE(r2.ok()) << r2.message;
  laserseq::testing::expect_same_plan(r.plan, r2.plan);
  EXPECT_EQ(r.entry_choice.after, r2.entry_choice.after);
  EXPECT_EQ(r.entry_choice.candidates, r2.entry_choice.candidates);
  return closed;
}

TEST(EntryChoice, PipelinePlanIsCheckedAtItsEntryPointsNoWorseAndReproducible) {
  const Sheet& s = sheet();
  const ls::PlanResult base = CellPlanning(s.cell, s.w.contours, small_options(0)).plan();
  ASSERT_TRUE(base.ok()) << base.message;
  EXPECT_EQ(base.entry_choice.rounds, 0u);

  auto o = small_options(2);
  o.entry_choice.joint = false;  // the greedy choice (the joint one: the test below)
  const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.entry_choice.rounds, 1u);
  EXPECT_LE(r.entry_choice.kept, r.entry_choice.rounds);
  EXPECT_GT(r.entry_choice.tried, 0u);
  EXPECT_EQ(r.entry_choice.candidates, 0u);  // no joint E-GTSP
  EXPECT_LE(r.tour_cost, base.tour_cost + 1e-12);
  if (base.verification.rounds == 1) {
    EXPECT_NEAR(r.entry_choice.before, base.tour_cost, 1e-12);  // its first search is the plain run's
  }
  // Where the choice moved an entry point the plan's differs from step 1's.
  std::size_t moved = 0;
  for (const auto& t : r.plan.sequence)
    for (const auto& b : base.plan.sequence)
      if (b.contour == t.contour && b.entry_sigma != t.entry_sigma) ++moved;
  // On this part (seed 3) a round is kept and moves an entry point: what is checked below is a moved plan.
  ASSERT_GE(r.entry_choice.kept, 1u);
  EXPECT_LT(r.entry_choice.after, r.entry_choice.before);
  EXPECT_GE(r.entry_choice.moved, 1u);
  EXPECT_GE(moved, 1u);  // contours of the plan whose entry point is not step 1's
  EXPECT_LE(moved, r.entry_choice.moved);
  expect_checked_at_its_points_and_reproducible(o, r);

  // With the refinement after it: still checked, and no worse than the choice alone.
  auto o3 = o;
  o3.refinement.rounds = 1;
  const ls::PlanResult r3 = CellPlanning(s.cell, s.w.contours, o3).plan();
  ASSERT_TRUE(r3.ok()) << r3.message;
  EXPECT_LE(r3.tour_cost, r.tour_cost + 1e-12);
  const auto check3 = ls::check_plan(r3.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check3.ok()) << check3.summary();
}

TEST(EntryChoice, BlockDiagonalReachabilityByBruteForce) {
  laserseq::Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<ls::ReachBits> blocks(1 + rng.below(4));
    for (auto& b : blocks) {
      b.entries = rng.below(5);  // an empty block too
      b.exits = 1 + rng.below(5);
      b.bits.resize(b.entries * b.exits);
      for (auto& x : b.bits) x = rng.below(2) ? 1 : 0;
    }
    const ls::ReachBits d = ls::block_diagonal(blocks);
    // Each entry and exit of d by brute force: which block it is in, at which index.
    std::vector<std::pair<std::size_t, std::size_t>> entry, exit;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      for (std::size_t e = 0; e < blocks[k].entries; ++e) entry.emplace_back(k, e);
      for (std::size_t x = 0; x < blocks[k].exits; ++x) exit.emplace_back(k, x);
    }
    ASSERT_EQ(d.entries, entry.size());
    ASSERT_EQ(d.exits, exit.size());
    ASSERT_EQ(d.bits.size(), d.entries * d.exits);
    for (std::size_t e = 0; e < d.entries; ++e)
      for (std::size_t x = 0; x < d.exits; ++x) {
        const bool want = entry[e].first == exit[x].first && blocks[entry[e].first](entry[e].second, exit[x].second);
        EXPECT_EQ(d(e, x), want) << "trial " << trial << " entry " << e << " exit " << x;
      }
  }
}

TEST(EntryChoice, GraphFromReachabilityIsTheConnectivitysGraph) {
  const Sheet& s = sheet();
  CellPlanning planning(s.cell, s.w.contours, small_options(0));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status, ls::PlanStatus::kOk) << p.message;
  const auto& metric = p.graph->metric;
  const auto& conn = p.connectivity;
  const auto g = ls::build_config_graph_from<std::decay_t<decltype(metric)>>(
      metric, std::span<const laserseq::geometry::Contour>(p.input), std::span<const int>(p.planned),
      p.configurations.a, p.configurations.b,
      [&](std::size_t c) {
        return std::pair<ls::ReachBits, ls::ReachBits>{
            ls::reach_bits(conn.forward[c]->matrix()),
            p.input[c].closed() ? ls::ReachBits{} : ls::reach_bits(conn.backward[c]->matrix())};
      },
      1);
  ASSERT_TRUE(g);
  ASSERT_EQ(g->node_count(), p.graph->node_count());
  EXPECT_EQ(g->clusters, p.graph->clusters);
  EXPECT_EQ(g->penalty, p.graph->penalty);
  laserseq::Rng rng(2);
  for (int k = 0; k < 20000; ++k) {
    const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(g->node_count())));
    const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(g->node_count())));
    if (i != j) {
      ASSERT_EQ(g->cost(i, j), p.graph->cost(i, j)) << i << " → " << j;
    }
  }
  // Sets and reachability that do not match are refused, naming the contour.
  const int c0 = p.planned.front();
  try {
    (void)ls::build_config_graph_from<std::decay_t<decltype(metric)>>(
        metric, std::span<const laserseq::geometry::Contour>(p.input), std::span<const int>(p.planned),
        p.configurations.a, p.configurations.b,
        [&](std::size_t) { return std::pair<ls::ReachBits, ls::ReachBits>{}; }, 1);
    FAIL() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("contour " + std::to_string(c0)), std::string::npos) << e.what();
  }
}

TEST(EntryChoice, JointChoiceIsCheckedAtItsEntryPointsAndReproducible) {
  const Sheet& s = sheet();
  const auto o = small_options(2);  // the joint choice is the default
  ASSERT_TRUE(o.entry_choice.joint);
  const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.entry_choice.kept, 1u);
  EXPECT_LT(r.entry_choice.after, r.entry_choice.before);
  EXPECT_LE(r.tour_cost, r.entry_choice.before + 1e-12);
  // The last round's E-GTSP held, per contour tried, its present point and up to `alternatives` others.
  EXPECT_GT(r.entry_choice.candidates, 0u);
  EXPECT_LE(r.entry_choice.candidates, r.entry_choice.tried * (o.entry_choice.alternatives + 1));
  EXPECT_GE(r.entry_choice.moved, 1u);
  EXPECT_FALSE(r.entry_choice.undone);
  EXPECT_GT(expect_checked_at_its_points_and_reproducible(o, r), 0u);
}

// The alternatives connected together (share_pieces): a contour planned at an alternative point is processed
// along the loop of the pieces between the points, and the plan passes the checker and is the same on two
// threads.
TEST(EntryChoice, SharedPiecesAreCheckedAtTheirEntryPointsAndReproducible) {
  const Sheet& s = sheet();
  auto o = small_options(1);
  o.entry_choice.share_pieces = true;
  ASSERT_GE(o.entry_choice.alternatives, 2u);
  const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(r.entry_choice.kept, 1u);
  EXPECT_GE(r.entry_choice.pieces, 2u);  // every contour tried cut at its 4 points: the loops were built
  EXPECT_EQ(r.entry_choice.pieces % o.entry_choice.alternatives, 0u);
  EXPECT_GE(r.entry_choice.moved, 1u);  // a contour planned at an alternative: along its loop
  EXPECT_LT(r.entry_choice.after, r.entry_choice.before);
  // The loops' trajectories passed the verification as they were (no pair removed, the run not undone).
  EXPECT_FALSE(r.entry_choice.undone);
  EXPECT_EQ(r.verification.rounds, 1u);
  EXPECT_EQ(r.verification.pairs_removed, 0u);
  EXPECT_GT(expect_checked_at_its_points_and_reproducible(o, r), 0u);
}

TEST(EntryChoice, BadOptionsAreNamed) {
  ls::PlanOptions o;
  o.entry_choice.alternatives = 65;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("entry_choice: alternatives"), std::string::npos) << e.what();
  }
  o = {};
  o.entry_choice.rounds = 65;
  EXPECT_THROW(o.validate(), laserseq::Error);
}

}  // namespace
