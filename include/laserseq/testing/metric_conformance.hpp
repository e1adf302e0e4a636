#pragma once
/// @file
/// Typed GoogleTest suites that check a `CostMetric` against the concept's contract. Header-only; the
/// including test links GTest. `MetricConformance` applies to every metric (non-negative, finite, zero on
/// identical configurations, deterministic, symmetric when it claims to be, the same values from several
/// threads at once); `SymmetricMetricConformance` adds that the metric does claim symmetry (for a metric
/// the sequencing module should treat as symmetric); `TriangleInequalityConformance` checks
/// m(a, c) <= m(a, b) + m(b, c) for metrics that promise it.
///
/// The type parameter is a *factory*: a struct with `using Config = …` (an Eigen vector) and
/// `static Metric make()`, and optionally
/// - `static Config random(laserseq::Rng&)` (default: every coordinate uniform in [−π, π]),
/// - `static constexpr int kSamples` (random triples per test, default 1000),
/// - `static constexpr double kTolerance` (relative slack for symmetry and triangle, default 1e-12),
/// - `static constexpr double kZeroTolerance` (largest |m(a, a)|, default 0),
/// - `static constexpr std::uint64_t kSeed` (default 1).
///
/// Example (in an integrator's test file):
/// @code
/// struct MyMetricFactory {
///   using Config = Eigen::Matrix<double, 9, 1>;
///   static MyMetric make() { return MyMetric(load_cell()); }
///   static Config random(laserseq::Rng& rng) { /* a configuration inside the cell's limits */ }
/// };
/// // GoogleTest pastes the suite's name into hidden names: instantiate it inside its namespace.
/// namespace laserseq::testing {
/// INSTANTIATE_TYPED_TEST_SUITE_P(MyMetric, MetricConformance, ::testing::Types<MyMetricFactory>);
/// INSTANTIATE_TYPED_TEST_SUITE_P(MyMetric, SymmetricMetricConformance, ::testing::Types<MyMetricFactory>);
/// }
/// @endcode

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <thread>
#include <vector>

#include "laserseq/core/random.hpp"
#include "laserseq/cost/concepts.hpp"
#include "laserseq/cost/properties.hpp"

namespace laserseq::testing {

/// The fixture of the metric conformance suites; `Factory` as described in the file comment.
template <class Factory>
class MetricConformance : public ::testing::Test {
 protected:
  using Config = typename Factory::Config;
  using Metric = decltype(Factory::make());
  static_assert(cost::CostMetric<Metric, Config>, "the factory must make a laserseq::cost::CostMetric over Config");

  static constexpr int samples() {
    if constexpr (requires { Factory::kSamples; }) return Factory::kSamples;
    return 1000;
  }
  static constexpr double tolerance() {
    if constexpr (requires { Factory::kTolerance; }) return Factory::kTolerance;
    return 1e-12;
  }
  static constexpr double zero_tolerance() {
    if constexpr (requires { Factory::kZeroTolerance; }) return Factory::kZeroTolerance;
    return 0.0;
  }
  static constexpr std::uint64_t seed() {
    if constexpr (requires { Factory::kSeed; }) return Factory::kSeed;
    return 1;
  }
  static Config random_config(Rng& rng) {
    if constexpr (requires { Factory::random(rng); }) {
      return Factory::random(rng);
    } else {
      Config q;
      for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = rng.uniform(-std::numbers::pi, std::numbers::pi);
      return q;
    }
  }
  cost::MetricCheckOptions options() const {
    cost::MetricCheckOptions o;
    o.samples = static_cast<std::size_t>(samples());
    o.seed = seed();
    o.tolerance = tolerance();
    o.zero_tolerance = zero_tolerance();
    return o;
  }

  MetricConformance() : metric_(Factory::make()) {}

  Metric metric_;
};

TYPED_TEST_SUITE_P(MetricConformance);

TYPED_TEST_P(MetricConformance, ContractHoldsOnRandomConfigurations) {
  const auto r = cost::check_metric_properties<typename TestFixture::Config>(
      this->metric_, [](Rng& rng) { return TestFixture::random_config(rng); }, this->options());
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.evaluations, 0u);
}

TYPED_TEST_P(MetricConformance, ZeroOnIdenticalConfigurations) {
  // The identity check of the contract, also on configurations at the edge of the random range and on
  // the zero configuration (where an implementation that divides by |q| would fail).
  Rng rng(this->seed() + 1);
  std::vector<typename TestFixture::Config> qs{TestFixture::Config::Zero()};
  for (int i = 0; i < 16; ++i) qs.push_back(TestFixture::random_config(rng));
  for (const auto& q : qs) {
    const typename TestFixture::Config copy = q;
    const double v = this->metric_(q, copy);
    EXPECT_LE(std::abs(v), this->zero_tolerance()) << "m(q, q) = " << v << " for q = " << q.transpose();
  }
}

TYPED_TEST_P(MetricConformance, SameValuesFromSeveralThreads) {
  // A metric must be pure and const: no cache or scratch shared between callers.
  Rng rng(this->seed() + 2);
  const int n = std::max(8, this->samples() / 10);
  std::vector<typename TestFixture::Config> qs;
  for (int i = 0; i < n + 1; ++i) qs.push_back(TestFixture::random_config(rng));
  std::vector<double> serial(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) serial[static_cast<std::size_t>(i)] = this->metric_(qs[i], qs[i + 1]);
  constexpr int kThreads = 4;
  std::vector<std::vector<double>> parallel(kThreads, std::vector<double>(static_cast<std::size_t>(n)));
  {
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (int rep = 0; rep < 4; ++rep) {
          for (int i = 0; i < n; ++i) {
            const int k = (i + t * 7 + rep) % n;  // different orders in different threads
            parallel[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)] = this->metric_(qs[k], qs[k + 1]);
          }
        }
      });
    }
    for (auto& th : threads) th.join();
  }
  for (int t = 0; t < kThreads; ++t)
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(parallel[static_cast<std::size_t>(t)][static_cast<std::size_t>(i)], serial[static_cast<std::size_t>(i)])
          << "thread " << t << ", pair " << i;
}

REGISTER_TYPED_TEST_SUITE_P(MetricConformance, ContractHoldsOnRandomConfigurations, ZeroOnIdenticalConfigurations,
                            SameValuesFromSeveralThreads);

/// The suite for a metric that must be treated as symmetric: it claims symmetry (`kSymmetric` or
/// `symmetric()`), and m(a, b) == m(b, a) on random pairs. Instantiate it beside `MetricConformance`.
template <class Factory>
class SymmetricMetricConformance : public MetricConformance<Factory> {};

TYPED_TEST_SUITE_P(SymmetricMetricConformance);

TYPED_TEST_P(SymmetricMetricConformance, ClaimsAndKeepsSymmetry) {
  auto o = this->options();
  o.require_symmetric = true;
  const auto r = cost::check_metric_properties<typename TestFixture::Config>(
      this->metric_, [](Rng& rng) { return TestFixture::random_config(rng); }, o);
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(cost::is_symmetric(this->metric_));
}

REGISTER_TYPED_TEST_SUITE_P(SymmetricMetricConformance, ClaimsAndKeepsSymmetry);

/// The suite for a metric that promises the triangle inequality m(a, c) <= m(a, b) + m(b, c) (a true
/// metric, or a time that no detour can shorten). Instantiate it beside `MetricConformance`.
template <class Factory>
class TriangleInequalityConformance : public MetricConformance<Factory> {};

TYPED_TEST_SUITE_P(TriangleInequalityConformance);

TYPED_TEST_P(TriangleInequalityConformance, NoDetourIsShorter) {
  auto o = this->options();
  o.check_triangle = true;
  const auto r = cost::check_metric_properties<typename TestFixture::Config>(
      this->metric_, [](Rng& rng) { return TestFixture::random_config(rng); }, o);
  EXPECT_TRUE(r.ok()) << r.message;
}

TYPED_TEST_P(TriangleInequalityConformance, NoDetourThroughANearbyConfiguration) {
  // Random triples rarely test the inequality where it is tight: b close to the segment from a to c.
  Rng rng(this->seed() + 3);
  for (int i = 0; i < this->samples(); ++i) {
    const auto a = TestFixture::random_config(rng), c = TestFixture::random_config(rng);
    const double s = rng.uniform01();
    typename TestFixture::Config b = a + s * (c - a);
    for (Eigen::Index j = 0; j < b.size(); ++j) b[j] += rng.uniform(-1e-3, 1e-3);
    const double ac = this->metric_(a, c), ab = this->metric_(a, b), bc = this->metric_(b, c);
    ASSERT_LE(ac, ab + bc + this->tolerance() * std::max({1.0, ac, ab + bc}))
        << "a = " << a.transpose() << "\nb = " << b.transpose() << "\nc = " << c.transpose();
  }
}

REGISTER_TYPED_TEST_SUITE_P(TriangleInequalityConformance, NoDetourIsShorter, NoDetourThroughANearbyConfiguration);

}  // namespace laserseq::testing
