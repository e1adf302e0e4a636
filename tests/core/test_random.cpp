#include <gtest/gtest.h>

#include <array>
#include <laserseq/core/random.hpp>

namespace {

using laserseq::Rng;

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a();
    EXPECT_EQ(x, b());
    differs |= (x != c());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, BelowIsUniformAndInRange) {
  Rng r(7);
  std::array<int, 10> counts{};
  const int draws = 100000;
  for (int i = 0; i < draws; ++i) {
    const auto k = r.below(10);
    ASSERT_LT(k, 10u);
    ++counts[k];
  }
  // Chi-square with 9 degrees of freedom; 27.9 is the 0.999 quantile.
  double chi2 = 0.0;
  for (const int c : counts) chi2 += (c - draws / 10.0) * (c - draws / 10.0) / (draws / 10.0);
  EXPECT_LT(chi2, 27.9);
}

TEST(Rng, Uniform01InUnitInterval) {
  Rng r(1);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
}

TEST(Rng, UniformIntCoversClosedRange) {
  Rng r(3);
  std::array<bool, 5> seen{};
  for (int i = 0; i < 1000; ++i) {
    const int k = r.uniform_int(-2, 2);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 2);
    seen[static_cast<std::size_t>(k + 2)] = true;
  }
  for (const bool s : seen) EXPECT_TRUE(s);
}

TEST(Rng, SplitStreamsDiffer) {
  EXPECT_NE(Rng::split(1, 0), Rng::split(1, 1));
  EXPECT_EQ(Rng::split(1, 5), Rng::split(1, 5));
}

}  // namespace
