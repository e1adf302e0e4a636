// The continuous program of a plan (sequencing/program.hpp) held to oracles: its timing is the plan's
// segments rounded up to whole cycles, it hits every contour sample of the plan at the sample's time, starts
// and ends at home at rest, passes the independent program checker (also after a CSV round trip); and the
// checker (sequencing/program_check.hpp) against programs with a known fault and a closed-form acceleration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <laserseq/core/error.hpp>
#include <laserseq/geometry/workpiece.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/io/example_cell.hpp>
#include <laserseq/io/program.hpp>
#include <laserseq/planning/cell_planning.hpp>
#include <laserseq/sequencing/check.hpp>
#include <laserseq/sequencing/motion.hpp>
#include <laserseq/sequencing/program.hpp>
#include <laserseq/sequencing/program_check.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using laserseq::io::Program;
using laserseq::sequencing::ProgramCheckReport;
using laserseq::sequencing::ProgramOptions;
using laserseq::sequencing::ProgramViolationKind;

constexpr double kDeg = std::numbers::pi / 180;

// The sheet example planned at small sizes (as tests/sequencing/test_planner.cpp does), once.
struct Planned {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  laserseq::io::CellDescription cell;
  laserseq::io::PlanDescription plan;
  Planned() {
    w.name = "sheet";
    cell = laserseq::io::example_cell(w);
    laserseq::sequencing::PlanOptions o;
    o.entry_candidates = 12;
    o.samples_per_point = 40;
    o.max_draws_per_point = 20'000;
    o.ladder.samples_per_layer = 30;
    o.ladder.layer_spacing = 0.02;
    o.iteration_limit = 40;
    o.seed = 1;
    o.threads = 2;
    const auto r = laserseq::planning::CellPlanning(cell, w.contours, o).plan();
    if (!r.ok()) throw laserseq::Error("the sheet did not plan: " + r.message);
    plan = r.plan;
  }
};
const Planned& planned() {
  static const Planned p;
  return p;
}

ProgramOptions at_cycle(double cycle) {
  ProgramOptions o;
  o.cycle = cycle;
  return o;
}

class ProgramOfPlan : public ::testing::TestWithParam<double> {};

TEST_P(ProgramOfPlan, TimingIsThePlansRoundedToWholeCycles) {
  const Planned& s = planned();
  const double cycle = GetParam();
  const auto result = laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, at_cycle(cycle));
  const Program& p = result.program;
  const auto system = laserseq::io::make_system(s.cell);
  const Eigen::VectorXd home = laserseq::io::home_configuration(s.cell);
  const auto& seq = s.plan.sequence;
  // Segment by segment, computed here: the moves from and to home by the profile, every task its samples'
  // span (longer where it was retimed onto cycles at its corners), every intertask move the longer of the
  // plan's time and the profile's.
  const auto& r = result.report;
  auto retimed = [&](const std::string& id) {
    return std::find(r.retimed_tasks.begin(), r.retimed_tasks.end(), id) != r.retimed_tasks.end();
  };
  std::vector<double> own;
  own.push_back(laserseq::sequencing::MoveProfile::rest_to_rest(home, seq.front().entry, system.limits()).duration());
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const double span = seq[i].trajectory.back().t - seq[i].trajectory.front().t;
    own.push_back(retimed(seq[i].contour) ? p.segments[own.size()].duration : span);
    EXPECT_GE(own.back(), span - 1e-12) << seq[i].contour;
    EXPECT_LE(own.back(), span + cycle * static_cast<double>(seq[i].trajectory.size())) << seq[i].contour;
    if (i + 1 < seq.size())
      own.push_back(std::max(
          s.plan.intertask[i].time,
          laserseq::sequencing::MoveProfile::rest_to_rest(seq[i].exit, seq[i + 1].entry, system.limits()).duration()));
  }
  own.push_back(laserseq::sequencing::MoveProfile::rest_to_rest(seq.back().exit, home, system.limits()).duration());
  ASSERT_EQ(p.segments.size(), own.size());
  double rounded = 0, sum = 0;
  for (std::size_t g = 0; g < own.size(); ++g) {
    const double whole = std::ceil(own[g] / cycle - 1e-9) * cycle;
    EXPECT_NEAR(p.segments[g].t1 - p.segments[g].t0, whole, 1e-9) << g;
    EXPECT_NEAR(p.segments[g].t0, rounded, 1e-9) << g;
    rounded += whole;
    sum += own[g];
  }
  EXPECT_NEAR(p.duration(), rounded, 1e-9);
  EXPECT_NEAR(r.unrounded_duration, sum, 1e-9);
  EXPECT_LT(p.duration() - sum, cycle * static_cast<double>(own.size()));
  // The plan's moves are timed as the profile times them (speed limits only here): none lengthened, and the
  // segments add up to the plan's cycle time, the retiming and the two moves from and to home.
  EXPECT_EQ(r.moves_lengthened, 0u);
  EXPECT_NEAR(sum, s.plan.metrics.cycle_time + r.retimed_by + own.front() + own.back(), 1e-9);
  // One sample per cycle, the last exactly at the end.
  ASSERT_EQ(p.samples.size(), static_cast<std::size_t>(std::llround(rounded / cycle)) + 1);
  for (std::size_t k = 0; k < p.samples.size(); ++k) ASSERT_DOUBLE_EQ(p.samples[k].t, static_cast<double>(k) * cycle);
}

TEST_P(ProgramOfPlan, HitsEveryContourSampleAndStartsAndEndsAtHome) {
  const Planned& s = planned();
  const double cycle = GetParam();
  const auto result = laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, at_cycle(cycle));
  const Program& p = result.program;
  const auto system = laserseq::io::make_system(s.cell);
  const Eigen::VectorXd home = laserseq::io::home_configuration(s.cell);
  EXPECT_LE((p.samples.front().q - home).norm(), 1e-12);
  EXPECT_LE((p.samples.back().q - home).norm(), 1e-12);
  // At rest there, when the profile has accelerations (a speed-only move starts and ends at full speed).
  if (system.limits().has_acceleration()) {
    EXPECT_LE(p.samples.front().qd.norm() + p.samples.back().qd.norm(), 1e-12);
  }
  const auto spot = [&](const Eigen::VectorXd& q) -> laserseq::Vec3 {
    return system.forward(laserseq::io::CellSystem::Config(q)).translation();
  };
  // Every sample of the plan (a contour point, at every vertex and every ≤ 1 mm) is passed: its spot within
  // the plan's interpolation tolerance of the program's path during its task — the spots of its cycles
  // joined by straight lines, as a controller interpolates between cycles (sharp corners, which the cycles
  // would straddle, are retimed onto cycles).
  const double tolerance = 2e-5 + 1e-12;
  double worst = 0;
  std::size_t samples = 0, missed = 0;
  std::vector<laserseq::Vec3> path;
  for (const auto& x : p.samples) path.push_back(spot(x.q));
  const auto chord = [](const laserseq::Vec3& q, const laserseq::Vec3& a, const laserseq::Vec3& b) {
    const laserseq::Vec3 ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp(ab.dot(q - a) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (q - (a + t * ab)).norm();
  };
  for (const auto& g : p.segments) {
    if (g.kind != laserseq::io::ProgramSegment::Kind::kTask) continue;
    const auto& traj = s.plan.sequence[g.task].trajectory;
    // The task starts on a cycle, exactly at its entry configuration, with the laser on.
    const auto first = static_cast<std::size_t>(std::llround(g.t0 / cycle));
    EXPECT_LE((p.samples[first].q - traj.front().q).norm(), 1e-12) << g.contour;
    EXPECT_TRUE(p.samples[first].laser_on) << g.contour;
    EXPECT_FALSE(p.samples[first - 1].laser_on) << g.contour;
    const auto last = static_cast<std::size_t>(std::llround(g.t1 / cycle));
    for (const auto& x : traj) {
      const laserseq::Vec3 target = spot(x.q);
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t i = first; i < last; ++i) d = std::min(d, chord(target, path[i], path[i + 1]));
      worst = std::max(worst, d);
      ++samples;
      missed += d > tolerance ? 1 : 0;
      // What the builder reports it misses (a cycle too long for the contour's curvature), no more.
      EXPECT_LE(d, std::max(tolerance, result.report.max_sample_miss + 1e-12)) << g.contour << " sample at t = " << x.t;
    }
  }
  EXPECT_LE(missed, result.report.missed_samples);
  // At 4 ms, the sheet's contours leave none out: the sharp corners are retimed onto cycles.
  if (cycle == 0.004) {
    EXPECT_EQ(result.report.missed_samples, 0u);
    EXPECT_LE(worst, tolerance);
  }
  EXPECT_GT(samples, 1000u);
  RecordProperty("worst_sample_miss_m", std::to_string(worst));
  // Incidence while the laser is on, within the process limit (6°, and a cone of √2·6° at most); NaN when off.
  for (const auto& x : p.samples) {
    if (x.laser_on) {
      EXPECT_LE(x.incidence, std::sqrt(2.0) * 6.0 * kDeg + 1e-6);
    } else {
      EXPECT_TRUE(std::isnan(x.incidence));
    }
  }
}

TEST_P(ProgramOfPlan, VelocitiesAreTheMotionsOwn) {
  // The interpolant's velocities against central differences of the positions, at cycles whose neighbours
  // are in the same segment: they agree to the difference's own error (O(cycle²) on the splines and the move
  // profiles), except across the few knots of joint-linear stretches, where the speed steps; so the median
  // disagreement is tiny, and none exceeds the speed limit.
  const Planned& s = planned();
  const double cycle = GetParam();
  const Program p = laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, at_cycle(cycle)).program;
  const auto limits = laserseq::io::make_system(s.cell).limits();
  std::vector<double> error;
  for (std::size_t k = 1; k + 1 < p.samples.size(); ++k) {
    if (p.samples[k - 1].segment != p.samples[k + 1].segment) continue;
    const Eigen::VectorXd fd = (p.samples[k + 1].q - p.samples[k - 1].q) / (2 * cycle);
    double worst = 0;
    for (int j = 0; j < 9; ++j) worst = std::max(worst, std::abs(fd[j] - p.samples[k].qd[j]) / limits.max_velocity[j]);
    error.push_back(worst);
  }
  ASSERT_GT(error.size(), 1000u);
  std::sort(error.begin(), error.end());
  EXPECT_LT(error[error.size() / 2], 1e-3);
  EXPECT_LT(error.back(), 1.0);
}

TEST_P(ProgramOfPlan, PassesTheIndependentCheckAlsoAfterACsvRoundTrip) {
  const Planned& s = planned();
  const Program p = laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, at_cycle(GetParam())).program;
  const ProgramCheckReport direct = laserseq::sequencing::check_program(p, s.w.contours, s.cell);
  EXPECT_TRUE(direct.ok()) << direct.summary();
  EXPECT_GT(direct.laser_cycles, 100u);
  std::ostringstream out;
  laserseq::io::csv_program_writer()->write(p, out, {});
  const Program back = laserseq::io::parse_program_csv(out.str(), "program.csv");
  const ProgramCheckReport r = laserseq::sequencing::check_program(back, s.w.contours, s.cell);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.laser_cycles, direct.laser_cycles);
}

// 4 ms (KUKA RSI, IPO_FAST), 12 ms (IPO), and a cycle whose times do not print exactly (1/300 s).
INSTANTIATE_TEST_SUITE_P(Cycles, ProgramOfPlan, ::testing::Values(0.004, 0.012, 1.0 / 300));

TEST(TaskSpline, ClampedAtRestReproducesACubicFromRestToRestAndNaturalEndsDoNot) {
  // q(t) = 3 (t/T)² − 2 (t/T)³ goes from rest to rest: a clamped cubic spline through any knots of it is it
  // exactly (position, velocity, acceleration); the natural spline has no acceleration at the ends instead.
  const double T = 0.1;
  auto q = [&](double t) { return 3 * std::pow(t / T, 2) - 2 * std::pow(t / T, 3); };
  auto qd = [&](double t) { return (6 * t / T - 6 * std::pow(t / T, 2)) / T; };
  auto qdd = [&](double t) { return (6 - 12 * t / T) / (T * T); };
  std::vector<laserseq::io::TrajectoryPoint> samples;
  for (const double t : {0.0, 0.013, 0.02, 0.041, 0.05, 0.067, 0.08, 0.1}) {
    Eigen::VectorXd x(2);
    x << q(t), q(t);
    samples.push_back({t, x});
  }
  const Eigen::VectorXd fast = Eigen::VectorXd::Constant(2, 100.0);
  const laserseq::sequencing::detail::TaskSpline spline(samples, 0.0, false, fast, {true, false});
  EXPECT_EQ(spline.linear_intervals(), 0u);
  EXPECT_TRUE(spline.clamped());
  Eigen::VectorXd x, v, a;
  std::size_t at = 0;
  for (int k = 0; k < 100; ++k) {  // joint 0 clamped (eval_at_rest): the cubic itself
    const double t = k * 0.001;
    spline.eval_at_rest(t, x, v, a, at);
    EXPECT_NEAR(x[0], q(t), 1e-12) << t;
    EXPECT_NEAR(v[0], qd(t), 1e-9) << t;
    EXPECT_NEAR(a[0], qdd(t), 1e-7) << t;
  }
  at = 0;
  spline.eval_at_rest(0.0, x, v, a, at);
  EXPECT_NEAR(v[0], 0.0, 1e-12);
  EXPECT_EQ(a[1], 0.0);            // joint 1 natural: no acceleration at the end, where q'' = 600
  EXPECT_GT(std::abs(v[1]), 0.1);  // and it starts at speed
  spline.eval_at_rest(0.1 - 1e-12, x, v, a, at);
  EXPECT_NEAR(v[0], 0.0, 1e-6);
  // eval is the natural spline for every joint: joint 0 as joint 1.
  at = 0;
  for (int k = 0; k < 100; k += 7) {
    spline.eval(k * 0.001, x, v, a, at);
    EXPECT_NEAR(x[0], x[1], 1e-15);
    EXPECT_NEAR(v[0], v[1], 1e-12);
  }
  // Without joints at rest there is one spline.
  const laserseq::sequencing::detail::TaskSpline natural(samples, 0.0, false, fast);
  EXPECT_FALSE(natural.clamped());
}

TEST(ProgramOptions, CycleAndSizeAreValidated) {
  const Planned& s = planned();
  for (const double bad : {0.0, -0.004, std::nan(""), std::numeric_limits<double>::infinity(), 1.5}) {
    try {
      (void)laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, at_cycle(bad));
      ADD_FAILURE() << bad;
    } catch (const laserseq::Error& e) {
      EXPECT_NE(std::string(e.what()).find("cycle must be finite and in (0, 1] s"), std::string::npos) << e.what();
    }
  }
  ProgramOptions few = at_cycle(0.004);
  few.max_cycles = 100;
  try {
    (void)laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, few);
    ADD_FAILURE();
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than max_cycles = 100"), std::string::npos) << e.what();
  }
}

// ---- the checker against known faults ----

struct Corrupted : ::testing::Test {
  const Planned& s = planned();
  Program p = laserseq::sequencing::make_program(s.plan, s.cell, s.w.contours, at_cycle(0.004)).program;
  // A cycle in the middle of the longest intertask move (a refined plan's moves can be a few cycles, their
  // middle near a contour), and one in the middle of the second task.
  std::size_t in_move() const {
    const laserseq::io::ProgramSegment* longest = nullptr;
    for (std::size_t i = 1; i + 1 < p.segments.size(); ++i) {
      const auto& g = p.segments[i];
      if (g.kind == laserseq::io::ProgramSegment::Kind::kMove && (!longest || g.t1 - g.t0 > longest->t1 - longest->t0))
        longest = &g;
    }
    return static_cast<std::size_t>(std::llround(0.5 * (longest->t0 + longest->t1) / p.cycle));
  }
  std::size_t in_task() const {
    const auto& g = p.segments[3];
    return static_cast<std::size_t>(std::llround(0.5 * (g.t0 + g.t1) / p.cycle));
  }
  ProgramCheckReport check() const { return laserseq::sequencing::check_program(p, s.w.contours, s.cell); }
  static void expect_named(const ProgramCheckReport& r, ProgramViolationKind kind, std::size_t cycle) {
    EXPECT_FALSE(r.ok());
    bool found = false;
    for (const auto& v : r.violations) {
      if (v.kind != kind) continue;
      found = true;
      // The checker names the worse cycle of the step it found the fault in: the one changed or a neighbour.
      EXPECT_TRUE(v.cycle + 1 >= cycle && v.cycle <= cycle + 1) << v.what;
      EXPECT_NE(v.what.find("cycle " + std::to_string(v.cycle) + " (t = "), std::string::npos) << v.what;
    }
    EXPECT_TRUE(found) << r.summary();
  }
};

TEST_F(Corrupted, AJumpIsNamed) {
  ASSERT_TRUE(check().ok());
  const std::size_t k = in_task();
  p.samples[k].q[0] += 2 * kDeg;  // a1 two degrees off at one cycle
  const auto r = check();
  expect_named(r, ProgramViolationKind::kJump, k);
  EXPECT_NE(r.summary().find("joint a1 steps"), std::string::npos) << r.summary();
}

TEST_F(Corrupted, AJointOverItsLimitIsNamed) {
  const std::size_t k = in_move();
  const auto limits = laserseq::io::make_system(s.cell).limits();
  p.samples[k].q[1] = limits.upper[1] + 0.01 * kDeg;  // a2 just above its upper limit (no jump: within a step)
  p.samples[k + 1].q[1] = p.samples[k].q[1];
  p.samples[k - 1].q[1] = p.samples[k].q[1];
  const auto r = check();
  expect_named(r, ProgramViolationKind::kJointLimit, k);
  EXPECT_NE(r.summary().find("joint a2 = -4.99°"), std::string::npos) << r.summary();
}

TEST_F(Corrupted, TheLaserOnOffTheContourIsNamed) {
  const std::size_t k = in_move();
  p.samples[k].laser_on = true;
  const auto r = check();
  expect_named(r, ProgramViolationKind::kOffContour, k);
  EXPECT_EQ(r.violations.size(), 1u) << r.summary();
}

TEST(ProgramCheck, AccelerationAgainstAClosedForm) {
  // One revolute joint under constant acceleration a: its second differences are a exactly, so a limit just
  // above passes and one just below fails, at every cycle.
  laserseq::sequencing::ProgramKinematics k;
  k.joints = {{"j", laserseq::kinematics::JointType::kRevolute}};
  k.lower = Eigen::VectorXd::Constant(1, -10);
  k.upper = Eigen::VectorXd::Constant(1, 10);
  k.max_velocity = Eigen::VectorXd::Constant(1, 100);
  k.spot = [](const Eigen::VectorXd&) { return laserseq::Pose::Identity(); };
  Program p;
  p.joints = k.joints;
  const double a = 3.0, dt = 0.004;
  for (int i = 0; i <= 250; ++i) {
    laserseq::io::ProgramSample x;
    x.t = i * dt;
    x.q = Eigen::VectorXd::Constant(1, 0.5 * a * x.t * x.t);
    p.samples.push_back(x);
  }
  k.max_acceleration = Eigen::VectorXd::Constant(1, a * 1.0001);
  auto r = laserseq::sequencing::check_program(p, {}, k);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_NEAR(r.max_acceleration_ratio, 1 / 1.0001, 1e-6);
  k.max_acceleration = Eigen::VectorXd::Constant(1, a / 1.01);
  r = laserseq::sequencing::check_program(p, {}, k);
  ASSERT_EQ(r.violations.size(), 1u) << r.summary();  // one run of 249 cycles
  EXPECT_EQ(r.violations[0].kind, ProgramViolationKind::kAcceleration);
  EXPECT_NE(r.violations[0].what.find("(worst of cycles 1–249"), std::string::npos) << r.violations[0].what;
  // A speed limit the motion reaches at 0.9 s: the jumps after it are named from there.
  k.max_acceleration.resize(0);
  k.max_velocity = Eigen::VectorXd::Constant(1, a * 0.9);
  r = laserseq::sequencing::check_program(p, {}, k);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.has(ProgramViolationKind::kJump));
  for (const auto& v : r.violations) EXPECT_GE(v.t, 0.89) << v.what;
}

}  // namespace

// The moves' timing (sequencing/motion.hpp): closed forms of a trapezoid, a triangle and a speed-only move,
// every joint synchronised; a zero-length move.
TEST(MoveProfile, ClosedForms) {
  laserseq::kinematics::JointLimits<2> l;
  l.max_velocity << 1.0, 2.0;
  l.max_acceleration << 4.0, 1.0;
  const Eigen::VectorXd a = Eigen::Vector2d(0, 0);
  // Joint 0 moves 2 rad, joint 1 1 rad: along s, speed ≤ min(1/2, 2/1) = 0.5, acceleration ≤ min(4/2, 1/1) = 1:
  // a trapezoid (0.5²/1 < 1) of 1/0.5 + 0.5/1 = 2.5 s.
  auto m = laserseq::sequencing::MoveProfile::rest_to_rest(a, Eigen::Vector2d(2, 1), l);
  EXPECT_NEAR(m.duration(), 2.5, 1e-12);
  EXPECT_NEAR(m.velocity(1.0)[0], 1.0, 1e-12);   // cruising: joint 0 at its speed limit
  EXPECT_NEAR(m.acceleration(0.2)[1], 1.0, 1e-12);  // joint 1 at its acceleration limit
  EXPECT_NEAR(m.position(0.5)[0], 2 * 0.125, 1e-12);  // s = ½·1·0.5²
  EXPECT_LE((m.position(2.5) - Eigen::Vector2d(2, 1)).norm(), 1e-12);
  EXPECT_EQ(m.velocity(2.5).norm(), 0.0);
  // 0.2 rad and 0.1 rad: speed ≤ 5, acceleration ≤ 10, 25/10 ≥ 1: a triangle of 2/√10 s.
  m = laserseq::sequencing::MoveProfile::rest_to_rest(a, Eigen::Vector2d(0.2, 0.1), l);
  EXPECT_NEAR(m.duration(), 2 / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(m.position(m.duration() / 2)[0], 0.1, 1e-12);
  // Without accelerations: the per-joint time max |Δ| / v = 2, every joint at a constant rate.
  l.max_acceleration.setZero();
  m = laserseq::sequencing::MoveProfile::rest_to_rest(a, Eigen::Vector2d(2, 1), l);
  EXPECT_NEAR(m.duration(), 2.0, 1e-12);
  EXPECT_NEAR(m.velocity(0.0)[1], 0.5, 1e-12);
  m = laserseq::sequencing::MoveProfile::rest_to_rest(a, a, l);
  EXPECT_EQ(m.duration(), 0.0);
  EXPECT_EQ(m.position(0.3), a);
}
