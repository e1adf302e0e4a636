// Redundancy limits: the unit-cube mapping lands inside the limits, uniformly; validation rejects bad limits.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/sampling.hpp>
#include <numbers>

namespace {

namespace ls = laserseq::sampling;
namespace lg = laserseq::geometry;
constexpr double kDeg = std::numbers::pi / 180;

ls::RedundancyLimits box_limits() {
  lg::ProcessData p;
  p.incidence = lg::IncidenceLimits::symmetric(6 * kDeg, 4 * kDeg);
  p.rotation_min = -1.0;
  p.rotation_max = 0.5;
  laserseq::kinematics::JointLimits<3> s;
  s.lower = Eigen::Vector3d(-0.1, -0.2, -0.05);
  s.upper = Eigen::Vector3d(0.1, 0.2, 0.03);
  return ls::RedundancyLimits::from(p, s);
}

TEST(RedundancyLimits, CornersOfTheUnitCubeMapToTheBoxCorners) {
  const auto l = box_limits();
  const auto lo = l.map_unit({0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(lo.work, -4 * kDeg);
  EXPECT_DOUBLE_EQ(lo.travel, -6 * kDeg);
  EXPECT_DOUBLE_EQ(lo.rotation, -1.0);
  EXPECT_TRUE(lo.scanner.isApprox(Eigen::Vector3d(-0.1, -0.2, -0.05)));
  const auto v = lo.vector();
  EXPECT_DOUBLE_EQ(v[0], lo.work);
  EXPECT_DOUBLE_EQ(v[1], lo.travel);
  EXPECT_DOUBLE_EQ(v[5], -0.05);
  const auto hi = l.map_unit({1, 1, 1, 1, 1, 1});
  EXPECT_NEAR(hi.travel, 6 * kDeg, 1e-15);
  EXPECT_NEAR(hi.scanner[2], 0.03, 1e-15);
  EXPECT_TRUE(l.admits(lo));
  EXPECT_TRUE(l.admits(hi, 1e-12));
}

TEST(RedundancyLimits, AdmitsRejectsEachLimit) {
  const auto l = box_limits();
  const auto mid = l.map_unit({0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  ASSERT_TRUE(l.admits(mid));
  auto s = mid;
  s.travel = 7 * kDeg;
  EXPECT_FALSE(l.admits(s));
  s = mid;
  s.work = -5 * kDeg;
  EXPECT_FALSE(l.admits(s));
  s = mid;
  s.rotation = 0.6;
  EXPECT_FALSE(l.admits(s));
  s.rotation = 0.4 + 2 * std::numbers::pi;  // the same angle as 0.4, inside modulo 2π
  EXPECT_TRUE(l.admits(s));
  s = mid;
  s.scanner[2] = 0.031;
  EXPECT_FALSE(l.admits(s));
  s.scanner[2] = std::nan("");
  EXPECT_FALSE(l.admits(s));
}

TEST(RedundancyLimits, ConeSamplesStayInTheCone) {
  ls::RedundancyLimits l;
  l.incidence = lg::IncidenceLimits::cone_of(10 * kDeg);
  laserseq::Rng rng(3);
  double max_angle = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto s = l.map_unit({rng.uniform01(), rng.uniform01(), rng.uniform01(), 0, 0, 0});
    const double t = std::acos(std::cos(s.travel) * std::cos(s.work));
    max_angle = std::max(max_angle, t);
    ASSERT_TRUE(l.admits_incidence(s.travel, s.work, 1e-12)) << i;
    ASSERT_TRUE(l.incidence.admits(s.travel, s.work) || t > 10 * kDeg - 1e-12);
  }
  EXPECT_GT(max_angle, 9.9 * kDeg);  // reaches the rim
  // u0 = 1 is the rim, u0 = 0 the axis; u1 = 0.25 turns the beam towards +y of the kerf (β > 0, α = 0).
  const auto rim = l.map_unit({1.0, 0.25, 0, 0, 0, 0});
  EXPECT_NEAR(rim.work, 10 * kDeg, 1e-12);
  EXPECT_NEAR(rim.travel, 0.0, 1e-12);
  const auto axis = l.map_unit({0.0, 0.7, 0, 0, 0, 0});
  EXPECT_NEAR(axis.work, 0.0, 1e-15);
  EXPECT_NEAR(axis.travel, 0.0, 1e-15);
}

TEST(RedundancyLimits, TheMappedBeamDirectionMatchesBeamFrame) {
  // map_unit's (α, β) for a cone, fed to kinematics::beam_frame, give a beam at the sampled polar angle.
  ls::RedundancyLimits l;
  l.incidence = lg::IncidenceLimits::cone_of(20 * kDeg);
  for (double u0 : {0.1, 0.5, 0.9}) {
    for (double u1 : {0.0, 0.3, 0.6, 0.95}) {
      const auto s = l.map_unit({u0, u1, 0.2, 0, 0, 0});
      const laserseq::Pose kerf = laserseq::Pose::Identity();
      const auto beam = laserseq::kinematics::beam_frame(kerf, s.incidence());
      const double cos_t = 1.0 - u0 * (1.0 - std::cos(20 * kDeg));
      EXPECT_NEAR(laserseq::kinematics::incidence_angle(kerf, beam), std::acos(cos_t), 1e-12);
      const Eigen::Vector3d d = beam.linear().col(2);
      const double psi = std::atan2(d.y(), d.x());
      EXPECT_NEAR(std::remainder(psi - 2 * std::numbers::pi * u1, 2 * std::numbers::pi), 0.0, 1e-9);
    }
  }
}

TEST(RedundancyLimits, ValidateRejectsBadLimits) {
  auto l = box_limits();
  EXPECT_NO_THROW(l.validate("t"));
  l.scanner_lower[1] = 0.5;
  EXPECT_THROW(l.validate("t"), laserseq::Error);
  l = box_limits();
  l.rotation_min = 1.0;
  EXPECT_THROW(l.validate("t"), laserseq::Error);
  l = box_limits();
  l.incidence.travel_max = 95 * kDeg;
  EXPECT_THROW(l.validate("t"), laserseq::Error);
  lg::ProcessData p;
  p.speed = -1;
  EXPECT_THROW(ls::RedundancyLimits::from(p, laserseq::kinematics::JointLimits<3>{}), laserseq::Error);
}

}  // namespace
