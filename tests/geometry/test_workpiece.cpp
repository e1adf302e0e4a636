#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <laserseq/geometry/workpiece.hpp>
#include <numbers>
#include <set>
#include <string>

namespace {

using laserseq::Vec3;
using laserseq::geometry::Contour;
using laserseq::geometry::Workpiece;

const Workpiece& reference() {
  static const Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  return w;
}

// The plateau a contour lies on: the one whose plane holds all of its points with its normal.
int plateau_of(const Workpiece& w, const Contour& c) {
  for (std::size_t k = 0; k < w.plateaus.size(); ++k) {
    const auto& p = w.plateaus[k];
    const Vec3 n = p.frame.linear().col(2);
    bool on = true;
    for (std::size_t i = 0; i < c.size() && on; ++i) {
      const Vec3 local = p.frame.inverse() * c.point(i);
      on = std::abs(local.z()) < 2e-6 && c.normal(i).isApprox(n, 1e-6) && std::abs(local.x()) <= p.size_x / 2 &&
           std::abs(local.y()) <= p.size_y / 2;
    }
    if (on) return static_cast<int>(k);
  }
  return -1;
}

TEST(Workpiece, PlateausHasTheReferenceCounts) {
  const Workpiece& w = reference();
  ASSERT_EQ(w.contours.size(), 38u);
  const auto closed = std::count_if(w.contours.begin(), w.contours.end(), [](const Contour& c) { return c.closed(); });
  EXPECT_EQ(closed, 24);
  std::set<std::string> ids;
  for (const auto& c : w.contours) ids.insert(c.id());
  EXPECT_EQ(ids.size(), 38u);
  for (const auto& c : w.contours) {
    EXPECT_DOUBLE_EQ(c.process().speed, 0.1);
    EXPECT_NEAR(c.process().incidence.travel_max, 6 * std::numbers::pi / 180, 1e-15);
  }
}

TEST(Workpiece, IsDeterministicAndSeeded) {
  const Workpiece again = laserseq::geometry::make_plateaus_workpiece();
  ASSERT_EQ(again.contours.size(), reference().contours.size());
  for (std::size_t k = 0; k < again.contours.size(); ++k)
    EXPECT_EQ(again.contours[k].points(), reference().contours[k].points());
  laserseq::geometry::PlateausOptions o;
  o.seed = 39;
  const Workpiece other = laserseq::geometry::make_plateaus_workpiece(o);
  ASSERT_EQ(other.contours.size(), 38u);
  EXPECT_NE(other.contours[0].points(), reference().contours[0].points());
}

TEST(Workpiece, ContoursLieOnTiltedPlateausInsideTheFootprint) {
  const Workpiece& w = reference();
  EXPECT_EQ(w.plateaus.size(), 6u);
  double max_tilt = 0, min_tilt = 1;
  std::set<long> axes;
  for (const auto& p : w.plateaus) {
    max_tilt = std::max(max_tilt, p.tilt);
    min_tilt = std::min(min_tilt, p.tilt);
    const Vec3 n = p.frame.linear().col(2);
    EXPECT_NEAR(std::acos(n.z()), p.tilt, 1e-12);
    if (p.tilt > 0) axes.insert(std::lround(std::atan2(n.y(), n.x()) * 180 / std::numbers::pi));
  }
  EXPECT_NEAR(max_tilt, std::numbers::pi / 6, 1e-12);
  EXPECT_EQ(min_tilt, 0.0);
  EXPECT_GE(axes.size(), 4u);  // tilted towards different sides
  for (const auto& c : w.contours) {
    EXPECT_GE(plateau_of(w, c), 0) << c.id();
    const auto b = c.bounding_box();
    EXPECT_GE(b.min().x(), 0.0);
    EXPECT_GE(b.min().y(), 0.0);
    EXPECT_LE(b.max().x(), w.footprint_x);
    EXPECT_LE(b.max().y(), w.footprint_y);
    EXPECT_GT(b.min().z(), 0.0);
  }
  EXPECT_DOUBLE_EQ(w.footprint_x, 1.4);
  EXPECT_DOUBLE_EQ(w.footprint_y, 0.8);
}

TEST(Workpiece, SizesAreRealisticAndContoursDoNotTouch) {
  const Workpiece& w = reference();
  double smallest = 1, largest = 0;
  for (const auto& c : w.contours) {
    const double extent = c.bounding_box().sizes().norm();  // diagonal: an upper bound of the in-plane extent
    double span = 0;  // the largest distance between two points: the contour's size
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) span = std::max(span, (c.point(i) - c.point(j)).norm());
    EXPECT_LE(span, extent + 1e-12);
    EXPECT_GE(span, 0.0199) << c.id();
    EXPECT_LE(span, 0.3 * std::numbers::sqrt2) << c.id();
    smallest = std::min(smallest, span);
    largest = std::max(largest, span);
  }
  EXPECT_LE(smallest, 0.025);
  EXPECT_GE(largest, 0.28);
  for (std::size_t a = 0; a < w.contours.size(); ++a) {
    for (std::size_t b = a + 1; b < w.contours.size(); ++b) {
      double d = 1e9;
      for (const auto& p : w.contours[a].points())
        for (const auto& q : w.contours[b].points()) d = std::min(d, (p - q).norm());
      EXPECT_GE(d, 0.01) << w.contours[a].id() << " " << w.contours[b].id();
    }
  }
}

TEST(Workpiece, SheetIsFlatWithCutOuts) {
  const Workpiece s = laserseq::geometry::make_sheet_workpiece();
  EXPECT_EQ(s.contours.size(), 8u);
  int open = 0;
  for (const auto& c : s.contours) {
    open += c.closed() ? 0 : 1;
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_EQ(c.point(i).z(), 0.0);
      EXPECT_TRUE(c.normal(i).isApprox(Vec3::UnitZ()));
    }
    const auto b = c.bounding_box();
    EXPECT_GE(b.min().x(), 0.0);
    EXPECT_LE(b.max().x(), 0.6);
    EXPECT_LE(b.max().y(), 0.4);
  }
  EXPECT_EQ(open, 2);
  EXPECT_THROW((void)laserseq::geometry::make_sheet_workpiece({0.1, 0.1, {}}), laserseq::Error);
  laserseq::geometry::PlateausOptions bad;
  bad.closed_count = -1;
  EXPECT_THROW((void)laserseq::geometry::make_plateaus_workpiece(bad), laserseq::Error);
}

}  // namespace
