// The lower bound on the configuration E-GTSP (sequencing/bound.hpp) against the exact optimum (dynamic
// programming over clusters, tests/gtsp/gtsp_oracle.hpp, independent of the bound) on random small
// configuration E-GTSPs — closed and open contours, sparse reachability, a monotone metric with and without
// the neighbour pruning and a metric that declares nothing — and on a tiny part planned end to end: never
// above the optimum, not trivially zero, the same on any thread count; the CAM baseline's tour of that part
// (sequencing/baseline.hpp) is a tour of its E-GTSP and decodes into a plan.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <laserseq/core/random.hpp>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing/baseline.hpp>
#include <laserseq/sequencing/bound.hpp>
#include <laserseq/sequencing/transform.hpp>
#include <memory>
#include <string_view>
#include <vector>

#include "gtsp/gtsp_oracle.hpp"
#include "sequencing/config_graphs.hpp"

namespace {

using laserseq::testing::Config;
using laserseq::testing::Graph;
using laserseq::testing::MaxMetric;
using laserseq::testing::random_graph;
using laserseq::testing::UphillMetric;

struct Tally {
  int instances = 0, positive = 0;
  double ratio = 0;  // Σ bound / optimum
};

template <class Metric>
Tally check_random(std::uint64_t seed, int count, const laserseq::sequencing::BoundOptions& options) {
  laserseq::Rng rng(seed);
  Tally t;
  for (int k = 0; k < count; ++k) {
    const int contours = rng.uniform_int(2, 5);
    const auto g = random_graph<Metric>(rng, contours, rng.uniform(0.15, 0.7));
    const double optimum = laserseq::gtsp::testing::exact_optimum(laserseq::sequencing::make_instance(g));
    EXPECT_LT(optimum, g->penalty);  // every contour has a pair: feasible
    const auto bound = laserseq::sequencing::tour_lower_bound(*g, options, 1);
    EXPECT_TRUE(bound.computed());
    EXPECT_LE(bound.value, optimum + 1e-12) << "instance " << k << " of seed " << seed << ", " << contours << " contours";
    EXPECT_GE(bound.value, 0.0);
    EXPECT_LE(bound.relaxed, bound.value);  // the ascent keeps its best
    ++t.instances;
    if (bound.value > 0) ++t.positive;
    if (optimum > 0) t.ratio += bound.value / optimum;
  }
  return t;
}

TEST(TourBound, NeverAboveTheExactOptimumOfRandomSmallInstances) {
  laserseq::sequencing::BoundOptions all;  // 5 contours at most: fewer than the neighbours, all exact
  const Tally exact = check_random<MaxMetric>(11, 120, all);
  laserseq::sequencing::BoundOptions pruned;
  pruned.neighbours = 1;  // one exact neighbour, the gap bound for the rest
  const Tally gap = check_random<MaxMetric>(12, 120, pruned);
  const Tally uphill = check_random<UphillMetric>(13, 120, all);
  laserseq::sequencing::BoundOptions held_karp;  // the bound of large instances, on small ones
  held_karp.ascent_contours = 0;
  const Tally hk = check_random<MaxMetric>(14, 120, held_karp);
  // Not trivially zero: positive on every instance (configurations never coincide), and a good share of the
  // optimum on average (measured: 0.99 — the bound is often the optimum itself on instances this small).
  for (const Tally* t : {&exact, &gap, &uphill, &hk}) {
    EXPECT_EQ(t->positive, t->instances);
    EXPECT_GT(t->ratio / t->instances, 0.9) << t->ratio / t->instances;
  }
  RecordProperty("mean_ratio_exact", std::to_string(exact.ratio / exact.instances));
  RecordProperty("mean_ratio_pruned", std::to_string(gap.ratio / gap.instances));
  RecordProperty("mean_ratio_uphill", std::to_string(uphill.ratio / uphill.instances));
  RecordProperty("mean_ratio_held_karp", std::to_string(hk.ratio / hk.instances));
}

TEST(TourBound, TheAscentRaisesTheRelaxationAndNoIterationsIsTheRelaxation) {
  laserseq::Rng rng(5);
  const auto g = random_graph<MaxMetric>(rng, 5, 0.3);
  laserseq::sequencing::BoundOptions none;
  none.iterations = 0;
  const auto relaxed = laserseq::sequencing::tour_lower_bound(*g, none);
  EXPECT_EQ(relaxed.iterations, 0u);
  EXPECT_EQ(relaxed.value, relaxed.relaxed);
  const auto ascended = laserseq::sequencing::tour_lower_bound(*g);
  EXPECT_GE(ascended.value, relaxed.value);
  EXPECT_EQ(ascended.contours, 5u);
  laserseq::sequencing::BoundOptions bad;
  bad.iterations = 2'000'000;
  EXPECT_THROW((void)laserseq::sequencing::tour_lower_bound(*g, bad), laserseq::Error);
  // A stop before the pass: not computed.
  EXPECT_FALSE(laserseq::sequencing::tour_lower_bound(*g, {}, 1, laserseq::StopCondition{}.with_timeout(0)).computed());
  auto shuffled = std::make_shared<Graph<MaxMetric>>(*g);
  std::swap(shuffled->clusters.front(), shuffled->clusters.back());  // the free node first: not the layout
  EXPECT_THROW((void)laserseq::sequencing::tour_lower_bound(*shuffled), laserseq::Error);
}

// Above ascent_contours the Held–Karp bound: below a tour (the contours in order, each with its first pair),
// positive, and the same on one and two threads.
TEST(TourBound, ManyContoursGetTheHeldKarpBound) {
  laserseq::Rng rng(7);
  const auto g = random_graph<MaxMetric>(rng, 130, 0.5);
  const auto one = laserseq::sequencing::tour_lower_bound(*g, {}, 1);
  EXPECT_EQ(one.method, "held-karp contour graph");
  EXPECT_EQ(laserseq::sequencing::tour_lower_bound(*g, {}, 2).value, one.value);
  std::vector<int> tour{g->clusters.back().front()};
  for (std::size_t k = 0; k + 1 < g->clusters.size(); k += 2) {
    bool found = false;
    for (const int e : g->clusters[k])
      for (const int x : g->clusters[k + 1])
        if (!found && g->cost(e, x) == 0.0) {
          tour.push_back(e);
          tour.push_back(x);
          found = true;
        }
    ASSERT_TRUE(found);
  }
  const double cost = laserseq::gtsp::tour_cost(laserseq::sequencing::make_instance(g), tour);
  EXPECT_GT(one.value, 0.0);
  EXPECT_LE(one.value, cost);
  EXPECT_GE(one.value, one.relaxed);
  // Every pair exact (no cap): a bound of the same tour too, on both thread counts alike; the capped scan
  // evaluated fewer pairs exactly.
  laserseq::sequencing::BoundOptions all;
  all.neighbours = 0;
  const auto exact = laserseq::sequencing::tour_lower_bound(*g, all, 2);
  EXPECT_EQ(exact.value, laserseq::sequencing::tour_lower_bound(*g, all, 1).value);
  EXPECT_GT(exact.value, 0.0);
  EXPECT_LE(exact.value, cost);
  EXPECT_EQ(exact.exact_pairs, 130u * 129u);
  EXPECT_LT(one.exact_pairs, exact.exact_pairs);
}

TEST(TourBound, OneContourIsZeroAndAContourWithoutPairsIsInfinite) {
  laserseq::Rng rng(6);
  auto one = std::const_pointer_cast<Graph<MaxMetric>>(random_graph<MaxMetric>(rng, 1, 0.5));
  EXPECT_EQ(laserseq::sequencing::tour_lower_bound(*one).value, 0.0);
  auto two = std::const_pointer_cast<Graph<MaxMetric>>(random_graph<MaxMetric>(rng, 2, 0.5));
  for (auto* side : {&two->from_a, &two->from_b})
    for (auto& b : *side) std::fill(b.bits.begin(), b.bits.end(), 0);
  EXPECT_TRUE(std::isinf(laserseq::sequencing::tour_lower_bound(*two).value));
}

// A tiny part planned end to end: three contours of the sheet with 3 configurations per point (as the
// planner's exact-optimum test): the planner's bound is below the exact optimum of its E-GTSP and the tour,
// and the same on one and two threads.
TEST(TourBound, ATinyPartsBoundIsBelowItsExactOptimum) {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  w.name = "sheet";
  const laserseq::io::CellDescription cell = laserseq::io::example_cell(w);
  std::vector<laserseq::geometry::Contour> three;
  for (const auto& c : w.contours)
    if (three.size() < 3 && ((c.closed() && three.size() < 2) || (!c.closed() && three.size() == 2))) three.push_back(c);
  ASSERT_EQ(three.size(), 3u);
  int tried = 0;
  for (std::uint64_t seed = 1; seed <= 10 && tried < 2; ++seed) {
    laserseq::sequencing::PlanOptions o;
    o.entry_candidates = 12;
    o.samples_per_point = 3;
    o.max_draws_per_point = 20'000;
    o.ladder.samples_per_layer = 30;
    o.ladder.layer_spacing = 0.02;
    o.iteration_limit = 100;
    o.seed = seed;
    o.threads = 1;
    o.refinement.rounds = 0;  // the plan's instance is then the prepared one, whose bound is checked
    const laserseq::planning::BasicCellPlanning<> planning(cell, three, o);
    const auto prepared = planning.prepare();
    if (prepared.status != laserseq::sequencing::PlanStatus::kOk) continue;
    ++tried;
    const double optimum = laserseq::gtsp::testing::exact_optimum(prepared.instance());
    ASSERT_TRUE(prepared.bound.computed());
    EXPECT_LE(prepared.bound.value, optimum + 1e-12) << "seed " << seed;
    EXPECT_GT(prepared.bound.value, 0.0) << "seed " << seed;
    EXPECT_EQ(laserseq::sequencing::tour_lower_bound(*prepared.graph, o.bound, 2).value, prepared.bound.value);
    const auto r = planning.solve(prepared);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.bound.value, prepared.bound.value);
    EXPECT_LE(r.bound.value, r.tour_cost);
    // The CAM baseline's tour is a tour of the same instance: its plan is checked, and bounded too.
    const auto cam = laserseq::sequencing::nearest_neighbour_tour(planning.system(), *prepared.graph,
                                                                  prepared.processed, prepared.entry_points.order);
    EXPECT_EQ(laserseq::gtsp::tour_error(prepared.instance(), cam), "");
    const auto decoded = planning.decode(prepared, cam);
    EXPECT_TRUE(decoded.ok() || decoded.status == laserseq::sequencing::PlanStatus::kInfeasible) << decoded.message;
    EXPECT_LE(prepared.bound.value, laserseq::gtsp::tour_cost(prepared.instance(), cam));
    if (decoded.ok()) {
      EXPECT_EQ(decoded.plan.sequence.size(), 3u);
    }
  }
  EXPECT_GE(tried, 1);
}

// A weighted L1 metric: monotone in every |Δq_j| (kMonotone), but not a maximum, so the pruned scan's
// single-joint test is far below the move it stands for.
struct WeightedSum {
  static constexpr bool kSymmetric = true;
  static constexpr bool kMonotone = true;
  double operator()(const Config& a, const Config& b) const { return (b - a).cwiseAbs().dot(Config{0.3, 1.0, 2.0}); }
};

template <class Metric>
void expect_pruned_scan_exact(std::uint64_t seed) {
  laserseq::Rng rng(seed);
  const auto g = random_graph<Metric>(rng, 12, 0.5);
  const std::size_t n = g->clusters.size() / 2;
  int compared = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const auto& exits = g->clusters[2 * i + 1];
      const auto& entries = g->clusters[2 * j];
      double brute = std::numeric_limits<double>::infinity();
      for (const int x : exits)
        for (const int e : entries) brute = std::min(brute, g->metric(g->q[static_cast<std::size_t>(x)], g->q[static_cast<std::size_t>(e)]));
      const auto sorted = laserseq::sequencing::detail::sort_entries(*g, entries);
      const Config mean = laserseq::sequencing::detail::mean_of(*g, exits);
      const auto move = [&](int x, int e) {
        return g->metric(g->q[static_cast<std::size_t>(x)], g->q[static_cast<std::size_t>(e)]);
      };
      using laserseq::sequencing::detail::cheapest_move;
      EXPECT_EQ(cheapest_move(*g, exits, mean, sorted, std::numeric_limits<double>::infinity(), move), brute)
          << "contours " << i << " -> " << j << " of seed " << seed;
      // Capped: the minimum where it is below the cap, else the cap.
      for (const double cap : {0.5 * brute, brute, 2.0 * brute})
        EXPECT_EQ(cheapest_move(*g, exits, mean, sorted, cap, move), std::min(brute, cap))
            << "contours " << i << " -> " << j << " of seed " << seed << ", cap " << cap;
      ++compared;
    }
  EXPECT_EQ(compared, static_cast<int>(n * (n - 1)));
}

TEST(TourBound, ThePrunedScanFindsTheCheapestMoveOfEveryPairOfContours) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    expect_pruned_scan_exact<MaxMetric>(seed);
    expect_pruned_scan_exact<WeightedSum>(seed);
  }
}

}  // namespace
