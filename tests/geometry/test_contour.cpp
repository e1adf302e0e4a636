#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/geometry/contour.hpp>
#include <numbers>
#include <string>
#include <vector>

namespace {

using laserseq::Pose;
using laserseq::Vec3;
using laserseq::geometry::Closure;
using laserseq::geometry::Contour;
using laserseq::geometry::ContourError;
constexpr double kPi = std::numbers::pi;

std::vector<Vec3> circle_points(double r, int n, double z = 0) {
  std::vector<Vec3> p;
  for (int k = 0; k < n; ++k) p.emplace_back(r * std::cos(2 * kPi * k / n), r * std::sin(2 * kPi * k / n), z);
  return p;
}

Contour rectangle(double w, double h) {
  return Contour("rect", {Vec3(0, 0, 0), Vec3(w, 0, 0), Vec3(w, h, 0), Vec3(0, h, 0)}, {Vec3::UnitZ()},
                 Closure::kClosed);
}

// A wavy open path on a tilted surface with a normal per point, so that frames are not trivially aligned.
Contour wavy(int n) {
  std::vector<Vec3> p, nn;
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i;
    p.emplace_back(t, 0.02 * std::sin(20 * t), 0.3 * t);
    nn.emplace_back(-0.3 + 0.1 * std::cos(7 * t), 0.05, 1.0);
  }
  return Contour("wavy", p, nn, Closure::kOpen);
}

std::size_t find_point(const Contour& c, const Vec3& p, double tol) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if ((c.point(i) - p).norm() <= tol) return i;
  return c.size();
}

TEST(Contour, DetectsAndForcesClosure) {
  const std::vector<Vec3> sq{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 0)};
  const Contour detected("a", sq, {Vec3::UnitZ()});
  EXPECT_TRUE(detected.closed());
  EXPECT_EQ(detected.size(), 4u);
  EXPECT_DOUBLE_EQ(detected.length(), 4.0);
  const Contour almost("a", {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 0.5e-6)},
                       {Vec3::UnitZ()});
  EXPECT_TRUE(almost.closed());
  const Contour forced_open("a", sq, {Vec3::UnitZ()}, Closure::kOpen);
  EXPECT_FALSE(forced_open.closed());
  EXPECT_EQ(forced_open.size(), 5u);
  EXPECT_DOUBLE_EQ(forced_open.length(), 4.0);
  const Contour forced_closed("a", {sq[0], sq[1], sq[2], sq[3]}, {Vec3::UnitZ()}, Closure::kClosed);
  EXPECT_TRUE(forced_closed.closed());
  EXPECT_DOUBLE_EQ(forced_closed.length(), 4.0);
  const Contour open("a", {sq[0], sq[1], sq[2]}, {Vec3::UnitZ()});
  EXPECT_FALSE(open.closed());
  EXPECT_DOUBLE_EQ(open.length(), 2.0);
}

// Bad geometry names the contour and the point as given.
void expect_contour_error(const std::vector<Vec3>& p, const std::vector<Vec3>& n, std::size_t point, bool normal,
                          const std::string& fragment, Closure closure = Closure::kDetect) {
  try {
    Contour c("bad-one", p, n, closure);
    ADD_FAILURE() << "no error for " << fragment;
  } catch (const ContourError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("contour \"bad-one\""), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(e.point(), point) << what;
    EXPECT_EQ(e.about_normal(), normal) << what;
  }
}

TEST(Contour, RejectsBadGeometryWithIdAndPoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Vec3 z = Vec3::UnitZ();
  expect_contour_error({Vec3(0, 0, 0)}, {z}, ContourError::npos, false, "at least 2 points");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0)}, {z}, 2, false, "repeats point 1");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, nan, 0)}, {z}, 1, false, "not finite");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(inf, 0, 0)}, {z}, 2, false, "not finite");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3::Zero()}, 0, true, "zero length");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {z, Vec3(0, 0, 0), z}, 1, true, "zero length");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {z, z, Vec3(nan, 0, 1)}, 2, true, "not finite");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3::UnitX()}, 0, true, "parallel to the cutting direction");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, {z, z, Vec3(0, 1, 0)}, 2, true, "parallel");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {z, z, z}, ContourError::npos, false, "one normal per point");
  expect_contour_error({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {z}, ContourError::npos, false, "at least 3 distinct",
                       Closure::kClosed);
}

TEST(Contour, FramesAreOrthonormalRightHandedAndFollowThePath) {
  for (const Contour& c : {wavy(60), rectangle(0.1, 0.03),
                           Contour("circle", circle_points(0.05, 40), {Vec3(0.2, 0.1, 1)}, Closure::kClosed)}) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Pose f = c.frame(i);
      const Eigen::Matrix3d r = f.linear();
      EXPECT_TRUE((r.transpose() * r).isIdentity(1e-12)) << c.id() << " " << i;
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_TRUE(r.col(2).isApprox(c.normal(i), 1e-12));
      EXPECT_TRUE(f.translation().isApprox(c.point(i)));
      // x points along the path: towards the next point, away from the previous one.
      const std::size_t n = c.size();
      if (c.closed() || i + 1 < n) {
        EXPECT_GT(r.col(0).dot(c.point((i + 1) % n) - c.point(i)), 0.0);
      }
      if (c.closed() || i > 0) {
        EXPECT_GT(r.col(0).dot(c.point(i) - c.point((i + n - 1) % n)), 0.0);
      }
    }
  }
}

TEST(Contour, FramesBetweenPointsAreRotationsWhereTheNormalsDiffer) {
  // An arc on a cylinder: the normal turns from point to point, so the interpolated normal is not
  // perpendicular to the raw segment direction; frame_at must still give a rotation.
  std::vector<Vec3> p, n;
  for (int k = 0; k < 12; ++k) {
    const double a = 0.15 * k;
    p.emplace_back(0.05 * k, std::sin(a) * 0.3, std::cos(a) * 0.3);
    n.emplace_back(0.0, std::sin(a), std::cos(a));
  }
  const Contour c("arc", p, n, Closure::kOpen);
  for (int i = 0; i <= 200; ++i) {
    const Pose f = c.frame_at(i / 200.0);
    const Eigen::Matrix3d r = f.linear();
    EXPECT_TRUE((r.transpose() * r).isIdentity(1e-12)) << i;
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << i;
    EXPECT_GT(r.col(0).dot(c.point(c.size() - 1) - c.point(0)), 0.0) << i;  // x follows the path
  }
}

// At a corner a point's own frame has the bisector for its cutting direction; the path on either side sees
// the segment's: side_frame is frame_at's limit approaching the point from that side.
TEST(Contour, SideFramesAtACornerAreTheSegmentsFrames) {
  const Contour c = rectangle(0.1, 0.03);
  const double just = 1e-9;  // σ, a tenth of a nm along the path
  EXPECT_TRUE(c.frame(0).linear().col(0).isApprox(Vec3(1, -1, 0).normalized(), 1e-12));  // the bisector
  EXPECT_TRUE(c.side_frame(0, true).linear().col(0).isApprox(Vec3::UnitX(), 1e-12));     // towards point 1
  EXPECT_TRUE(c.side_frame(0, false).linear().col(0).isApprox(-Vec3::UnitY(), 1e-12));   // from point 3
  EXPECT_TRUE(c.side_frame(0, true).linear().isApprox(c.frame_at(just).linear(), 1e-12));
  EXPECT_TRUE(c.side_frame(0, false).linear().isApprox(c.frame_at(1 - just).linear(), 1e-12));
  EXPECT_TRUE(c.side_frame(2, false).linear().isApprox(c.frame_at(c.sigma(2) - just).linear(), 1e-12));
  EXPECT_TRUE(c.side_frame(2, true).translation().isApprox(c.point(2)));
  // An open contour's ends: the one segment there, whichever side is asked.
  const Contour w = wavy(10);
  EXPECT_TRUE(w.side_frame(0, false).isApprox(w.side_frame(0, true), 1e-12));
  EXPECT_TRUE(w.side_frame(9, true).linear().isApprox(w.frame_at(1 - just).linear(), 1e-9));
}

TEST(Contour, LengthOfACircleApproachesTwoPiR) {
  for (int n : {8, 100, 2000}) {
    const double r = 0.07;
    const Contour c("circle", circle_points(r, n), {Vec3::UnitZ()}, Closure::kClosed);
    EXPECT_NEAR(c.length(), 2 * n * r * std::sin(kPi / n), 1e-12);  // the inscribed polygon, to rounding
    EXPECT_LE(c.length(), 2 * kPi * r);
    EXPECT_NEAR(c.length(), 2 * kPi * r, 2 * kPi * r * (kPi * kPi / (6.0 * n * n)) + 1e-15);
  }
}

TEST(Contour, ResampleKeepsCornersAndSpacing) {
  const Contour rect = rectangle(0.1, 0.0373);
  for (double spacing : {0.001, 0.0042}) {
    const Contour r = rect.resampled(spacing);
    for (std::size_t k = 0; k < rect.size(); ++k) EXPECT_LT(find_point(r, rect.point(k), 1e-12), r.size());
    EXPECT_EQ(r.point(0), rect.point(0));
    EXPECT_NEAR(r.length(), rect.length(), 1e-12);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double d = (r.point((i + 1) % r.size()) - r.point(i)).norm();
      EXPECT_LE(d, spacing * (1 + 1e-9));
      EXPECT_GE(d, 0.5 * spacing);
    }
    EXPECT_TRUE(r.closed());
  }
  // A fine polygon of a circle has no corners: the result is evenly spaced all round.
  const Contour circle("c", circle_points(0.05, 72), {Vec3::UnitZ()}, Closure::kClosed);
  const Contour rc = circle.resampled(0.001);
  const double first = (rc.point(1) - rc.point(0)).norm();
  for (std::size_t i = 0; i < rc.size(); ++i)
    EXPECT_NEAR((rc.point((i + 1) % rc.size()) - rc.point(i)).norm(), first, 2e-6);
  EXPECT_NEAR(rc.length(), circle.length(), 1e-4);
  // An open path keeps its ends and its sharp corner, not its gentle bends.
  const Contour open("o", {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0.02, 0.001, 0), Vec3(0.02, 0.011, 0)},
                     {Vec3::UnitZ()});
  const Contour ro = open.resampled(0.001);
  EXPECT_EQ(ro.point(0), open.point(0));
  EXPECT_EQ(ro.point(ro.size() - 1), open.point(3));
  EXPECT_LT(find_point(ro, open.point(2), 1e-12), ro.size());  // turns by ~84°
  EXPECT_EQ(find_point(ro, open.point(1), 1e-9), ro.size());   // turns by ~6°: smoothed over
  EXPECT_THROW((void)open.resampled(0.0), laserseq::Error);
}

TEST(Contour, ReverseTwiceIsIdentity) {
  for (const Contour& c : {wavy(30), rectangle(0.1, 0.05),
                           Contour("circle", circle_points(0.05, 17), {Vec3::UnitZ()}, Closure::kClosed)}) {
    const Contour r = c.reversed();
    const Contour rr = r.reversed();
    ASSERT_EQ(rr.size(), c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_EQ(rr.point(i), c.point(i));
      EXPECT_EQ(rr.normal(i), c.normal(i));
      EXPECT_EQ(rr.direction(i), c.direction(i));
    }
    EXPECT_NEAR(r.length(), c.length(), 1e-15);
    if (c.closed()) {
      EXPECT_EQ(r.point(0), c.point(0));  // same start, other sense
      for (std::size_t i = 1; i < c.size(); ++i) {
        EXPECT_EQ(r.point(i), c.point(c.size() - i));
        EXPECT_NEAR(r.sigma(i), 1 - c.sigma(c.size() - i), 1e-12);
      }
    } else {
      EXPECT_EQ(r.point(0), c.point(c.size() - 1));
      EXPECT_TRUE(r.direction(0).isApprox(-c.direction(c.size() - 1), 1e-12));
    }
  }
}

TEST(Contour, RotateStartShiftsSigma) {
  const Contour c = Contour("circle", circle_points(0.05, 31), {Vec3::UnitZ()}, Closure::kClosed).resampled(0.003);
  laserseq::Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const double s0 = trial == 0 ? c.sigma(5) : rng.uniform(-1.5, 2.5);
    const Contour r = c.rotated_start(s0);
    EXPECT_NEAR(r.length(), c.length(), 1e-12);
    EXPECT_TRUE(r.point(0).isApprox(c.point_at(s0), 1e-12));
    const double wrapped = s0 - std::floor(s0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::size_t j = find_point(r, c.point(i), 1e-12);
      ASSERT_LT(j, r.size());
      double expect = c.sigma(i) - wrapped;
      expect -= std::floor(expect);
      const double got = r.sigma(j);
      EXPECT_NEAR(std::min(std::abs(got - expect), 1 - std::abs(got - expect)), 0.0, 1e-9) << s0 << " " << i;
    }
  }
  EXPECT_EQ(c.rotated_start(c.sigma(3)).size(), c.size());  // at a point: nothing inserted
  EXPECT_THROW((void)wavy(5).rotated_start(0.5), laserseq::Error);
}

TEST(Contour, PiecesBetweenPointsMakeUpTheContour) {
  const Contour c = Contour("circle", circle_points(0.05, 31), {Vec3::UnitZ()}, Closure::kClosed).resampled(0.003);
  laserseq::Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    // Three points, one of them on a contour point in the first trial, the pieces passing σ = 0 somewhere.
    std::vector<double> at{trial == 0 ? c.sigma(4) : rng.uniform(-1.0, 2.0)};
    at.push_back(at[0] + rng.uniform(0.1, 0.4));
    at.push_back(at[1] + rng.uniform(0.1, 0.4));
    double total = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double from = at[k], to = at[(k + 1) % 3];
      const Contour p = c.piece(from, to);
      EXPECT_FALSE(p.closed());
      EXPECT_EQ(p.id(), c.id());
      EXPECT_TRUE(p.point(0).isApprox(c.point_at(from), 1e-12));
      EXPECT_TRUE(p.point(p.size() - 1).isApprox(c.point_at(to), 1e-12));
      double share = to - from;
      share -= std::floor(share);
      EXPECT_NEAR(p.length(), share * c.length(), 1e-12) << trial << " " << k;
      for (std::size_t i = 0; i < p.size(); ++i)  // every point on the contour, in its sense
        EXPECT_TRUE(p.point(i).isApprox(c.point_at(from + p.arc_length(i) / c.length()), 1e-9)) << trial << " " << i;
      total += p.length();
    }
    EXPECT_NEAR(total, c.length(), 1e-12);
  }
  // A point within the tolerance of a corner: the piece starts at the corner, as rotated_start does, and the
  // pieces still meet end to end and make up the contour.
  const Contour square("square", {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.1, 0.1, 0), Vec3(0, 0.1, 0)}, {Vec3::UnitZ()},
                       Closure::kClosed, {}, 1e-4);
  const double near_corner = 0.25 + 5e-5 / square.length();
  const Contour p0 = square.piece(near_corner, 0.6), p1 = square.piece(0.6, near_corner);
  EXPECT_TRUE(p0.point(0).isApprox(Vec3(0.1, 0, 0), 1e-12));
  EXPECT_NEAR((p0.point(p0.size() - 1) - p1.point(0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p1.point(p1.size() - 1) - p0.point(0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p0.length() + p1.length(), square.length(), 1e-12);
  EXPECT_THROW((void)wavy(5).piece(0.1, 0.5), laserseq::Error);
  EXPECT_THROW((void)c.piece(0.3, 0.3), laserseq::Error);  // nothing between them
  EXPECT_THROW((void)c.piece(0.3, 1.3), laserseq::Error);
  EXPECT_THROW((void)c.piece(0.3, std::nan("")), laserseq::Error);
}

TEST(Contour, SamplesAreEvenlySpacedAlongThePath) {
  const Contour c = rectangle(0.1, 0.05);
  const auto s = c.sample_sigmas(6);
  ASSERT_EQ(s.size(), 6u);
  for (std::size_t k = 0; k < s.size(); ++k) EXPECT_DOUBLE_EQ(s[k], static_cast<double>(k) / 6.0);
  const auto f = c.sample(6);
  EXPECT_TRUE(f[0].translation().isApprox(c.point(0)));
  EXPECT_TRUE(f[1].translation().isApprox(Vec3(0.05, 0, 0)));  // σ = 1/6 of 0.3 m
  EXPECT_TRUE(f[2].translation().isApprox(Vec3(0.1, 0, 0)));   // a corner: its own frame
  EXPECT_TRUE(f[1].linear().col(0).isApprox(Vec3::UnitX()));
  const Contour o = wavy(20);
  const auto so = o.sample_sigmas(5);
  EXPECT_DOUBLE_EQ(so.front(), 0.0);
  EXPECT_DOUBLE_EQ(so.back(), 1.0);
  EXPECT_TRUE(o.sample(5).back().translation().isApprox(o.point(o.size() - 1)));
  EXPECT_THROW((void)o.sample(0), laserseq::Error);
}

TEST(Contour, ProjectTransformAndBoundingBox) {
  const Contour c = wavy(25);
  const Contour p = c.projected(0.5);
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_TRUE(p.point(i).isApprox(c.point(i) + 0.5 * c.normal(i), 1e-12));
    EXPECT_TRUE(p.normal(i).isApprox(c.normal(i), 1e-12));
  }
  Pose t = Pose::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() = Vec3(1, -2, 0.5);
  const Contour w = c.transformed(t);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_TRUE(w.frame(i).isApprox(t * c.frame(i), 1e-12));
  const auto b = rectangle(0.1, 0.05).bounding_box();
  EXPECT_TRUE(b.min().isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(b.max().isApprox(Vec3(0.1, 0.05, 0)));
}

}  // namespace
