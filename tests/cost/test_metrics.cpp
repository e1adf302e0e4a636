// cost/metrics.hpp against oracles: hand formulas on random vectors, the trapezoidal time against a
// simulated time-optimal profile, and the triangle/trapezoid switch point.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/cost/metrics.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <limits>
#include <string>
#include <type_traits>

namespace {

namespace lc = laserseq::cost;
namespace lk = laserseq::kinematics;
using Q9 = Eigen::Matrix<double, 9, 1>;
using laserseq::Rng;

Q9 random_q(Rng& rng, double range = 3.0) {
  Q9 q;
  for (int j = 0; j < 9; ++j) q[j] = rng.uniform(-range, range);
  return q;
}
Q9 random_positive(Rng& rng, double lo, double hi) {
  Q9 v;
  for (int j = 0; j < 9; ++j) v[j] = rng.uniform(lo, hi);
  return v;
}

// Time-optimal rest-to-rest motion over `d` with |v| <= vmax and |a| <= amax, simulated with a fixed step:
// accelerate (up to vmax) while the braking distance v²/2a is short of what is left, then brake. Returns
// the time and the peak speed. The error is O(dt).
struct Simulated {
  double time = 0;
  double peak = 0;
};
Simulated simulate(double d, double vmax, double amax, double dt) {
  double x = 0, v = 0, t = 0;
  Simulated s;
  while (true) {
    const double left = d - x;
    if (left <= 0 || (v <= 0 && t > 0)) break;
    double a = 0;
    if (v * v / (2 * amax) >= left) {
      a = -v * v / (2 * left);  // brake to stop exactly at d (amax, but for the step's granularity)
    } else if (v < vmax) {
      a = amax;
    }
    double v1 = std::clamp(v + a * dt, 0.0, vmax);
    // Do not run past the target: the last step covers exactly what is left.
    double step = 0.5 * (v + v1) * dt;
    if (step >= left && v + v1 > 0) {
      t += 2 * left / (v + v1);
      x = d;
      break;
    }
    x += step;
    v = v1;
    t += dt;
    s.peak = std::max(s.peak, v);
  }
  s.time = t;
  return s;
}

TEST(PerJointTime, EqualsTheHandFormula) {
  Rng rng(1);
  for (int i = 0; i < 2000; ++i) {
    const Q9 v = random_positive(rng, 0.1, 10.0);
    const lc::PerJointTime<9> m(v);
    const Q9 a = random_q(rng), b = random_q(rng);
    double t = 0;
    int at = 0;
    for (int j = 0; j < 9; ++j) {
      const double tj = std::abs(b[j] - a[j]) / v[j];
      if (tj > t) {
        t = tj;
        at = j;
      }
    }
    ASSERT_EQ(m(a, b), t);
    ASSERT_EQ(m(b, a), t);
    ASSERT_EQ(m.limiting_joint(a, b), at);
  }
}

TEST(PerJointTime, FromJointLimitsAndExpressions) {
  const lk::JointLimits<6> l = lk::kr120r2500pro_limits();
  const lc::PerJointTime m(l);  // N deduced
  static_assert(std::is_same_v<decltype(m), const lc::PerJointTime<6>>);
  Eigen::Matrix<double, 6, 1> a = Eigen::Matrix<double, 6, 1>::Zero(), b = a;
  b[0] = l.max_velocity[0];  // one second of a1
  EXPECT_DOUBLE_EQ(m(a, b), 1.0);
  EXPECT_DOUBLE_EQ(m(a, 2.0 * b), 2.0);  // any Eigen expression
  EXPECT_EQ(m(a, a), 0.0);
  EXPECT_EQ(m.limiting_joint(a, a), 0);
}

TEST(PerJointTime, NanPropagates) {
  const lc::PerJointTime<9> m(Q9::Ones());
  Q9 a = Q9::Zero(), b = Q9::Ones();
  for (int j = 0; j < 9; ++j) {
    Q9 c = b;
    c[j] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(m(a, c))) << "joint " << j;
  }
}

TEST(PerJointTime, RejectsBadSpeeds) {
  Q9 v = Q9::Ones();
  v[2] = 0.0;
  try {
    lc::PerJointTime<9> m(v);
    FAIL() << "accepted a zero speed";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
  }
  v[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(lc::PerJointTime<9>{v}, laserseq::Error);
}

TEST(TrapezoidalTime, MatchesASimulatedTimeOptimalProfile) {
  Rng rng(2);
  for (int i = 0; i < 300; ++i) {
    const double v = rng.uniform(0.2, 5.0), a = rng.uniform(0.5, 20.0);
    // Distances on both sides of the switch point v²/a.
    const double d = v * v / a * std::exp(rng.uniform(-3.0, 3.0));
    const double closed = lc::TrapezoidalTime<1>::rest_to_rest(d, v, a);
    const double dt = closed * 1e-4;
    const Simulated s = simulate(d, v, a, dt);
    ASSERT_NEAR(s.time, closed, 1e-3 * closed) << "d " << d << " v " << v << " a " << a;
    ASSERT_LE(s.peak, v * (1 + 1e-12));
  }
}

TEST(TrapezoidalTime, TriangleBelowTheSwitchPointTrapezoidAbove) {
  const double v = 2.0, a = 5.0, dstar = v * v / a;
  const lc::TrapezoidalTime<1> m{Eigen::Matrix<double, 1, 1>(v), Eigen::Matrix<double, 1, 1>(a)};
  EXPECT_DOUBLE_EQ(m.switch_distance()[0], dstar);
  // Continuous at the switch point, where both profiles take 2v/a …
  EXPECT_NEAR(lc::TrapezoidalTime<1>::rest_to_rest(dstar * (1 - 1e-9), v, a), 2 * v / a, 1e-8);
  EXPECT_NEAR(lc::TrapezoidalTime<1>::rest_to_rest(dstar * (1 + 1e-9), v, a), 2 * v / a, 1e-8);
  // … and so is the slope: 1/v on both sides.
  const double h = 1e-7;
  const double left =
      (lc::TrapezoidalTime<1>::rest_to_rest(dstar, v, a) - lc::TrapezoidalTime<1>::rest_to_rest(dstar - h, v, a)) / h;
  const double right =
      (lc::TrapezoidalTime<1>::rest_to_rest(dstar + h, v, a) - lc::TrapezoidalTime<1>::rest_to_rest(dstar, v, a)) / h;
  EXPECT_NEAR(left, 1 / v, 1e-5);
  EXPECT_NEAR(right, 1 / v, 1e-5);
  // Below the switch point the profile never reaches v; above it, it cruises at v.
  EXPECT_LT(simulate(0.9 * dstar, v, a, 1e-6).peak, v * 0.99);
  EXPECT_NEAR(simulate(1.1 * dstar, v, a, 1e-6).peak, v, 1e-12);
  // The closed forms themselves.
  EXPECT_DOUBLE_EQ(lc::TrapezoidalTime<1>::rest_to_rest(0.25 * dstar, v, a), 2 * std::sqrt(0.25 * dstar / a));
  EXPECT_DOUBLE_EQ(lc::TrapezoidalTime<1>::rest_to_rest(3 * dstar, v, a), 3 * dstar / v + v / a);
  EXPECT_EQ(lc::TrapezoidalTime<1>::rest_to_rest(0.0, v, a), 0.0);
}

TEST(TrapezoidalTime, IsTheSlowestJointAndNeverFasterThanPerJointTime) {
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Q9 v = random_positive(rng, 0.5, 5.0), acc = random_positive(rng, 1.0, 30.0);
    const lc::TrapezoidalTime<9> m(v, acc);
    const lc::PerJointTime<9> p(v);
    const Q9 a = random_q(rng, 1.0), b = random_q(rng, 1.0);
    double t = 0;
    for (int j = 0; j < 9; ++j)
      t = std::max(t, lc::TrapezoidalTime<1>::rest_to_rest(std::abs(b[j] - a[j]), v[j], acc[j]));
    ASSERT_NEAR(m(a, b), t, 1e-15 * t);
    ASSERT_GE(m(a, b), p(a, b));
    ASSERT_EQ(m(a, b), m(b, a));
  }
  // With unbounded acceleration it is the per-joint time.
  const Q9 v = Q9::Constant(2.0);
  const lc::TrapezoidalTime<9> fast(v, Q9::Constant(1e12));
  const Q9 a = Q9::Zero(), b = Q9::LinSpaced(0.1, 0.9);
  EXPECT_NEAR(fast(a, b), lc::PerJointTime<9>(v)(a, b), 1e-9);
}

TEST(TrapezoidalTime, NeedsAccelerations) {
  const auto l = lk::kr120r2500pro_limits();  // the datasheet gives none
  ASSERT_FALSE(l.has_acceleration());
  try {
    lc::TrapezoidalTime<6> m(l);
    FAIL() << "built without accelerations";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("acceleration"), std::string::npos) << e.what();
  }
  auto with = l;
  with.max_acceleration.setConstant(5.0);
  EXPECT_NO_THROW(lc::TrapezoidalTime<6>{with});
  EXPECT_THROW((lc::TrapezoidalTime<9>(Q9::Ones(), -Q9::Ones())), laserseq::Error);
}

TEST(WeightedDistance, EqualsTheHandFormulas) {
  Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    Q9 w = random_positive(rng, 0.0, 3.0);
    w[i % 9] = 0.0;  // zero weights are allowed
    const Q9 a = random_q(rng), b = random_q(rng);
    double l2 = 0, l1 = 0;
    for (int j = 0; j < 9; ++j) {
      l2 += w[j] * (b[j] - a[j]) * (b[j] - a[j]);
      l1 += w[j] * std::abs(b[j] - a[j]);
    }
    ASSERT_NEAR(lc::WeightedDistance<9>(w)(a, b), std::sqrt(l2), 1e-14 * std::sqrt(l2));
    ASSERT_NEAR(lc::WeightedDistance<9>(w, lc::DistanceNorm::kManhattan)(a, b), l1, 1e-14 * l1);
  }
}

TEST(WeightedDistance, TimeScaledWeightsGiveSeconds) {
  Rng rng(5);
  lk::JointLimits<9> l;
  l.max_velocity = random_positive(rng, 0.5, 5.0);
  const auto l2 = lc::WeightedDistance<9>::time_scaled(l);
  const auto l1 = lc::WeightedDistance<9>::time_scaled(l, lc::DistanceNorm::kManhattan);
  const lc::PerJointTime<9> inf(l);
  for (int i = 0; i < 1000; ++i) {
    const Q9 a = random_q(rng), b = random_q(rng);
    const Q9 t = (b - a).cwiseAbs().cwiseQuotient(l.max_velocity);  // per-joint times
    ASSERT_NEAR(l2(a, b), t.norm(), 1e-13 * t.norm());
    ASSERT_NEAR(l1(a, b), t.sum(), 1e-13 * t.sum());
    // Norm inequalities: ‖t‖∞ <= ‖t‖₂ <= ‖t‖₁ <= 9 ‖t‖∞.
    ASSERT_LE(inf(a, b), l2(a, b) * (1 + 1e-14));
    ASSERT_LE(l2(a, b), l1(a, b) * (1 + 1e-14));
    ASSERT_LE(l1(a, b), 9 * inf(a, b) * (1 + 1e-14));
  }
}

TEST(WeightedDistance, RejectsBadWeights) {
  Q9 w = Q9::Ones();
  w[4] = -1;
  EXPECT_THROW(lc::WeightedDistance<9>{w}, laserseq::Error);
  w[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lc::WeightedDistance<9>{w}, laserseq::Error);
  EXPECT_THROW(lc::WeightedDistance<9>{Q9::Zero()}, laserseq::Error);
}

}  // namespace

// Every member of every class template compiled at least once.
template class laserseq::cost::PerJointTime<9>;
template class laserseq::cost::TrapezoidalTime<9>;
template class laserseq::cost::WeightedDistance<9>;
template class laserseq::cost::PerJointTime<1>;
template class laserseq::cost::TrapezoidalTime<1>;
template class laserseq::cost::WeightedDistance<1>;
