// Control of a planning run and every policy through it (the pipeline without collision, on the sheet
// example at small sizes): cancellation from each step and an exception from each extension point — the
// progress callback, the cost metric, the sampling policy, a validity filter — with 1, 2 and 3 threads end
// with a clean status naming what happened (never std::terminate); a custom metric's objective is the
// tour's cost under it while the times stay physical; a custom sampling policy is the one the pipeline
// draws with; the same seed gives the same plan with the machine idle and with both cores busy; a contour
// whose trajectories a verifier always rejects is left out after kFailureStrikes rounds, the rest planned;
// a plan that fails its checks after a cancellation (or the deadline) is cut before its first failure.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sequencing.hpp>
#include <memory>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "sequencing/plan_compare.hpp"

namespace {

namespace sq = laserseq::sequencing;
namespace ls = laserseq::sampling;
using Sys = laserseq::io::CellSystem;
using Config = Sys::Config;
using laserseq::geometry::Contour;

struct Sheet {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  laserseq::io::CellDescription cell = laserseq::io::example_cell(w);
  Sys sys = laserseq::io::make_system(cell);
  std::vector<Contour> world = laserseq::io::contours_in_world(cell, w.contours);
};

const Sheet& sheet() {
  static const Sheet s;
  return s;
}

sq::PlanOptions small(unsigned threads = 1, std::uint64_t seed = 1) {
  sq::PlanOptions o;
  o.entry_candidates = 12;
  o.samples_per_point = 30;
  o.max_draws_per_point = 20'000;
  o.ladder.samples_per_layer = 20;
  o.ladder.layer_spacing = 0.02;
  o.iteration_limit = 30;
  o.threads = threads;
  o.seed = seed;
  return o;
}

using Time = laserseq::cost::PerJointTime<9>;

using laserseq::testing::expect_same_plan;

TEST(PlanControl, CancelFromEveryStepWithOneTwoAndThreeThreads) {
  const Sheet& s = sheet();
  for (const unsigned threads : {1u, 2u, 3u}) {
    const sq::Planner planner(s.sys, small(threads), Time(s.sys.limits()));
    for (const sq::Step at : {sq::Step::kEntryPoints, sq::Step::kConfigurations, sq::Step::kConnectivity,
                              sq::Step::kSolve, sq::Step::kDecode}) {
      std::stop_source cancel;
      sq::PlanControl control;
      control.stop = laserseq::StopCondition(cancel.get_token());
      control.progress = [&](const sq::PlanProgress& p) {
        if (p.step == at && (at != sq::Step::kConnectivity || p.done >= 2)) cancel.request_stop();
      };
      const sq::PlanResult r = planner.plan(s.world, control);
      const std::string where = std::string(sq::to_string(at)) + ", " + std::to_string(threads) + " threads";
      if (at == sq::Step::kDecode) {
        // The search had finished: the plan is complete and checked.
        EXPECT_TRUE(r.status == sq::PlanStatus::kOk || r.status == sq::PlanStatus::kCancelled) << where;
        EXPECT_TRUE(r.has_plan()) << where;
      } else {
        EXPECT_EQ(r.status, sq::PlanStatus::kCancelled) << where << ": " << r.message;
        EXPECT_EQ(r.interrupted, laserseq::Interruption::kCancelled) << where;
        ASSERT_TRUE(r.interrupted_in.has_value()) << where;
        EXPECT_EQ(*r.interrupted_in, at) << where;
        EXPECT_FALSE(r.message.empty()) << where;
      }
      // Whatever plan came back is checked: every contour processed or listed as skipped.
      if (r.has_plan()) {
        const auto check = sq::check_plan(r.plan, s.world, s.sys);
        EXPECT_TRUE(check.ok()) << where << "\n" << check.summary();
        EXPECT_EQ(r.plan.complete, r.plan.sequence.size() == s.world.size()) << where;
      }
    }
  }
}

TEST(PlanControl, AProgressCallbackThatThrowsIsAnErrorNamingIt) {
  const Sheet& s = sheet();
  for (const unsigned threads : {1u, 2u, 3u}) {
    const sq::Planner planner(s.sys, small(threads), Time(s.sys.limits()));
    for (const sq::Step at : {sq::Step::kEntryPoints, sq::Step::kConfigurations, sq::Step::kConnectivity,
                              sq::Step::kSolve, sq::Step::kDecode}) {
      sq::PlanControl control;
      control.progress = [&](const sq::PlanProgress& p) {
        if (p.step == at && p.done >= 1) throw std::runtime_error("the user's progress bar broke");
      };
      const sq::PlanResult r = planner.plan(s.world, control);
      EXPECT_EQ(r.status, sq::PlanStatus::kError) << sq::to_string(at) << ", " << threads << " threads";
      EXPECT_NE(r.message.find("the progress callback threw: the user's progress bar broke"), std::string::npos)
          << r.message;
      EXPECT_NE(r.message.find(sq::to_string(at)), std::string::npos) << r.message;
      EXPECT_FALSE(r.has_plan());
    }
  }
}

// The tests' one custom metric (one pipeline instantiation for both of its uses): the per-joint time, plus
// `settle` for every move that moves at all, throwing at call `at` (counted over copies and threads; -1: never).
struct TestMetric {
  Time time;
  double settle = 0;
  long at = -1;
  std::shared_ptr<std::atomic<long>> calls = std::make_shared<std::atomic<long>>(0);
  static constexpr bool kSymmetric = true;
  [[nodiscard]] std::string_view name() const noexcept { return "per-joint time + settle"; }
  double operator()(const Config& a, const Config& b) const {
    if (calls->fetch_add(1) == at) throw std::domain_error("metric out of its domain");
    return a == b ? 0.0 : time(a, b) + settle;
  }
};

// The tests' one custom sampling policy (one pipeline instantiation for both of its uses), built from a
// seed as the pipeline builds it, so its mode is the tests' to set: with `throwing`, it throws at the 5th
// draw of the seeds ≡ 3 (mod 7) (so in exactly some points or layers, on whichever thread runs them); it
// counts every draw, and draws a Halton sequence.
struct TestSampler {
  static inline std::atomic<long> draws{0};
  static inline std::atomic<bool> throwing{false};
  ls::HaltonSampler inner;
  std::uint64_t seed;
  long own = 0;
  explicit TestSampler(std::uint64_t s) : inner(s), seed(s) {}
  ls::RedundancySample next(const ls::RedundancyLimits& l) {
    draws.fetch_add(1, std::memory_order_relaxed);
    if (++own == 5 && seed % 7 == 3 && throwing.load()) throw std::runtime_error("sampler exhausted");
    return inner.next(l);
  }
};

// A filter that throws at its n-th call.
struct ThrowingFilter {
  std::shared_ptr<std::atomic<long>> calls = std::make_shared<std::atomic<long>>(0);
  long at = 0;
  bool operator()(const Config&) const {
    if (calls->fetch_add(1) == at) throw std::runtime_error("filter broke");
    return true;
  }
  [[nodiscard]] std::string_view name() const noexcept { return "my rule"; }
};

TEST(PlanControl, AMetricSamplerOrFilterThatThrowsInAnyThreadIsAnErrorNamingIt) {
  const Sheet& s = sheet();
  for (const unsigned threads : {1u, 2u, 3u}) {
    for (const long at : {0L, 1000L}) {
      const sq::Planner planner(s.sys, small(threads), TestMetric{Time(s.sys.limits()), 0.0, at});
      const sq::PlanResult r = planner.plan(s.world);
      EXPECT_EQ(r.status, sq::PlanStatus::kError) << threads;
      EXPECT_NE(r.message.find("the cost metric threw: metric out of its domain"), std::string::npos) << r.message;
    }
    {
      TestSampler::throwing = true;
      const std::unique_ptr<void, void (*)(void*)> reset(&TestSampler::throwing, [](void*) { TestSampler::throwing = false; });
      const sq::Planner<Sys, Time, TestSampler> planner(s.sys, small(threads), Time(s.sys.limits()));
      const sq::PlanResult r = planner.plan(s.world);
      EXPECT_EQ(r.status, sq::PlanStatus::kError) << threads;
      EXPECT_NE(r.message.find("the sampling policy threw: sampler exhausted"), std::string::npos) << r.message;
    }
    for (const long at : {0L, 3000L, 200'000L}) {
      const ls::FilterChain chain(ThrowingFilter{std::make_shared<std::atomic<long>>(0), at});
      const sq::Planner planner(s.sys, small(threads), Time(s.sys.limits()), chain);
      const sq::PlanResult r = planner.plan(s.world);
      EXPECT_EQ(r.status, sq::PlanStatus::kError) << threads << " at " << at;
      EXPECT_NE(r.message.find("the validity filter 'my rule' threw: filter broke"), std::string::npos) << r.message;
    }
  }
}

TEST(PlanControl, ACustomMetricIsTheObjectiveAndTheTimesStayPhysical) {
  const Sheet& s = sheet();
  const TestMetric metric{Time(s.sys.limits()), 0.05};
  const sq::Planner planner(s.sys, small(2), metric);
  const sq::PlanResult r = planner.plan(s.world);
  ASSERT_TRUE(r.ok()) << r.message;
  // The objective is the metric over the tour's moves, computed here independently.
  double objective = 0, physical = 0;
  for (std::size_t k = 0; k + 1 < r.plan.sequence.size(); ++k) {
    const Config a = r.plan.sequence[k].exit, b = r.plan.sequence[k + 1].entry;
    objective += metric(a, b);
    physical += metric.time(a, b);
  }
  EXPECT_EQ(r.plan.metrics.objective_metric, "per-joint time + settle");
  EXPECT_NEAR(r.plan.metrics.objective, objective, 1e-12);
  EXPECT_NEAR(r.tour_cost, objective, 1e-12);
  EXPECT_EQ(r.graph.metric, "per-joint time + settle");
  // The intertask time is the physical time of the moves, not the objective.
  EXPECT_NEAR(r.plan.metrics.intertask_time, physical, 1e-12);
  EXPECT_GT(r.plan.metrics.objective, r.plan.metrics.intertask_time + 0.05 * static_cast<double>(r.plan.intertask.size() - 1));
  EXPECT_TRUE(sq::check_plan(r.plan, s.world, s.sys).ok());
  // Through the file: the objective is written under the metric's name.
  const auto back = laserseq::io::parse_plan(laserseq::io::format_plan([&] {
    auto p = r.plan;
    p.cell.cell = s.cell;
    return p;
  }()));
  EXPECT_EQ(back.metrics.objective_metric, "per-joint time + settle");
  EXPECT_NEAR(back.metrics.objective, objective, 1e-9);
}

TEST(PlanControl, ACustomSamplerIsWhatThePipelineDrawsWith) {
  const Sheet& s = sheet();
  TestSampler::draws = 0;
  const sq::Planner<Sys, Time, TestSampler> planner(s.sys, small(2), Time(s.sys.limits()));
  const sq::PlanResult r = planner.plan(s.world);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(sq::check_plan(r.plan, s.world, s.sys).ok());
  // Every draw of step 2 and of the ladders' layers went through it.
  EXPECT_GE(static_cast<std::uint64_t>(TestSampler::draws.load()), r.sampling.draws);
  EXPECT_GT(r.sampling.draws, 0u);
  // And it changes the plan: the uniform policy gives other configurations.
  const sq::PlanResult u = sq::Planner(s.sys, small(2), Time(s.sys.limits())).plan(s.world);
  ASSERT_TRUE(u.ok());
  EXPECT_NE(u.plan.sequence.front().entry, r.plan.sequence.front().entry);
}

TEST(PlanControl, TheSamePlanWithTheMachineIdleAndBothCoresBusy) {
  const Sheet& s = sheet();
  const sq::Planner planner(s.sys, small(2, 9), Time(s.sys.limits()));
  const sq::PlanResult idle = planner.plan(s.world);
  ASSERT_TRUE(idle.ok()) << idle.message;
  std::atomic<bool> stop{false};
  std::vector<std::thread> hogs;
  for (int i = 0; i < 2; ++i)
    hogs.emplace_back([&] {
      volatile double x = 1;
      while (!stop.load(std::memory_order_relaxed)) x = std::sqrt(x + 1.0);
    });
  const sq::PlanResult busy = planner.plan(s.world);
  stop = true;
  for (auto& t : hogs) t.join();
  ASSERT_TRUE(busy.ok()) << busy.message;
  expect_same_plan(idle.plan, busy.plan);
  EXPECT_EQ(idle.tour, busy.tour);
  EXPECT_EQ(idle.solver.iterations, busy.solver.iterations);
}

TEST(PlanControl, ADeadlineInThePastStopsAtOnceAndSaysSo) {
  const Sheet& s = sheet();
  const sq::Planner planner(s.sys, small(2), Time(s.sys.limits()));
  sq::PlanControl control;
  control.stop = laserseq::StopCondition().with_timeout(0.0);
  const sq::PlanResult r = planner.plan(s.world, control);
  EXPECT_EQ(r.status, sq::PlanStatus::kDeadline) << r.message;
  EXPECT_EQ(r.interrupted, laserseq::Interruption::kDeadline);
  EXPECT_FALSE(r.has_plan());
  // Every contour is listed as not planned, with the reason.
  ASSERT_EQ(r.plan.skipped.size(), s.world.size());
  for (const auto& k : r.plan.skipped) EXPECT_NE(k.reason.find("deadline"), std::string::npos) << k.reason;
}

// A planner of the sheet whose verifier rejects every trajectory of contour `hard`.
std::unique_ptr<sq::Planner<Sys, Time>> rejecting_planner(const Sheet& s, const std::string& hard, sq::PlanOptions o) {
  auto planner = std::make_unique<sq::Planner<Sys, Time>>(s.sys, std::move(o), Time(s.sys.limits()));
  planner->set_verifier([hard](const laserseq::io::PlanDescription& plan) {
    std::vector<sq::RejectedTask> out;
    for (std::size_t k = 0; k < plan.sequence.size(); ++k)
      if (plan.sequence[k].contour == hard) out.push_back({k, "the test's verifier rejects it"});
    return out;
  });
  return planner;
}

// A verifier that rejects every trajectory of one contour: each round removes that task's pair and the next
// pair fails too. After kFailureStrikes rounds the contour is left out, named with the verifier's reason,
// and the rest is planned (not "still fails the checks" after the last round, with no plan at all).
TEST(PlanControl, AContourWhoseTrajectoriesAlwaysFailIsLeftOutAndTheRestPlanned) {
  const Sheet& s = sheet();
  const std::string hard = s.world[1].id();
  auto rejecting = [&](sq::PlanOptions o) { return rejecting_planner(s, hard, std::move(o)); };
  sq::PlanOptions o = small(2);
  o.skip_unreachable = true;
  o.refinement.rounds = 0;  // the rounds counted below are the strikes' (refined pairs that fail take one more)
  const sq::PlanResult r = rejecting(o)->plan(s.world);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.plan.sequence.size(), s.world.size() - 1);
  for (const auto& t : r.plan.sequence) EXPECT_NE(t.contour, hard);
  ASSERT_EQ(r.plan.skipped.size(), 1u);
  EXPECT_EQ(r.plan.skipped.front().contour, hard);
  const std::string& why = r.plan.skipped.front().reason;
  EXPECT_NE(why.find("failed the checks in " + std::to_string(sq::kFailureStrikes) + " rounds"), std::string::npos) << why;
  EXPECT_NE(why.find("the test's verifier rejects it"), std::string::npos) << why;
  EXPECT_EQ(r.verification.rounds, static_cast<std::size_t>(sq::kFailureStrikes) + 1);
  // Without skipping, the run stops there and names it.
  o.skip_unreachable = false;
  const sq::PlanResult strict = rejecting(o)->plan(s.world);
  EXPECT_EQ(strict.status, sq::PlanStatus::kUnreachable) << strict.message;
  EXPECT_NE(strict.message.find(hard), std::string::npos) << strict.message;
  EXPECT_NE(strict.message.find("the test's verifier rejects it"), std::string::npos) << strict.message;
}

// When the verification rounds run out before a contour has failed kFailureStrikes times, the contours that
// failed in the last round are left out (with skip_unreachable) and one more round plans the rest: a part
// with a hard contour still gets a plan. Without skip_unreachable the run ends kInfeasible, as before.
TEST(PlanControl, WhenTheRoundsRunOutTheContoursThatFailedInTheLastAreLeftOut) {
  const Sheet& s = sheet();
  const std::string hard = s.world[1].id();
  auto rejecting = [&](sq::PlanOptions o) { return rejecting_planner(s, hard, std::move(o)); };
  sq::PlanOptions o = small(2);
  o.verify_rounds = 3;  // fewer than kFailureStrikes
  o.skip_unreachable = true;
  const sq::PlanResult r = rejecting(o)->plan(s.world);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.verification.rounds, 4u);
  EXPECT_EQ(r.plan.sequence.size(), s.world.size() - 1);
  for (const auto& t : r.plan.sequence) EXPECT_NE(t.contour, hard);
  ASSERT_EQ(r.plan.skipped.size(), 1u);
  EXPECT_EQ(r.plan.skipped.front().contour, hard);
  const std::string& why = r.plan.skipped.front().reason;
  EXPECT_NE(why.find("when the 3 verification rounds ran out"), std::string::npos) << why;
  EXPECT_NE(why.find("the test's verifier rejects it"), std::string::npos) << why;
  EXPECT_TRUE(sq::check_plan(r.plan, s.world, s.sys).ok());
  o.skip_unreachable = false;
  const sq::PlanResult strict = rejecting(o)->plan(s.world);
  EXPECT_EQ(strict.status, sq::PlanStatus::kInfeasible) << strict.message;
  EXPECT_EQ(strict.verification.rounds, 3u);
}

// A failure found once the run is stopped starts no further round (each would decode and smooth every task
// again, after the deadline): the plan is cut before its first failure, every task and move before it
// checked, and the contours from there on are not planned, named with the failure. Here the verifier
// cancels the run and rejects the last task.
TEST(PlanControl, APlanThatFailsAfterTheRunWasStoppedIsCutBeforeItsFirstFailure) {
  const Sheet& s = sheet();
  std::stop_source cancel;
  std::string rejected;
  auto planner = std::make_unique<sq::Planner<Sys, Time>>(s.sys, small(2), Time(s.sys.limits()));
  planner->set_verifier([&](const laserseq::io::PlanDescription& plan) {
    cancel.request_stop();
    rejected = plan.sequence.back().contour;
    return std::vector<sq::RejectedTask>{{plan.sequence.size() - 1, "the test's verifier rejects it"}};
  });
  sq::PlanControl control;
  control.stop = laserseq::StopCondition(cancel.get_token());
  const sq::PlanResult r = planner->plan(s.world, control);
  EXPECT_EQ(r.status, sq::PlanStatus::kCancelled) << r.message;
  EXPECT_EQ(r.verification.rounds, 1u);
  ASSERT_TRUE(r.has_plan()) << r.message;
  EXPECT_FALSE(r.plan.complete);
  ASSERT_EQ(r.plan.sequence.size(), s.world.size() - 1);
  EXPECT_EQ(r.plan.intertask.size(), s.world.size() - 2);
  for (const auto& t : r.plan.sequence) EXPECT_NE(t.contour, rejected);
  ASSERT_EQ(r.plan.skipped.size(), 1u);
  EXPECT_EQ(r.plan.skipped.front().contour, rejected);
  EXPECT_NE(r.plan.skipped.front().reason.find("cancelled"), std::string::npos) << r.plan.skipped.front().reason;
  EXPECT_NE(r.plan.skipped.front().reason.find("the test's verifier rejects it"), std::string::npos)
      << r.plan.skipped.front().reason;
  double moves = 0;
  for (const auto& m : r.plan.intertask) moves += m.time;
  EXPECT_NEAR(r.plan.metrics.intertask_time, moves, 1e-12);
  // The lower bound was of the whole instance, which the cut plan no longer covers.
  EXPECT_FALSE(r.bound.computed());
  EXPECT_TRUE(std::isnan(r.plan.metrics.objective_lower_bound));
  EXPECT_TRUE(sq::check_plan(r.plan, s.world, s.sys).ok());
}

}  // namespace
