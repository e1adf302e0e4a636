#pragma once
/// @file
/// Extension point of the cost module: `CostMetric`, the reconfiguration metric between two configurations,
/// and `is_symmetric`, how a metric says whether m(a, b) == m(b, a).

#include <concepts>
#include <string>
#include <string_view>

namespace laserseq::cost {

/// A reconfiguration metric: `m(a, b)` is the cost (typically a time, s) of moving from configuration a to
/// configuration b.
///
/// Contract:
/// - `m(a, b)` is `const` and returns a `double`; it is called for every pair of sampled configurations the
///   E-GTSP solver looks at, so it should be cheap: inline, no allocation, no virtual call. It should not
///   throw: an exception ends a planning run with an error naming the metric.
/// - An optional `name()` (convertible to std::string_view) names it in reports and in the plan file's
///   objective (see `metric_name`).
/// - Pure and thread-safe: the same arguments give the same value, from any number of threads at once on
///   one shared metric (no mutable scratch inside).
/// - Non-negative and finite for finite arguments, and `m(a, a) == 0`.
/// - Symmetric or not: a metric that promises `m(a, b) == m(b, a)` says so with a `static constexpr bool
///   kSymmetric = true` member, or with a `bool symmetric() const` query when that depends on its parameters
///   (see `is_symmetric`). The sequencing module builds a symmetric E-GTSP for a symmetric metric; a metric
///   that says nothing is treated as asymmetric, which is always correct, only slower.
/// - Monotone or not: a metric whose value depends only on the per-joint distances |b_j − a_j| and never
///   decreases when one of them grows (every built-in metric) may say so with a `static constexpr bool
///   kMonotone = true` member. The sequencing module then bounds the largest metric over a set of
///   configurations by m(lo, hi) of their per-joint bounds, instead of evaluating every pair (2.7·10⁹ pairs
///   on a 380-contour workpiece); a metric that says nothing gets every pair evaluated.
/// - The triangle inequality is not required (a penalised metric may break it), but the metric
///   conformance suite (laserseq/testing/metric_conformance.hpp) can check it for metrics that promise it.
///
/// Example (a metric that charges axis-1 motion double):
/// @code
/// struct AxisOneHeavy {
///   static constexpr bool kSymmetric = true;
///   laserseq::cost::PerJointTime<9> time;
///   double operator()(const Eigen::Matrix<double, 9, 1>& a, const Eigen::Matrix<double, 9, 1>& b) const noexcept {
///     return time(a, b) + std::abs(b[0] - a[0]) / time.max_velocity()[0];
///   }
/// };
/// static_assert(laserseq::cost::CostMetric<AxisOneHeavy, Eigen::Matrix<double, 9, 1>>);
/// @endcode
template <class M, class Config>
concept CostMetric = std::copy_constructible<M> && requires(const M& m, const Config& a, const Config& b) {
  { m(a, b) } -> std::convertible_to<double>;
};

/// The metric's `name()`, or "unnamed metric".
template <class M>
[[nodiscard]] std::string metric_name(const M& m) {
  if constexpr (requires {
                  { m.name() } -> std::convertible_to<std::string_view>;
                }) {
    return std::string(std::string_view(m.name()));
  } else {
    return "unnamed metric";
  }
}

/// True when the metric type declares `static constexpr bool kSymmetric = true`.
template <class M>
[[nodiscard]] constexpr bool declares_symmetric() noexcept {
  if constexpr (requires { M::kSymmetric; }) {
    return static_cast<bool>(M::kSymmetric);
  } else {
    return false;
  }
}

/// True when the metric type declares `static constexpr bool kMonotone = true` (see CostMetric).
template <class M>
[[nodiscard]] constexpr bool declares_monotone() noexcept {
  if constexpr (requires { M::kMonotone; }) {
    return static_cast<bool>(M::kMonotone);
  } else {
    return false;
  }
}

/// Whether a metric promises m(a, b) == m(b, a): its `symmetric()` query when it has one, else its
/// `kSymmetric` member, else false (an undeclared metric is treated as asymmetric).
template <class M>
[[nodiscard]] constexpr bool is_symmetric(const M& m) noexcept {
  if constexpr (requires {
                  { m.symmetric() } -> std::convertible_to<bool>;
                }) {
    return static_cast<bool>(m.symmetric());
  } else {
    return declares_symmetric<M>();
  }
}

}  // namespace laserseq::cost
