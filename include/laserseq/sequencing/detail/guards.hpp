#pragma once
// Private: adapters that put a user's policy (metric, sampling policy, validity filters) behind a
// try/catch, so that an exception it throws — on whichever thread — reaches the pipeline as a
// UserCodeError naming the extension point, and becomes a status (docs/design.md, "Threads, cancellation
// and deadlines"). Zero cost on the path that does not throw.

#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "laserseq/core/stop.hpp"
#include "laserseq/cost/concepts.hpp"
#include "laserseq/sampling/concepts.hpp"
#include "laserseq/sampling/filters.hpp"
#include "laserseq/sampling/redundancy.hpp"

namespace laserseq::sequencing::detail {

/// Rethrows the exception being handled as a UserCodeError of `component` (one already is: unchanged).
[[noreturn]] inline void rethrow_from(const std::string& component) {
  try {
    throw;
  } catch (const UserCodeError&) {
    throw;
  } catch (const std::exception& e) {
    throw UserCodeError(component, e.what());
  } catch (...) {
    throw UserCodeError(component, "an exception that is not a std::exception");
  }
}

/// A metric behind a guard; keeps its symmetry, monotonicity and name.
template <class M>
class GuardedMetric {
 public:
  static constexpr bool kMonotone = cost::declares_monotone<M>();  ///< as the metric declares

  explicit GuardedMetric(M metric) : metric_(std::move(metric)) {}
  template <class A, class B>
  double operator()(const A& a, const B& b) const {
    try {
      return static_cast<double>(metric_(a, b));
    } catch (...) {
      rethrow_from("the cost metric");
    }
  }
  [[nodiscard]] bool symmetric() const noexcept { return cost::is_symmetric(metric_); }
  [[nodiscard]] std::string name() const { return cost::metric_name(metric_); }
  [[nodiscard]] const M& metric() const noexcept { return metric_; }

 private:
  M metric_;
};

/// A seeded sampling policy behind a guard.
template <class P>
class GuardedSampler {
 public:
  explicit GuardedSampler(std::uint64_t seed) try : policy_(seed) {
  } catch (...) {
    rethrow_from("the sampling policy");
  }
  sampling::RedundancySample next(const sampling::RedundancyLimits& limits) {
    try {
      return policy_.next(limits);
    } catch (...) {
      rethrow_from("the sampling policy");
    }
  }

 private:
  P policy_;
};

/// One validity filter behind a guard, answering from known poses when the filter can.
template <class F>
struct GuardedFilter {
  /// As the filter declares (sampling::ignores_scanner_joints).
  static constexpr bool kIgnoresScannerJoints = sampling::ignores_scanner_joints<F>();
  F filter;  ///< the user's filter

  template <class Q>
  bool operator()(const Q& q) const {
    try {
      return static_cast<bool>(filter(q));
    } catch (...) {
      rethrow_from(label());
    }
  }
  template <class Q>
    requires sampling::PoseAwareChecker<F, Q>
  bool operator()(const Q& q, const sampling::KnownPoses& known) const {
    try {
      return static_cast<bool>(filter(q, known));
    } catch (...) {
      rethrow_from(label());
    }
  }
  [[nodiscard]] std::string_view name() const noexcept { return sampling::detail::filter_name(filter); }
  [[nodiscard]] std::string label() const { return "the validity filter '" + std::string(name()) + "'"; }
  template <class Q>
  [[nodiscard]] std::string explain(const Q& q) const {
    try {
      return sampling::explain_rejection(filter, q);
    } catch (...) {
      rethrow_from(label());
    }
  }
};

/// A filter set that is not a FilterChain, behind one guard.
template <class F>
struct GuardedFilterSet {
  static constexpr std::size_t kSize = F::kSize;  ///< filters
  F filters;                                      ///< the user's set

  template <class Q>
  [[nodiscard]] std::size_t first_rejecting(const Q& q) const {
    try {
      return filters.first_rejecting(q);
    } catch (...) {
      rethrow_from("the validity filters");
    }
  }
  template <class Q>
  [[nodiscard]] std::size_t first_rejecting(const Q& q, const sampling::KnownPoses& known) const {
    try {
      if constexpr (requires { filters.first_rejecting(q, known); })
        return filters.first_rejecting(q, known);
      else
        return filters.first_rejecting(q);
    } catch (...) {
      rethrow_from("the validity filters");
    }
  }
  template <class Q>
  bool operator()(const Q& q) const {
    return first_rejecting(q) == kSize;
  }
  template <class Q>
  bool operator()(const Q& q, const sampling::KnownPoses& known) const {
    return first_rejecting(q, known) == kSize;
  }
  [[nodiscard]] auto names() const { return filters.names(); }
  template <class Q>
  [[nodiscard]] std::string explain(const Q& q) const {
    try {
      if constexpr (requires { filters.explain(q); }) {
        return std::string(filters.explain(q));
      } else {
        const std::size_t bad = filters.first_rejecting(q);
        return bad < kSize ? std::string(filters.names()[bad]) : std::string();
      }
    } catch (...) {
      rethrow_from("the validity filters");
    }
  }
};

/// The guarded type of a filter set: a FilterChain of guarded filters, or one guard around another set.
template <class F>
struct Guard {
  using type = GuardedFilterSet<F>;
  static type make(const F& f) { return type{f}; }
};
template <class... Fs>
struct Guard<sampling::FilterChain<Fs...>> {
  using type = sampling::FilterChain<GuardedFilter<Fs>...>;
  static type make(const sampling::FilterChain<Fs...>& chain) {
    return std::apply([](const auto&... f) { return type(GuardedFilter<Fs>{f}...); }, chain.filters());
  }
};

/// A progress callback behind a guard (an empty one is never called).
template <class Fn, class... Args>
void report(const Fn& fn, Args&&... args) {
  if (!fn) return;
  try {
    fn(std::forward<Args>(args)...);
  } catch (...) {
    rethrow_from("the progress callback");
  }
}

}  // namespace laserseq::sequencing::detail
