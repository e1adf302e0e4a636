#pragma once
/// @file
/// Step 4c of the pipeline: the configurations of a solved tour refined within their redundancy
/// (docs/design.md, "Step 4c"). With the order and the entry/exit pairs fixed, every intertask move — the
/// exit configuration x of one task to the entry configuration e of the next — is shortened on its own:
/// the robot joints of x and e move continuously (NLopt's Sbplx, derivative-free, so any metric will do)
/// while the scanner keeps the focus on the contour's point (its joints solved for the robot's), inside the
/// joint limits and the incidence and Z_R limits at that point (and, where the point serves another
/// direction or lies at a corner, at its other frames) with a margin kept from the scanner's ranges and
/// the incidence limits. The moves are independent: an exit takes part in one move, an entry in one.
///
/// What comes out is not a plan but more configurations: per move the optimum and the point halfway to it
/// (in robot joints), each kept where the filters accept it. The pipeline adds them to the configuration
/// sets, builds the connectivity of the contours that got some again — so every trajectory a plan uses is
/// still one the ladder found and checked, with the processing speed and every limit — and searches again
/// from the last tour (PlanOptions::refinement). A refined configuration the ladder cannot connect is
/// simply not used.
///
/// Example (the planner does this; `tour` is a solved tour of the prepared E-GTSP):
/// @code
/// const auto more = laserseq::sequencing::refine_moves(system, filters, p.input, p.processed, *p.graph, tour,
///                                                      laserseq::sequencing::RefinementOptions{}, /*threads=*/2);
/// // more.a[c], more.b[c]: configurations to add at contour c's ends
/// @endcode

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlopt.hpp>

#include "laserseq/core/detail/parallel.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/sampling/redundancy.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/decode.hpp"
#include "laserseq/sequencing/detail/focus.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/motion.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// What `refine_moves` found: per contour, the configurations to add at each end, and its figures.
template <class Config>
struct RefinedMoves {
  std::vector<std::vector<Config>> a;  ///< per contour: to add at end A (closed: to the entry set)
  std::vector<std::vector<Config>> b;  ///< per contour: to add at end B (closed: to the exit set)
  std::size_t moves = 0;               ///< intertask moves of the tour refined
  std::size_t shortened = 0;           ///< moves whose refined pair costs less than the tour's
  double before = 0;                   ///< the refined moves' metric in the tour
  double after = 0;                    ///< the same moves with the refined pairs (where shortened)
  /// Configurations found, in all.
  [[nodiscard]] std::size_t added() const noexcept {
    std::size_t n = 0;
    for (const auto& v : a) n += v.size();
    for (const auto& v : b) n += v.size();
    return n;
  }
};

namespace detail {

// Where a node's configuration must hold: the kerf frame its focus is on, and the frames whose incidence
// limits it must meet too (an open contour's end serves the other direction; a closed contour's point the
// paths arriving and leaving), with the limits there — as step 2 sampled it.
struct RefinePoint {
  Pose kerf;
  std::vector<Pose> also;
  sampling::RedundancyLimits limits;
  double incidence_pad = 0;  // rad: `margin` of the cone's half-angle, or of the box's narrower half-width
};

template <class System>
RefinePoint refine_point(const System& system, std::span<const geometry::Contour> input,
                         const ProcessedContours& processed, std::size_t c, End end, double margin) {
  RefinePoint p;
  const bool closed = input[c].closed();
  const geometry::Contour& k = closed || end == End::kA ? processed.forward[c] : processed.backward[c];
  p.kerf = k.frame(0);
  p.limits = sampling::RedundancyLimits::from(k.process(), system.scanner().limits());
  const auto& inc = p.limits.incidence;
  p.incidence_pad = margin * (inc.shape == geometry::IncidenceLimits::Shape::kCone
                                  ? inc.cone
                                  : 0.5 * std::min(inc.travel_max - inc.travel_min, inc.work_max - inc.work_min));
  if (closed) {
    p.also = {k.side_frame(0, true), k.side_frame(0, false)};
  } else {
    const geometry::Contour& other = end == End::kA ? processed.backward[c] : processed.forward[c];
    p.also = {other.frame(other.size() - 1)};
  }
  return p;
}

}  // namespace detail

/// Refines the intertask moves of `tour` (a feasible tour of `g`, any rotation) over `input` as processed
/// (`processed`, as step 1 made it): see the file comment. The configurations returned pass `filters` and
/// every limit at their point; a move whose pair cannot be shortened adds none. Runs the moves on `threads`
/// workers with the same result for any count; `stop` is asked between moves (the moves not refined add
/// nothing). Throws laserseq::Error for invalid options; rethrows a filter's or the metric's exception.
template <PlanningSystem System, class Metric, class Filters>
RefinedMoves<typename System::Config> refine_moves(const System& system, const Filters& filters,
                                                   std::span<const geometry::Contour> input,
                                                   const ProcessedContours& processed,
                                                   const ConfigGraph<typename System::Config, Metric>& g,
                                                   std::span<const int> tour, const RefinementOptions& options,
                                                   unsigned threads, const StopCondition& stop = {}) {
  using Config = typename System::Config;
  constexpr int kRobot = System::kRobotDof;
  constexpr int kDof = System::kDof;
  options.validate("refine_moves");
  const std::size_t m = input.size();
  RefinedMoves<Config> out;
  out.a.assign(m, {});
  out.b.assign(m, {});

  // The moves: exit node → the next entry node (the free node's edges cost nothing), and per move the other
  // end of each task in the tour (the exit's entry, the entry's exit).
  const std::vector<int> order = from_free_node(g, tour);
  struct Move {
    int x, e, x_partner, e_partner;
    bool in_tour = true;  // else an adjacency within the window: its pair is found first, from the clusters
  };
  std::vector<Move> moves;
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const auto x = static_cast<std::size_t>(order[k]), e = static_cast<std::size_t>(order[k + 1]);
    if (g.role[x] != NodeRole::kExit || g.role[e] != NodeRole::kEntry) continue;
    moves.push_back({order[k], order[k + 1], k > 0 ? order[k - 1] : -1, k + 2 < order.size() ? order[k + 2] : -1});
  }
  out.moves = moves.size();
  // RefinementOptions::window: the adjacencies a search could make near the tour — from each task to the
  // tasks within `window` places of it, other than its successor — each from the cheapest pair of the two
  // contours' clusters (found in the worker), so that the next search has refined pairs for other orders.
  std::vector<std::pair<std::size_t, std::size_t>> cluster_of(m, {0, 0});  // contour → (entry, exit) cluster
  for (std::size_t ci = 0; ci < g.clusters.size(); ++ci) {
    if (g.clusters[ci].empty()) continue;
    const auto v = static_cast<std::size_t>(g.clusters[ci].front());
    if (g.role[v] == NodeRole::kFree) continue;
    auto& slot = cluster_of[static_cast<std::size_t>(g.contour[v])];
    (g.role[v] == NodeRole::kEntry ? slot.first : slot.second) = ci;
  }
  if (options.window > 0) {
    std::vector<std::pair<int, int>> tasks;  // (entry, exit) nodes in tour order
    for (std::size_t k = 0; k + 1 < order.size(); ++k) {
      const auto e = static_cast<std::size_t>(order[k]), x = static_cast<std::size_t>(order[k + 1]);
      if (g.role[e] == NodeRole::kEntry && g.role[x] == NodeRole::kExit) tasks.emplace_back(order[k], order[k + 1]);
    }
    const auto w = static_cast<std::ptrdiff_t>(options.window), n = static_cast<std::ptrdiff_t>(tasks.size());
    for (std::ptrdiff_t i = 0; i < n; ++i)
      for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - w); j <= std::min(n - 1, i + w); ++j) {
        if (j == i || j == i + 1) continue;
        const auto& from = tasks[static_cast<std::size_t>(i)];
        const auto& to = tasks[static_cast<std::size_t>(j)];
        moves.push_back({from.second, to.first, from.first, to.second, false});
      }
  }

  const auto& jl = system.limits();
  struct Found {
    std::vector<Config> x, e;  // configurations for the exit's end and the entry's end
    double before = 0, after = 0;
  };
  std::vector<Found> found(moves.size());

  // The configuration with robot joints r at point p (scanner solved) when it meets every limit with the
  // margin; false otherwise.
  auto place = [&](const detail::RefinePoint& p, const Eigen::Matrix<double, kRobot, 1>& r, Config& q) {
    q.template head<kRobot>() = r;
    for (int j = 0; j < kRobot; ++j)
      if (!(r[j] >= jl.lower[j] && r[j] <= jl.upper[j])) return false;
    if (!detail::focus_on(system, q, p.kerf.translation())) return false;
    for (int j = kRobot; j < kDof; ++j) {
      const double lo = jl.lower[j], hi = jl.upper[j], pad = options.margin * (hi - lo);
      if (!(q[j] >= lo + pad && q[j] <= hi - pad)) return false;
    }
    if ((system.forward(q).translation() - p.kerf.translation()).norm() > 1e-9) return false;
    auto admits = [&](const Pose& kerf) {
      const kinematics::Incidence a = system.incidence(q, kerf);
      return p.limits.admits_incidence(a.travel, a.work, -p.incidence_pad) && p.limits.admits_rotation(a.rotation, 0.0);
    };
    if (!admits(p.kerf)) return false;
    for (const Pose& f : p.also)
      if (!admits(f)) return false;
    return true;
  };

  // With acceleration limits, a task's other end in the tour and its processing time: a refined configuration
  // must be reachable from it, rest to rest, at kPairPaceShare of the accelerations (what drop_too_fast holds
  // every pair to), or the smoothing could not follow the pair and it would only be lost in verification.
  struct Pace {
    const Config* other = nullptr;  // none: no constraint
    double duration = 0;
  };
  auto pace_of = [&](int partner) {
    Pace p;
    if (!jl.has_acceleration() || partner < 0) return p;
    const geometry::Contour& k = processed.forward[static_cast<std::size_t>(g.contour[static_cast<std::size_t>(partner)])];
    p.other = &g.q[static_cast<std::size_t>(partner)];
    p.duration = k.length() / k.process().speed;
    return p;
  };
  auto paced = [&](const Pace& p, const Config& q) {
    return !p.other || rest_to_rest_time<kRobot>(jl, *p.other, q, kPairPaceShare) <= p.duration;
  };

  auto refine = [&](std::size_t i) {
    Move& mv = moves[i];
    if (!mv.in_tour) {  // the cheapest pair between the two contours' exit and entry clusters
      const auto& xs = g.clusters[cluster_of[static_cast<std::size_t>(g.contour[static_cast<std::size_t>(mv.x)])].second];
      const auto& es = g.clusters[cluster_of[static_cast<std::size_t>(g.contour[static_cast<std::size_t>(mv.e)])].first];
      double least = std::numeric_limits<double>::infinity();
      for (const int x : xs)
        for (const int e : es) {
          const double c = static_cast<double>(g.metric(g.q[static_cast<std::size_t>(x)], g.q[static_cast<std::size_t>(e)]));
          if (c < least) {
            least = c;
            mv.x = x;
            mv.e = e;
          }
        }
    }
    const auto xs = static_cast<std::size_t>(mv.x), es = static_cast<std::size_t>(mv.e);
    const detail::RefinePoint px = detail::refine_point(system, input, processed,
                                                        static_cast<std::size_t>(g.contour[xs]), g.end[xs], options.margin);
    const detail::RefinePoint pe = detail::refine_point(system, input, processed,
                                                        static_cast<std::size_t>(g.contour[es]), g.end[es], options.margin);
    const Pace pace_x = pace_of(mv.x_partner), pace_e = pace_of(mv.e_partner);
    const Config& x0 = g.q[xs];
    const Config& e0 = g.q[es];
    const double c0 = static_cast<double>(g.metric(x0, e0));
    Found& f = found[i];
    f.before = f.after = c0;
    if (!(c0 > 0) || !std::isfinite(c0)) return;
    // Variables: the robot joints of x then e, in seconds at their speed limits, within the box.
    constexpr int n = 2 * kRobot;
    std::vector<double> v0(n), lo(n), hi(n);
    const double box = std::min(options.reach, c0);
    for (int j = 0; j < n; ++j) {
      const int joint = j % kRobot;
      const double s = jl.max_velocity[joint];
      const auto u = static_cast<std::size_t>(j);
      v0[u] = (j < kRobot ? x0 : e0)[joint] / s;
      lo[u] = std::max(v0[u] - box, jl.lower[joint] / s);
      hi[u] = std::min(v0[u] + box, jl.upper[joint] / s);
    }
    auto robot_of = [&](const double* v) {
      Eigen::Matrix<double, kRobot, 1> r;
      for (int j = 0; j < kRobot; ++j) r[j] = v[j] * jl.max_velocity[j];
      return r;
    };
    // The placed pair at w, each end valid (every limit, the pace, and `filtered`: the filters too).
    auto pair_at = [&](const double* w, Config& qx, Config& qe, bool filtered, bool& okx, bool& oke) {
      qx = x0;
      qe = e0;
      okx = place(px, robot_of(w), qx) && paced(pace_x, qx) && (!filtered || filters(qx));
      oke = place(pe, robot_of(w + kRobot), qe) && paced(pace_e, qe) && (!filtered || filters(qe));
    };
    // The objective: the metric between the placed pair; outside the limits worse than the start (the
    // simplex turns back). The metric's exception is kept and rethrown once the optimiser returns.
    auto evaluate = [&](const double* w) {
      Config qx, qe;
      bool okx = false, oke = false;
      pair_at(w, qx, qe, false, okx, oke);
      if (!okx || !oke) return 2.0 * c0 + 1.0;
      const double c = static_cast<double>(g.metric(qx, qe));
      return std::isfinite(c) ? c : 2.0 * c0 + 1.0;
    };
    struct Objective {
      decltype(evaluate)* f;
      std::exception_ptr error;
    } data{&evaluate, nullptr};
    auto objective = [](unsigned, const double* w, double*, void* raw) -> double {
      auto& d = *static_cast<Objective*>(raw);
      try {
        return (*d.f)(w);
      } catch (...) {
        d.error = std::current_exception();
        throw nlopt::forced_stop();
      }
    };
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective, &data);
    opt.set_maxeval(static_cast<int>(options.evaluations));
    opt.set_xtol_abs(1e-6);
    std::vector<double> step(n);
    for (std::size_t j = 0; j < step.size(); ++j) step[j] = std::max(1e-4, 0.25 * (hi[j] - lo[j]));
    opt.set_initial_step(step);
    std::vector<double> v = v0;
    double best = c0;
    try {
      (void)opt.optimize(v, best);
    } catch (const nlopt::roundoff_limited&) {
      // v holds the best point found
    } catch (const std::invalid_argument&) {
      return;  // a degenerate box (a joint at its limit with no room): nothing to refine
    } catch (const std::runtime_error&) {
      // A stopped callback: NLopt reports it as forced_stop or as a failure.
      if (data.error) std::rethrow_exception(data.error);
      return;
    }
    if (!(best < c0 * (1 - 1e-6))) return;
    // The optimum, and the point halfway to it: each end kept where it passes the filters.
    for (const double t : {1.0, 0.5}) {
      std::vector<double> w(n);
      for (std::size_t j = 0; j < w.size(); ++j) w[j] = v0[j] + t * (v[j] - v0[j]);
      Config qx, qe;
      bool okx = false, oke = false;
      pair_at(w.data(), qx, qe, true, okx, oke);
      if (okx) f.x.push_back(qx);
      if (oke) f.e.push_back(qe);
      if (okx && oke && t == 1.0) f.after = std::min(f.after, static_cast<double>(g.metric(qx, qe)));
    }
  };

  (void)laserseq::detail::parallel_for(moves.size(), laserseq::detail::worker_count(threads, moves.size()), stop,
                                       [&](std::size_t i, unsigned) { refine(i); }, [](std::size_t) {});
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const auto xs = static_cast<std::size_t>(moves[i].x), es = static_cast<std::size_t>(moves[i].e);
    const Found& f = found[i];
    if (moves[i].in_tour) {
      out.before += f.before;
      out.after += f.after;
      if (f.after < f.before) ++out.shortened;
    }
    auto& xset = g.end[xs] == End::kA ? out.a : out.b;
    auto& eset = g.end[es] == End::kA ? out.a : out.b;
    for (const Config& q : f.x) xset[static_cast<std::size_t>(g.contour[xs])].push_back(q);
    for (const Config& q : f.e) eset[static_cast<std::size_t>(g.contour[es])].push_back(q);
  }
  return out;
}

}  // namespace laserseq::sequencing
