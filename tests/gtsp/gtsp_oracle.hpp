#pragma once
// Test helpers for the gtsp tests: random instances and an exact oracle, written independently of the
// solver (dynamic programming over subsets of clusters).

#include <algorithm>
#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/gtsp/instance.hpp>
#include <limits>
#include <vector>

namespace laserseq::gtsp::testing {

/// Random instance: m clusters of 1..max_size nodes; Euclidean (symmetric) or random (asymmetric)
/// integer costs; a `penalty_share` of the edges gets `penalty` instead.
inline DenseInstance random_instance(Rng& rng, int m, int max_size, bool symmetric, double penalty_share = 0.0,
                                     double penalty = 999999.0) {
  std::vector<std::vector<int>> sets(static_cast<std::size_t>(m));
  int n = 0;
  for (auto& s : sets) {
    const int size = rng.uniform_int(1, max_size);
    for (int k = 0; k < size; ++k) s.push_back(n++);
  }
  // Shuffle node ids so that clusters are not contiguous ranges.
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
  for (std::size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[rng.below(i)]);
  for (auto& s : sets)
    for (int& v : s) v = perm[static_cast<std::size_t>(v)];
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = rng.uniform(0, 1000);
    y[static_cast<std::size_t>(i)] = rng.uniform(0, 1000);
  }
  DenseCost cost(n);
  for (int i = 0; i < n; ++i)
    for (int j = symmetric ? i + 1 : 0; j < n; ++j) {
      if (i == j) continue;
      double w = symmetric ? std::round(std::hypot(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)],
                                                   y[static_cast<std::size_t>(i)] - y[static_cast<std::size_t>(j)]))
                           : static_cast<double>(rng.uniform_int(1, 1000));
      if (rng.uniform01() < penalty_share) w = penalty;
      cost.at(i, j) = w;
      if (symmetric) cost.at(j, i) = w;
    }
  return {Clustering(n, sets), cost, symmetric ? Symmetry::Symmetric : Symmetry::Asymmetric, "random"};
}

/// The exact optimum by dynamic programming over (set of visited clusters, last node), the cycle cut
/// at cluster 0. For m <= 12 or so.
template <class Inst>
double exact_optimum(const Inst& inst) {
  const int m = inst.cluster_count();
  const int n = inst.node_count();
  if (m == 1) return 0.0;
  const auto& cl = inst.clustering();
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t full = std::size_t{1} << m;
  double best = inf;
  std::vector<double> dp(full * static_cast<std::size_t>(n));
  for (const int s : cl.members(0)) {
    std::fill(dp.begin(), dp.end(), inf);
    dp[(std::size_t{1}) * static_cast<std::size_t>(n) + static_cast<std::size_t>(s)] = 0.0;
    for (std::size_t mask = 1; mask < full; mask += 2) {  // masks containing cluster 0
      for (int v = 0; v < n; ++v) {
        const double d = dp[mask * static_cast<std::size_t>(n) + static_cast<std::size_t>(v)];
        if (d == inf) continue;
        for (int c = 1; c < m; ++c) {
          if (mask & (std::size_t{1} << c)) continue;
          const std::size_t next = mask | (std::size_t{1} << c);
          for (const int u : cl.members(c)) {
            double& slot = dp[next * static_cast<std::size_t>(n) + static_cast<std::size_t>(u)];
            slot = std::min(slot, d + inst.cost(v, u));
          }
        }
      }
    }
    for (int v = 0; v < n; ++v) {
      const double d = dp[(full - 1) * static_cast<std::size_t>(n) + static_cast<std::size_t>(v)];
      if (d < inf) best = std::min(best, d + inst.cost(v, s));
    }
  }
  return best;
}

}  // namespace laserseq::gtsp::testing
