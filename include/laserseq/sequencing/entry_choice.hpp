#pragma once
/// @file
/// Step 4b (PlanOptions::entry_choice): the entry points of closed contours chosen again with the
/// configurations. Step 1 fixes one entry point per closed contour on Cartesian distance, before anything is
/// known of the configurations; with the order and the configurations of a solved tour, a contour's entry
/// point decides how much its two intertask moves cost: where the robot can stay in the pose it arrives in,
/// the move costs only the scanner's. The planner (sequencing/planner.hpp, `choose_entries`) tries other
/// points per closed contour — configurations sampled there, its connectivity built from them — and keeps,
/// where it beats the present one, the point whose best pair is cheapest between the contour's neighbours
/// in the tour (`local_cost`). This file holds what it is made of:
///
/// - `tour_neighbours`: per contour of a tour, the exit configuration it is entered from and the entry
///   configuration it is left for;
/// - `alternative_sigma`: where the alternatives lie on the contour (a low-discrepancy sequence: every round
///   tries new points, spread over the contour);
/// - `held_configurations`: the neighbours' robot poses held at the contour's entry point, the scanner solved
///   (the pairs that make a move cost only the scanner's, when processing can start or end there);
/// - `local_cost`: the least cost of the contour's two moves over its reachable entry/exit pairs.
///
/// Example (what the planner computes for one contour c of a solved tour of `graph`):
/// @code
/// const auto nb = laserseq::sequencing::tour_neighbours(graph, tour, contours.size());
/// const double now = laserseq::sequencing::local_cost(graph.metric, configs.a[c], configs.b[c],
///                                                     [&](std::size_t e, std::size_t x) { return reach(e, x); },
///                                                     nb.before[c], nb.after[c]);
/// @endcode

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "laserseq/geometry/contour.hpp"
#include "laserseq/sampling/redundancy.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/configurations.hpp"
#include "laserseq/sequencing/decode.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// Per contour of a solved tour, what it is processed between.
template <class Config>
struct TourNeighbours {
  std::vector<int> order;                     ///< the contours in the tour's order
  std::vector<int> position;                  ///< per contour: its place in `order`, −1 when not in the tour
  std::vector<std::optional<Config>> before;  ///< per contour: the exit configuration of the task before it
  std::vector<std::optional<Config>> after;   ///< per contour: the entry configuration of the task after it
  std::vector<double> cost;                   ///< per contour: the metric of its moves from `before` and to `after`
};

/// The neighbours of every contour in `tour` (a tour of `g`, from any node) over `m` contours.
template <class Config, class Metric>
[[nodiscard]] TourNeighbours<Config> tour_neighbours(const ConfigGraph<Config, Metric>& g, std::span<const int> tour,
                                                     std::size_t m) {
  TourNeighbours<Config> n;
  n.position.assign(m, -1);
  n.before.assign(m, std::nullopt);
  n.after.assign(m, std::nullopt);
  n.cost.assign(m, 0.0);
  const std::vector<int> order = from_free_node(g, tour);
  // The tasks: an entry node followed by its exit node.
  struct Task {
    std::size_t contour, entry, exit;
  };
  std::vector<Task> tasks;
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const auto e = static_cast<std::size_t>(order[k]), x = static_cast<std::size_t>(order[k + 1]);
    if (g.role[e] != NodeRole::kEntry || g.role[x] != NodeRole::kExit || g.contour[e] != g.contour[x]) continue;
    const auto c = static_cast<std::size_t>(g.contour[e]);
    if (c >= m) continue;
    tasks.push_back({c, e, x});
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const Task& k = tasks[t];
    n.position[k.contour] = static_cast<int>(n.order.size());
    n.order.push_back(static_cast<int>(k.contour));
    if (t > 0) {
      n.before[k.contour] = g.q[tasks[t - 1].exit];
      n.cost[k.contour] += static_cast<double>(g.metric(g.q[tasks[t - 1].exit], g.q[k.entry]));
    }
    if (t + 1 < tasks.size()) {
      n.after[k.contour] = g.q[tasks[t + 1].entry];
      n.cost[k.contour] += static_cast<double>(g.metric(g.q[k.exit], g.q[tasks[t + 1].entry]));
    }
  }
  return n;
}

/// The σ of a closed contour's alternative entry point `k` (0-based, of `alternatives`) in `round`, from its
/// present σ: offsets by the golden ratio's low-discrepancy sequence, so that the points of one round are
/// spread over the contour and every round tries new ones. In [0, 1).
[[nodiscard]] inline double alternative_sigma(double sigma, std::size_t round, std::size_t alternatives,
                                              std::size_t k) noexcept {
  constexpr double kGolden = 0.6180339887498949;  // (√5 − 1) / 2
  const double offset = static_cast<double>(round * alternatives + k + 1) * kGolden;
  const double s = sigma + (offset - std::floor(offset));
  return s - std::floor(s);
}

/// The configurations with the robot joints of each of `robots` at the entry point of the closed contour
/// `processed` (as processed, started at its entry point), the scanner solved for the point, that are
/// valid there: joint limits, the incidence limits at the point and in the frames just after and just before
/// it (what step 2 requires of a closed contour's entry point), and `filters`. In the order of `robots`, the
/// invalid ones left out.
template <PlanningSystem System, class Filters>
[[nodiscard]] std::vector<typename System::Config> held_configurations(
    const System& system, const Filters& filters, const geometry::Contour& processed,
    std::span<const typename System::Config> robots) {
  using Config = typename System::Config;
  std::vector<Config> out;
  if (processed.size() == 0) return out;
  const sampling::RedundancyLimits limits =
      sampling::RedundancyLimits::from(processed.process(), system.scanner().limits());
  const Pose kerf = processed.frame(0), after = processed.side_frame(0, true), before = processed.side_frame(0, false);
  Config q;
  for (const Config& r : robots)
    if (detail::hold_robot_at(system, filters, r, kerf, &after, limits, q) && detail::admits_at(system, q, before, limits))
      out.push_back(q);
  return out;
}

/// The least cost of a contour's two moves in a tour: min over the entry/exit pairs (e, x) that `reachable`
/// allows of metric(before, a[e]) + metric(b[x], after), a missing neighbour costing nothing; infinity when
/// no pair is reachable. |a| + |b| metric calls.
template <class Config, class Metric, class Reachable>
[[nodiscard]] double local_cost(const Metric& metric, std::span<const Config> a, std::span<const Config> b,
                                const Reachable& reachable, const std::optional<Config>& before,
                                const std::optional<Config>& after) {
  std::vector<double> in(a.size(), 0.0), out(b.size(), 0.0);
  if (before)
    for (std::size_t e = 0; e < a.size(); ++e) in[e] = static_cast<double>(metric(*before, a[e]));
  if (after)
    for (std::size_t x = 0; x < b.size(); ++x) out[x] = static_cast<double>(metric(b[x], *after));
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < a.size(); ++e) {
    if (!(in[e] < best)) continue;
    for (std::size_t x = 0; x < b.size(); ++x)
      if (in[e] + out[x] < best && reachable(e, x)) best = in[e] + out[x];
  }
  return best;
}

}  // namespace laserseq::sequencing
