// PlanOptions::runs, independent runs of the whole pipeline: the result is the best run's plan, and that plan
// is the one a single run with that run's seed gives (the oracle: each run planned alone); the same plan on
// any thread count; a cancellation during a later run keeps the best checked plan so far and says so; an
// exception of the user's code in a later run is the result; bad values are named. With pool_runs: the runs
// are those without it, the pool is planned after them and kept only where it is better; a cancellation or
// an exception in the pool is handled as in a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing.hpp>
#include <stdexcept>
#include <stop_token>
#include <string>

#include "sequencing/plan_compare.hpp"
#include "sequencing/sheet_part.hpp"

namespace {

namespace ls = laserseq::sequencing;
using CellPlanning = laserseq::planning::BasicCellPlanning<>;
using Sheet = laserseq::testing::SheetPart;
const Sheet& sheet() { return laserseq::testing::sheet_part(); }

ls::PlanOptions runs_options(std::size_t runs, unsigned threads = 1) {
  ls::PlanOptions o = laserseq::testing::small_sheet_options(threads);
  o.runs = runs;
  return o;
}

TEST(Runs, TheBestRunIsKeptAndIsThatSeedsSingleRun) {
  const Sheet& s = sheet();
  const ls::PlanOptions o = runs_options(3);
  const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.runs.size(), 3u);
  ASSERT_LT(r.chosen_run, 3u);
  double least = INFINITY;
  double seconds = 0;
  for (std::size_t j = 0; j < r.runs.size(); ++j) {
    EXPECT_EQ(r.runs[j].seed, ls::run_seed(o.seed, j));
    EXPECT_EQ(r.runs[j].status, ls::PlanStatus::kOk);
    least = std::min(least, r.runs[j].cost);
    seconds += r.runs[j].seconds;
    // Each run is the single run of its seed.
    ls::PlanOptions one = o;
    one.runs = 1;
    one.seed = r.runs[j].seed;
    const ls::PlanResult alone = CellPlanning(s.cell, s.w.contours, one).plan();
    ASSERT_TRUE(alone.ok()) << alone.message;
    EXPECT_TRUE(alone.runs.empty());
    EXPECT_EQ(alone.tour_cost, r.runs[j].cost) << "run " << j;
    if (j == r.chosen_run) laserseq::testing::expect_same_plan(r.plan, alone.plan);
  }
  EXPECT_EQ(r.runs[0].seed, o.seed);
  EXPECT_NE(r.runs[1].seed, r.runs[2].seed);
  EXPECT_EQ(r.tour_cost, least);
  EXPECT_EQ(r.tour_cost, r.runs[r.chosen_run].cost);
  EXPECT_EQ(r.plan.solver.seed, r.runs[r.chosen_run].seed);
  EXPECT_EQ(r.plan.solver.stats.at("runs"), 3.0);
  EXPECT_EQ(r.plan.solver.stats.at("run_chosen"), static_cast<double>(r.chosen_run));
  // The step times are the runs' together.
  EXPECT_NEAR(r.times.total(), seconds, 1e-9);
  const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check.ok()) << check.summary();

  // Two threads: the same runs and plan.
  const ls::PlanResult r2 = CellPlanning(s.cell, s.w.contours, runs_options(3, 2)).plan();
  ASSERT_TRUE(r2.ok()) << r2.message;
  ASSERT_EQ(r2.runs.size(), 3u);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(r2.runs[j].cost, r.runs[j].cost) << "run " << j;
  EXPECT_EQ(r2.chosen_run, r.chosen_run);
  laserseq::testing::expect_same_plan(r.plan, r2.plan);
}

// The progress callback sees the entry-point step start once per run, and which run reports.
struct RunCounter {
  int starts = 0;
  std::size_t last_run = 0;
  void started(const ls::PlanProgress& p) {
    if (p.step == ls::Step::kEntryPoints && p.done == 0) {
      ++starts;
      EXPECT_EQ(p.run, static_cast<std::size_t>(starts - 1));
    }
    EXPECT_GE(p.run, last_run);  // runs in order
    last_run = p.run;
  }
};

TEST(Runs, ACancellationInALaterRunKeepsTheBestCheckedPlan) {
  const Sheet& s = sheet();
  for (const unsigned threads : {1u, 2u}) {
    std::stop_source cancel;
    RunCounter counter;
    ls::PlanControl control;
    control.stop = laserseq::StopCondition(cancel.get_token());
    control.progress = [&](const ls::PlanProgress& p) {
      counter.started(p);
      if (counter.starts == 2 && p.step == ls::Step::kConnectivity) cancel.request_stop();
    };
    const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, runs_options(3, threads)).plan(control);
    EXPECT_EQ(r.status, ls::PlanStatus::kCancelled) << r.message;
    ASSERT_TRUE(r.has_plan()) << r.message;
    EXPECT_TRUE(r.plan.complete);
    ASSERT_EQ(r.runs.size(), 2u);
    EXPECT_EQ(r.runs[0].status, ls::PlanStatus::kOk);
    EXPECT_EQ(r.chosen_run, 0u);
    EXPECT_NE(r.message.find("run 2 of 3"), std::string::npos) << r.message;
    EXPECT_EQ(r.interrupted, laserseq::Interruption::kCancelled);
    const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
    EXPECT_TRUE(check.ok()) << check.summary();
  }
}

TEST(Runs, AnExceptionInALaterRunIsTheResult) {
  const Sheet& s = sheet();
  for (const unsigned threads : {1u, 2u}) {
    RunCounter counter;
    ls::PlanControl control;
    control.progress = [&](const ls::PlanProgress& p) {
      counter.started(p);
      if (counter.starts == 2 && p.step == ls::Step::kConfigurations && p.done > 0)
        throw std::runtime_error("the test's callback refuses");
    };
    const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, runs_options(3, threads)).plan(control);
    EXPECT_EQ(r.status, ls::PlanStatus::kError) << r.message;
    EXPECT_NE(r.message.find("the test's callback refuses"), std::string::npos) << r.message;
    EXPECT_EQ(r.message.rfind("run 2 of 3 (seed ", 0), 0u) << r.message;
    EXPECT_EQ(r.runs.size(), 2u);
    EXPECT_EQ(r.chosen_run, 1u);
  }
}

ls::PlanOptions pool_options(std::size_t runs, unsigned threads = 1) {
  ls::PlanOptions o = runs_options(runs, threads);
  o.pool_runs = true;
  return o;
}

TEST(Runs, ThePoolFollowsTheRunsAndIsKeptOnlyWhereBetter) {
  const Sheet& s = sheet();
  const ls::PlanResult runs = CellPlanning(s.cell, s.w.contours, runs_options(3)).plan();
  ASSERT_TRUE(runs.ok()) << runs.message;
  for (const unsigned threads : {1u, 2u}) {
    const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, pool_options(3, threads)).plan();
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.runs.size(), 4u);
    double least = INFINITY;
    for (std::size_t j = 0; j < 3; ++j) {  // the runs are the runs without the pool
      EXPECT_FALSE(r.runs[j].pooled);
      EXPECT_EQ(r.runs[j].seed, runs.runs[j].seed);
      EXPECT_EQ(r.runs[j].cost, runs.runs[j].cost) << "run " << j;
      least = std::min(least, r.runs[j].cost);
    }
    const ls::RunSummary& pool = r.runs[3];
    EXPECT_TRUE(pool.pooled);
    EXPECT_EQ(pool.seed, runs.runs[runs.chosen_run].seed);  // on the best run's instance
    EXPECT_EQ(pool.status, ls::PlanStatus::kOk);
    EXPECT_EQ(pool.tasks, r.plan.sequence.size());
    EXPECT_EQ(r.tour_cost, std::min(least, pool.cost));
    if (pool.cost < least) {
      EXPECT_EQ(r.chosen_run, 3u);
      EXPECT_EQ(r.plan.solver.stats.at("pooled"), 1.0);
    } else {
      EXPECT_EQ(r.chosen_run, runs.chosen_run);
      laserseq::testing::expect_same_plan(r.plan, runs.plan);
    }
    EXPECT_EQ(r.plan.solver.stats.at("runs"), 3.0);
    // It added the other runs' configurations and connected those contours again.
    EXPECT_GT(r.pool.configurations, 0u);
    EXPECT_GT(r.pool.contours, 0u);
    EXPECT_LE(r.pool.kept_as_were, r.pool.contours);
    const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
    EXPECT_TRUE(check.ok()) << check.summary();
  }
}

// With steps 4b and 4c in the runs and the pool: the entry points of a closed contour that a run started
// elsewhere go beside the kept run's point, and the plan's entry points are the result's (the checker
// follows them).
TEST(Runs, ThePoolWithEntryChoiceKeepsEachConfigurationAtItsPoint) {
  const Sheet& s = sheet();
  ls::PlanOptions o = pool_options(2);
  o.seed = 2;
  o.entry_choice.rounds = 2;
  o.entry_choice.alternatives = 4;
  o.refinement.rounds = 1;
  const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.runs.size(), 3u);
  // On this part (seed 2) the runs' step 4b moved entry points, and the pool's plan is kept.
  EXPECT_GT(r.pool.other_points, 0u);
  EXPECT_GT(r.pool.points, 0u);
  EXPECT_LE(r.pool.points, r.pool.other_points);
  EXPECT_EQ(r.chosen_run, 2u);
  for (const auto& t : r.plan.sequence) {
    std::size_t c = 0;
    while (c < s.w.contours.size() && s.w.contours[c].id() != t.contour) ++c;
    ASSERT_LT(c, s.w.contours.size());
    if (!s.w.contours[c].closed()) continue;
    EXPECT_EQ(t.entry_sigma, r.entry_points.sigma[c]) << t.contour;
    EXPECT_EQ(t.entry_sigma, r.contours[c].entry_sigma) << t.contour;
  }
  const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
  EXPECT_TRUE(check.ok()) << check.summary();
  EXPECT_LE(r.pool.moved, r.pool.points);
  EXPECT_GE(r.pool.moved, 1u);  // on this part a contour is planned at another run's point
  // The other points sampled, connected and searched with the kept one: the same plan on two threads.
  o.threads = 2;
  const ls::PlanResult r2 = CellPlanning(s.cell, s.w.contours, o).plan();
  ASSERT_TRUE(r2.ok()) << r2.message;
  laserseq::testing::expect_same_plan(r.plan, r2.plan);
  EXPECT_EQ(r.pool.points, r2.pool.points);
  EXPECT_EQ(r.pool.moved, r2.pool.moved);
}

TEST(Runs, ACancellationOrAnExceptionInThePoolIsHandledAsInARun) {
  const Sheet& s = sheet();
  for (const unsigned threads : {1u, 2u}) {
    std::stop_source cancel;
    ls::PlanControl control;
    control.stop = laserseq::StopCondition(cancel.get_token());
    control.progress = [&](const ls::PlanProgress& p) {
      if (p.pool) {  // the pool reports as the run after the last
        EXPECT_EQ(p.run, 3u);
        cancel.request_stop();
      }
    };
    const ls::PlanResult r = CellPlanning(s.cell, s.w.contours, pool_options(3, threads)).plan(control);
    EXPECT_EQ(r.status, ls::PlanStatus::kCancelled) << r.message;
    ASSERT_TRUE(r.has_plan()) << r.message;
    EXPECT_TRUE(r.plan.complete);
    ASSERT_EQ(r.runs.size(), 4u);
    EXPECT_LT(r.chosen_run, 3u);
    EXPECT_NE(r.message.find("cancelled during the pool of the runs; the plan is run "), std::string::npos)
        << r.message;
    const auto check = ls::check_plan(r.plan, s.w.contours, s.cell);
    EXPECT_TRUE(check.ok()) << check.summary();

    ls::PlanControl throwing;
    throwing.progress = [&](const ls::PlanProgress& p) {
      if (p.pool) throw std::runtime_error("the test's callback refuses");
    };
    const ls::PlanResult e = CellPlanning(s.cell, s.w.contours, pool_options(3, threads)).plan(throwing);
    EXPECT_EQ(e.status, ls::PlanStatus::kError) << e.message;
    EXPECT_EQ(e.message.rfind("the pool of the 3 runs: ", 0), 0u) << e.message;
    EXPECT_NE(e.message.find("the test's callback refuses"), std::string::npos) << e.message;
    EXPECT_EQ(e.chosen_run, 3u);
  }
}

TEST(Runs, BadValuesAreNamed) {
  {
    ls::PlanOptions o;
    o.pool_runs = true;
    try {
      o.validate();
      FAIL() << "no error for a pool of one run";
    } catch (const laserseq::Error& e) {
      EXPECT_NE(std::string(e.what()).find("pool_runs needs runs of at least 2"), std::string::npos) << e.what();
    }
    o.runs = 2;
    EXPECT_NO_THROW(o.validate());
  }
  for (const std::size_t runs : {std::size_t{0}, std::size_t{65}}) {
    ls::PlanOptions o;
    o.runs = runs;
    try {
      o.validate();
      FAIL() << "no error for " << runs;
    } catch (const laserseq::Error& e) {
      EXPECT_NE(std::string(e.what()).find("runs must lie in [1, 64]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
