// cost/travel.hpp: the flange path length of a joint-linear move, against the exact arc of an a1-only
// move and the polyline's refinement property.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/cost/travel.hpp>
#include <laserseq/io/cell_system.hpp>

namespace {

using laserseq::Vec3;
using Q9 = Eigen::Matrix<double, 9, 1>;

const laserseq::io::CellSystem& system() {
  static const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
  return sys;
}

Q9 random_q(laserseq::Rng& rng) {
  const auto& l = system().limits();
  Q9 q;
  for (int j = 0; j < 9; ++j) q[j] = rng.uniform(l.lower[j], l.upper[j]);
  return q;
}

TEST(FlangeTravel, ZeroForNoMotionAndForScannerOnlyMotion) {
  laserseq::Rng rng(1);
  const Q9 a = random_q(rng);
  EXPECT_EQ(laserseq::cost::flange_travel(system(), a, a), 0.0);
  Q9 b = a;
  b.tail<3>() = Eigen::Vector3d(0.1, -0.1, 0.02);  // the scanner does not move the flange
  EXPECT_EQ(laserseq::cost::flange_travel(system(), a, b, 16), 0.0);
}

TEST(FlangeTravel, OneStepIsTheStraightDistance) {
  laserseq::Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const Q9 a = random_q(rng), b = random_q(rng);
    const double d = (system().flange(b).translation() - system().flange(a).translation()).norm();
    ASSERT_NEAR(laserseq::cost::flange_travel(system(), a, b, 1), d, 1e-12);
  }
}

TEST(FlangeTravel, AxisOneMoveIsACircularArc) {
  // a1 turns the whole arm about the vertical axis through the base: the flange runs on a circle of
  // radius r (its distance from that axis), and n chords of the arc Δ add up to 2 r n sin(Δ / 2n).
  laserseq::Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const Q9 a = random_q(rng);
    Q9 b = a;
    b[0] = rng.uniform(system().limits().lower[0], system().limits().upper[0]);
    const Vec3 p = system().flange(a).translation() - system().base().translation();
    const double r = std::hypot(p.x(), p.y()), delta = std::abs(b[0] - a[0]);
    for (const int n : {1, 7, 64}) {
      ASSERT_NEAR(laserseq::cost::flange_travel(system(), a, b, n), 2 * r * n * std::sin(delta / (2 * n)), 1e-9)
          << "steps " << n;
    }
    ASSERT_NEAR(laserseq::cost::flange_travel(system(), a, b, 4096), r * delta, 1e-6 * std::max(1.0, r * delta));
  }
}

TEST(FlangeTravel, RefiningNeverShortensThePath) {
  laserseq::Rng rng(4);
  for (int i = 0; i < 100; ++i) {
    const Q9 a = random_q(rng), b = random_q(rng);
    double prev = 0;
    for (int n = 1; n <= 256; n *= 2) {  // each polyline's vertices are among the next one's
      const double len = laserseq::cost::flange_travel(system(), a, b, n);
      ASSERT_GE(len, prev - 1e-12) << "steps " << n;
      prev = len;
    }
    // Symmetric: the same path backwards.
    ASSERT_NEAR(laserseq::cost::flange_travel(system(), b, a, 32), laserseq::cost::flange_travel(system(), a, b, 32),
                1e-12);
  }
}

TEST(FlangeTravel, NeedsAtLeastOneStep) {
  EXPECT_THROW((void)laserseq::cost::flange_travel(system(), Q9::Zero(), Q9::Ones(), 0), laserseq::Error);
}

}  // namespace
