// sequencing/motion.hpp and cost::MoveTime against oracles: the closed-form trapezoid and triangle of one
// joint, several joints synchronised (a dense sampling of the profile within every joint's limits, all
// starting and stopping together, the path on the joint-space line), numeric integration and
// differentiation of the profile, zero-length moves, and the finite-difference acceleration of samples of
// a known quadratic.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/cost/metrics.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/io/example_cell.hpp>
#include <laserseq/sequencing/motion.hpp>
#include <laserseq/sequencing/move_path.hpp>
#include <vector>

namespace {

namespace ls = laserseq::sequencing;
namespace lc = laserseq::cost;
using Eigen::VectorXd;

VectorXd vec(std::initializer_list<double> v) {
  VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (const double x : v) r[i++] = x;
  return r;
}

TEST(MoveProfile, OneJointTrapezoidIsTheClosedForm) {
  // d = 1 rad, v = 1 rad/s, a = 2 rad/s²: 0.5 s to full speed (0.25 rad), 0.5 s cruise, 0.5 s braking.
  const auto m = ls::MoveProfile::rest_to_rest(vec({0.0}), vec({1.0}), vec({1.0}), vec({2.0}));
  EXPECT_TRUE(m.accelerated());
  EXPECT_FALSE(m.triangular());
  EXPECT_NEAR(m.duration(), 1.5, 1e-15);
  EXPECT_NEAR(m.ramp_time(), 0.5, 1e-15);
  EXPECT_NEAR(m.position(0.5)[0], 0.25, 1e-15);
  EXPECT_NEAR(m.position(0.75)[0], 0.5, 1e-15);
  EXPECT_NEAR(m.position(1.0)[0], 0.75, 1e-15);
  EXPECT_NEAR(m.position(1.5)[0], 1.0, 1e-15);
  EXPECT_NEAR(m.velocity(0.25)[0], 0.5, 1e-15);
  EXPECT_NEAR(m.velocity(0.75)[0], 1.0, 1e-15);
  EXPECT_NEAR(m.acceleration(0.25)[0], 2.0, 1e-15);
  EXPECT_NEAR(m.acceleration(0.75)[0], 0.0, 1e-15);
  EXPECT_NEAR(m.acceleration(1.25)[0], -2.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.duration(), lc::TrapezoidalTime<1>::rest_to_rest(1.0, 1.0, 2.0));
}

TEST(MoveProfile, AShortMoveNeverReachesFullSpeed) {
  // d = 0.1 rad with v = 1, a = 2: a triangle of 2·sqrt(d/a) = 0.4472 s, peak speed sqrt(a·d) = 0.4472 rad/s.
  const auto m = ls::MoveProfile::rest_to_rest(vec({0.3}), vec({0.2}), vec({1.0}), vec({2.0}));
  EXPECT_TRUE(m.triangular());
  EXPECT_NEAR(m.duration(), 2 * std::sqrt(0.05), 1e-15);
  EXPECT_NEAR(std::abs(m.velocity(m.duration() / 2)[0]), std::sqrt(0.2), 1e-14);
  EXPECT_LT(std::abs(m.velocity(m.duration() / 2)[0]), 1.0);
  EXPECT_NEAR(m.position(m.duration() / 2)[0], 0.25, 1e-15);
  EXPECT_NEAR(m.position(m.duration())[0], 0.2, 1e-15);
  // The switch: d = v²/a is both a triangle and a trapezoid without cruise.
  const auto edge = ls::MoveProfile::rest_to_rest(vec({0.0}), vec({0.5}), vec({1.0}), vec({2.0}));
  EXPECT_NEAR(edge.duration(), 1.0, 1e-15);
}

TEST(MoveProfile, SeveralJointsStartAndStopTogetherWithinEveryLimit) {
  laserseq::Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng.uniform(0, 9));
    VectorXd a(n), b(n), v(n), acc(n);
    for (int j = 0; j < n; ++j) {
      a[j] = rng.uniform(-3, 3);
      b[j] = rng.uniform(-3, 3) * (rng.uniform(0, 1) < 0.2 ? 0.01 : 1.0);
      v[j] = rng.uniform(0.5, 5);
      acc[j] = rng.uniform(1, 20);
    }
    const auto m = ls::MoveProfile::rest_to_rest(a, b, v, acc);
    // No joint alone could be faster than the synchronised move; the slowest joint alone is at most as fast.
    double slowest = 0;
    for (int j = 0; j < n; ++j)
      slowest = std::max(slowest, lc::TrapezoidalTime<1>::rest_to_rest(std::abs(b[j] - a[j]), v[j], acc[j]));
    EXPECT_GE(m.duration(), slowest * (1 - 1e-12));
    // Sampled densely: within the limits, on the line, at rest at both ends.
    const int steps = 2000;
    for (int k = 0; k <= steps; ++k) {
      const double t = m.duration() * k / steps;
      const VectorXd q = m.position(t), qd = m.velocity(t), qdd = m.acceleration(t);
      const double s = m.fraction(t);
      EXPECT_LE((q - (a + s * (b - a))).cwiseAbs().maxCoeff(), 1e-12);
      for (int j = 0; j < n; ++j) {
        EXPECT_LE(std::abs(qd[j]), v[j] * (1 + 1e-12));
        EXPECT_LE(std::abs(qdd[j]), acc[j] * (1 + 1e-12));
      }
    }
    EXPECT_LE(m.velocity(0).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LE(m.velocity(m.duration()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE((m.position(m.duration()) - b).cwiseAbs().maxCoeff(), 1e-12);
    // Some joint is at its speed or acceleration limit (time-optimal for the line).
    double used = 0;
    for (int k = 0; k <= steps; ++k) {
      const double t = m.duration() * k / steps;
      for (int j = 0; j < n; ++j)
        used = std::max({used, std::abs(m.velocity(t)[j]) / v[j], std::abs(m.acceleration(t)[j]) / acc[j]});
    }
    EXPECT_NEAR(used, 1.0, 1e-9);
    // The duration is the metric's.
    EXPECT_NEAR(m.duration(), lc::synchronized_move_time((b - a).cwiseAbs().cwiseQuotient(v).maxCoeff(),
                                                         (b - a).cwiseAbs().cwiseQuotient(acc).maxCoeff()),
                1e-15);
  }
}

TEST(MoveProfile, PositionIsTheIntegralOfVelocityAndVelocityOfAcceleration) {
  const auto m = ls::MoveProfile::rest_to_rest(vec({0.0, 1.0, -2.0}), vec({1.2, 0.7, -1.0}), vec({1.0, 2.0, 1.5}),
                                               vec({3.0, 1.0, 8.0}));
  const int steps = 200000;
  const double dt = m.duration() / steps;
  VectorXd q = m.start(), qd = VectorXd::Zero(3);
  for (int k = 0; k < steps; ++k) {  // midpoint rule
    const double t = (k + 0.5) * dt;
    q += m.velocity(t) * dt;
    qd += m.acceleration(t) * dt;
    if (k % 20000 == 0) {
      EXPECT_LE((q - m.position((k + 1) * dt)).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LE((qd - m.velocity((k + 1) * dt)).cwiseAbs().maxCoeff(), 1e-4);
    }
  }
  EXPECT_LE((q - vec({1.2, 0.7, -1.0})).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(MoveProfile, TimeAtInvertsFraction) {
  for (const bool acc : {true, false}) {
    const auto m = ls::MoveProfile::rest_to_rest(vec({0.0, 0.0}), vec({2.0, -0.3}), vec({1.0, 1.0}),
                                                 acc ? vec({2.0, 2.0}) : VectorXd());
    EXPECT_EQ(m.accelerated(), acc);
    for (int k = 0; k <= 100; ++k) {
      const double s = k / 100.0;
      EXPECT_NEAR(m.fraction(m.time_at(s)), s, 1e-12);
    }
  }
}

TEST(MoveProfile, ZeroLengthMovesTakeNoTime) {
  const auto m = ls::MoveProfile::rest_to_rest(vec({0.5, -1}), vec({0.5, -1}), vec({1, 1}), vec({1, 1}));
  EXPECT_EQ(m.duration(), 0.0);
  EXPECT_EQ(m.position(0.0), vec({0.5, -1}));
  EXPECT_EQ(m.velocity(0.0), vec({0, 0}));
  const auto path = ls::move_path(m, 2);
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path.back().t, 0.0);
}

TEST(MoveProfile, WithoutAccelerationsItIsThePerJointTime) {
  const auto m = ls::MoveProfile::rest_to_rest(vec({0, 0}), vec({1, -3}), vec({2, 1}), VectorXd());
  EXPECT_FALSE(m.accelerated());
  EXPECT_NEAR(m.duration(), 3.0, 1e-15);
  EXPECT_NEAR(m.velocity(1.0)[1], -1.0, 1e-15);
}

TEST(MoveProfile, BadLimitsAreErrors) {
  EXPECT_THROW((void)ls::MoveProfile::rest_to_rest(vec({0}), vec({1}), vec({0.0}), VectorXd()), laserseq::Error);
  EXPECT_THROW((void)ls::MoveProfile::rest_to_rest(vec({0}), vec({1}), vec({1.0}), vec({-1.0})), laserseq::Error);
  EXPECT_THROW((void)ls::MoveProfile::rest_to_rest(vec({0}), vec({NAN}), vec({1.0}), VectorXd()), laserseq::Error);
  EXPECT_THROW((void)ls::MoveProfile::rest_to_rest(vec({0}), vec({1, 2}), vec({1.0}), VectorXd()), laserseq::Error);
}

TEST(MovePath, SamplesAreOnTheLineAndTimedByTheProfile) {
  const auto m = ls::MoveProfile::rest_to_rest(vec({0, 0, 0}), vec({0.5, -0.2, 0.01}), vec({1, 1, 100}),
                                               vec({2, 2, 1e4}));
  const auto path = ls::move_path(m, 2);
  ASSERT_EQ(path.size(), 51u);  // 0.5 rad in steps of at most 0.01 rad
  for (const auto& p : path) EXPECT_LE((p.q - m.position(p.t)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(path.back().t, m.duration());
  // Faster in the middle: equal steps of the way take less time there.
  EXPECT_LT(path[26].t - path[25].t, path[1].t - path[0].t);
}

TEST(MoveTime, IsThePerJointTimeWithoutAccelerationsAndTheProfileWithThem) {
  const auto limits =
      laserseq::io::make_system(laserseq::io::with_default_accelerations(laserseq::io::default_cell())).limits();
  ASSERT_TRUE(limits.has_acceleration());
  const lc::MoveTime<9> timed(limits);
  const lc::MoveTime<9> speed(limits, lc::MoveTiming::kSpeed);
  const lc::PerJointTime<9> per_joint(limits);
  EXPECT_EQ(timed.name(), "synchronised trapezoidal time");
  EXPECT_EQ(speed.name(), "per-joint time");
  laserseq::Rng rng(3);
  for (int k = 0; k < 1000; ++k) {
    Eigen::Matrix<double, 9, 1> a, b;
    for (int j = 0; j < 9; ++j) {
      a[j] = rng.uniform(limits.lower[j], limits.upper[j]);
      b[j] = rng.uniform(limits.lower[j], limits.upper[j]);
    }
    EXPECT_EQ(speed(a, b), per_joint(a, b));
    EXPECT_NEAR(timed(a, b), ls::MoveProfile::rest_to_rest(a, b, limits).duration(), 1e-12);
    EXPECT_GE(timed(a, b), per_joint(a, b));
  }
  auto no_acc = limits;
  no_acc.max_acceleration.setZero();
  EXPECT_THROW((lc::MoveTime<9>(no_acc, lc::MoveTiming::kAcceleration)), laserseq::Error);
  EXPECT_EQ(lc::MoveTime<9>(no_acc).timing(), lc::MoveTiming::kSpeed);
}

TEST(SampleAccelerations, AreExactOnAQuadraticAndCountTheRestAtTheEnds) {
  // q(t) = 0.5 · 3 · t² sampled at uneven times, from rest at t = 0: the accelerations are 3 exactly, at the
  // first sample too (from rest there, the first step's mean velocity 1.5 · 0.01 reached over half of it).
  std::vector<laserseq::io::TrajectoryPoint> traj;
  for (const double t : {0.0, 0.01, 0.025, 0.03, 0.05, 0.08}) traj.push_back({t, vec({1.5 * t * t})});
  const Eigen::MatrixXd acc = ls::sample_accelerations(traj);
  for (Eigen::Index i = 0; i + 1 < acc.cols(); ++i) EXPECT_NEAR(acc(0, i), 3.0, 1e-9) << i;
  // At the end it stops from the last step's mean velocity within half that step.
  const double v_last = 1.5 * (0.08 * 0.08 - 0.05 * 0.05) / 0.03;
  EXPECT_NEAR(acc(0, acc.cols() - 1), -v_last / 0.015, 1e-9);
}

}  // namespace
