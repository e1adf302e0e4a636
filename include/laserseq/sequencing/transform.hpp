#pragma once
/// @file
/// Step 4 of the pipeline: the E-GTSP over configurations (docs/design.md). Per closed contour an entry cluster
/// C_S and an exit cluster C_E; per open contour an entry and an exit cluster, each made of an A part (the
/// configurations at its first end) and a B part (at its last end). A free node, alone in its cluster, starts
/// and ends the tour with zero-cost edges, so that the best cycle through it is the best open sequence.
///
/// Costs, computed on demand from the configurations (never an n × n matrix):
/// - C_S(c) → C_E(c): 0 where the contour's reachability matrix is finite — for an open contour A-entry →
///   B-exit (processing A→B) and B-entry → A-exit (B→A) only;
/// - C_E(c) → C_S(c′), c′ ≠ c: the reconfiguration metric between the two configurations;
/// - free → any entry and any exit → free: 0;
/// - an exit → entry move that the verification found invalid (`forbidden_moves`): the penalty;
/// - every other transition (into an exit from anywhere but its own entry, out of an entry to anything but
///   its own exit, exit → own entry, …): the penalty P = (m + 1)·max_metric + 1, where max_metric is the
///   largest metric over all allowed exit → entry pairs (for a metric that declares kMonotone, the metric
///   across the per-joint bounds of all configurations, an upper bound of it) and m the number of
///   contours. A feasible tour uses at most m + 1 metric edges, so it costs less than P: a best tour that
///   costs P or more has no feasible alternative in the instance, and is reported as infeasible.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <span>
#include <vector>

#include "laserseq/connectivity/reachability.hpp"
#include "laserseq/core/digest.hpp"
#include "laserseq/gtsp/instance.hpp"

namespace laserseq::sequencing {

/// The role of a node of the configuration E-GTSP.
enum class NodeRole : std::uint8_t {
  kEntry,  ///< a configuration processing can start from
  kExit,   ///< a configuration processing can end at
  kFree,   ///< the free start node
};

/// Which end of a contour a node's configuration is at: kA for a closed contour's entry point and an open
/// contour's first point, kB for an open contour's last point.
enum class End : std::uint8_t { kA, kB };

/// An entries × exits bit matrix.
struct ReachBits {
  std::size_t entries = 0;          ///< rows
  std::size_t exits = 0;            ///< columns
  std::vector<std::uint8_t> bits;   ///< row-major, 1 = reachable
  /// True when exit x is reachable from entry e.
  [[nodiscard]] bool operator()(std::size_t e, std::size_t x) const noexcept { return bits[e * exits + x] != 0; }
};

/// The reachability matrix `r` as the E-GTSP's bits.
inline ReachBits reach_bits(const connectivity::Reachability& r) {
  ReachBits b;
  b.entries = r.entries();
  b.exits = r.exits();
  b.bits.resize(b.entries * b.exits);
  for (std::size_t e = 0; e < b.entries; ++e)
    for (std::size_t x = 0; x < b.exits; ++x) b.bits[e * b.exits + x] = r.reachable(e, x) ? 1 : 0;
  return b;
}

/// Several entries × exits matrices side by side on the diagonal: block k's entries and exits follow block
/// k − 1's, and an entry reaches only exits of its own block (what step 4b's joint choice gives a contour with
/// its entry points' sets one after another: no pair mixes two entry points).
inline ReachBits block_diagonal(std::span<const ReachBits> blocks) {
  ReachBits d;
  for (const ReachBits& b : blocks) {
    d.entries += b.entries;
    d.exits += b.exits;
  }
  d.bits.assign(d.entries * d.exits, 0);
  std::size_t e0 = 0, x0 = 0;
  for (const ReachBits& b : blocks) {
    for (std::size_t e = 0; e < b.entries; ++e)
      for (std::size_t x = 0; x < b.exits; ++x) d.bits[(e0 + e) * d.exits + x0 + x] = b(e, x) ? 1 : 0;
    e0 += b.entries;
    x0 += b.exits;
  }
  return d;
}

/// The nodes of the configuration E-GTSP and what their costs are computed from. Immutable once built;
/// shared by the cost function's copies. Thread-safe to read.
template <class Config, class Metric>
struct ConfigGraph {
  /// An empty graph with its metric.
  explicit ConfigGraph(Metric m) : metric(std::move(m)) {}

  std::vector<Config> q;           ///< configuration per node (the free node: zeros)
  std::vector<int> contour;        ///< contour (index into the planned contours) per node, −1 for the free node
  std::vector<NodeRole> role;      ///< per node
  std::vector<End> end;            ///< per node
  std::vector<int> local;          ///< per node: index in its end's configuration set
  std::vector<bool> open;          ///< per contour: open
  /// Per contour, the reachability of processing from end A (closed: the entry set to the exit set; open:
  /// A-entries to B-exits) and, for an open contour, from end B (B-entries to A-exits).
  std::vector<ReachBits> from_a, from_b;
  Metric metric;                   ///< the reconfiguration metric
  double penalty = 1.0;            ///< cost of a forbidden transition
  double max_metric = 0.0;         ///< largest metric over the allowed exit → entry pairs, or a bound of it
  std::vector<std::vector<int>> clusters;  ///< the clusters (entry, exit per contour, then the free node)
  /// Exit → entry moves found invalid (e.g. colliding), as sorted codes `exit << 32 | entry`: they cost the
  /// penalty. Empty unless the verification found some.
  std::vector<std::uint64_t> forbidden_moves;

  /// Appends contour `c`'s two clusters as build_config_graph lays them out: the entry cluster (closed: the
  /// entry set a; open: A-entries a, then B-entries b), then the exit cluster (closed: the exit set b;
  /// open: A-exits a, then B-exits b), with the contour's reachability (`from_b` only for an open contour).
  /// `open`, `from_a` and `from_b` must have room for c. What sequencing/bound.hpp and the solver rely on.
  void add_contour(int c, bool is_open, ReachBits reach_a, ReachBits reach_b, std::span<const Config> a,
                   std::span<const Config> b) {
    const auto sc = static_cast<std::size_t>(c);
    open[sc] = is_open;
    from_a[sc] = std::move(reach_a);
    if (is_open) from_b[sc] = std::move(reach_b);
    clusters.emplace_back();
    for (std::size_t i = 0; i < a.size(); ++i) add_node(a[i], c, NodeRole::kEntry, End::kA, i);
    if (is_open)
      for (std::size_t i = 0; i < b.size(); ++i) add_node(b[i], c, NodeRole::kEntry, End::kB, i);
    // A closed contour's exit nodes carry End::kB only to tell them apart; their reachability is from_a.
    clusters.emplace_back();
    if (is_open)
      for (std::size_t i = 0; i < a.size(); ++i) add_node(a[i], c, NodeRole::kExit, End::kA, i);
    for (std::size_t i = 0; i < b.size(); ++i) add_node(b[i], c, NodeRole::kExit, End::kB, i);
  }
  /// Appends the free node's cluster (last, after every contour's).
  void add_free_node() {
    clusters.emplace_back();
    add_node(Config::Zero(), -1, NodeRole::kFree, End::kA, 0);
  }

  /// Appends one node to the last cluster.
  void add_node(const Config& config, int c, NodeRole r, End e, std::size_t local_index) {
    clusters.back().push_back(static_cast<int>(q.size()));
    q.push_back(config);
    contour.push_back(c);
    role.push_back(r);
    end.push_back(e);
    local.push_back(static_cast<int>(local_index));
  }

  /// The code of the move from exit node x to entry node e in `forbidden_moves`.
  [[nodiscard]] static std::uint64_t move_code(int x, int e) noexcept {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32 | static_cast<std::uint32_t>(e);
  }

  /// Cost of i → j (see the file comment).
  [[nodiscard]] double cost(int i, int j) const {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    switch (role[a]) {
      case NodeRole::kEntry: {
        if (role[b] != NodeRole::kExit || contour[a] != contour[b]) return penalty;
        const auto c = static_cast<std::size_t>(contour[a]);
        const auto ea = static_cast<std::size_t>(local[a]), xb = static_cast<std::size_t>(local[b]);
        if (!open[c]) return from_a[c](ea, xb) ? 0.0 : penalty;
        if (end[a] == end[b]) return penalty;
        const ReachBits& r = end[a] == End::kA ? from_a[c] : from_b[c];
        return r(ea, xb) ? 0.0 : penalty;
      }
      case NodeRole::kExit:
        if (role[b] == NodeRole::kFree) return 0.0;
        if (role[b] != NodeRole::kEntry || contour[a] == contour[b]) return penalty;
        if (!forbidden_moves.empty() &&
            std::binary_search(forbidden_moves.begin(), forbidden_moves.end(), move_code(i, j)))
          return penalty;
        return static_cast<double>(metric(q[a], q[b]));
      case NodeRole::kFree:
        return role[b] == NodeRole::kEntry ? 0.0 : penalty;
    }
    return penalty;
  }
  /// Number of nodes.
  [[nodiscard]] int node_count() const noexcept { return static_cast<int>(q.size()); }
};

/// The cost function of the configuration E-GTSP: a cheap handle on a shared `ConfigGraph`.
template <class Config, class Metric>
struct ConfigCost {
  std::shared_ptr<const ConfigGraph<Config, Metric>> graph;  ///< the nodes
  /// Cost of i → j.
  double operator()(int i, int j) const { return graph->cost(i, j); }
};

/// The configuration E-GTSP instance (asymmetric).
template <class Config, class Metric>
using ConfigInstance = gtsp::Instance<ConfigCost<Config, Metric>>;

/// The instance over `graph` (shared, not copied).
template <class Config, class Metric>
ConfigInstance<Config, Metric> make_instance(std::shared_ptr<const ConfigGraph<Config, Metric>> graph,
                                             std::string name = "laserseq configuration E-GTSP") {
  gtsp::Clustering clustering(graph->node_count(), graph->clusters);
  return ConfigInstance<Config, Metric>(std::move(clustering), ConfigCost<Config, Metric>{std::move(graph)},
                                        gtsp::Symmetry::Asymmetric, std::move(name));
}

/// The identity of the configuration E-GTSP of `g`: a digest of everything its costs are computed from —
/// the nodes (configurations, contours, roles, ends), the clusters, the reachability bits, the forbidden
/// moves, the penalty — and `metric` (the metric's name). An exported instance carries it (in its NAME) so
/// that a tour imported for it can be told apart from a tour of another run (another seed, other options or
/// contours). O(nodes × joints + pairs).
template <class Config, class Metric>
[[nodiscard]] std::string instance_identity(const ConfigGraph<Config, Metric>& g, std::string_view metric) {
  Fnv1a64 h;
  h.text(metric).value(g.q.size()).value(g.penalty);
  for (std::size_t v = 0; v < g.q.size(); ++v) {
    for (Eigen::Index j = 0; j < g.q[v].size(); ++j) h.value(static_cast<double>(g.q[v][j]));
    h.value(g.contour[v]).value(static_cast<int>(g.role[v])).value(static_cast<int>(g.end[v])).value(g.local[v]);
  }
  for (const auto& c : g.clusters) {
    h.value(c.size());
    for (const int v : c) h.value(v);
  }
  for (const auto* set : {&g.from_a, &g.from_b})
    for (const ReachBits& b : *set) {
      h.value(b.entries).value(b.exits);
      if (!b.bits.empty()) h.bytes(b.bits.data(), b.bits.size());
    }
  for (const std::uint64_t m : g.forbidden_moves) h.value(m);
  return h.str();
}

}  // namespace laserseq::sequencing
