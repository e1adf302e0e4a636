#pragma once
/// @file
/// Extension points of the gtsp module.

#include <concepts>

namespace laserseq::gtsp {

/// A cost function over the nodes of an E-GTSP instance: `cost(i, j)` is the cost of travelling from
/// node i to node j (0-based), a finite double, not necessarily symmetric. A forbidden transition is a
/// large finite penalty, never infinity or NaN.
///
/// Contract: pure and const, so the solver may call it from any thread and any number of times;
/// `cost(i, i)` is never asked for. It is called in the solver's innermost loops: make it cheap
/// (inline, no allocation, no virtual call), or wrap an expensive metric in a `DenseCost` first.
///
/// Example:
/// @code
/// struct Manhattan {
///   const std::vector<Eigen::Vector2d>* xy;
///   double operator()(int i, int j) const { return ((*xy)[i] - (*xy)[j]).cwiseAbs().sum(); }
/// };
/// static_assert(laserseq::gtsp::CostFunction<Manhattan>);
/// @endcode
template <class C>
concept CostFunction = std::copy_constructible<C> && requires(const C& c, int i, int j) {
  { c(i, j) } -> std::convertible_to<double>;
};

}  // namespace laserseq::gtsp
