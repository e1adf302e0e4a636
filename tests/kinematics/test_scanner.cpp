// Two-mirror scanner: the data README's closed form falls out of the reflection model, solve inverts beam,
// out-of-range points are reported, solve_unlimited extends solve beyond the range.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/scanner.hpp>
#include <limits>
#include <numbers>

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using laserseq::Vec3;
constexpr double kDeg = std::numbers::pi / 180;

lk::TwoMirrorScanner head(double e, double w, double range_deg = 10, double focus = 0.05) {
  lk::TwoMirrorScannerParameters p;
  p.mirror_spacing = e;
  p.working_distance = w;
  p.limits.lower = Eigen::Vector3d(-range_deg * kDeg, -range_deg * kDeg, -focus);
  p.limits.upper = Eigen::Vector3d(range_deg * kDeg, range_deg * kDeg, focus);
  return lk::TwoMirrorScanner(p);
}

TEST(TwoMirrorScanner, ReflectionModelGivesTheClosedFormOnAPlane) {
  Rng rng(3);
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    const double e = rng.uniform(0.01, 0.1), w = rng.uniform(0.3, 1.5), h = rng.uniform(0.2, 2.0);
    const auto s = head(e, w, 12.5);
    const double phi1 = rng.uniform(-12.5, 12.5) * kDeg, phi2 = rng.uniform(-12.5, 12.5) * kDeg;
    const double t1 = 2 * phi1, t2 = 2 * phi2;  // optical = twice mechanical
    const Vec3 closed((h / std::cos(t2) + e) * std::tan(t1), h * std::tan(t2), h);
    worst = std::max(worst, (s.spot_on_plane(phi1, phi2, h) - closed).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(worst, 2e-15);
}

TEST(TwoMirrorScanner, FocusOnThePlaneNeedsTheClosedFormShift) {
  const auto s = head(0.04, 0.5, 10, 0.2);
  Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    const double phi1 = rng.uniform(-10, 10) * kDeg, phi2 = rng.uniform(-10, 10) * kDeg, h = rng.uniform(0.45, 0.6);
    const double delta = s.focus_offset_for_plane(phi1, phi2, h);
    const Vec3 f = s.head_beam(Eigen::Vector3d(phi1, phi2, delta)).translation();
    ASSERT_NEAR(f.z(), h, 1e-14);
    ASSERT_LT((f - s.spot_on_plane(phi1, phi2, h)).norm(), 1e-14);
  }
}

TEST(TwoMirrorScanner, FocusShiftFiguresOfTheDataReadme) {
  // e = 40 mm, h = 800 mm: 18.8 mm at 6° mechanical on one mirror, 108 mm at 10° on both.
  const auto s = head(0.04, 0.8);
  EXPECT_NEAR(s.focus_offset_for_plane(6 * kDeg, 0, 0.8), 0.0188, 0.00005);
  EXPECT_NEAR(s.focus_offset_for_plane(10 * kDeg, 10 * kDeg, 0.8), 0.1085, 0.0005);  // "108 mm"
}

TEST(TwoMirrorScanner, ZeroJointsGiveTheNominalFocusOnTheHeadAxis) {
  const lk::TwoMirrorScanner s;
  const Pose b = s.head_beam(Eigen::Vector3d::Zero());
  EXPECT_LT((b.translation() - Vec3(0, 0, 0.5)).norm(), 1e-15);
  EXPECT_TRUE(b.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(s.beam(Eigen::Vector3d::Zero()).isApprox(s.mount() * b, 1e-15));
  // Positive angles move the spot towards +x and +y.
  EXPECT_GT(s.head_beam(Eigen::Vector3d(0.05, 0, 0)).translation().x(), 0);
  EXPECT_GT(s.head_beam(Eigen::Vector3d(0, 0.05, 0)).translation().y(), 0);
}

TEST(TwoMirrorScanner, FocusMovesAlongTheBeamZ) {
  const lk::TwoMirrorScanner s;
  Rng rng(5);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d u(rng.uniform(-0.17, 0.17), rng.uniform(-0.17, 0.17), rng.uniform(-0.05, 0.0));
    const Pose a = s.head_beam(u);
    const Pose b = s.head_beam(Eigen::Vector3d(u[0], u[1], u[2] + 0.03));
    ASSERT_LT((b.translation() - a.translation() - 0.03 * a.linear().col(2)).norm(), 1e-15);
  }
}

TEST(TwoMirrorScanner, SolveInvertsBeam) {
  const lk::TwoMirrorScanner s;
  Rng rng(6);
  for (int i = 0; i < 10000; ++i) {
    Eigen::Vector3d u;
    for (int j = 0; j < 3; ++j) u[j] = rng.uniform(s.limits().lower[j], s.limits().upper[j]);
    const auto r = s.solve(s.head_beam(u).translation());
    ASSERT_TRUE(r.ok()) << lk::to_string(r.status);
    ASSERT_LT((r.u - u).lpNorm<Eigen::Infinity>(), 1e-13) << u.transpose();
    const auto rf = s.solve_flange(s.beam(u).translation());
    ASSERT_TRUE(rf.ok());
    ASSERT_LT((rf.u - u).lpNorm<Eigen::Infinity>(), 1e-12);
  }
}

TEST(TwoMirrorScanner, OutOfRangePointsAreReportedWithTheReason) {
  const lk::TwoMirrorScanner s;
  EXPECT_EQ(s.solve(Vec3(0.3, 0, 0.5)).status, lk::ScanStatus::kMirror1OutOfRange);
  EXPECT_EQ(s.solve(Vec3(0, -0.3, 0.5)).status, lk::ScanStatus::kMirror2OutOfRange);
  EXPECT_EQ(s.solve(Vec3(0, 0, 0.6)).status, lk::ScanStatus::kFocusOutOfRange);
  EXPECT_EQ(s.solve(Vec3(0, 0, 0.4)).status, lk::ScanStatus::kFocusOutOfRange);
  EXPECT_EQ(s.solve(Vec3(0, 0, -0.5)).status, lk::ScanStatus::kBehindHead);
  EXPECT_EQ(s.solve(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0.5)).status, lk::ScanStatus::kInvalidInput);
  EXPECT_TRUE(s.solve(Vec3(0.05, 0.05, 0.51)).ok());
  EXPECT_FALSE(static_cast<bool>(s.solve(Vec3(0, 0, 0.6))));
  EXPECT_EQ(lk::to_string(lk::ScanStatus::kFocusOutOfRange), "focus shift out of range");
  // Exactly at the mirror limit is still in range.
  const auto edge = s.solve(s.head_beam(Eigen::Vector3d(s.limits().upper[0], s.limits().lower[1], 0.05)).translation());
  EXPECT_TRUE(edge.ok());
}

// solve_unlimited: solve's joints inside the range, and beyond it the joints whose beam still puts the focus
// on the point (outside the limits); nothing behind the head or for NaN.
TEST(TwoMirrorScanner, SolveUnlimitedExtendsSolveBeyondTheRange) {
  const lk::TwoMirrorScanner s;
  Rng rng(7);
  for (int i = 0; i < 10000; ++i) {
    Eigen::Vector3d u;
    for (int j = 0; j < 3; ++j) {
      const double lo = s.limits().lower[j], hi = s.limits().upper[j];
      u[j] = rng.uniform(lo - 0.5 * (hi - lo), hi + 0.5 * (hi - lo));  // inside and up to half a range outside
    }
    const Vec3 p = s.head_beam(u).translation();
    Eigen::Vector3d v;
    ASSERT_TRUE(s.solve_unlimited(p, v));
    ASSERT_LT((v - u).lpNorm<Eigen::Infinity>(), 1e-12) << u.transpose();
    const auto r = s.solve(p);
    bool inside = true;
    for (int j = 0; j < 3; ++j) inside = inside && u[j] >= s.limits().lower[j] && u[j] <= s.limits().upper[j];
    ASSERT_EQ(r.ok(), inside) << u.transpose();
    if (inside) {
      ASSERT_LT((r.u - v).lpNorm<Eigen::Infinity>(), 1e-13);
    }
  }
  Eigen::Vector3d v;
  EXPECT_FALSE(s.solve_unlimited(Vec3(0, 0, -0.5), v));
  EXPECT_FALSE(s.solve_unlimited(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0.5), v));
}

TEST(TwoMirrorScanner, InvalidParametersAreRejected) {
  lk::TwoMirrorScannerParameters p;
  p.mirror_spacing = 0;
  EXPECT_THROW(lk::TwoMirrorScanner{p}, laserseq::Error);
  p = {};
  p.working_distance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lk::TwoMirrorScanner{p}, laserseq::Error);
  p = {};
  p.limits.upper[0] = 30 * kDeg;
  EXPECT_THROW(lk::TwoMirrorScanner{p}, laserseq::Error);
  p = {};
  p.limits.lower[2] = 0.1;  // lower > upper
  EXPECT_THROW(lk::TwoMirrorScanner{p}, laserseq::Error);
  p = {};
  p.limits.lower[2] = -0.6;  // focus before mirror 2
  EXPECT_THROW(lk::TwoMirrorScanner{p}, laserseq::Error);
  p = {};
  p.mount.linear() *= 2.0;
  EXPECT_THROW(lk::TwoMirrorScanner{p}, laserseq::Error);
}

}  // namespace
