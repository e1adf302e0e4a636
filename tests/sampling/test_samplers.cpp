// Sampler policies: determinism by seed, the points lie in the unit cube, low-discrepancy and
// stratification properties, and the (α, β) distribution fills the box or cone (chi-square, fixed seeds).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <laserseq/sampling.hpp>
#include <numbers>
#include <set>
#include <vector>

namespace {

namespace ls = laserseq::sampling;
namespace lg = laserseq::geometry;
constexpr double kDeg = std::numbers::pi / 180;

template <class S>
void expect_same_sequence(S a, S b, S c) {
  bool differs = false;
  for (int i = 0; i < 500; ++i) {
    const auto x = a.next_unit(), y = b.next_unit(), z = c.next_unit();
    for (std::size_t d = 0; d < x.size(); ++d) {
      ASSERT_EQ(x[d], y[d]);
      ASSERT_GE(x[d], 0.0);
      ASSERT_LT(x[d], 1.0);
      differs = differs || x[d] != z[d];
    }
  }
  EXPECT_TRUE(differs);  // another seed, another sequence
}

TEST(Samplers, TheSameSeedGivesTheSameSamples) {
  expect_same_sequence(ls::UniformSampler(5), ls::UniformSampler(5), ls::UniformSampler(6));
  expect_same_sequence(ls::HaltonSampler(5), ls::HaltonSampler(5), ls::HaltonSampler(6));
  expect_same_sequence(ls::StratifiedSampler(4, 5), ls::StratifiedSampler(4, 5), ls::StratifiedSampler(4, 6));
}

TEST(HaltonSampler, EachDimensionIsStratifiedInItsBase) {
  // Digit scrambling keeps the radical inverse's net property: the first b^k points of the base-b dimension
  // hit each interval [j/b^k, (j+1)/b^k) exactly once.
  for (std::uint64_t seed : {0u, 1u, 99u}) {
    ls::HaltonSampler h(seed);
    std::vector<ls::UnitPoint> pts;
    for (int i = 0; i < 169; ++i) pts.push_back(h.next_unit());
    EXPECT_EQ(h.index(), 169u);
    const std::array<int, 6> counts{64, 81, 125, 49, 121, 169};
    for (std::size_t d = 0; d < 6; ++d) {
      const int n = counts[d];
      std::set<int> bins;
      for (int i = 0; i < n; ++i) bins.insert(static_cast<int>(pts[static_cast<std::size_t>(i)][d] * n));
      EXPECT_EQ(static_cast<int>(bins.size()), n) << "dimension " << d << " seed " << seed;
    }
  }
}

TEST(HaltonSampler, ScramblingChangesThePoints) {
  ls::HaltonSampler a(1), b(2);
  int same = 0;
  for (int i = 0; i < 100; ++i) same += a.next_unit()[3] == b.next_unit()[3] ? 1 : 0;
  EXPECT_LT(same, 10);
}

TEST(StratifiedSampler, EveryBatchHitsEveryStratumOnce) {
  ls::StratifiedSampler s(5, 11);
  ASSERT_EQ(s.batch_size(), 25u);
  for (int batch = 0; batch < 3; ++batch) {
    std::set<int> cells;
    std::array<std::set<int>, 6> strata;
    for (int i = 0; i < 25; ++i) {
      const auto u = s.next_unit();
      cells.insert(static_cast<int>(u[0] * 5) + 5 * static_cast<int>(u[1] * 5));
      for (std::size_t d = 2; d < 6; ++d) strata[d].insert(static_cast<int>(u[d] * 25));
    }
    EXPECT_EQ(cells.size(), 25u);
    for (std::size_t d = 2; d < 6; ++d) EXPECT_EQ(strata[d].size(), 25u);
  }
  EXPECT_THROW(ls::StratifiedSampler(0, 1), laserseq::Error);
}

// Pearson's chi-square statistic of counts against equal expectation.
double chi_square(const std::vector<int>& counts, int n) {
  const double e = static_cast<double>(n) / static_cast<double>(counts.size());
  double x2 = 0;
  for (int c : counts) x2 += (c - e) * (c - e) / e;
  return x2;
}

// (α, β) over a 10 × 10 grid of the box: chi-square with 99 degrees of freedom; 148.2 is its 0.999 quantile.
template <class S>
double box_chi_square(S sampler, const ls::RedundancyLimits& l, int n) {
  std::vector<int> counts(100, 0);
  for (int i = 0; i < n; ++i) {
    const auto s = sampler.next(l);
    EXPECT_TRUE(l.admits(s));
    const int a = static_cast<int>((s.travel - l.incidence.travel_min) / (l.incidence.travel_max - l.incidence.travel_min) * 10);
    const int b = static_cast<int>((s.work - l.incidence.work_min) / (l.incidence.work_max - l.incidence.work_min) * 10);
    ++counts[static_cast<std::size_t>(std::clamp(a, 0, 9) * 10 + std::clamp(b, 0, 9))];
  }
  return chi_square(counts, n);
}

// Beam directions over a cone: 5 equal-solid-angle rings × 8 azimuth sectors, 39 degrees of freedom;
// 72.05 is the 0.999 quantile.
template <class S>
double cone_chi_square(S sampler, const ls::RedundancyLimits& l, int n) {
  std::vector<int> counts(40, 0);
  const double c = std::cos(l.incidence.cone);
  for (int i = 0; i < n; ++i) {
    const auto s = sampler.next(l);
    EXPECT_TRUE(l.admits(s, 1e-12));
    const double cos_t = std::cos(s.work) * std::cos(s.travel);
    const double dx = -std::cos(s.work) * std::sin(s.travel), dy = std::sin(s.work);
    const double psi = std::atan2(dy, dx) + std::numbers::pi;  // [0, 2π]
    const int ring = std::clamp(static_cast<int>((1 - cos_t) / (1 - c) * 5), 0, 4);
    const int sector = std::clamp(static_cast<int>(psi / (2 * std::numbers::pi) * 8), 0, 7);
    ++counts[static_cast<std::size_t>(ring * 8 + sector)];
  }
  return chi_square(counts, n);
}

TEST(Samplers, IncidenceAnglesFillTheBox) {
  ls::RedundancyLimits l;
  l.incidence.travel_min = -6 * kDeg;
  l.incidence.travel_max = 6 * kDeg;
  l.incidence.work_min = -3 * kDeg;
  l.incidence.work_max = 5 * kDeg;
  EXPECT_LT(box_chi_square(ls::UniformSampler(2024), l, 20000), 148.2);
  EXPECT_LT(box_chi_square(ls::HaltonSampler(2024), l, 20000), 148.2);
  EXPECT_LT(box_chi_square(ls::StratifiedSampler(10, 2024), l, 20000), 148.2);
  // Low discrepancy and stratification beat independent sampling by far.
  EXPECT_LT(box_chi_square(ls::HaltonSampler(2024), l, 20000), 20.0);
  EXPECT_LT(box_chi_square(ls::StratifiedSampler(10, 2024), l, 20000), 0.1);  // every cell exactly 200 times
}

TEST(Samplers, BeamDirectionsFillTheCone) {
  ls::RedundancyLimits l;
  l.incidence = lg::IncidenceLimits::cone_of(8 * kDeg);
  EXPECT_LT(cone_chi_square(ls::UniformSampler(77), l, 20000), 72.05);
  EXPECT_LT(cone_chi_square(ls::HaltonSampler(77), l, 20000), 72.05);
  EXPECT_LT(cone_chi_square(ls::StratifiedSampler(10, 77), l, 20000), 72.05);
}

TEST(Samplers, TheChiSquareTestDetectsABiasedSampler) {
  // A sampler that squares u0 (crowding β towards its lower limit) must fail the same test.
  struct Biased {
    ls::UniformSampler inner{3};
    ls::RedundancySample next(const ls::RedundancyLimits& l) noexcept {
      auto u = inner.next_unit();
      u[0] = u[0] * u[0];
      return l.map_unit(u);
    }
  };
  static_assert(ls::RedundancySampler<Biased>);
  ls::RedundancyLimits l;
  EXPECT_GT(box_chi_square(Biased{}, l, 20000), 148.2);
  l.incidence = lg::IncidenceLimits::cone_of(8 * kDeg);
  EXPECT_GT(cone_chi_square(Biased{}, l, 20000), 72.05);
}

}  // namespace
