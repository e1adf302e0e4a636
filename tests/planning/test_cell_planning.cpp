// The compiled default pipeline for a cell (planning::CellPlanning): it plans with every check, exports the
// E-GTSP and decodes a tour from elsewhere; a deadline of 1 s on the reference workpiece is kept within 10 %
// and the result says so and holds a checked plan (of the contours finished by then); cancellation and a
// throwing progress callback through the facade with 1, 2 and 3 threads end with a clean status.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <laserseq/geometry.hpp>
#include <laserseq/gtsp/tsplib.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

namespace {

namespace sq = laserseq::sequencing;
using laserseq::planning::CellPlanning;

sq::PlanOptions small(unsigned threads = 2) {
  sq::PlanOptions o;
  o.entry_candidates = 12;
  o.samples_per_point = 30;
  o.ladder.samples_per_layer = 20;
  o.ladder.layer_spacing = 0.02;
  o.threads = threads;
  return o;
}

struct Sheet {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  laserseq::io::CellDescription cell = laserseq::io::example_cell(w);
};

TEST(CellPlanning, PlansExportsAndDecodes) {
  const Sheet s;
  // Without step 4c: its tour is then one of the prepared E-GTSP, which the export and the decode use.
  auto options = small();
  options.refinement.rounds = 0;
  const CellPlanning planning(s.cell, s.w.contours, options);
  const auto prepared = planning.prepare();
  ASSERT_EQ(prepared.status(), sq::PlanStatus::kOk) << prepared.message();
  EXPECT_GT(prepared.nodes(), 2 * s.w.contours.size());
  EXPECT_EQ(prepared.clusters(), 2 * s.w.contours.size() + 1);
  const sq::PlanResult r = planning.solve(prepared);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.plan.cell.cell.has_value());  // the plan embeds the cell
  EXPECT_TRUE(r.plan.complete);
  EXPECT_TRUE(sq::check_plan(r.plan, s.w.contours, s.cell).ok());
  EXPECT_EQ(r.plan.metrics.objective_metric, "per-joint time");
  // The GTSPLIB export and the tour back through a TOUR file give the same plan.
  const auto dir = std::filesystem::temp_directory_path();
  const auto gtsp = dir / "laserseq_test_cell_planning.gtsp", tour = dir / "laserseq_test_cell_planning.tour";
  const double scale = planning.write_gtsplib(prepared, gtsp, "test");
  EXPECT_GT(scale, 0);
  EXPECT_EQ(static_cast<std::size_t>(laserseq::gtsp::read_gtsplib(gtsp).node_count()), prepared.nodes());
  laserseq::gtsp::write_tour(tour, r.tour, "test", r.tour_cost);
  const sq::PlanResult back = planning.decode(prepared, laserseq::gtsp::read_tour(tour));
  std::filesystem::remove(gtsp);
  std::filesystem::remove(tour);
  ASSERT_TRUE(back.ok()) << back.message;
  ASSERT_EQ(back.plan.sequence.size(), r.plan.sequence.size());
  for (std::size_t k = 0; k < r.plan.sequence.size(); ++k) EXPECT_EQ(back.plan.sequence[k].exit, r.plan.sequence[k].exit);
  // Moved, it still plans.
  const CellPlanning moved = std::move(const_cast<CellPlanning&>(planning));
  EXPECT_TRUE(moved.plan().ok());
}

TEST(CellPlanning, CancelAndAThrowingCallbackThroughTheFacade) {
  const Sheet s;
  for (const unsigned threads : {1u, 2u, 3u}) {
    const CellPlanning planning(s.cell, s.w.contours, small(threads));
    for (const sq::Step at : {sq::Step::kConfigurations, sq::Step::kConnectivity, sq::Step::kSolve}) {
      std::stop_source cancel;
      sq::PlanControl control;
      control.stop = laserseq::StopCondition(cancel.get_token());
      control.progress = [&](const sq::PlanProgress& p) {
        if (p.step == at && p.done >= 1) cancel.request_stop();
      };
      const sq::PlanResult r = planning.plan(control);
      EXPECT_EQ(r.status, sq::PlanStatus::kCancelled) << sq::to_string(at) << ", " << threads << " threads: " << r.message;
      if (r.has_plan()) {
        EXPECT_TRUE(sq::check_plan(r.plan, s.w.contours, s.cell).ok());
      }
      sq::PlanControl throwing;
      throwing.progress = [&](const sq::PlanProgress& p) {
        if (p.step == at && p.done >= 1) throw std::runtime_error("stop the presses");
      };
      const sq::PlanResult e = planning.plan(throwing);
      EXPECT_EQ(e.status, sq::PlanStatus::kError);
      EXPECT_NE(e.message.find("the progress callback threw: stop the presses"), std::string::npos) << e.message;
    }
  }
}

// The reference workpiece at the default sizes with a deadline of 1 s (8 s under the sanitizers): the run ends within 10 % of it,
// says that the deadline passed and where, and holds a checked plan of the contours finished by then.
// With the acceleration limits too: decoding then smooths every trajectory and verification takes more rounds
// (PlanControl::finish_share is 0.35 by default there, and the finishing rounds repair the tour with the
// smallest population).
class Deadline : public ::testing::TestWithParam<bool> {};

TEST_P(Deadline, OfOneSecondIsKeptAndTheResultHoldsACheckedPlan) {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  w.name = "plateaus38";
  const laserseq::io::CellDescription cell = GetParam()
                                                 ? laserseq::io::with_default_accelerations(laserseq::io::example_cell(w))
                                                 : laserseq::io::example_cell(w);
  sq::PlanOptions options;
  options.threads = 2;
  // With the default accelerations a contour whose smoothed paths keep failing is left out as "cannot be
  // processed at its speed"; whether one is among those the deadline leaves time for depends on the machine,
  // and without skip_unreachable it ends the run as kUnreachable. This test is about the deadline.
  options.skip_unreachable = GetParam();
  const CellPlanning planning(cell, w.contours, options);
  sq::PlanControl control;
  const auto t0 = std::chrono::steady_clock::now();
#ifdef LASERSEQ_SANITIZED
  // Under the sanitizers every step is 25–45× slower: 1 s does not reach the end of any contour's
  // connectivity, and at 4 s the accelerated run (its search ends at 65 % of the deadline) planned 3 of the
  // 38 contours alone and none beside another test; 8 s gives it room.
  // The sanitized suite runs beside other tests on both cores: within 25 % there, 10 % in Release.
  const double deadline = 8.0, tolerance = 0.25;
#else
  // After the deadline no verification round follows: a plan that fails is cut before its first failure.
  const double deadline = 1.0, tolerance = 0.10;
#endif
  control.stop = laserseq::StopCondition().with_timeout(deadline);
  const sq::PlanResult r = planning.plan(control);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LE(took, (1 + tolerance) * deadline);
  EXPECT_EQ(r.status, sq::PlanStatus::kDeadline) << r.message;
  EXPECT_EQ(r.interrupted, laserseq::Interruption::kDeadline);
  ASSERT_TRUE(r.interrupted_in.has_value());
  EXPECT_NE(r.message.find("deadline"), std::string::npos) << r.message;
  ASSERT_TRUE(r.has_plan()) << r.message;
  EXPECT_FALSE(r.plan.complete);
  EXPECT_GE(r.plan.sequence.size(), 1u);
  EXPECT_EQ(r.plan.sequence.size() + r.plan.skipped.size(), w.contours.size());
  for (const auto& k : r.plan.skipped)
    EXPECT_TRUE(k.reason.find("deadline") != std::string::npos ||
                (GetParam() && k.reason.find("cannot be processed at its speed") != std::string::npos))
        << k.reason;
  const auto check = sq::check_plan(r.plan, w.contours, cell);
  EXPECT_TRUE(check.ok()) << check.summary();
  std::printf("deadline %.1f s%s: %.3f s, %zu of %zu contours planned, stopped in the %s step\n", deadline,
              GetParam() ? " (accelerations)" : "", took, r.plan.sequence.size(), w.contours.size(),
              sq::to_string(*r.interrupted_in));
}

INSTANTIATE_TEST_SUITE_P(CellPlanning, Deadline, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Accelerated" : "SpeedOnly"; });

}  // namespace
