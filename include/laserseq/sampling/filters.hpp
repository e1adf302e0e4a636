#pragma once
/// @file
/// Configuration filters (`ValidityChecker`s) and their composition, `FilterChain`, which reports which
/// filter rejected a configuration so that the sampler can count rejections per filter.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/sampling/concepts.hpp"

namespace laserseq::sampling {

/// Accepts configurations whose joints lie inside `limits` widened by `tolerance` (e.g. tighter, "soft"
/// limits than the robot's own, which its IK already enforces). Immutable: thread-safe.
template <int N>
struct JointLimitFilter {
  kinematics::JointLimits<N> limits;  ///< the limits to enforce
  double tolerance = 0.0;             ///< slack on every joint, rad or m

  /// True when q is inside the limits.
  template <class D>
  bool operator()(const Eigen::MatrixBase<D>& q) const noexcept {
    return limits.contains(q, tolerance);
  }
  /// "joint limits".
  [[nodiscard]] std::string_view name() const noexcept { return "joint limits"; }
};

/// A user predicate `bool(const Config&)` with a name for reports. Thread-safe when the predicate is.
template <class F>
struct Predicate {
  F check;                             ///< the predicate
  std::string_view label = "user check";  ///< its name in reports (must outlive the filter)

  /// The predicate's verdict.
  template <class Q>
  bool operator()(const Q& q) const noexcept(noexcept(check(q))) {
    return static_cast<bool>(check(q));
  }
  /// The label.
  [[nodiscard]] std::string_view name() const noexcept { return label; }
};

/// A named user predicate.
template <class F>
Predicate<F> predicate(F f, std::string_view label = "user check") {
  return Predicate<F>{std::move(f), label};
}

namespace detail {
template <class F>
concept Named = requires(const F& f) {
  { f.name() } -> std::convertible_to<std::string_view>;
};
template <class F>
std::string_view filter_name(const F& f) noexcept {
  if constexpr (Named<F>)
    return f.name();
  else
    return "unnamed filter";
}
}  // namespace detail

/// Why filter `f` rejects q, in words: `f.explain(q)` when the filter has one (e.g. "collision of link 5 and
/// clamp"), else its name. Cold path (diagnosis of an unreachable contour); asked only of rejected q.
template <class F, class Q>
std::string explain_rejection(const F& f, const Q& q) {
  if constexpr (requires { { f.explain(q) } -> std::convertible_to<std::string>; }) {
    std::string why = f.explain(q);
    return why.empty() ? std::string(detail::filter_name(f)) : why;
  } else {
    return std::string(detail::filter_name(f));
  }
}

/// Filters applied in order; the first that rejects a configuration is the one that is blamed. A
/// collision checker or a beam line-of-sight check is added as one more element. Holds its filters by
/// value; thread-safe when every filter is.
///
/// Example:
/// @code
/// auto chain = laserseq::sampling::FilterChain(
///     laserseq::sampling::JointLimitFilter<9>{sys.limits()},
///     laserseq::sampling::predicate([](const auto& q) { return q[4] > 0.0; }, "wrist up"));
/// @endcode
template <class... Fs>
class FilterChain {
 public:
  /// The number of filters.
  static constexpr std::size_t kSize = sizeof...(Fs);

  /// A chain of the given filters.
  explicit FilterChain(Fs... filters) : filters_(std::move(filters)...) {}

  /// The index of the first filter that rejects q, or `kSize` when all accept it.
  template <class Q>
  [[nodiscard]] std::size_t first_rejecting(const Q& q) const {
    return first_rejecting_impl(q, std::index_sequence_for<Fs...>{});
  }
  /// `first_rejecting(q)`, asking the filters that can use them with the poses the caller knows.
  template <class Q>
  [[nodiscard]] std::size_t first_rejecting(const Q& q, const KnownPoses& known) const {
    return first_rejecting_known(q, known, std::index_sequence_for<Fs...>{});
  }
  /// True when every filter accepts q.
  template <class Q>
  bool operator()(const Q& q) const {
    return first_rejecting(q) == kSize;
  }
  /// True when every filter accepts q (asked with `known` where they can use it).
  template <class Q>
  bool operator()(const Q& q, const KnownPoses& known) const {
    return first_rejecting(q, known) == kSize;
  }
  /// The names of the filters, in order.
  [[nodiscard]] std::array<std::string_view, kSize> names() const noexcept {
    return std::apply([](const auto&... f) { return std::array<std::string_view, kSize>{detail::filter_name(f)...}; },
                      filters_);
  }
  /// Why the first rejecting filter rejects q (see explain_rejection); empty when every filter accepts it.
  template <class Q>
  [[nodiscard]] std::string explain(const Q& q) const {
    std::string why;
    const std::size_t bad = first_rejecting(q);
    std::size_t i = 0;
    std::apply([&](const auto&... f) { ((i++ == bad ? (void)(why = explain_rejection(f, q)) : (void)0), ...); },
               filters_);
    return why;
  }
  /// The filters.
  [[nodiscard]] const std::tuple<Fs...>& filters() const noexcept { return filters_; }

 private:
  template <class Q, std::size_t... I>
  std::size_t first_rejecting_impl(const Q& q, std::index_sequence<I...>) const {
    std::size_t r = kSize;
    // Short-circuits at the first rejecting filter.
    (void)((std::get<I>(filters_)(q) ? true : (r = I, false)) && ...);
    return r;
  }
  template <class Q, std::size_t... I>
  std::size_t first_rejecting_known(const Q& q, const KnownPoses& known, std::index_sequence<I...>) const {
    std::size_t r = kSize;
    (void)((check_with(std::get<I>(filters_), q, known) ? true : (r = I, false)) && ...);
    return r;
  }
  std::tuple<Fs...> filters_;
};

}  // namespace laserseq::sampling
