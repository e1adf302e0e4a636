// cost/concepts.hpp: which types are metrics, and how a metric's symmetry is read.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <laserseq/cost/concepts.hpp>
#include <laserseq/cost/metrics.hpp>
#include <string>

namespace {

namespace lc = laserseq::cost;
using Q9 = Eigen::Matrix<double, 9, 1>;

struct Declared {
  static constexpr bool kSymmetric = true;
  double operator()(const Q9& a, const Q9& b) const noexcept { return (b - a).norm(); }
};
struct DeclaredAsymmetric {
  static constexpr bool kSymmetric = false;
  double operator()(const Q9& a, const Q9& b) const noexcept { return (b - a).norm(); }
};
struct Silent {  // says nothing about symmetry
  double operator()(const Q9& a, const Q9& b) const noexcept { return (b - a).norm(); }
};
struct Queried {  // symmetric only without its directional penalty
  double penalty = 0;
  static constexpr bool kSymmetric = false;  // the query wins over the member
  bool symmetric() const noexcept { return penalty == 0; }
  double operator()(const Q9& a, const Q9& b) const noexcept { return (b - a).norm() + penalty * (b[0] > a[0]); }
};
struct NotCallable {};
struct ReturnsText {
  std::string operator()(const Q9&, const Q9&) const { return "far"; }
};
struct NonConst {
  double operator()(const Q9& a, const Q9& b) noexcept { return (b - a).norm(); }
};

static_assert(lc::CostMetric<Declared, Q9>);
static_assert(lc::CostMetric<Silent, Q9>);
static_assert(lc::CostMetric<Queried, Q9>);
static_assert(lc::CostMetric<lc::PerJointTime<9>, Q9>);
static_assert(lc::CostMetric<lc::TrapezoidalTime<9>, Q9>);
static_assert(lc::CostMetric<lc::WeightedDistance<9>, Q9>);
static_assert(lc::CostMetric<lc::PerJointTime<6>, Eigen::Matrix<double, 6, 1>>);
static_assert(!lc::CostMetric<NotCallable, Q9>);
static_assert(!lc::CostMetric<ReturnsText, Q9>);
static_assert(!lc::CostMetric<NonConst, Q9>, "m(a, b) must be const");

static_assert(lc::declares_symmetric<Declared>());
static_assert(!lc::declares_symmetric<DeclaredAsymmetric>());
static_assert(!lc::declares_symmetric<Silent>());
static_assert(lc::declares_symmetric<lc::PerJointTime<9>>());
static_assert(lc::is_symmetric(Declared{}));
static_assert(!lc::is_symmetric(Silent{}));

TEST(CostConcepts, LambdasAreMetrics) {
  const auto manhattan = [](const Q9& a, const Q9& b) { return (b - a).cwiseAbs().sum(); };
  static_assert(lc::CostMetric<decltype(manhattan), Q9>);
  EXPECT_FALSE(lc::is_symmetric(manhattan));  // nothing declared: treated as asymmetric
  EXPECT_DOUBLE_EQ(manhattan(Q9::Zero(), Q9::Ones()), 9.0);
}

TEST(CostConcepts, SymmetryQueryWinsOverTheMember) {
  EXPECT_TRUE(lc::is_symmetric(Queried{0.0}));
  EXPECT_FALSE(lc::is_symmetric(Queried{0.5}));
  EXPECT_TRUE(lc::is_symmetric(Declared{}));
  EXPECT_FALSE(lc::is_symmetric(DeclaredAsymmetric{}));
  EXPECT_TRUE(lc::is_symmetric(lc::PerJointTime<9>(Q9::Ones())));
}

}  // namespace
