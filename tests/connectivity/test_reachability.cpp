// Reachability, Trajectory and ContourReport: the value types of the connectivity results.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/connectivity/reachability.hpp>
#include <limits>
#include <vector>

namespace {

namespace lc = laserseq::connectivity;

TEST(Reachability, StartsAllUnreachable) {
  const lc::Reachability r(3, 4);
  EXPECT_EQ(r.entries(), 3u);
  EXPECT_EQ(r.exits(), 4u);
  EXPECT_EQ(r.finite_pairs(), 0u);
  ASSERT_EQ(r.costs().size(), 12u);
  for (std::size_t e = 0; e < 3; ++e) {
    for (std::size_t x = 0; x < 4; ++x) {
      EXPECT_FALSE(r.reachable(e, x));
      EXPECT_EQ(r.cost(e, x), std::numeric_limits<double>::infinity());
    }
  }
  const lc::Reachability empty;
  EXPECT_EQ(empty.entries(), 0u);
  EXPECT_EQ(empty.finite_pairs(), 0u);
}

TEST(Reachability, SetIsRowMajorAndCountsPairsOnce) {
  lc::Reachability r(2, 3);
  r.set(1, 2);
  r.set(1, 2, 0.5);  // the same pair again: a new cost, not a new pair
  r.set(0, 1, 0.0);
  EXPECT_EQ(r.finite_pairs(), 2u);
  EXPECT_TRUE(r.reachable(1, 2));
  EXPECT_TRUE(r.reachable(0, 1));
  EXPECT_FALSE(r.reachable(0, 2));
  EXPECT_EQ(r.cost(1, 2), 0.5);
  EXPECT_EQ(r.costs()[1 * 3 + 2], 0.5);
  EXPECT_EQ(r.costs()[0 * 3 + 1], 0.0);
  // A brute-force count of the finite costs agrees.
  std::size_t n = 0;
  for (double c : r.costs()) n += std::isfinite(c) ? 1 : 0;
  EXPECT_EQ(n, r.finite_pairs());
}

TEST(Reachability, RejectsBadIndicesAndCosts) {
  lc::Reachability r(2, 3);
  EXPECT_THROW((void)r.reachable(2, 0), laserseq::Error);
  EXPECT_THROW((void)r.cost(0, 3), laserseq::Error);
  EXPECT_THROW(r.set(5, 5), laserseq::Error);
  EXPECT_THROW(r.set(0, 0, -1.0), laserseq::Error);
  EXPECT_THROW(r.set(0, 0, std::numeric_limits<double>::infinity()), laserseq::Error);
  EXPECT_THROW(r.set(0, 0, std::numeric_limits<double>::quiet_NaN()), laserseq::Error);
  EXPECT_EQ(r.finite_pairs(), 0u);
  try {
    (void)r.reachable(7, 1);
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("(7, 1)"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, SizeAndDuration) {
  lc::Trajectory<double> t;
  EXPECT_EQ(t.size(), 0u);
  EXPECT_EQ(t.duration(), 0.0);
  t.t = {0.0, 0.01, 0.02};
  t.q = {1.0, 2.0, 3.0};
  t.sigma = {0.0, 0.5, 1.0};
  EXPECT_EQ(t.size(), 3u);
  EXPECT_EQ(t.duration(), 0.02);
}

TEST(ContourReport, Defaults) {
  const lc::ContourReport r;
  EXPECT_EQ(r.cut_layer, lc::ContourReport::npos);
  EXPECT_EQ(r.meet_layer, lc::ContourReport::npos);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(r.finite_pairs, 0u);
}

}  // namespace
