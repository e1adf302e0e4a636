// Hard parts through the compiled pipeline (planning::CellPlanning): the box part "walls" (walls at 30° to
// 75°, a clamp over its top) and the pipe (non-planar contours) plan everything that can be processed and
// skip exactly the contours that cannot, each with its reason (the clamp that blocks the beam, the link that
// collides, no IK; a kink too sharp for the joint speeds and an incidence too tight to hold, on the sheet); every plan passes the checker, the interpolation tolerance between samples and a
// collision check of every sample and move; the reference workpiece's trajectories stay within the
// interpolation tolerance.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <laserseq/collision/cell_world.hpp>
#include <laserseq/collision/world.hpp>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <string>
#include <vector>

namespace {

namespace sq = laserseq::sequencing;
using laserseq::planning::CellPlanning;

sq::PlanOptions options(bool skip) {
  sq::PlanOptions o;
  o.samples_per_point = 40;
  o.max_draws_per_point = 10'000;  // T9 under the clamp is called unreachable at 10,000 draws as at 200,000
  o.ladder.samples_per_layer = 30;
  o.threads = 2;
  o.skip_unreachable = skip;
  return o;
}

const laserseq::io::SkippedContour* skipped(const laserseq::io::PlanDescription& plan, const std::string& id) {
  const auto it = std::find_if(plan.skipped.begin(), plan.skipped.end(), [&](const auto& s) { return s.contour == id; });
  return it == plan.skipped.end() ? nullptr : &*it;
}

// Collision at every processing sample and along every move (its path samples), the beam at every sample.
std::string first_collision(const laserseq::io::PlanDescription& plan, const laserseq::io::CellDescription& cell) {
  const auto world = laserseq::collision::make_world(cell, ".");
  auto& ws = laserseq::collision::thread_workspace();
  for (const auto& t : plan.sequence)
    for (const auto& p : t.trajectory) {
      if (auto c = world.first_contact(p.q, ws)) return t.contour + ": " + std::string(c->first) + "/" + std::string(c->second);
      if (auto b = world.beam_obstruction(p.q)) return t.contour + ": beam blocked by " + std::string(*b);
    }
  for (const auto& m : plan.intertask) {
    if (m.trajectory.size() < 2) return "the move from " + m.from + " has no path";
    for (const auto& p : m.trajectory)
      if (auto c = world.first_contact(p.q, ws)) return "move " + m.from + " → " + m.to + ": " + std::string(c->first);
  }
  return {};
}

void expect_checked(const sq::PlanResult& r, const std::vector<laserseq::geometry::Contour>& contours,
                    const laserseq::io::CellDescription& cell) {
  const auto report = sq::check_plan(r.plan, contours, cell, sq::check_options_for(2e-5));
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_LE(report.max_interpolation_error, 2e-5);
  EXPECT_EQ(first_collision(r.plan, cell), "");
}

TEST(HardParts, WallsPlanTheReachableContoursAndNameTheOthers) {
  const auto w = laserseq::geometry::make_box_workpiece();
  const auto cell = laserseq::io::example_cell(w);
  const CellPlanning planning(cell, w.contours, options(true));
  const sq::PlanResult r = planning.plan();
  ASSERT_TRUE(r.ok()) << r.message;
  // T9 lies under the clamp: no beam within the incidence limits reaches it.
  const auto* t9 = skipped(r.plan, "T9");
  ASSERT_NE(t9, nullptr);
  EXPECT_NE(t9->reason.find("beam blocked by clamp"), std::string::npos) << t9->reason;
  // Every contour of the top face and of the walls that face the robot or its sides is planned.
  for (const std::string id : {"T1", "T2", "T3", "T4", "WN1", "WN2", "WN3", "WW1", "WW2", "WW3"})
    EXPECT_EQ(skipped(r.plan, id), nullptr) << id << ": " << skipped(r.plan, id)->reason;
  // Whatever else is skipped says where it is cut and what collides or blocks the beam there.
  for (const auto& s : r.plan.skipped) {
    if (s.contour == "T9") continue;
    EXPECT_NE(s.reason.find("along the contour"), std::string::npos) << s.contour << ": " << s.reason;
    EXPECT_TRUE(s.reason.find("collision of") != std::string::npos || s.reason.find("beam blocked by") != std::string::npos)
        << s.contour << ": " << s.reason;
  }
  EXPECT_EQ(r.plan.sequence.size() + r.plan.skipped.size(), w.contours.size());
  EXPECT_LE(r.plan.skipped.size(), 3u);
  // At least one contour needed its connectivity rebuilt with collision checked while processing (the
  // 60° wall facing away from the robot), and still got a plan.
  const bool rebuilt_and_planned = std::any_of(r.contours.begin(), r.contours.end(), [](const sq::ContourSummary& c) {
    return c.checked_while_processing && !c.skipped;
  });
  EXPECT_TRUE(rebuilt_and_planned);
  expect_checked(r, w.contours, cell);

  // Without skipping, the run names the contour that cannot be processed and why.
  const CellPlanning strict(cell, w.contours, options(false));
  const auto p = strict.prepare();
  EXPECT_EQ(p.status(), sq::PlanStatus::kUnreachable);
  EXPECT_NE(p.message().find("contour \"T9\""), std::string::npos) << p.message();
  EXPECT_NE(p.message().find("beam blocked by clamp"), std::string::npos) << p.message();
}

TEST(HardParts, PipePlansNonPlanarContours) {
  const auto w = laserseq::geometry::make_pipe_workpiece();
  const auto cell = laserseq::io::example_cell(w);
  const CellPlanning planning(cell, w.contours, options(true));
  const sq::PlanResult r = planning.plan();
  ASSERT_TRUE(r.ok()) << r.message;
  // H3 and H5 face the robot too steeply: the head would have to be within reach of axis 1 — no IK.
  for (const std::string id : {"H3", "H5"}) {
    const auto* s = skipped(r.plan, id);
    ASSERT_NE(s, nullptr) << id;
    EXPECT_NE(s->reason.find("no IK: "), std::string::npos) << s->reason;
  }
  for (const std::string id : {"H1", "H2", "H4", "S1", "L1", "A1"})
    EXPECT_EQ(skipped(r.plan, id), nullptr) << id << ": " << skipped(r.plan, id)->reason;
  expect_checked(r, w.contours, cell);
}

// A cut whose surface normal turns by 80° within half a millimetre: at 0.1 m/s the head would have to
// turn in 5 ms. Known answer: no entry reaches the other side, for the joint speeds, at the kink.
TEST(HardParts, AKinkTooSharpForTheJointsIsNamedWithTheSpeed) {
  const auto w = laserseq::geometry::make_sheet_workpiece();
  const auto cell = laserseq::io::example_cell(w);
  const double a = 40.0 * 3.14159265358979 / 180.0;
  const laserseq::Vec3 up(0, std::sin(a), std::cos(a)), down(0, -std::sin(a), std::cos(a));
  const laserseq::geometry::Contour kink("kink",
                                         {{0.25, 0.2, 0}, {0.3, 0.2, 0}, {0.3005, 0.2, 0}, {0.35, 0.2, 0}},
                                         {up, up, down, down}, laserseq::geometry::Closure::kOpen);
  const CellPlanning planning(cell, {kink}, options(false));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status(), sq::PlanStatus::kUnreachable) << p.message();
  EXPECT_NE(p.message().find("contour \"kink\""), std::string::npos) << p.message();
  EXPECT_NE(p.message().find(" speed ×"), std::string::npos) << p.message();
  EXPECT_NE(p.message().find("along the contour"), std::string::npos) << p.message();
}

// A straight cut at ±0.001° of incidence: the sampled ends hold it, but no motion along the line does (the
// robot's joints move linearly, which tilts the head by more than that). Known answer: the incidence is named.
TEST(HardParts, IncidenceTooTightToHoldWhileMovingIsNamed) {
  const auto w = laserseq::geometry::make_sheet_workpiece();
  const auto cell = laserseq::io::example_cell(w);
  laserseq::geometry::ProcessData proc;
  const double tight = 0.001 * 3.14159265358979 / 180.0;
  proc.incidence = laserseq::geometry::IncidenceLimits::symmetric(tight, tight);
  const laserseq::geometry::Contour line("line", {{0.2, 0.2, 0}, {0.4, 0.2, 0}}, {laserseq::Vec3::UnitZ()},
                                         laserseq::geometry::Closure::kOpen, proc);
  const CellPlanning planning(cell, {line}, options(false));
  const auto p = planning.prepare();
  ASSERT_EQ(p.status(), sq::PlanStatus::kUnreachable) << p.message();
  EXPECT_NE(p.message().find("contour \"line\""), std::string::npos) << p.message();
  EXPECT_NE(p.message().find("incidence outside the limits ×"), std::string::npos) << p.message();
}

TEST(HardParts, ReferenceTrajectoriesStayOnTheContourBetweenSamples) {
  auto w = laserseq::geometry::make_plateaus_workpiece();
#ifdef LASERSEQ_SANITIZED
  // Under the sanitizers (every step 25–45× slower): every third contour, the same checks on a third of the work.
  std::vector<laserseq::geometry::Contour> every;
  for (std::size_t k = 0; k < w.contours.size(); k += 3) every.push_back(w.contours[k]);
  w.contours = std::move(every);
#endif
  const auto cell = laserseq::io::example_cell(w);
  auto o = options(false);
  o.interpolation_tolerance = 0;  // unrefined: the wrist moves fast on some contours
  const CellPlanning raw(cell, w.contours, o);
  const auto before = raw.plan();
  ASSERT_TRUE(before.ok()) << before.message;
  const auto unrefined = sq::check_plan(before.plan, w.contours, cell, sq::check_options_for(2e-5));
  EXPECT_GT(unrefined.max_interpolation_error, 2e-5);  // the oracle sees what the refinement is for
  EXPECT_TRUE(unrefined.has(sq::ViolationKind::kInterpolation));
  o.interpolation_tolerance = 2e-5;
  const CellPlanning refined(cell, w.contours, o);
  const auto after = refined.plan();
  ASSERT_TRUE(after.ok()) << after.message;
  const auto report = sq::check_plan(after.plan, w.contours, cell, sq::check_options_for(2e-5));
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_LE(report.max_interpolation_error, 2e-5);
  EXPECT_GT(after.plan.metrics.extra.at("samples_inserted"), 0);
}

}  // namespace
