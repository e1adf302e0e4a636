#pragma once
/// @file
/// Step 4 of the pipeline: the configuration E-GTSP (the graph of sequencing/transform.hpp) built from
/// what steps 1–3 found, and its solve: the solver's options with the structure it cannot see from sampled
/// costs (neighbour hints), a warm start in the order of step 1's Cartesian tour, and the run — by the
/// contour search (sequencing/contour_search.hpp, the default) or the memetic solver (PlanOptions::sequencer).
///
/// Example (another solver between the steps: export the instance, decode its tour with `decode_tour`):
/// @code
/// auto graph = laserseq::sequencing::build_config_graph(metric, contours, planned, configs, connectivity, 2);
/// auto inst = laserseq::sequencing::make_instance(graph);   // a gtsp::Instance: write_gtsplib, solve, …
/// @endcode

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/core/detail/parallel.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/cost/concepts.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/gtsp/solver.hpp"
#include "laserseq/sequencing/configurations.hpp"
#include "laserseq/sequencing/contour_connectivity.hpp"
#include "laserseq/sequencing/contour_search.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// The configuration E-GTSP over the contours `planned` (indices into `input`) with their configuration
/// sets `a` and `b` (per contour, as ConfigurationSets lays them out) and `reach(c)`, contour c's reachability
/// as a pair of ReachBits (from end A; from end B, used for an open contour only): what build_config_graph
/// does with a connectivity's matrices, and step 4b with several entry points' sets side by side (their
/// reachability block-diagonal). The penalty as in build_config_graph. Returns null when `stop` stopped
/// the penalty's bound; throws laserseq::Error when the metric gives a negative or non-finite value.
template <class Metric, class Config, class Reach>
std::shared_ptr<const ConfigGraph<Config, Metric>> build_config_graph_from(
    const Metric& metric, std::span<const geometry::Contour> input, std::span<const int> planned,
    const std::vector<std::vector<Config>>& a, const std::vector<std::vector<Config>>& b, Reach&& reach,
    unsigned threads, const StopCondition& stop = {}) {
  auto g = std::make_shared<ConfigGraph<Config, Metric>>(metric);
  const std::size_t m = input.size();
  g->open.assign(m, false);
  g->from_a.resize(m);
  g->from_b.resize(m);
  for (const int ci : planned) {
    const auto c = static_cast<std::size_t>(ci);
    const bool open = !input[c].closed();
    auto [ra, rb] = reach(c);
    if (ra.entries != a[c].size() || ra.exits != b[c].size() ||
        (open && (rb.entries != b[c].size() || rb.exits != a[c].size())))
      throw Error("build_config_graph: contour " + std::to_string(ci) +
                  "'s reachability does not match its configuration sets");
    g->add_contour(ci, open, std::move(ra), open ? std::move(rb) : ReachBits{}, a[c], b[c]);
  }
  g->add_free_node();

  // The penalty: (planned + 1) times the largest allowed metric edge, plus one.
  std::vector<int> entry_nodes, exit_nodes;
  for (int v = 0; v < g->node_count(); ++v) {
    const auto r = g->role[static_cast<std::size_t>(v)];
    if (r == NodeRole::kEntry) entry_nodes.push_back(v);
    if (r == NodeRole::kExit) exit_nodes.push_back(v);
  }
  auto checked = [](double v) {
    if (!std::isfinite(v) || v < 0)
      throw Error("plan: the reconfiguration metric returned " + std::to_string(v) +
                  " (it must be finite and non-negative)");
    return v;
  };
  if (cost::declares_monotone<Metric>() && !entry_nodes.empty()) {
    // A metric that grows with the joint distances only (kMonotone): every allowed exit → entry metric is at
    // most the metric across the per-joint bounds of all configurations — an upper bound is all the penalty
    // needs, in O(n) rather than O(exits × entries) evaluations.
    Config lo = g->q[static_cast<std::size_t>(entry_nodes.front())], hi = lo;
    for (const auto* set : {&entry_nodes, &exit_nodes})
      for (const int v : *set) {
        lo = lo.cwiseMin(g->q[static_cast<std::size_t>(v)]);
        hi = hi.cwiseMax(g->q[static_cast<std::size_t>(v)]);
      }
    g->max_metric = checked(static_cast<double>(metric(lo, hi)));
  } else {
    const unsigned workers = laserseq::detail::worker_count(threads, exit_nodes.size());
    std::vector<double> worst(workers, 0.0);
    const auto run = laserseq::detail::parallel_for(
        exit_nodes.size(), workers, stop,
        [&](std::size_t k, unsigned w) {
          const auto x = static_cast<std::size_t>(exit_nodes[k]);
          double mx = worst[w];
          for (const int e : entry_nodes) {
            const auto ee = static_cast<std::size_t>(e);
            if (g->contour[ee] == g->contour[x]) continue;
            mx = std::max(mx, checked(static_cast<double>(metric(g->q[x], g->q[ee]))));
          }
          worst[w] = mx;
        },
        [](std::size_t) {});
    if (!run.complete(exit_nodes.size())) return nullptr;
    g->max_metric = worst.empty() ? 0.0 : *std::max_element(worst.begin(), worst.end());
  }
  g->penalty = static_cast<double>(planned.size() + 1) * g->max_metric + 1.0;
  return g;
}

/// The configuration E-GTSP over the contours `planned` (indices into `input`, each with configurations
/// and a finished connectivity), their configurations and connectivity, under `metric` (see transform.hpp
/// for the nodes, clusters and costs). The penalty's bound takes O(n) metric evaluations for a metric that
/// declares kMonotone, else every exit → entry pair on `threads` workers. Returns null when `stop` stopped
/// that bound; throws laserseq::Error when the metric gives a negative or non-finite value.
template <class Metric, class System>
std::shared_ptr<const ConfigGraph<typename System::Config, Metric>> build_config_graph(
    const Metric& metric, std::span<const geometry::Contour> input, std::span<const int> planned,
    const ConfigurationSets<typename System::Config>& configs, const ConnectivitySet<System>& connectivity,
    unsigned threads, const StopCondition& stop = {}) {
  const std::size_t m = input.size();
  for (const int ci : planned) {
    const auto c = static_cast<std::size_t>(ci);
    if (c >= m || !connectivity.forward[c] || !connectivity.finished[c] ||
        (!input[c].closed() && !connectivity.backward[c]))
      throw Error("build_config_graph: contour " + std::to_string(ci) + " has no finished connectivity");
  }
  return build_config_graph_from(
      metric, input, planned, configs.a, configs.b,
      [&](std::size_t c) {
        return std::pair<ReachBits, ReachBits>{
            reach_bits(connectivity.forward[c]->matrix()),
            input[c].closed() ? ReachBits{} : reach_bits(connectivity.backward[c]->matrix())};
      },
      threads, stop);
}

/// A first tour in the order of step 1's Cartesian tour (`order`, contour indices): the free node, then
/// per planned contour an entry and an exit configuration that the connectivity allows (the solver's
/// cluster optimisation then picks the best ones for that order). Feasible by construction, and on large
/// instances a far better start than random or nearest-neighbour tours. Empty when a contour has no
/// allowed pair.
template <class Config, class Metric>
std::vector<int> ordered_warm_start(const ConfigGraph<Config, Metric>& g, std::span<const int> planned,
                                    std::span<const std::size_t> order, std::size_t contours) {
  std::vector<int> slot(contours, -1);  // contour → its position among the planned ones
  for (std::size_t k = 0; k < planned.size(); ++k) slot[static_cast<std::size_t>(planned[k])] = static_cast<int>(k);
  std::vector<std::size_t> sequence;
  std::vector<char> seen(contours, 0);
  for (const std::size_t c : order)
    if (c < contours && slot[c] >= 0 && !seen[c]) {
      sequence.push_back(c);
      seen[c] = 1;
    }
  for (const int c : planned)
    if (!seen[static_cast<std::size_t>(c)]) sequence.push_back(static_cast<std::size_t>(c));
  std::vector<int> tour{g.clusters.back().front()};
  for (const std::size_t c : sequence) {
    const auto k = static_cast<std::size_t>(slot[c]);
    bool found = false;
    for (const int e : g.clusters[2 * k]) {
      for (const int x : g.clusters[2 * k + 1])
        if (g.cost(e, x) < g.penalty) {
          tour.push_back(e);
          tour.push_back(x);
          found = true;
          break;
        }
      if (found) break;
    }
    if (!found) return {};
  }
  return tour;
}

/// The solver's options for the configuration E-GTSP of `g`: the pipeline's limits (generations, stall,
/// the time-limit safety net), its seed (split for the solver), `stop`, the target 0 (no intertask motion
/// at all cannot be improved), and the structure the solver cannot see from sampled costs as neighbour
/// hints — an entry cluster's only allowed successor is its contour's exit cluster (entry 2k, exit
/// 2k + 1, the free node last), and an exit leaves to the free node or to an entry.
template <class Config, class Metric>
gtsp::SolverOptions config_solver_options(const PlanOptions& options, const ConfigGraph<Config, Metric>& g,
                                          const StopCondition& stop) {
  gtsp::SolverOptions so;
  so.time_limit = options.time_limit;
  so.iteration_limit = options.iteration_limit;
  so.stall_limit = options.stall_limit;
  so.population_size = options.population_size;
  so.seed = Rng::split(options.seed, 4);
  so.target = 0.0;
  so.stop = stop;
  const int mc = static_cast<int>(g.clusters.size());
  so.neighbour_hints.resize(static_cast<std::size_t>(mc));
  for (int k = 0; k + 1 < mc; k += 2) {
    so.neighbour_hints[static_cast<std::size_t>(k)] = {k + 1};
    so.neighbour_hints[static_cast<std::size_t>(k) + 1] = {k, mc - 1};
  }
  return so;
}

/// Solves the configuration E-GTSP of `graph` with the built-in memetic solver.
template <class Config, class Metric>
gtsp::Solution solve_config_graph(const std::shared_ptr<const ConfigGraph<Config, Metric>>& graph,
                                  const gtsp::SolverOptions& options) {
  return gtsp::solve(make_instance(graph), options);
}

/// Solves the configuration E-GTSP of `graph` with `sequencer`: the memetic solver with `options`, or the
/// contour search with `limits` (its chains on `threads` workers) and, from `options`, the seed, warm start (its order of contours), time
/// limit and clock, target, stop condition and progress callback.
template <class Config, class Metric>
gtsp::Solution solve_sequence(const std::shared_ptr<const ConfigGraph<Config, Metric>>& graph, Sequencer sequencer,
                              const gtsp::SolverOptions& options, const ContourSearchLimits& limits,
                              unsigned threads = 1) {
  if (sequencer == Sequencer::kMemetic) return solve_config_graph(graph, options);
  ContourSearchOptions o;
  o.limits = limits;
  o.seed = options.seed;
  o.warm_start = options.warm_start;
  o.time_limit = options.time_limit;
  o.clock = options.clock;
  o.target = options.target;
  o.stop = options.stop;
  o.progress = options.progress;
  o.threads = threads;
  return contour_search(*graph, o);
}

}  // namespace laserseq::sequencing
