#pragma once
/// @file
/// A lower bound on the configuration E-GTSP (sequencing/transform.hpp): a value that no feasible tour of
/// the instance undercuts — the sum of the metric over the n − 1 intertask moves of any processing order of
/// its contours with any of their reachable entry/exit pairs. It bounds the E-GTSP over the sampled
/// configurations and the fixed entry points of the instance, not the continuous problem (other entry
/// points, other configurations). docs/design.md, "The lower bound", gives the derivation.
///
/// The relaxation, at the contour level (n contours and the free node F):
/// 1. Each move x → e from contour i to contour j is split into halves charged to its two contours:
///    d(x, e) ≥ ½ out(x, j) + ½ in(i, e), where out(x, j) is the cheapest move from exit x into any entry
///    of j and in(i, e) the cheapest move from any exit of i into entry e (over the configurations that are
///    in some reachable pair).
/// 2. A contour k with predecessor p and successor s therefore pays at least
///    T_k(p, s) = min over its reachable pairs (e, x) of ½ in(p, e) + ½ out(x, s)   (a half is 0 at F):
///    its entry and exit must be a reachable pair, whatever its neighbours do.
/// 3. A tour is a Hamiltonian cycle through F; relaxing it to "every node picks a predecessor and a
///    successor, the two different" and pricing the agreement of the picks with Lagrange multipliers λ_ij
///    gives L(λ) = Σ_v min_{p ≠ s} T_v(p, s) + λ_vs − λ_pv ≤ every tour's cost, for every λ (the λ terms
///    cancel on a tour).
/// 4. Subtour cuts, priced in as the picks close subtours (relax and cut): a tour leaves and enters every
///    proper subset S of the nodes at least once, Σ_{v∈S} [succ v ∉ S] ≥ 1 and Σ_{v∈S} [pred v ∉ S] ≥ 1;
///    with multipliers μ_S, ν_S ≥ 0 a node of S earns μ_S (ν_S) for a successor (predecessor) outside S
///    and L gains μ_S + ν_S — still ≤ every tour's cost, and each node still picks on its own.
/// Subgradient ascent on (λ, μ, ν) raises L; the best value seen is the bound. The cuts are the cycles of
/// the successor picks and the components of the picks, found every 5 iterations.
///
/// Above BoundOptions::ascent_contours contours the Held–Karp bound of the contour graph (1-trees with node penalties;
/// an edge costs the cheapest move between its contours either way) takes its place: weaker (plateaus38:
/// 0.6485 s against the ascent's 0.6942 s) but O(n²) per iteration. For a metric that declares kMonotone its
/// edges come from a pruned scan (detail::cheapest_move): exact to each contour's `neighbours` nearest,
/// capped at the dearest of those for the others (a value below every move of the pair, so still a bound).
///
/// Cost: one pass over the exit × entry pairs of different contours (the metric, as the solver sees it;
/// for a metric that declares kMonotone only between each contour and its `BoundOptions::neighbours`
/// nearest ones, the gap bound or the capped scan for the rest), O(pairs · n) for the T tables, O(n³ + cuts · n²) per ascent
/// iteration. Deterministic: the ascent runs on one thread for a fixed number of iterations; the pass and
/// the tables are exact minima, the same on any thread count.
///
/// Example:
/// @code
/// const auto bound = laserseq::sequencing::tour_lower_bound(*prepared.graph);
/// const double gap = (result.tour_cost - bound.value) / result.tour_cost;   // ≥ 0
/// @endcode

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/core/detail/parallel.hpp"
#include "laserseq/cost/concepts.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/result.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

namespace detail {

// The contours of a configuration graph as the bound sees them: per contour the entry and exit nodes that
// are in some reachable pair, the pairs (as indices into those lists), and global numbers of the entries
// and exits (offsets) for the flat tables.
struct BoundContour {
  std::vector<int> entries, exits;                           // node ids
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (entry index, exit index), reachable
  std::size_t entry_offset = 0, exit_offset = 0;            // into the global numbering
  Eigen::VectorXd entry_lo, entry_hi, exit_lo, exit_hi;     // per-joint bounds of the entries, the exits
};

// The metric across the per-joint gap between the boxes [lo_a, hi_a] and [lo_b, hi_b] (`like` gives the
// configuration type its size): for a metric that declares kMonotone (a non-decreasing function of the
// |Δq_j|), at most the metric between any configuration of one box and any of the other.
template <class Config, class Metric>
double box_gap_cost(const ConfigGraph<Config, Metric>& g, const Config& like, const Eigen::VectorXd& lo_a,
                    const Eigen::VectorXd& hi_a, const Eigen::VectorXd& lo_b, const Eigen::VectorXd& hi_b) {
  Config zero = like, gap = like;
  for (Eigen::Index j = 0; j < like.size(); ++j) {
    zero[j] = 0;
    gap[j] = std::max({0.0, lo_b[j] - hi_a[j], lo_a[j] - hi_b[j]});
  }
  return static_cast<double>(g.metric(zero, gap));
}

// The same from the configuration q to the box [lo, hi].
template <class Config, class Metric>
double gap_cost(const ConfigGraph<Config, Metric>& g, const Config& q, const Eigen::VectorXd& lo,
                const Eigen::VectorXd& hi) {
  Eigen::VectorXd p(q.size());
  for (Eigen::Index j = 0; j < q.size(); ++j) p[j] = static_cast<double>(q[j]);
  return box_gap_cost(g, q, p, p, lo, hi);
}

// True when the pass bounds some contour pairs instead of evaluating them: a metric that declares kMonotone
// and fewer `neighbours` than other contours (0: all exact).
template <class Metric>
bool bounds_far_pairs(std::size_t contours, std::size_t neighbours) {
  return cost::declares_monotone<Metric>() && neighbours > 0 && neighbours + 1 < contours;
}

// The per-joint bounds of every contour's entries and exits (BoundContour's lo/hi).
template <class Config, class Metric>
void fill_boxes(const ConfigGraph<Config, Metric>& g, std::vector<BoundContour>& parts) {
  auto box = [&](const std::vector<int>& nodes, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
    const Config& first = g.q[static_cast<std::size_t>(nodes.front())];
    lo.resize(first.size());
    hi.resize(first.size());
    for (Eigen::Index j = 0; j < first.size(); ++j) lo[j] = hi[j] = static_cast<double>(first[j]);
    for (const int v : nodes) {
      const Config& q = g.q[static_cast<std::size_t>(v)];
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        lo[j] = std::min(lo[j], static_cast<double>(q[j]));
        hi[j] = std::max(hi[j], static_cast<double>(q[j]));
      }
    }
  };
  for (BoundContour& p : parts) {
    box(p.entries, p.entry_lo, p.entry_hi);
    box(p.exits, p.exit_lo, p.exit_hi);
  }
}

// Per contour i, the contours whose moves from i are evaluated exactly: the `neighbours` nearest by the
// metric across the gap between the per-joint bounds of i's exits and their entries (ties: the lower
// index); fills the bounds. Empty (all exact) unless bounds_far_pairs.
template <class Config, class Metric>
std::vector<std::vector<char>> near_contours(const ConfigGraph<Config, Metric>& g,
                                             std::vector<BoundContour>& parts, std::size_t neighbours) {
  const std::size_t n = parts.size();
  if (!bounds_far_pairs<Metric>(n, neighbours)) return {};
  fill_boxes(g, parts);
  std::vector<std::vector<char>> near(n, std::vector<char>(n, 0));
  std::vector<std::pair<double, std::size_t>> by_gap;
  for (std::size_t i = 0; i < n; ++i) {
    by_gap.clear();
    const Config& some = g.q[static_cast<std::size_t>(parts[i].exits.front())];
    for (std::size_t j = 0; j < n; ++j)
      if (j != i)
        by_gap.emplace_back(
            box_gap_cost(g, some, parts[i].exit_lo, parts[i].exit_hi, parts[j].entry_lo, parts[j].entry_hi), j);
    std::sort(by_gap.begin(), by_gap.end());
    for (std::size_t k = 0; k < neighbours; ++k) near[i][by_gap[k].second] = 1;
  }
  return near;
}

// The mean of the configurations `nodes` (not empty).
template <class Config, class Metric>
Config mean_of(const ConfigGraph<Config, Metric>& g, const std::vector<int>& nodes) {
  Config m = g.q[static_cast<std::size_t>(nodes.front())];
  m.setZero();
  for (const int v : nodes) m += g.q[static_cast<std::size_t>(v)];
  return m / static_cast<double>(nodes.size());
}

// A contour's entries sorted along each joint, for the pruned scan of `cheapest_move`: per joint k the
// entries' q_k ascending with their nodes, and the mean of the entries' configurations.
template <class Config>
struct SortedEntries {
  std::vector<std::vector<std::pair<double, int>>> by_joint;  // [k]: (q_k, node), ascending
  Config mean;
};

template <class Config, class Metric>
SortedEntries<Config> sort_entries(const ConfigGraph<Config, Metric>& g, const std::vector<int>& entries) {
  SortedEntries<Config> out;
  out.mean = mean_of(g, entries);
  out.by_joint.resize(static_cast<std::size_t>(out.mean.size()));
  for (Eigen::Index k = 0; k < out.mean.size(); ++k) {
    auto& v = out.by_joint[static_cast<std::size_t>(k)];
    v.reserve(entries.size());
    for (const int e : entries) v.emplace_back(static_cast<double>(g.q[static_cast<std::size_t>(e)][k]), e);
    std::sort(v.begin(), v.end());
  }
  return out;
}

// The cheapest move from one of `exits` (mean `exit_mean`) into one of `to`'s entries — or `cap` when
// every such move costs at least `cap` — for a metric that declares kMonotone. The entries are scanned
// along the joint k whose difference between the two means costs the most by itself; per exit x outwards
// from x's q_k, each way until the metric of |Δq_k| alone reaches the cheapest move so far (or `cap`): it
// is below every move further out (monotone), so the entries skipped cannot be cheaper. `move(x, e)` is
// the move's cost (≥ the metric). With an infinite cap the same minimum as every pair evaluated; with a
// cap below a far pair's moves, about two metric calls per exit.
template <class Config, class Metric, class Move>
double cheapest_move(const ConfigGraph<Config, Metric>& g, const std::vector<int>& exits, const Config& exit_mean,
                     const SortedEntries<Config>& to, double cap, Move&& move) {
  double best = cap;
  if (exits.empty() || to.by_joint.empty() || to.by_joint.front().empty()) return best;
  Config zero = g.q[static_cast<std::size_t>(exits.front())], gap = zero;
  for (Eigen::Index j = 0; j < zero.size(); ++j) zero[j] = gap[j] = 0;
  Eigen::Index k = 0;
  double widest = -1;
  for (Eigen::Index j = 0; j < zero.size(); ++j) {
    gap[j] = std::abs(exit_mean[j] - to.mean[j]);
    const double c = static_cast<double>(g.metric(zero, gap));
    gap[j] = 0;
    if (c > widest) {
      widest = c;
      k = j;
    }
  }
  auto alone = [&](double d) {
    gap[k] = d;
    return static_cast<double>(g.metric(zero, gap));
  };
  const auto& v = to.by_joint[static_cast<std::size_t>(k)];
  for (const int x : exits) {
    const double qx = static_cast<double>(g.q[static_cast<std::size_t>(x)][k]);
    const auto at = static_cast<std::size_t>(
        std::lower_bound(v.begin(), v.end(), std::make_pair(qx, std::numeric_limits<int>::min())) - v.begin());
    for (std::size_t u = at; u < v.size(); ++u) {
      if (!(alone(v[u].first - qx) < best)) break;
      best = std::min(best, static_cast<double>(move(x, v[u].second)));
    }
    for (std::size_t u = at; u-- > 0;) {
      if (!(alone(qx - v[u].first) < best)) break;
      best = std::min(best, static_cast<double>(move(x, v[u].second)));
    }
  }
  return best;
}

// The Held–Karp bound of the contour graph with the free node: edge {i, j} costs the cheapest move between
// the two contours either way (`w`, n × n: i → j at i · n + j; every configuration in some reachable pair,
// ignoring which pair the tour uses), the free node's edges 0; 1-trees over the contours plus the free node's two edges, with node
// penalties π raised by subgradient steps. Every move of a tour costs at least its edge, so every 1-tree
// value is below every tour.
inline double held_karp(std::vector<double> w, std::size_t n, std::size_t iterations) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) w[i * n + j] = w[j * n + i] = std::min(w[i * n + j], w[j * n + i]);
  std::vector<double> pi(n + 1, 0.0), key(n);
  std::vector<std::size_t> parent(n), degree(n + 1);
  std::vector<char> in_tree(n);
  auto one_tree = [&]() {
    // Prim over the contours, then the free node (index n) joined to its two cheapest contours.
    std::fill(degree.begin(), degree.end(), 0);
    std::fill(in_tree.begin(), in_tree.end(), 0);
    std::fill(key.begin(), key.end(), kInf);
    key[0] = 0;
    double total = 0;
    for (std::size_t step = 0; step < n; ++step) {
      std::size_t u = n;
      for (std::size_t v = 0; v < n; ++v)
        if (!in_tree[v] && (u == n || key[v] < key[u])) u = v;
      in_tree[u] = 1;
      if (step > 0) {
        total += key[u];
        ++degree[u];
        ++degree[parent[u]];
      }
      for (std::size_t v = 0; v < n; ++v) {
        if (in_tree[v]) continue;
        const double c = w[u * n + v] + pi[u] + pi[v];
        if (c < key[v]) {
          key[v] = c;
          parent[v] = u;
        }
      }
    }
    std::size_t a = n, b = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (a == n || pi[v] < pi[a]) {
        b = a;
        a = v;
      } else if (b == n || pi[v] < pi[b]) {
        b = v;
      }
    }
    total += 2 * pi[n] + pi[a] + pi[b];
    ++degree[a];
    ++degree[b];
    degree[n] = 2;
    for (const double x : pi) total -= 2 * x;
    return total;
  };
  double value = one_tree(), best = value, share = 0.3;
  std::size_t stalled = 0;
  for (std::size_t it = 0; it < iterations && std::isfinite(value); ++it) {
    double norm = 0;
    for (std::size_t v = 0; v <= n; ++v) norm += (static_cast<double>(degree[v]) - 2) * (static_cast<double>(degree[v]) - 2);
    if (norm == 0) break;  // a tour: its cost
    const double step = (best + share * std::max(std::abs(best), 1e-9) - value) / norm;
    for (std::size_t v = 0; v <= n; ++v) pi[v] += step * (static_cast<double>(degree[v]) - 2);
    value = one_tree();
    if (value > best + 1e-12 * std::abs(best)) {
      best = value;
      stalled = 0;
    } else if (++stalled >= 30) {
      share *= 0.5;
      stalled = 0;
    }
  }
  return best;
}

// Every Lagrangian value is a bound in exact arithmetic; its sums of n + 1 terms round by far less than
// this margin, which keeps the reported value below the optimum when the bound is tight (tiny instances).
inline double rounding_safe(double v, std::size_t n) {
  return std::max(0.0, v - 1e-12 * std::abs(v) * static_cast<double>(n + 1));
}

}  // namespace detail

/// A lower bound on the cost of every feasible tour of `g` (see the file comment): the metric summed over
/// the intertask moves, in the metric's unit. `threads` workers for the pass over the move costs (0 = the
/// hardware's concurrency); `stop` is asked between contours — stopped there, the bound is not computed
/// (value NaN) — and during the ascent — stopped there, it is the best value by then (`iterations` says how
/// far it got). A graph without a feasible tour (a contour without a reachable pair) gives +∞. Throws
/// laserseq::Error for invalid options.
template <class Config, class Metric>
TourBound tour_lower_bound(const ConfigGraph<Config, Metric>& g, const BoundOptions& options = {},
                           unsigned threads = 0, const StopCondition& stop = {}) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  TourBound out;
  out.method = "lagrangian contour pairs";
  const std::size_t clusters = g.clusters.size();
  const std::size_t n = clusters / 2;
  // The layout of build_config_graph: entry cluster 2k, exit cluster 2k + 1 of one contour, the free node last.
  bool laid_out = clusters % 2 == 1 && g.clusters.back().size() == 1 &&
                  g.role[static_cast<std::size_t>(g.clusters.back().front())] == NodeRole::kFree;
  for (std::size_t k = 0; laid_out && k < n; ++k) {
    const auto& entry_cluster = g.clusters[2 * k];
    const auto& exit_cluster = g.clusters[2 * k + 1];
    if (entry_cluster.empty() || exit_cluster.empty()) laid_out = false;
    for (const auto* cluster : {&entry_cluster, &exit_cluster})
      for (const int v : *cluster) {
        const auto sv = static_cast<std::size_t>(v);
        if (g.role[sv] != (cluster == &entry_cluster ? NodeRole::kEntry : NodeRole::kExit) ||
            g.contour[sv] != g.contour[static_cast<std::size_t>(entry_cluster.front())])
          laid_out = false;
      }
  }
  if (!laid_out)
    throw Error("tour_lower_bound: the graph is not laid out as build_config_graph lays it out (an entry and an "
                "exit cluster per contour, the free node alone in the last cluster)");
  out.contours = n;
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  constexpr double kInf = std::numeric_limits<double>::infinity();

  // The contours: reachable pairs, and the configurations that take part in one.
  std::vector<detail::BoundContour> parts(n);
  std::size_t entries = 0, exits = 0;
  for (std::size_t k = 0; k < n; ++k) {
    detail::BoundContour& part = parts[k];
    const auto& in = g.clusters[2 * k];
    const auto& outs = g.clusters[2 * k + 1];
    std::vector<std::int32_t> exit_index(outs.size(), -1);
    for (std::size_t a = 0; a < in.size(); ++a) {
      bool used = false;
      for (std::size_t b = 0; b < outs.size(); ++b) {
        if (!(g.cost(in[a], outs[b]) < g.penalty)) continue;
        if (!used) {
          part.entries.push_back(in[a]);
          used = true;
        }
        if (exit_index[b] < 0) {
          exit_index[b] = static_cast<std::int32_t>(part.exits.size());
          part.exits.push_back(outs[b]);
        }
        part.pairs.emplace_back(static_cast<std::uint32_t>(part.entries.size() - 1),
                                static_cast<std::uint32_t>(exit_index[b]));
      }
    }
    if (part.pairs.empty()) {
      out.value = kInf;
      out.seconds = seconds();
      return out;
    }
    part.entry_offset = entries;
    part.exit_offset = exits;
    entries += part.entries.size();
    exits += part.exits.size();
  }
  if (n <= 1) {  // one contour: no move at all
    out.value = 0.0;
    out.relaxed = 0.0;
    out.seconds = seconds();
    return out;
  }

  auto move = [&](int x, int e) {
    return g.forbidden_moves.empty() ? static_cast<double>(g.metric(g.q[static_cast<std::size_t>(x)],
                                                                     g.q[static_cast<std::size_t>(e)]))
                                     : g.cost(x, e);
  };
  // Many contours: the Held–Karp bound of the contour graph alone (BoundOptions::ascent_contours), from the cheapest
  // move between each two contours.
  if (n > options.ascent_contours) {
    out.method = "held-karp contour graph";
    std::vector<double> w(n * n, kInf);
    if constexpr (cost::declares_monotone<Metric>()) {
      // A monotone metric: every pair's cheapest move by the pruned scan (cheapest_move), exact between each
      // contour and its `neighbours` nearest (by the metric between the means of its exits and their
      // entries); for the others capped at the dearest of those, which the 1-trees hardly use (a capped
      // value is below the pair's every move, so the bound stays valid), and at least the gap bound.
      std::vector<detail::SortedEntries<Config>> sorted(n);
      std::vector<Config> exit_means(n);
      for (std::size_t j = 0; j < n; ++j) {
        sorted[j] = detail::sort_entries(g, parts[j].entries);
        exit_means[j] = detail::mean_of(g, parts[j].exits);
      }
      const bool capped = detail::bounds_far_pairs<Metric>(n, options.neighbours);
      if (capped) detail::fill_boxes(g, parts);
      std::vector<std::size_t> exact_in_row(n, 0);
      const auto pass = laserseq::detail::parallel_for(
          n, laserseq::detail::worker_count(threads, n), stop,
          [&](std::size_t i, unsigned) {
            const detail::BoundContour& from = parts[i];
            std::vector<std::pair<double, std::size_t>> by_mean;
            for (std::size_t j = 0; j < n; ++j)
              if (j != i)
                by_mean.emplace_back(capped ? static_cast<double>(g.metric(exit_means[i], sorted[j].mean)) : 0.0, j);
            if (capped) std::sort(by_mean.begin(), by_mean.end());
            const std::size_t nearest = capped ? options.neighbours : by_mean.size();
            double cap = 0;
            std::size_t exact = 0;
            for (std::size_t r = 0; r < by_mean.size(); ++r) {
              const std::size_t j = by_mean[r].second;
              const detail::BoundContour& to = parts[j];
              const double limit = r < nearest ? kInf : cap;
              const double c = detail::cheapest_move(g, from.exits, exit_means[i], sorted[j], limit, move);
              if (r < nearest) cap = std::max(cap, c);
              if (c < limit) ++exact;
              w[i * n + j] =
                  r < nearest ? c
                              : std::max(c, detail::box_gap_cost(g, g.q[static_cast<std::size_t>(from.exits.front())],
                                                                 from.exit_lo, from.exit_hi, to.entry_lo, to.entry_hi));
            }
            exact_in_row[i] = exact;
          },
          [](std::size_t) {});
      if (!pass.complete(n)) return out;
      out.exact_pairs = 0;
      for (const std::size_t e : exact_in_row) out.exact_pairs += e;
    } else {
      const auto pass = laserseq::detail::parallel_for(
          n, laserseq::detail::worker_count(threads, n), stop,
          [&](std::size_t i, unsigned) {
            for (std::size_t j = 0; j < n; ++j) {
              if (j == i) continue;
              double best = kInf;
              for (const int x : parts[i].exits)
                for (const int e : parts[j].entries) best = std::min(best, move(x, e));
              w[i * n + j] = best;
            }
          },
          [](std::size_t) {});
      if (!pass.complete(n)) return out;
      out.exact_pairs = n * (n - 1);
    }
    out.relaxed = detail::rounding_safe(detail::held_karp(w, n, 0), n);
    out.value = detail::rounding_safe(detail::held_karp(std::move(w), n, options.iterations), n);
    out.iterations = options.iterations;
    out.seconds = seconds();
    return out;
  }

  // The contours near each other, whose moves are evaluated exactly (fills the per-joint bounds of `parts`).
  const std::vector<std::vector<char>> near = detail::near_contours(g, parts, options.neighbours);
  // in(i, e) and out(x, j): the cheapest move into entry e from contour i, and from exit x into contour j —
  // exact between near contours; for a metric that declares kMonotone and contours far apart, the metric
  // across the gap between the configuration and the other contour's per-joint bounds, below every move
  // it stands for. Contour i's item writes only its own rows (into_from[i]) and its exits' rows (out_to),
  // so the items are independent and the minima exact whatever the thread count.
  std::vector<std::vector<double>> into_from(n, std::vector<double>(entries, kInf));  // [i][global entry]
  std::vector<double> out_to(exits * n, kInf);                                          // [global exit · n + j]
  const auto run = laserseq::detail::parallel_for(
      n, laserseq::detail::worker_count(threads, n), stop,
      [&](std::size_t i, unsigned) {
        const detail::BoundContour& from = parts[i];
        std::vector<double>& into = into_from[i];
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i) continue;
          const detail::BoundContour& to = parts[j];
          if (!near.empty() && !near[i][j]) {
            for (std::size_t a = 0; a < from.exits.size(); ++a)
              out_to[(from.exit_offset + a) * n + j] =
                  detail::gap_cost(g, g.q[static_cast<std::size_t>(from.exits[a])], to.entry_lo, to.entry_hi);
            for (std::size_t b = 0; b < to.entries.size(); ++b)
              into[to.entry_offset + b] = std::min(
                  into[to.entry_offset + b],
                  detail::gap_cost(g, g.q[static_cast<std::size_t>(to.entries[b])], from.exit_lo, from.exit_hi));
            continue;
          }
          for (std::size_t a = 0; a < from.exits.size(); ++a) {
            const int x = from.exits[a];
            double best = kInf;
            for (std::size_t b = 0; b < to.entries.size(); ++b) {
              const double d = move(x, to.entries[b]);
              best = std::min(best, d);
              double& slot = into[to.entry_offset + b];
              slot = std::min(slot, d);
            }
            out_to[(from.exit_offset + a) * n + j] = best;
          }
        }
      },
      [](std::size_t) {});
  if (!run.complete(n)) return out;
  out.exact_pairs = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && (near.empty() || near[i][j])) ++out.exact_pairs;

  // T_k(p, s), p and s in [0, n] (n = the free node), as (n + 1)² tables: the cheapest charge of contour k
  // between predecessor p and successor s.
  const std::size_t v_count = n + 1, free_node = n;
  std::vector<std::vector<double>> charge(n, std::vector<double>(v_count * v_count, kInf));
  const auto tables = laserseq::detail::parallel_for(
      n, laserseq::detail::worker_count(threads, n), stop,
      [&](std::size_t k, unsigned) {
        const detail::BoundContour& part = parts[k];
        const std::size_t xs = part.exits.size();
        // best_in[p · xs + x]: the cheapest half move into an entry of a pair with exit x, from p.
        std::vector<double> best_in(v_count * xs, kInf);
        for (const auto& [e, x] : part.pairs) {
          for (std::size_t p = 0; p < n; ++p) {
            if (p == k) continue;
            double& slot = best_in[p * xs + x];
            slot = std::min(slot, 0.5 * into_from[p][part.entry_offset + e]);
          }
          best_in[free_node * xs + x] = 0.0;
        }
        std::vector<double>& t = charge[k];
        for (std::size_t p = 0; p < v_count; ++p) {
          if (p == k) continue;
          for (std::size_t x = 0; x < xs; ++x) {
            const double in = best_in[p * xs + x];
            if (in == kInf) continue;
            const double* row = &out_to[(part.exit_offset + x) * n];
            for (std::size_t s = 0; s < v_count; ++s) {
              if (s == k || s == p) continue;
              const double o = s == free_node ? 0.0 : 0.5 * row[s];
              double& slot = t[p * v_count + s];
              slot = std::min(slot, in + o);
            }
          }
        }
      },
      [](std::size_t) {});
  if (!tables.complete(n)) return out;

  // The Lagrangian ascent over λ (v_count² multipliers; the free node's charge is 0), with subtour cuts
  // priced in as they are found (relax and cut): for a set S of nodes that the picks close into a cycle,
  // a tour leaves S at least once and enters it at least once — Σ_{v∈S} [succ v ∉ S] ≥ 1 and
  // Σ_{v∈S} [pred v ∉ S] ≥ 1 —, with multipliers μ, ν ≥ 0: every node of S that picks a successor
  // (predecessor) outside S earns μ_S (ν_S), and L gains μ_S + ν_S. Each node still picks on its own.
  std::vector<double> lambda(v_count * v_count, 0.0);
  struct Cut {
    std::vector<char> in;  // membership
    double leave = 0, enter = 0;  // μ, ν
  };
  std::vector<Cut> cuts;
  const std::size_t max_cuts = options.subtour_cuts ? 8 * v_count : 0;
  std::vector<double> leave_bonus(v_count * v_count), enter_bonus(v_count * v_count);
  std::vector<std::size_t> pred(v_count), succ(v_count);
  auto evaluate = [&]() {
    double total = 0;
    std::fill(leave_bonus.begin(), leave_bonus.end(), 0.0);
    std::fill(enter_bonus.begin(), enter_bonus.end(), 0.0);
    for (const Cut& c : cuts) {
      total += c.leave + c.enter;
      if (c.leave == 0 && c.enter == 0) continue;
      for (std::size_t v = 0; v < v_count; ++v) {
        if (!c.in[v]) continue;
        for (std::size_t u = 0; u < v_count; ++u)
          if (!c.in[u]) {
            leave_bonus[v * v_count + u] += c.leave;
            enter_bonus[v * v_count + u] += c.enter;
          }
      }
    }
    for (std::size_t v = 0; v < v_count; ++v) {
      double best = kInf;
      std::size_t bp = 0, bs = 0;
      for (std::size_t p = 0; p < v_count; ++p) {
        if (p == v) continue;
        const double head = -lambda[p * v_count + v] - enter_bonus[v * v_count + p];
        for (std::size_t s = 0; s < v_count; ++s) {
          if (s == v || s == p) continue;
          const double t = v == free_node ? 0.0 : charge[v][p * v_count + s];
          const double c = t + head + lambda[v * v_count + s] - leave_bonus[v * v_count + s];
          if (c < best) {
            best = c;
            bp = p;
            bs = s;
          }
        }
      }
      pred[v] = bp;
      succ[v] = bs;
      total += best;
    }
    return total;
  };
  // The cycles the successor picks close, short of all nodes, as new cuts.
  std::vector<int> mark(v_count);
  auto add_cuts = [&]() {
    std::fill(mark.begin(), mark.end(), -1);
    for (std::size_t start = 0; start < v_count && cuts.size() < max_cuts; ++start) {
      std::size_t v = start;
      while (mark[v] < 0) {
        mark[v] = static_cast<int>(start);
        v = succ[v];
      }
      if (mark[v] != static_cast<int>(start)) continue;  // reached an earlier walk: no new cycle
      std::vector<char> in(v_count, 0);
      std::size_t size = 0;
      for (std::size_t u = v; !in[u]; u = succ[u], ++size) in[u] = 1;
      if (size >= v_count) continue;  // a tour
      if (std::none_of(cuts.begin(), cuts.end(), [&](const Cut& c) { return c.in == in; }))
        cuts.push_back({std::move(in), 0.0, 0.0});
    }
    // The components of the picks (successor and predecessor links, undirected) short of all nodes.
    std::vector<int> comp(v_count, -1);
    int comps = 0;
    for (std::size_t start = 0; start < v_count; ++start) {
      if (comp[start] >= 0) continue;
      std::vector<std::size_t> stack{start};
      comp[start] = comps;
      while (!stack.empty()) {
        const std::size_t v = stack.back();
        stack.pop_back();
        for (std::size_t u = 0; u < v_count; ++u)
          if (comp[u] < 0 && (succ[v] == u || pred[v] == u || succ[u] == v || pred[u] == v)) {
            comp[u] = comps;
            stack.push_back(u);
          }
      }
      ++comps;
    }
    if (comps > 1)
      for (int k = 0; k < comps && cuts.size() < max_cuts; ++k) {
        std::vector<char> in(v_count, 0);
        for (std::size_t v = 0; v < v_count; ++v) in[v] = comp[v] == k ? 1 : 0;
        if (std::none_of(cuts.begin(), cuts.end(), [&](const Cut& c) { return c.in == in; }))
          cuts.push_back({std::move(in), 0.0, 0.0});
      }
  };
  double value = evaluate();
  out.relaxed = detail::rounding_safe(value, n);
  double best = value;
  // Polyak steps towards a target above the best bound: the target starts 10 % above and comes down as the
  // ascent stalls (no known tour is needed).
  double share = 0.3;
  constexpr std::size_t kStall = 30;  // measured on plateaus38: 0.6942 s after 1,000 iterations (10, 0.1: 0.6855)
  std::size_t stalled = 0;
  std::vector<double> grad(v_count * v_count, 0.0);
  std::vector<double> cut_leave, cut_enter;
  for (std::size_t it = 0; it < options.iterations && std::isfinite(value); ++it) {
    if (it % 16 == 15 && stop.check() != Interruption::kNone) break;  // every value so far is a bound
    if (it % 5 == 0) add_cuts();
    std::fill(grad.begin(), grad.end(), 0.0);
    for (std::size_t v = 0; v < v_count; ++v) {
      grad[v * v_count + succ[v]] += 1.0;  // v says its successor is succ[v]
      grad[pred[v] * v_count + v] -= 1.0;  // v says its predecessor is pred[v]
    }
    double norm = 0;
    for (const double x : grad) norm += x * x;
    cut_leave.assign(cuts.size(), 0.0);
    cut_enter.assign(cuts.size(), 0.0);
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      double leaving = 1, entering = 1;
      for (std::size_t v = 0; v < v_count; ++v)
        if (cuts[k].in[v]) {
          leaving -= cuts[k].in[succ[v]] ? 0.0 : 1.0;
          entering -= cuts[k].in[pred[v]] ? 0.0 : 1.0;
        }
      // Projected on μ, ν ≥ 0: a direction that would take a zero multiplier below zero is not one.
      cut_leave[k] = cuts[k].leave > 0 || leaving > 0 ? leaving : 0.0;
      cut_enter[k] = cuts[k].enter > 0 || entering > 0 ? entering : 0.0;
      norm += cut_leave[k] * cut_leave[k] + cut_enter[k] * cut_enter[k];
    }
    if (norm == 0) break;  // the picks agree and form a tour: L(λ) is its cost, the optimum
    const double target = best + share * std::max(std::abs(best), 1e-9);
    const double step = (target - value) / norm;
    for (std::size_t k = 0; k < lambda.size(); ++k) lambda[k] += step * grad[k];
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      cuts[k].leave = std::max(0.0, cuts[k].leave + step * cut_leave[k]);
      cuts[k].enter = std::max(0.0, cuts[k].enter + step * cut_enter[k]);
    }
    value = evaluate();
    ++out.iterations;
    if (value > best + 1e-12 * std::abs(best)) {
      best = value;
      stalled = 0;
    } else if (++stalled >= kStall) {
      share *= 0.5;
      stalled = 0;
    }
  }
  out.cuts = cuts.size();
  out.value = detail::rounding_safe(best, n);
  out.seconds = seconds();
  return out;
}

}  // namespace laserseq::sequencing
