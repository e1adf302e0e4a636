// The contour search (sequencing/contour_search.hpp) against the exact optimum (dynamic programming over
// clusters, tests/gtsp/gtsp_oracle.hpp, which knows nothing of contours) on random small configuration
// E-GTSPs — closed and open contours, sparse reachability, forbidden moves, a metric that declares nothing,
// every insertion place and one neighbour only: the same optimum, a tour of the instance whose cost is the
// one reported; the same seed gives the same tour; a contour without a pair gives the penalty; the stop
// condition, the kick limit and the progress callback stop it with their reasons; bad options and warm
// starts are errors that say what is wrong; and through the compiled pipeline, both sequencers give plans
// that pass the plan checker.
#include <gtest/gtest.h>

#include <cstdint>
#include <laserseq/geometry.hpp>
#include <laserseq/gtsp/solver.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <laserseq/sequencing/contour_search.hpp>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "gtsp/gtsp_oracle.hpp"
#include "sequencing/config_graphs.hpp"

namespace {

namespace sq = laserseq::sequencing;
using laserseq::testing::Graph;
using laserseq::testing::MaxMetric;
using laserseq::testing::random_graph;
using laserseq::testing::UphillMetric;

// Some exit → entry moves of `g` forbidden (each with probability `share`), as the verification forbids
// a colliding move.
template <class Metric>
std::shared_ptr<const Graph<Metric>> with_forbidden_moves(laserseq::Rng& rng, const Graph<Metric>& g, double share) {
  auto f = std::make_shared<Graph<Metric>>(g);
  for (int x = 0; x < g.node_count(); ++x)
    for (int e = 0; e < g.node_count(); ++e)
      if (g.role[static_cast<std::size_t>(x)] == sq::NodeRole::kExit &&
          g.role[static_cast<std::size_t>(e)] == sq::NodeRole::kEntry &&
          g.contour[static_cast<std::size_t>(x)] != g.contour[static_cast<std::size_t>(e)] && rng.uniform01() < share)
        f->forbidden_moves.push_back(Graph<Metric>::move_code(x, e));
  std::sort(f->forbidden_moves.begin(), f->forbidden_moves.end());
  return f;
}

template <class Metric>
void expect_optimal(std::uint64_t seed, int count, std::size_t neighbours, double forbidden) {
  laserseq::Rng rng(seed);
  for (int k = 0; k < count; ++k) {
    const int contours = rng.uniform_int(1, 5);
    auto g = random_graph<Metric>(rng, contours, rng.uniform(0.15, 0.7));
    if (forbidden > 0) g = with_forbidden_moves(rng, *g, forbidden);
    const auto inst = sq::make_instance(g);
    const double optimum = laserseq::gtsp::testing::exact_optimum(inst);
    sq::ContourSearchOptions o;
    o.limits.stall = 30;
    o.limits.neighbours = neighbours;
    o.seed = rng();
    const laserseq::gtsp::Solution s = sq::contour_search(*g, o);
    const std::string where = "instance " + std::to_string(k) + " of seed " + std::to_string(seed) + ", " +
                              std::to_string(contours) + " contours";
    ASSERT_EQ(laserseq::gtsp::tour_error(inst, s.tour), "") << where;
    EXPECT_EQ(s.tour.front(), g->clusters.back().front()) << where;  // the free node first
    EXPECT_NEAR(s.cost, laserseq::gtsp::tour_cost(inst, s.tour), 1e-12) << where;
    EXPECT_NEAR(s.cost, optimum, 1e-9) << where;
  }
}

TEST(ContourSearch, FindsTheExactOptimumOfRandomSmallInstances) {
  expect_optimal<MaxMetric>(21, 150, 16, 0.0);     // every place (more neighbours than contours)
  expect_optimal<MaxMetric>(22, 150, 1, 0.0);      // the nearest contour's places only
  expect_optimal<UphillMetric>(23, 150, 16, 0.0);  // asymmetric, declares nothing
  expect_optimal<MaxMetric>(24, 150, 16, 0.3);     // forbidden moves cost the penalty
}

TEST(ContourSearch, TheSameSeedGivesTheSameTour) {
  laserseq::Rng rng(5);
  const auto g = random_graph<MaxMetric>(rng, 40, 0.3);
  sq::ContourSearchOptions o;
  o.limits.stall = 20;
  o.seed = 9;
  const auto a = sq::contour_search(*g, o);
  const auto b = sq::contour_search(*g, o);
  EXPECT_EQ(a.tour, b.tour);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  o.limits.neighbours = 0;  // every place: another search, still a tour
  const auto c = sq::contour_search(*g, o);
  EXPECT_EQ(laserseq::gtsp::tour_error(sq::make_instance(g), c.tour), "");
}

TEST(ContourSearch, StartsFromTheWarmStartsOrderAndNeverEndsAboveIt) {
  laserseq::Rng rng(6);
  const auto g = random_graph<MaxMetric>(rng, 30, 0.3);
  sq::ContourSearchOptions o;
  o.limits.kicks = 1;
  const auto first = sq::contour_search(*g, o);
  // Its own tour as the warm start: the descent finds nothing to improve, the result is no worse.
  o.warm_start = first.tour;
  const auto again = sq::contour_search(*g, o);
  EXPECT_LE(again.cost, first.cost + 1e-12);
  o.warm_start = {g->node_count()};
  EXPECT_THROW((void)sq::contour_search(*g, o), laserseq::Error);
}

TEST(ContourSearch, AContourWithoutAPairGivesThePenalty) {
  laserseq::Rng rng(7);
  auto g = std::make_shared<Graph<MaxMetric>>(*random_graph<MaxMetric>(rng, 4, 0.5));
  auto& bits = g->from_a[2].bits;  // contour 2: no pair at all
  std::fill(bits.begin(), bits.end(), 0);
  if (g->open[2]) std::fill(g->from_b[2].bits.begin(), g->from_b[2].bits.end(), 0);
  sq::ContourSearchOptions o;
  const auto s = sq::contour_search(*g, o);
  EXPECT_EQ(laserseq::gtsp::tour_error(sq::make_instance(std::shared_ptr<const Graph<MaxMetric>>(g)), s.tour), "");
  EXPECT_GE(s.cost, g->penalty);
}

TEST(ContourSearch, StopsForTheStopConditionTheKickLimitAndTheCallback) {
  laserseq::Rng rng(8);
  const auto g = random_graph<MaxMetric>(rng, 60, 0.3);
  const auto inst = sq::make_instance(g);
  sq::ContourSearchOptions o;
  o.limits.stall = 0;
  o.limits.kicks = 0;
  o.time_limit = 60.0;
  std::stop_source cancel;
  cancel.request_stop();
  o.stop = laserseq::StopCondition(cancel.get_token());
  auto s = sq::contour_search(*g, o);
  EXPECT_EQ(s.stats.stop_reason, laserseq::gtsp::StopReason::Cancelled);
  EXPECT_EQ(laserseq::gtsp::tour_error(inst, s.tour), "");  // the best so far: still a tour
  o.stop = {};
  o.limits.kicks = 3;
  s = sq::contour_search(*g, o);
  EXPECT_EQ(s.stats.stop_reason, laserseq::gtsp::StopReason::IterationLimit);
  EXPECT_EQ(s.stats.iterations, 3 * static_cast<std::int64_t>(o.limits.chains));  // per chain
  o.limits.kicks = 0;
  // One chain: the callback once per kick (and at each new best) until it says stop.
  o.limits.chains = 1;
  int calls = 0;
  o.progress = [&](const laserseq::gtsp::Progress& p) {
    ++calls;
    EXPECT_GE(p.best_cost, 0.0);
    return calls < 5;
  };
  s = sq::contour_search(*g, o);
  EXPECT_EQ(s.stats.stop_reason, laserseq::gtsp::StopReason::Callback);
  EXPECT_EQ(calls, 5);
  // Three chains on two threads: once per chain as it ends; false halts the others.
  o.limits.chains = 3;
  o.limits.kicks = 20;
  o.threads = 2;
  calls = 0;
  o.progress = [&](const laserseq::gtsp::Progress&) { return ++calls < 1; };
  s = sq::contour_search(*g, o);
  EXPECT_EQ(s.stats.stop_reason, laserseq::gtsp::StopReason::Callback);
  EXPECT_GE(calls, 1);
  EXPECT_LE(calls, 3);
  EXPECT_EQ(laserseq::gtsp::tour_error(inst, s.tour), "");
}

TEST(ContourSearch, TheChainsGiveTheSameTourOnAnyThreadCount) {
  laserseq::Rng rng(10);
  const auto g = random_graph<MaxMetric>(rng, 50, 0.3);
  sq::ContourSearchOptions o;
  o.limits.stall = 15;
  o.limits.chains = 3;
  o.seed = 4;
  std::vector<int> first;
  for (const unsigned threads : {1u, 2u, 3u}) {
    o.threads = threads;
    const auto s = sq::contour_search(*g, o);
    if (first.empty()) first = s.tour;
    EXPECT_EQ(s.tour, first) << threads << " threads";
  }
  // Chain 0 is the one-chain search: more chains never end above it.
  o.limits.chains = 1;
  const auto one = sq::contour_search(*g, o);
  EXPECT_LE(laserseq::gtsp::tour_cost(sq::make_instance(g), first), one.cost + 1e-12);
}

TEST(ContourSearch, RejectsOptionsThatNeverStop) {
  laserseq::Rng rng(9);
  const auto g = random_graph<MaxMetric>(rng, 3, 0.5);
  sq::ContourSearchOptions o;
  o.limits.stall = 0;
  try {
    (void)sq::contour_search(*g, o);
    ADD_FAILURE() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("never stops"), std::string::npos) << e.what();
  }
  sq::PlanOptions p;
  p.contour_search.stall = 0;
  EXPECT_THROW(p.validate(), laserseq::Error);
  p.sequencer = sq::Sequencer::kMemetic;  // the memetic solver's own limits apply
  EXPECT_NO_THROW(p.validate());
}

// Both sequencers through the compiled pipeline on the sheet: plans that pass the checker, named by the
// sequencer in the plan's solver record.
TEST(ContourSearch, BothSequencersGiveCheckedPlansThroughThePipeline) {
  const laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  const laserseq::io::CellDescription cell = laserseq::io::example_cell(w);
  for (const sq::Sequencer s : {sq::Sequencer::kContourSearch, sq::Sequencer::kMemetic}) {
    sq::PlanOptions o;
    o.entry_candidates = 12;
    o.samples_per_point = 30;
    o.ladder.samples_per_layer = 20;
    o.threads = 2;
    o.sequencer = s;
    const laserseq::planning::CellPlanning planning(cell, w.contours, o);
    const sq::PlanResult r = planning.plan();
    ASSERT_TRUE(r.ok()) << sq::to_string(s) << ": " << r.message;
    EXPECT_EQ(r.plan.solver.name, sq::to_string(s));
    EXPECT_TRUE(sq::check_plan(r.plan, w.contours, cell).ok()) << sq::to_string(s);
    EXPECT_GE(r.tour_cost, r.bound.value - 1e-12) << sq::to_string(s);
  }
}

}  // namespace
