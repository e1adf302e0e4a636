// cost/properties.hpp: the contract checks catch each kind of broken metric, and pass the good ones.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/cost/metrics.hpp>
#include <laserseq/cost/properties.hpp>
#include <limits>
#include <string>

namespace {

namespace lc = laserseq::cost;
using Q3 = Eigen::Vector3d;
using laserseq::Rng;

Q3 random_q(Rng& rng) { return Q3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)); }

template <class M>
lc::MetricCheckReport run(const M& m, lc::MetricCheckOptions o = {}) {
  o.samples = 500;
  return lc::check_metric_properties<Q3>(m, random_q, o);
}

struct Signed {  // b0 − a0: negative half the time
  double operator()(const Q3& a, const Q3& b) const noexcept { return b[0] - a[0]; }
};
struct NanFar {  // NaN once the move is long
  double operator()(const Q3& a, const Q3& b) const noexcept {
    const double d = (b - a).norm();
    return d > 4 ? std::numeric_limits<double>::quiet_NaN() : d;
  }
};
struct Offset {  // a fixed charge even for no move
  double operator()(const Q3& a, const Q3& b) const noexcept { return (b - a).norm() + 0.1; }
};
struct Uphill {  // claims symmetry, but going up in joint 1 costs extra
  static constexpr bool kSymmetric = true;
  double operator()(const Q3& a, const Q3& b) const noexcept { return (b - a).norm() + std::max(0.0, b[0] - a[0]); }
};
struct Squared {  // symmetric, but a detour can be cheaper: no triangle inequality
  static constexpr bool kSymmetric = true;
  double operator()(const Q3& a, const Q3& b) const noexcept { return (b - a).squaredNorm(); }
};
struct Drifting {  // a hidden counter changes the answer (and is not thread-safe)
  mutable double calls = 0;
  double operator()(const Q3& a, const Q3& b) const noexcept { return (b - a).norm() * (1 + 1e-9 * ++calls); }
};
struct Bumpy {  // claims monotonicity, but costs less past a distance of 2 in joint 0
  static constexpr bool kMonotone = true;
  double operator()(const Q3& a, const Q3& b) const noexcept {
    const double d = std::abs(b[0] - a[0]);
    return (d > 2 ? d - 1.5 : d) + std::abs(b[1] - a[1]) + std::abs(b[2] - a[2]);
  }
};
struct Directed {  // claims monotonicity, but moving joint 0 up costs double: not a function of |b − a|
  static constexpr bool kMonotone = true;
  double operator()(const Q3& a, const Q3& b) const noexcept { return (b - a).norm() + std::max(0.0, b[0] - a[0]); }
};
struct Honest {
  double operator()(const Q3& a, const Q3& b) const noexcept { return (b - a).norm(); }
};

TEST(MetricProperties, GoodMetricsPass) {
  lc::MetricCheckOptions o;
  o.check_triangle = true;
  o.require_symmetric = true;
  const auto r = run(lc::PerJointTime<3>(Q3(1, 2, 3)), o);
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.symmetric);
  EXPECT_TRUE(r.monotone);
  EXPECT_EQ(r.evaluations, 500u * 8);  // ab, ab again, aa, ba, a-farther b, a-mirrored b, bc, ac
  const auto h = run(Honest{});
  EXPECT_TRUE(h.ok()) << h.message;
  EXPECT_FALSE(h.symmetric);
  EXPECT_FALSE(h.monotone);
  EXPECT_EQ(h.evaluations, 500u * 4);
}

TEST(MetricProperties, CatchesNegativeValues) {
  const auto r = run(Signed{});
  EXPECT_EQ(r.failed, lc::MetricProperty::kNegative);
  EXPECT_NE(r.message.find("a = ["), std::string::npos) << r.message;
}

TEST(MetricProperties, CatchesNonFiniteValues) { EXPECT_EQ(run(NanFar{}).failed, lc::MetricProperty::kNotFinite); }

TEST(MetricProperties, CatchesNonZeroIdentity) {
  EXPECT_EQ(run(Offset{}).failed, lc::MetricProperty::kIdentityNotZero);
  lc::MetricCheckOptions o;
  o.zero_tolerance = 0.2;  // accepted when the caller allows it
  EXPECT_TRUE(run(Offset{}, o).ok());
}

TEST(MetricProperties, CatchesAFalseSymmetryClaim) {
  const auto r = run(Uphill{});
  EXPECT_EQ(r.failed, lc::MetricProperty::kNotSymmetric);
  EXPECT_NE(r.message.find("m(b, a)"), std::string::npos) << r.message;
}

TEST(MetricProperties, CatchesAMissingSymmetryClaim) {
  lc::MetricCheckOptions o;
  o.require_symmetric = true;
  EXPECT_EQ(run(Honest{}, o).failed, lc::MetricProperty::kNotDeclaredSymmetric);
}

TEST(MetricProperties, CatchesABrokenTriangleInequalityOnlyWhenAsked) {
  EXPECT_TRUE(run(Squared{}).ok());
  lc::MetricCheckOptions o;
  o.check_triangle = true;
  EXPECT_EQ(run(Squared{}, o).failed, lc::MetricProperty::kTriangle);
}

TEST(MetricProperties, CatchesNonDeterminism) {
  EXPECT_EQ(run(Drifting{}).failed, lc::MetricProperty::kNotDeterministic);
}

TEST(MetricProperties, CatchesAFalseMonotonicityClaim) {
  const auto r = run(Bumpy{});
  EXPECT_EQ(r.failed, lc::MetricProperty::kNotMonotone) << r.message;
  EXPECT_NE(r.message.find("b' = ["), std::string::npos) << r.message;
  const auto d = run(Directed{});
  EXPECT_EQ(d.failed, lc::MetricProperty::kNotMonotone) << d.message;
  EXPECT_NE(d.message.find("m(a, 2a - b)"), std::string::npos) << d.message;
  for (const auto& good : {run(lc::TrapezoidalTime<3>(Q3(1, 2, 3), Q3(4, 5, 6))),
                           run(lc::WeightedDistance<3>(Q3(1, 2, 3), lc::DistanceNorm::kManhattan)),
                           run(lc::WeightedDistance<3>(Q3(1, 2, 3)))}) {
    EXPECT_TRUE(good.ok()) << good.message;
    EXPECT_TRUE(good.monotone);
  }
}

TEST(MetricProperties, PropertiesHaveNames) {
  for (int p = 0; p <= static_cast<int>(lc::MetricProperty::kNotMonotone); ++p)
    EXPECT_NE(lc::to_string(static_cast<lc::MetricProperty>(p)), "unknown");
}

}  // namespace
