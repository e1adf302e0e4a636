// Joint limits, the solution set, and the private helpers the closed forms rely on.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/detail/fast_math.hpp>
#include <laserseq/kinematics/detail/periodic.hpp>
#include <laserseq/kinematics/joint_limits.hpp>
#include <laserseq/kinematics/solution_set.hpp>
#include <limits>
#include <numbers>
#include <string>

namespace {

namespace lk = laserseq::kinematics;
constexpr double kPi = std::numbers::pi;

TEST(JointLimits, ValidationNamesTheJointAndValue) {
  auto l = lk::JointLimits<3>::symmetric(1.0, 2.0);
  EXPECT_NO_THROW(l.validate("x"));
  l.lower[1] = 2.0;
  try {
    l.validate("MyRobot");
    FAIL();
  } catch (const laserseq::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("MyRobot"), std::string::npos) << m;
    EXPECT_NE(m.find("joint 2"), std::string::npos) << m;
  }
  l = lk::JointLimits<3>::symmetric(1.0, 2.0);
  l.max_acceleration = Eigen::Vector3d(1, -1, 1);
  EXPECT_THROW(l.validate("x"), laserseq::Error);
  EXPECT_THROW(lk::JointLimits<2>::symmetric(std::numeric_limits<double>::quiet_NaN(), 1.0), laserseq::Error);
}

TEST(JointLimits, DegreesContainsAndConcatenate) {
  const auto l = lk::JointLimits<2>::from_degrees({-90, 0}, {90, 180}, {180, 90});
  EXPECT_DOUBLE_EQ(l.upper[0], kPi / 2);
  EXPECT_DOUBLE_EQ(l.max_velocity[1], kPi / 2);
  EXPECT_TRUE(l.contains(Eigen::Vector2d(0.1, 0.1)));
  EXPECT_FALSE(l.contains(Eigen::Vector2d(0.1, -0.1)));
  EXPECT_FALSE(l.contains(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.1)));
  const auto c = lk::concatenate(l, lk::JointLimits<1>::symmetric(0.5, 3.0));
  EXPECT_DOUBLE_EQ(c.lower[2], -0.5);
  EXPECT_DOUBLE_EQ(c.max_velocity[2], 3.0);
  EXPECT_FALSE(c.has_acceleration());
}

TEST(SolutionSet, AppendsUpToCapacityThenFlags) {
  lk::SolutionSet<2, 2> s;
  EXPECT_TRUE(s.empty());
  EXPECT_TRUE(s.push_back(Eigen::Vector2d(1, 2)));
  auto* slot = s.append_slot();
  ASSERT_NE(slot, nullptr);
  *slot = Eigen::Vector2d(3, 4);
  EXPECT_TRUE(s.full());
  EXPECT_FALSE(s.push_back(Eigen::Vector2d(5, 6)));
  EXPECT_EQ(s.append_slot(), nullptr);
  EXPECT_TRUE(s.overflowed());
  EXPECT_EQ(s[1], Eigen::Vector2d(3, 4));
  int n = 0;
  for (const auto& q : s) n += q[0] > 0 ? 1 : 0;
  EXPECT_EQ(n, 2);
  s.truncate(1);
  EXPECT_EQ(s.size(), 1u);
  s.clear();
  EXPECT_TRUE(s.empty());
  EXPECT_FALSE(s.overflowed());
}

TEST(Detail, CopiesOfRevoluteJointsInsideTheLimits) {
  lk::JointLimits<2> l;
  l.lower << -350 * kPi / 180, -1.0;
  l.upper << 350 * kPi / 180, 1.0;
  lk::SolutionSet<2, 8> out;
  EXPECT_EQ(lk::detail::append_with_copies<2>(Eigen::Vector2d(3.0, 0.5), l, 0b11u, out), 2);
  EXPECT_NEAR(out[0][0], 3.0 - 2 * kPi, 1e-15);
  EXPECT_NEAR(out[1][0], 3.0, 1e-15);
  out.clear();
  // Joint 2 revolute with a 2 rad range: 0.5 + 2π is brought back to 0.5.
  EXPECT_EQ(lk::detail::append_with_copies<2>(Eigen::Vector2d(0.1, 0.5 + 2 * kPi), l, 0b11u, out), 1);
  EXPECT_NEAR(out[0][1], 0.5, 1e-14);
  out.clear();
  // Joint 2 prismatic: no copies.
  EXPECT_EQ(lk::detail::append_with_copies<2>(Eigen::Vector2d(0.1, 0.5 + 2 * kPi), l, 0b01u, out), 0);
  EXPECT_EQ(
      lk::detail::append_with_copies<2>(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0), l, 0b11u, out),
      0);
  EXPECT_TRUE(out.empty());
}

TEST(Detail, FastAtan2IsWithinAFewUlpOfStd) {
  laserseq::Rng rng(8);
  double worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    double y = rng.uniform(-1, 1), x = rng.uniform(-1, 1);
    if (i % 7 == 0) y *= 1e-9;
    if (i % 11 == 0) x *= 1e-12;
    worst = std::max(worst, std::abs(lk::detail::fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LE(worst, 5e-16);
  for (const double y : {0.0, -0.0, 1.0, -1.0}) {
    for (const double x : {0.0, -0.0, 1.0, -1.0}) {
      const double a = lk::detail::fast_atan2(y, x), b = std::atan2(y, x);
      EXPECT_NEAR(a, b, 5e-16) << y << " " << x;
      EXPECT_EQ(std::signbit(a), std::signbit(b)) << y << " " << x;
    }
  }
  EXPECT_TRUE(std::isnan(lk::detail::fast_atan2(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  EXPECT_EQ(lk::detail::fast_atan2(1.0, std::numeric_limits<double>::infinity()), 0.0);
}

TEST(Detail, FastSincosIsWithinAFewUlpOfStd) {
  laserseq::Rng rng(9);
  double worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double x = i % 3 == 0 ? rng.uniform(-1e-6, 1e-6) : rng.uniform(-30, 30);
    double s, c;
    lk::detail::fast_sincos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LE(worst, 5e-16);
  double s, c;
  lk::detail::fast_sincos(1e6, s, c);
  EXPECT_EQ(s, std::sin(1e6));
  lk::detail::fast_sincos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
