#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <laserseq/gtsp.hpp>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gtsp/gtsp_oracle.hpp"

namespace {

using namespace laserseq::gtsp;
using laserseq::gtsp::testing::exact_optimum;
using laserseq::gtsp::testing::random_instance;

SolverOptions deterministic_options(std::uint64_t seed) {
  SolverOptions opt;
  opt.time_limit = std::numeric_limits<double>::infinity();
  opt.stall_limit = 300;
  opt.seed = seed;
  return opt;
}

void expect_valid(const DenseInstance& inst, const Solution& s) {
  EXPECT_EQ(tour_error(inst, s.tour), "");
  EXPECT_NEAR(s.cost, tour_cost(inst, s.tour), 1e-9 * (1 + std::abs(s.cost)));
}

struct OracleCase {
  bool symmetric;
  double penalty_share;
};

class SolverOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(SolverOracle, FindsExactOptimumOnSmallRandomInstances) {
  const auto param = GetParam();
  laserseq::Rng rng(param.symmetric ? 11 : 12);
  for (int trial = 0; trial < 40; ++trial) {
    const int m = rng.uniform_int(2, 9);
    const auto inst = random_instance(rng, m, 4, param.symmetric, param.penalty_share);
    const double optimum = exact_optimum(inst);
    const Solution s = solve(inst, deterministic_options(static_cast<std::uint64_t>(trial)));
    expect_valid(inst, s);
    EXPECT_NEAR(s.cost, optimum, 1e-6) << "trial " << trial << ", m = " << m << ", n = " << inst.node_count();
  }
}

INSTANTIATE_TEST_SUITE_P(Gtsp, SolverOracle,
                         ::testing::Values(OracleCase{true, 0.0}, OracleCase{false, 0.0}, OracleCase{true, 0.3},
                                           OracleCase{false, 0.5}),
                         [](const auto& case_info) {
                           return std::string(case_info.param.symmetric ? "Symmetric" : "Asymmetric") +
                                  (case_info.param.penalty_share > 0 ? "WithPenalties" : "");
                         });

// Every move the local search applies keeps a tour and prices itself exactly: a checked run re-evaluates
// the tour after each one and throws otherwise (the solver only recomputes the cost at the end of a local
// search, where a wrong delta would be hidden). Random instances of 40-80 clusters, both symmetries.
TEST(Solver, EveryMoveKeepsATourAndItsCost) {
  laserseq::Rng rng(21);
  for (int trial = 0; trial < 4; ++trial) {
    const auto inst = random_instance(rng, rng.uniform_int(40, 80), 6, trial % 2 == 0, trial >= 2 ? 0.2 : 0.0);
    SolverOptions opt = deterministic_options(static_cast<std::uint64_t>(trial + 1));
    opt.iteration_limit = 3;
    laserseq::gtsp::detail::Memetic<DenseCost, true> engine(inst, opt);
    Solution s;
    ASSERT_NO_THROW(s = engine.run()) << "trial " << trial;
    expect_valid(inst, s);
    EXPECT_GT(engine.checked_moves(), 100) << "trial " << trial;
  }
}

TEST(Solver, SameSeedSameTour) {
  laserseq::Rng rng(5);
  const auto inst = random_instance(rng, 30, 5, false, 0.2);
  auto opt = deterministic_options(77);
  opt.stall_limit = 0;
  opt.iteration_limit = 15;
  const Solution a = solve(inst, opt);
  const Solution b = solve(inst, opt);
  EXPECT_EQ(a.tour, b.tour);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.stats.iterations, 15);
  EXPECT_EQ(a.stats.stop_reason, StopReason::IterationLimit);
  expect_valid(inst, a);
}

TEST(Solver, StopsAtTargetAndReportsProgress) {
  laserseq::Rng rng(8);
  const auto inst = random_instance(rng, 8, 3, true);
  const double optimum = exact_optimum(inst);
  auto opt = deterministic_options(1);
  opt.stall_limit = 0;
  opt.target = optimum;
  int calls = 0;
  double last = std::numeric_limits<double>::infinity();
  opt.progress = [&](const Progress& p) {
    ++calls;
    EXPECT_LE(p.best_cost, last);
    last = p.best_cost;
    return true;
  };
  const Solution s = solve(inst, opt);
  EXPECT_EQ(s.stats.stop_reason, StopReason::Target);
  EXPECT_NEAR(s.cost, optimum, 1e-9);
  EXPECT_GE(calls, 0);
  EXPECT_LE(s.stats.time_to_best, s.stats.time_total);
}

TEST(Solver, CallbackCanStop) {
  laserseq::Rng rng(9);
  const auto inst = random_instance(rng, 40, 4, true);
  auto opt = deterministic_options(1);
  opt.stall_limit = 0;
  opt.progress = [](const Progress& p) { return p.iteration < 3; };
  const Solution s = solve(inst, opt);
  EXPECT_EQ(s.stats.stop_reason, StopReason::Callback);
  EXPECT_EQ(s.stats.iterations, 3);
  expect_valid(inst, s);
}

TEST(Solver, ReturnsATourEvenWhenTheLimitLeavesNoTimeToSearch) {
  laserseq::Rng rng(17);
  const auto inst = random_instance(rng, 60, 6, false, 0.2);
  SolverOptions opt;
  opt.time_limit = 1e-12;  // spent before the first local search
  const Solution s = solve(inst, opt);
  EXPECT_EQ(tour_error(inst, s.tour), "");
  EXPECT_NEAR(s.cost, tour_cost(inst, s.tour), 1e-9);
}

TEST(Solver, TimeLimitIsHonoured) {
  laserseq::Rng rng(10);
  const auto inst = random_instance(rng, 150, 6, true);
  SolverOptions opt;
  opt.time_limit = 0.3;
  const Solution s = solve(inst, opt);
  EXPECT_EQ(s.stats.stop_reason, StopReason::TimeLimit);
  EXPECT_LT(s.stats.time_total, 0.3 + 0.5);  // at most one local search past the limit
  expect_valid(inst, s);
}

TEST(Solver, WarmStartIsNeverWorsened) {
  laserseq::Rng rng(13);
  const auto inst = random_instance(rng, 20, 3, false);
  const Solution first = solve(inst, deterministic_options(3));
  auto opt = deterministic_options(4);
  opt.warm_start = first.tour;
  opt.iteration_limit = 1;
  const Solution second = solve(inst, opt);
  EXPECT_LE(second.cost, first.cost + 1e-9);
}

TEST(Solver, RejectsBadWarmStartAndOptions) {
  laserseq::Rng rng(14);
  const auto inst = random_instance(rng, 5, 3, true);
  SolverOptions opt;
  opt.warm_start = {inst.clustering().members(0)[0], inst.clustering().members(0)[0]};
  EXPECT_THROW(solve(inst, opt), laserseq::Error);
  SolverOptions bad;
  bad.time_limit = 0;
  std::string why;
  EXPECT_FALSE(bad.is_valid(&why));
  EXPECT_NE(why.find("time_limit"), std::string::npos);
  EXPECT_THROW(solve(inst, bad), laserseq::Error);
  bad = SolverOptions{};
  bad.target = std::nan("");
  EXPECT_FALSE(bad.is_valid());
}

TEST(Solver, SingleAndTwoClusterInstances) {
  DenseCost cost(3);
  cost.at(0, 1) = 5;
  cost.at(1, 0) = 2;
  cost.at(0, 2) = 1;
  cost.at(2, 0) = 1;
  cost.at(1, 2) = cost.at(2, 1) = 100;
  const DenseInstance two(Clustering(3, {{0}, {1, 2}}), cost, Symmetry::Asymmetric);
  const Solution s2 = solve(two, deterministic_options(1));
  EXPECT_DOUBLE_EQ(s2.cost, 2.0);  // 0 -> 2 -> 0
  const DenseInstance one(Clustering(3, {{0, 1, 2}}), cost, Symmetry::Asymmetric);
  const Solution s1 = solve(one, deterministic_options(1));
  EXPECT_EQ(s1.tour.size(), 1u);
  EXPECT_DOUBLE_EQ(s1.cost, 0.0);
}

TEST(Solver, CallableCostWithoutMatrix) {
  // Nodes on a circle of 12 positions, 3 per cluster spread out; the optimum walks the circle.
  struct Ring {
    double operator()(int i, int j) const {
      const int d = std::abs(i - j);
      return std::min(d, 12 - d);
    }
  };
  static_assert(CostFunction<Ring>);
  const Instance<Ring> inst(Clustering(12, {{0, 4, 8}, {1, 5, 9}, {2, 6, 10}, {3, 7, 11}}), Ring{},
                            Symmetry::Symmetric);
  SolverOptions opt;
  opt.time_limit = std::numeric_limits<double>::infinity();
  opt.stall_limit = 10;
  const Solution s = solve(inst, opt);
  EXPECT_DOUBLE_EQ(s.cost, 6.0);  // four consecutive positions (span 3), there and back
  EXPECT_EQ(tour_error(inst, s.tour), "");
}

// An instance too large for exact neighbour lists and full nearest-neighbour scans (1,000 clusters of 30
// nodes: n² = 9·10⁸, n·m = 3·10⁷ cost evaluations, both above the solver's budget), with a known optimum:
// cluster k holds one node on a circle of radius 1 at angle 2πk/m and 29 at the same angle up to 10⁻⁵
// farther out. Points in convex position are best visited in angular order, and moving a node outwards
// lengthens both of its edges (r·cos(2π/m) < 1 for r ≤ 1 + 10⁻⁵), so the optimum is the regular m-gon.
TEST(Solver, LargeInstanceReachesItsKnownOptimum) {
  constexpr int m = 1000, size = 30;
  struct Polar {
    std::shared_ptr<const std::vector<std::pair<double, double>>> xy;
    double operator()(int i, int j) const {
      const auto& a = (*xy)[static_cast<std::size_t>(i)];
      const auto& b = (*xy)[static_cast<std::size_t>(j)];
      return std::hypot(a.first - b.first, a.second - b.second);
    }
  };
  auto xy = std::make_shared<std::vector<std::pair<double, double>>>();
  std::vector<std::vector<int>> clusters(m);
  laserseq::Rng rng(31);
  for (int k = 0; k < m; ++k) {
    const double angle = 2 * std::acos(-1.0) * k / m;
    for (int i = 0; i < size; ++i) {
      // The node on the circle is at a different place in every cluster, not always first.
      const double r = i == k % size ? 1.0 : 1.0 + 1e-5 * (0.05 + 0.95 * rng.uniform01());
      clusters[static_cast<std::size_t>(k)].push_back(static_cast<int>(xy->size()));
      xy->emplace_back(r * std::cos(angle), r * std::sin(angle));
    }
  }
  // Shuffle the cluster order so that the instance's numbering says nothing about the tour.
  for (std::size_t i = clusters.size(); i > 1; --i) std::swap(clusters[i - 1], clusters[rng.below(i)]);
  const Instance<Polar> inst(Clustering(m * size, clusters), Polar{xy}, Symmetry::Symmetric);
  const double optimum = 2 * m * std::sin(std::acos(-1.0) / m);
  SolverOptions opt = deterministic_options(3);
  opt.stall_limit = 20;
  opt.target = optimum + 1e-9;
  const Solution s = solve(inst, opt);
  EXPECT_EQ(tour_error(inst, s.tour), "");
  EXPECT_NEAR(s.cost, optimum, 1e-9) << "stopped by " << to_string(s.stats.stop_reason) << " after "
                                     << s.stats.iterations << " generations";
}

// The gain criterion (SolverOptions::gain_criterion) skips the neighbours a 2-opt or or-opt move cannot
// gain from: on a symmetric instance, over the same number of generations, it evaluates far fewer costs,
// and its tours are no worse for it beyond the noise of one run (here within 1 %; at equal time they are
// better, docs/design.md "The E-GTSP solver"). Asymmetric instances are searched in full either way.
TEST(Solver, TheGainCriterionEvaluatesFewerCostsForToursAsGood) {
  struct Counted {
    std::shared_ptr<const DenseInstance> inst;
    std::shared_ptr<std::int64_t> calls;
    double operator()(int i, int j) const {
      ++*calls;
      return static_cast<double>(inst->cost()(i, j));
    }
  };
  laserseq::Rng rng(41);
  for (const bool symmetric : {true, false}) {
    auto dense = std::make_shared<const DenseInstance>(random_instance(rng, 150, 5, symmetric));
    Solution sol[2];
    std::int64_t calls[2] = {0, 0};
    for (const int gain : {0, 1}) {
      auto counter = std::make_shared<std::int64_t>(0);
      const Instance<Counted> inst(dense->clustering(), Counted{dense, counter},
                                   symmetric ? Symmetry::Symmetric : Symmetry::Asymmetric);
      SolverOptions opt = deterministic_options(5);
      opt.stall_limit = 0;
      opt.iteration_limit = 10;
      opt.gain_criterion = gain == 1;
      sol[gain] = solve(inst, opt);
      EXPECT_EQ(tour_error(inst, sol[gain].tour), "");
      EXPECT_EQ(sol[gain].stats.iterations, 10);
      calls[gain] = *counter;
    }
    if (symmetric) {
      EXPECT_LT(calls[1], calls[0] / 2);
      EXPECT_LT(sol[1].cost, 1.01 * sol[0].cost);
    } else {
      EXPECT_EQ(calls[1], calls[0]);
      EXPECT_EQ(sol[1].tour, sol[0].tour);
    }
  }
}

TEST(Solver, NeighbourHintsAreCheckedAndUsed) {
  laserseq::Rng rng(15);
  const auto inst = random_instance(rng, 6, 3, false);
  SolverOptions opt = deterministic_options(1);
  opt.neighbour_hints = {{1}, {2}};  // two lists for six clusters
  try {
    (void)solve(inst, opt);
    ADD_FAILURE() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("neighbour_hints has 2 lists, the instance has 6 clusters"),
              std::string::npos)
        << e.what();
  }
  opt.neighbour_hints.assign(6, {});
  opt.neighbour_hints[4] = {0, 6};
  try {
    (void)solve(inst, opt);
    ADD_FAILURE() << "no error";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("neighbour_hints of cluster 5 names cluster 7"), std::string::npos)
        << e.what();
  }
  // Valid hints (every other cluster, in reverse, with repeats and the cluster itself): the optimum still.
  for (int c = 0; c < 6; ++c) {
    auto& h = opt.neighbour_hints[static_cast<std::size_t>(c)];
    h.clear();
    for (int d = 5; d >= 0; --d) h.insert(h.end(), {d, d});
  }
  const Solution s = solve(inst, opt);
  expect_valid(inst, s);
  EXPECT_NEAR(s.cost, exact_optimum(inst), 1e-9);
}

}  // namespace
