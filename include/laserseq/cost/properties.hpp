#pragma once
/// @file
/// Checks of a `CostMetric`'s contract on random configurations: non-negative, finite, zero on identical
/// configurations, deterministic, symmetric when it claims to be, and optionally the triangle inequality.
/// The typed GoogleTest suites of laserseq/testing/metric_conformance.hpp run these; an integrator can
/// also call them directly (no GoogleTest needed), e.g. when validating a metric loaded at run time.
///
/// Example:
/// @code
/// const laserseq::cost::PerJointTime<9> m(sys.limits());
/// auto random_q = [&](laserseq::Rng& rng) { /* a configuration inside sys.limits() */ };
/// const auto r = laserseq::cost::check_metric_properties<Eigen::Matrix<double, 9, 1>>(m, random_q);
/// if (!r.ok()) std::puts(r.message.c_str());
/// @endcode

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "laserseq/core/random.hpp"
#include "laserseq/cost/concepts.hpp"

namespace laserseq::cost {

/// Which property a metric broke.
enum class MetricProperty {
  kNone,                  ///< every checked property held
  kNotFinite,             ///< m(a, b) is NaN or infinite for finite a, b
  kNegative,              ///< m(a, b) < 0
  kIdentityNotZero,       ///< m(a, a) != 0 (beyond `zero_tolerance`)
  kNotDeterministic,      ///< two calls with the same arguments differ
  kNotSymmetric,          ///< the metric claims symmetry but m(a, b) != m(b, a)
  kNotDeclaredSymmetric,  ///< symmetry was required but the metric does not claim it
  kTriangle,              ///< m(a, c) > m(a, b) + m(b, c)
  kNotMonotone,           ///< the metric claims monotonicity (kMonotone) but a farther b costs less, or a
                          ///< mirrored b (same |b_j − a_j|) costs otherwise
};

/// A short name of a property, for messages.
constexpr std::string_view to_string(MetricProperty p) noexcept {
  switch (p) {
    case MetricProperty::kNone:
      return "ok";
    case MetricProperty::kNotFinite:
      return "not finite";
    case MetricProperty::kNegative:
      return "negative";
    case MetricProperty::kIdentityNotZero:
      return "m(a, a) is not zero";
    case MetricProperty::kNotDeterministic:
      return "not deterministic";
    case MetricProperty::kNotSymmetric:
      return "claims symmetry but m(a, b) != m(b, a)";
    case MetricProperty::kNotDeclaredSymmetric:
      return "does not declare symmetry";
    case MetricProperty::kTriangle:
      return "triangle inequality broken";
    case MetricProperty::kNotMonotone:
      return "claims monotonicity but is not a non-decreasing function of the joint distances";
  }
  return "unknown";
}

/// What to check and how hard.
struct MetricCheckOptions {
  std::size_t samples = 1000;      ///< random triples (a, b, c) drawn
  std::uint64_t seed = 1;          ///< seed of the generator handed to the configuration source
  double tolerance = 1e-12;        ///< relative slack for symmetry and the triangle inequality
  double zero_tolerance = 0.0;     ///< largest |m(a, a)| accepted
  bool require_symmetric = false;  ///< fail when the metric does not claim symmetry (see is_symmetric)
  bool check_triangle = false;     ///< also check m(a, c) <= m(a, b) + m(b, c)
};

/// The outcome: the first property that failed, with its counterexample, or kNone.
struct MetricCheckReport {
  MetricProperty failed = MetricProperty::kNone;  ///< the first property broken, or kNone
  std::string message;                            ///< the counterexample (configurations and values); empty when ok
  std::size_t evaluations = 0;                    ///< metric calls made
  bool symmetric = false;                         ///< what the metric claims (is_symmetric)
  bool monotone = false;                          ///< what the metric claims (declares_monotone)
  /// True when every checked property held.
  [[nodiscard]] bool ok() const noexcept { return failed == MetricProperty::kNone; }
};

namespace detail {
template <class Config>
std::string describe_config(const Config& q) {
  std::ostringstream s;
  s.precision(17);
  s << '[';
  for (Eigen::Index j = 0; j < q.size(); ++j) s << (j ? ", " : "") << q[j];
  s << ']';
  return s.str();
}
}  // namespace detail

/// Checks metric `m` on `options.samples` random triples of configurations made by
/// `random_config(Rng&) -> Config` (seeded with `options.seed`); stops at the first broken property.
/// `Config` must be an Eigen vector (a counterexample is printed in the message). Runs on the calling
/// thread; holds no state between calls.
template <class Config, class M, class Source>
requires CostMetric<M, Config>
[[nodiscard]] MetricCheckReport check_metric_properties(const M& m, Source&& random_config,
                                                        const MetricCheckOptions& options = {}) {
  MetricCheckReport r;
  r.symmetric = is_symmetric(m);
  r.monotone = declares_monotone<M>();
  auto fail = [&](MetricProperty p, const std::string& what) {
    r.failed = p;
    std::ostringstream s;
    s.precision(17);
    s << "metric " << to_string(p) << ": " << what;
    r.message = s.str();
    return r;
  };
  auto eval = [&](const Config& a, const Config& b) {
    ++r.evaluations;
    return static_cast<double>(m(a, b));
  };
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  };
  if (options.require_symmetric && !r.symmetric)
    return fail(MetricProperty::kNotDeclaredSymmetric,
                "give the metric `static constexpr bool kSymmetric = true` or a `bool symmetric() const` query");
  Rng rng(options.seed);
  for (std::size_t i = 0; i < options.samples; ++i) {
    const Config a = random_config(rng), b = random_config(rng), c = random_config(rng);
    const std::string in = "a = " + detail::describe_config(a) + ", b = " + detail::describe_config(b);
    const double ab = eval(a, b);
    if (!std::isfinite(ab)) return fail(MetricProperty::kNotFinite, "m(a, b) = " + num(ab) + " for " + in);
    if (ab < 0) return fail(MetricProperty::kNegative, "m(a, b) = " + num(ab) + " for " + in);
    if (const double again = eval(a, b); !(again == ab))
      return fail(MetricProperty::kNotDeterministic, "m(a, b) = " + num(ab) + ", then " + num(again) + " for " + in);
    const Config a_copy = a;
    if (const double aa = eval(a, a_copy); !(std::abs(aa) <= options.zero_tolerance))
      return fail(MetricProperty::kIdentityNotZero,
                  "m(a, a) = " + num(aa) + " (tolerance " + num(options.zero_tolerance) + ") for " + in);
    const double ba = eval(b, a);
    if (!std::isfinite(ba)) return fail(MetricProperty::kNotFinite, "m(b, a) = " + num(ba) + " for " + in);
    if (ba < 0) return fail(MetricProperty::kNegative, "m(b, a) = " + num(ba) + " for " + in);
    if (r.symmetric && !(std::abs(ab - ba) <= options.tolerance * std::max({1.0, ab, ba})))
      return fail(MetricProperty::kNotSymmetric, "m(a, b) = " + num(ab) + ", m(b, a) = " + num(ba) + " for " + in);
    if (r.monotone) {
      // b moved farther from a in one joint, and b mirrored through a: the distances grow, or stay.
      const auto j = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(a.size())));
      Config far = b;
      const double d = b[j] - a[j];
      far[j] = a[j] + (d == 0 ? 0.1 : d * (1.0 + rng.uniform01()));
      const Config mirrored = a - (b - a);
      const double af = eval(a, far), am = eval(a, mirrored);
      const double slack = options.tolerance * std::max({1.0, ab, af, am});
      if (!(af >= ab - slack))
        return fail(MetricProperty::kNotMonotone, "m(a, b) = " + num(ab) + " > m(a, b') = " + num(af) +
                                                      " with b' = " + detail::describe_config(far) + " for " + in);
      if (!(std::abs(am - ab) <= slack))
        return fail(MetricProperty::kNotMonotone, "m(a, b) = " + num(ab) + " but m(a, 2a - b) = " + num(am) +
                                                      " for " + in);
    }
    if (options.check_triangle) {
      const double bc = eval(b, c), ac = eval(a, c);
      if (!std::isfinite(bc) || !std::isfinite(ac))
        return fail(MetricProperty::kNotFinite, "m(b, c) = " + num(bc) + ", m(a, c) = " + num(ac) + " for " + in +
                                                    ", c = " + detail::describe_config(c));
      if (!(ac <= ab + bc + options.tolerance * std::max({1.0, ac, ab + bc})))
        return fail(MetricProperty::kTriangle, "m(a, c) = " + num(ac) + " > m(a, b) + m(b, c) = " + num(ab) + " + " +
                                                   num(bc) + " for " + in + ", c = " + detail::describe_config(c));
    }
  }
  return r;
}

}  // namespace laserseq::cost
