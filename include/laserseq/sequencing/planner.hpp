#pragma once
/// @file
/// The planning pipeline (DESIGN.md): contours in the world frame and a 9-joint remote laser system in, a
/// plan out — entry points, configurations, connectivity, the configuration E-GTSP, and its decoding into
/// the order, directions, entry and exit configurations, processing trajectories, intertask moves and the
/// metrics of the reference paper's Table 2.
///
/// The pipeline runs in two halves so that another solver can be plugged in between: `prepare` (steps 1–3
/// and the E-GTSP of step 4) and `solve` / `decode` (step 4's solve or a tour from elsewhere, then step 5).
///
/// Example:
/// @code
/// auto sys = laserseq::io::make_system(cell);
/// laserseq::sequencing::PlanOptions opt;
/// opt.time_limit = 2.0;
/// laserseq::sequencing::Planner planner(sys, opt, laserseq::cost::PerJointTime<9>(sys.limits()));
/// auto result = planner.plan(laserseq::io::contours_in_world(cell, contours));
/// if (result.ok()) laserseq::io::write_plan("plan.json", result.plan);
/// @endcode

#include <algorithm>
#include <array>
#include <chrono>
#include <concepts>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/connectivity.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/cost/metrics.hpp"
#include "laserseq/cost/travel.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/gtsp/solver.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sampling.hpp"
#include "laserseq/sequencing/detail/parallel.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// How a planning run ended.
enum class PlanStatus {
  kOk,           ///< a plan was found; every contour not skipped is in it
  kUnreachable,  ///< a contour cannot be processed (no configuration at a point, or no entry/exit pair)
  kInfeasible,   ///< the best tour found uses a forbidden transition
};

/// Name of a status ("ok", …).
[[nodiscard]] inline const char* to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kUnreachable:
      return "unreachable contour";
    case PlanStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

/// What the pipeline found out about one contour.
struct ContourSummary {
  std::string id;                   ///< contour id
  bool closed = false;              ///< closed contour
  double length = 0;                ///< m
  double entry_sigma = 0;           ///< the entry point of step 1 (closed contours)
  std::size_t configs_a = 0;        ///< configurations at the entry point (closed: entry set; open: end A)
  std::size_t configs_b = 0;        ///< closed: exit set at the entry point; open: end B
  std::size_t finite_pairs = 0;     ///< reachable entry/exit pairs (open: both directions)
  std::size_t pairs = 0;            ///< entry/exit pairs in all
  connectivity::ContourReport forward;   ///< the ladder of the forward direction
  connectivity::ContourReport backward;  ///< open contours: the ladder of the reverse direction
  bool skipped = false;             ///< left out of the plan
  std::string reason;               ///< why it is unreachable (empty otherwise)
};

/// Wall time per step, s.
struct StepTimes {
  std::array<double, 5> seconds{};  ///< indexed by Step
  /// All steps.
  [[nodiscard]] double total() const noexcept { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }
  /// One step.
  [[nodiscard]] double operator[](Step s) const noexcept { return seconds[static_cast<std::size_t>(s)]; }
};

/// The result of a planning run. Plain data.
struct PlanResult {
  PlanStatus status = PlanStatus::kOk;  ///< how it ended
  std::string message;                  ///< what went wrong (naming the contour), empty when ok
  io::PlanDescription plan;             ///< the plan (complete when ok; the cell reference is left to the caller)
  std::vector<ContourSummary> contours; ///< per input contour
  StepTimes times;                      ///< wall time per step
  std::size_t nodes = 0;                ///< nodes of the configuration E-GTSP
  std::size_t clusters = 0;             ///< its clusters
  double tour_cost = 0;                 ///< the decoded tour's cost in the E-GTSP (metric units)
  double penalty = 0;                   ///< the E-GTSP's penalty for a forbidden transition
  std::vector<int> tour;                ///< the E-GTSP tour (from the free node)
  gtsp::SolverStats solver;             ///< the solver's run (zeros when the tour came from elsewhere)
  sampling::SamplingStats sampling;     ///< step 2 in all
  EntryPoints entry_points;             ///< step 1
  /// True when a plan was found.
  [[nodiscard]] bool ok() const noexcept { return status == PlanStatus::kOk; }
};

/// Progress callback of the pipeline (see PlanProgress).
using PlanProgressFn = std::function<void(const PlanProgress&)>;

/// Everything steps 1–3 found and the E-GTSP built from it; the input of `Planner::solve` and
/// `Planner::decode`. Holds the processed contours and their connectivity (which can give any reachable
/// pair's trajectory). Move-only in practice (large); read-only after `prepare`.
template <class System, class Metric>
struct Prepared {
  using Config = typename System::Config;  ///< a configuration
  std::vector<geometry::Contour> input;    ///< the contours as given (world frame)
  /// Per contour: the contour as processed from end A (closed: started at the entry point; open: as given),
  /// resampled at the ladder's resolution; and for open contours the reverse.
  std::vector<geometry::Contour> forward, backward;
  std::vector<std::vector<Config>> configs_a, configs_b;  ///< per contour, see ContourSummary
  /// Per contour: connectivity of the forward direction, and of the reverse (open contours).
  std::vector<std::optional<connectivity::ContourConnectivity<System>>> conn_forward, conn_backward;
  std::vector<ContourSummary> contours;     ///< per contour
  std::vector<int> planned;                 ///< the contours in the E-GTSP (not skipped)
  std::shared_ptr<const ConfigGraph<Config, Metric>> graph;  ///< the E-GTSP's nodes (null when unreachable)
  PlanStatus status = PlanStatus::kOk;      ///< kUnreachable when a contour cannot be processed and may not be skipped
  std::string message;                      ///< why
  StepTimes times;                          ///< steps 1–3 and the build of step 4
  sampling::SamplingStats sampling;         ///< step 2 in all
  EntryPoints entry_points;                 ///< step 1
  std::uint64_t seed = 0;                   ///< the seed of the run

  /// The configuration E-GTSP (asymmetric). Throws laserseq::Error when nothing was built (status not ok).
  [[nodiscard]] ConfigInstance<Config, Metric> instance() const {
    if (!graph) throw Error("Prepared::instance: no E-GTSP was built (" + message + ")");
    return make_instance(graph);
  }
};

/// The pipeline for a `System` of 9 joints (robot then a 3-joint scanner; e.g. io::CellSystem), optimising
/// the intertask moves for a reconfiguration `Metric` (a cost::CostMetric, e.g. cost::PerJointTime<9>), with
/// `Filters` (a sampling::FilterChain, e.g. collision and line of sight) applied to every sampled and every
/// trajectory configuration. The connectivity step may use cheaper `LadderFilters` (e.g. the same chain with
/// collision switched off: a collision query at every millimetre of every edge dominates the run otherwise);
/// the trajectories of the plan are then verified with `Filters` at every sample, a pair whose trajectory
/// fails is removed from the E-GTSP and the instance solved again (see PlanOptions::verify_rounds).
///
/// Thread safety: immutable; `prepare`, `solve`, `decode` and `plan` are const and may run concurrently
/// (each run makes its own workers). The system must outlive the planner and its results.
template <class System, class Metric, class Filters = sampling::FilterChain<>, class LadderFilters = Filters>
class Planner {
 public:
  static_assert(System::kDof == 9, "Planner: plans are written for 9 joints (a1…a6, φ1, φ2, δ)");
  using Config = typename System::Config;               ///< a configuration
  using PreparedType = Prepared<System, Metric>;        ///< what prepare returns

  /// A planner whose connectivity step uses `filters` too; throws laserseq::Error for invalid options.
  Planner(const System& system, PlanOptions options, Metric metric, Filters filters = Filters())
    requires std::same_as<Filters, LadderFilters>
      : Planner(system, std::move(options), std::move(metric), filters, filters) {}

  /// A planner whose connectivity step uses `ladder_filters`; throws laserseq::Error for invalid options.
  Planner(const System& system, PlanOptions options, Metric metric, Filters filters, LadderFilters ladder_filters)
      : system_(&system),
        time_(system.limits()),
        options_(std::move(options)),
        metric_(std::move(metric)),
        filters_(std::move(filters)),
        ladder_filters_(std::move(ladder_filters)) {
    options_.validate("PlanOptions");
    const auto& l = system_->limits();
    if (options_.reference) {
      reference_ = *options_.reference;
      if (!l.contains(reference_, 1e-9))
        throw Error("PlanOptions.reference: the reference posture is outside the joint limits");
    } else {
      reference_ = 0.5 * (l.lower + l.upper);
    }
  }

  /// The options.
  [[nodiscard]] const PlanOptions& options() const noexcept { return options_; }

  /// Steps 1–3 and the E-GTSP. `contours` in the world frame, ids unique. Throws laserseq::Error for no
  /// contours or duplicate ids; an unprocessable contour is a status (see PlanOptions::skip_unreachable).
  PreparedType prepare(std::span<const geometry::Contour> contours, const PlanProgressFn& progress = {}) const {
    if (contours.empty()) throw Error("plan: no contours to plan");
    for (std::size_t i = 0; i < contours.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (contours[i].id() == contours[j].id())
          throw Error("plan: two contours have the id \"" + contours[i].id() + "\" (ids must be unique)");
    PreparedType p;
    p.seed = options_.seed;
    p.input.assign(contours.begin(), contours.end());
    const std::size_t m = contours.size();
    p.contours.resize(m);
    for (std::size_t c = 0; c < m; ++c) {
      p.contours[c].id = contours[c].id();
      p.contours[c].closed = contours[c].closed();
      p.contours[c].length = contours[c].length();
    }
    auto report = [&](Step s, std::size_t done, std::size_t total, std::string_view detail = {}) {
      if (progress) progress(PlanProgress{s, done, total, detail});
    };

    // 1. Entry points.
    auto t0 = Clock::now();
    report(Step::kEntryPoints, 0, 1);
    gtsp::SolverOptions eo;
    eo.time_limit = options_.entry_time_limit;
    eo.seed = Rng::split(options_.seed, 1);
    eo.stall_limit = 200;
    p.entry_points = choose_entry_points(contours, options_.entry_candidates, options_.standoff, eo);
    p.forward.reserve(m);
    p.backward.reserve(m);
    // Resampled with every vertex kept (corner angle 0): the processed path is the given polyline itself,
    // so its kerf frames are the contour's own and a plan can be checked against the contour as given.
    for (std::size_t c = 0; c < m; ++c) {
      const geometry::Contour& k = contours[c];
      p.contours[c].entry_sigma = p.entry_points.sigma[c];
      if (k.closed()) {
        p.forward.push_back(k.rotated_start(p.entry_points.sigma[c]).resampled(options_.ladder.resolution, 0.0));
        p.backward.push_back(p.forward.back());  // unused
      } else {
        p.forward.push_back(k.resampled(options_.ladder.resolution, 0.0));
        p.backward.push_back(p.forward.back().reversed());
      }
    }
    report(Step::kEntryPoints, 1, 1);
    p.times.seconds[0] = seconds_since(t0);

    // 2. Configurations: K at end A and K at end B of every contour (a closed contour's B set is its exit
    // set, at the entry point again).
    t0 = Clock::now();
    sample_configurations(p, report);
    p.times.seconds[1] = seconds_since(t0);

    // 3. Connectivity.
    t0 = Clock::now();
    build_connectivity(p, report);
    p.times.seconds[2] = seconds_since(t0);

    // Unreachable contours: skipped, or the run stops here.
    std::string unreachable;
    for (std::size_t c = 0; c < m; ++c) {
      ContourSummary& s = p.contours[c];
      if (s.reason.empty()) {
        p.planned.push_back(static_cast<int>(c));
        continue;
      }
      if (options_.skip_unreachable) {
        s.skipped = true;
      } else {
        if (!unreachable.empty()) unreachable += "; ";
        unreachable += "contour \"" + s.id + "\": " + s.reason;
      }
    }
    if (!unreachable.empty()) {
      p.status = PlanStatus::kUnreachable;
      p.message = unreachable;
      return p;
    }
    if (p.planned.empty()) {
      p.status = PlanStatus::kUnreachable;
      p.message = "no contour can be processed (all were skipped as unreachable)";
      return p;
    }

    // 4a. The E-GTSP.
    t0 = Clock::now();
    p.graph = build_graph(p);
    p.times.seconds[3] = seconds_since(t0);
    return p;
  }

  /// Solves the prepared E-GTSP with the built-in solver and decodes the tour (steps 4 and 5).
  PlanResult solve(const PreparedType& p, const PlanProgressFn& progress = {}) const {
    if (p.status != PlanStatus::kOk) return failed(p);
    gtsp::SolverOptions so;
    so.time_limit = options_.time_limit;
    so.iteration_limit = options_.iteration_limit;
    so.stall_limit = options_.stall_limit;
    so.seed = Rng::split(options_.seed, 4);
    so.target = 0.0;  // a tour of cost 0 (no intertask motion at all) cannot be improved
    // The structure the solver cannot see from sampled costs: an entry cluster's only allowed successor is
    // its contour's exit cluster (entry 2k, exit 2k + 1, the free node last), and an exit leaves to the free
    // node or to an entry.
    const int mc = static_cast<int>(p.graph->clusters.size());
    so.neighbour_hints.resize(static_cast<std::size_t>(mc));
    for (int k = 0; k + 1 < mc; k += 2) {
      so.neighbour_hints[static_cast<std::size_t>(k)] = {k + 1};
      so.neighbour_hints[static_cast<std::size_t>(k) + 1] = {k, mc - 1};
    }
    so.warm_start = step1_tour(p);
    if (progress) {
      so.progress = [&progress, total = options_.time_limit](const gtsp::Progress& g) {
        const std::string d = "best " + std::to_string(g.best_cost);
        const double frac = std::isfinite(total) ? std::min(1.0, g.elapsed / total) : 0.0;
        progress(PlanProgress{Step::kSolve, static_cast<std::size_t>(frac * 1000.0), 1000, d});
        return true;
      };
    }
    // Solve, decode, verify the trajectories with the full filters; a pair whose trajectory fails them is
    // removed from (a copy of) the instance, which is solved again from the last tour.
    std::shared_ptr<const ConfigGraph<Config, Metric>> graph = p.graph;
    std::size_t removed = 0;
    double solve_time = 0;
    gtsp::SolverStats total;
    for (std::size_t round = 0;; ++round) {
      const auto ts = Clock::now();
      const ConfigInstance<Config, Metric> gi = make_instance(graph);
      const gtsp::Solution sol = gtsp::solve(gi, so);
      solve_time += seconds_since(ts);
      total.iterations += sol.stats.iterations;
      total.local_searches += sol.stats.local_searches;
      total.restarts += sol.stats.restarts;
      total.time_to_best = solve_time - sol.stats.time_total + sol.stats.time_to_best;
      total.time_total = solve_time;
      total.stop_reason = sol.stats.stop_reason;
      PlanResult r = decode_graph(p, graph, sol.tour, total);
      r.times.seconds[3] += solve_time;
      if (!r.ok()) return r;
      const auto bad = failing_pairs(r);
      const auto bad_moves = failing_moves(r, *graph);
      if (bad.empty() && bad_moves.empty()) {
        r.plan.metrics.extra["verification_rounds"] = static_cast<double>(round + 1);
        r.plan.metrics.extra["pairs_removed_by_verification"] = static_cast<double>(removed);
        r.plan.metrics.extra["moves_forbidden_by_verification"] = static_cast<double>(graph->forbidden_moves.size());
        return r;
      }
      if (round + 1 >= options_.verify_rounds) {
        r.status = PlanStatus::kInfeasible;
        r.message = "after " + std::to_string(round + 1) + " rounds, the plan still fails the checks: " +
                    (bad.empty() ? bad_moves.front().second : bad.front().second);
        return r;
      }
      auto copy = std::make_shared<ConfigGraph<Config, Metric>>(*graph);
      for (const auto& [move, why] : bad_moves) copy->forbidden_moves.push_back(move);
      std::sort(copy->forbidden_moves.begin(), copy->forbidden_moves.end());
      copy->forbidden_moves.erase(std::unique(copy->forbidden_moves.begin(), copy->forbidden_moves.end()),
                                  copy->forbidden_moves.end());
      for (const auto& [pair, why] : bad) {
        const auto [e, x] = pair;
        const auto c = static_cast<std::size_t>(copy->contour[static_cast<std::size_t>(e)]);
        ReachBits& rb = copy->end[static_cast<std::size_t>(e)] == End::kA ? copy->from_a[c] : copy->from_b[c];
        rb.bits[static_cast<std::size_t>(copy->local[static_cast<std::size_t>(e)]) * rb.exits +
                static_cast<std::size_t>(copy->local[static_cast<std::size_t>(x)])] = 0;
        ++removed;
      }
      graph = copy;
      so.warm_start = sol.tour;
    }
  }

  /// Decodes a tour of the prepared E-GTSP (one node per cluster, in visiting order, from any cluster) into
  /// a plan (step 5). Throws laserseq::Error when `tour` is not a tour of the instance; a tour that uses a
  /// forbidden transition gives status kInfeasible with the transition named.
  PlanResult decode(const PreparedType& p, std::span<const int> tour, const gtsp::SolverStats& stats = {}) const {
    if (p.status != PlanStatus::kOk) return failed(p);
    return decode_graph(p, p.graph, tour, stats);
  }

  /// `prepare` then `solve`.
  PlanResult plan(std::span<const geometry::Contour> contours, const PlanProgressFn& progress = {}) const {
    const PreparedType p = prepare(contours, progress);
    return solve(p, progress);
  }

 private:
  // Decodes `tour` of the E-GTSP of `graph` (the prepared one, or a copy with pairs removed).
  PlanResult decode_graph(const PreparedType& p, const std::shared_ptr<const ConfigGraph<Config, Metric>>& graph,
                          std::span<const int> tour, const gtsp::SolverStats& stats) const {
    const auto t0 = Clock::now();
    const ConfigGraph<Config, Metric>& g = *graph;
    const ConfigInstance<Config, Metric> inst = make_instance(graph);
    if (const std::string why = gtsp::tour_error(inst, tour); !why.empty())
      throw Error("plan: the tour is not a tour of the E-GTSP: " + why);
    PlanResult r = base_result(p);
    r.solver = stats;
    r.tour_cost = gtsp::tour_cost(inst, tour);
    // From the free node on.
    std::size_t start = 0;
    for (std::size_t k = 0; k < tour.size(); ++k)
      if (g.role[static_cast<std::size_t>(tour[k])] == NodeRole::kFree) start = k;
    r.tour.clear();
    for (std::size_t k = 0; k < tour.size(); ++k) r.tour.push_back(tour[(start + k) % tour.size()]);
    if (r.tour_cost >= g.penalty) {
      r.status = PlanStatus::kInfeasible;
      r.message = "the best tour found uses a forbidden transition: " + forbidden_edge(p, g, r.tour) +
                  " (no entry/exit sequence of the contours was found that the connectivity allows" +
                  (stats.stop_reason == gtsp::StopReason::TimeLimit
                       ? "; the solver stopped at its time limit after " + std::to_string(stats.iterations) +
                             " generations: a longer time limit may find one)"
                       : ")");
      r.times.seconds[4] = seconds_since(t0);
      return r;
    }
    io::PlanDescription& plan = r.plan;
    for (std::size_t k = 1; k + 1 < r.tour.size(); k += 2) {
      const auto e = static_cast<std::size_t>(r.tour[k]), x = static_cast<std::size_t>(r.tour[k + 1]);
      const auto c = static_cast<std::size_t>(g.contour[e]);
      const bool from_a = g.end[e] == End::kA;
      const auto& conn = from_a ? p.conn_forward[c] : p.conn_backward[c];
      auto traj = conn->trajectory(static_cast<std::size_t>(g.local[e]), static_cast<std::size_t>(g.local[x]));
      if (!traj) throw Error("plan: internal error: no trajectory for a reachable pair of contour \"" + p.input[c].id() + "\"");
      io::PlanTask task;
      task.contour = p.input[c].id();
      const bool closed = p.input[c].closed();
      task.direction = from_a ? geometry::Direction::kForward : geometry::Direction::kReverse;
      task.entry_sigma = closed ? p.entry_points.sigma[c] : (from_a ? 0.0 : 1.0);
      task.entry = g.q[e];
      task.exit = g.q[x];
      task.trajectory.reserve(traj->q.size());
      for (std::size_t i = 0; i < traj->q.size(); ++i) task.trajectory.push_back({traj->t[i], traj->q[i]});
      plan.sequence.push_back(std::move(task));
    }
    for (const ContourSummary& s : p.contours)
      if (s.skipped) plan.skipped.push_back({s.id, s.reason});
    for (std::size_t k = 0; k + 1 < plan.sequence.size(); ++k) {
      io::IntertaskMove mv;
      mv.from = plan.sequence[k].contour;
      mv.to = plan.sequence[k + 1].contour;
      mv.time = time_(plan.sequence[k].exit, plan.sequence[k + 1].entry);
      plan.intertask.push_back(std::move(mv));
    }
    fill_metrics(r);
    r.times.seconds[4] = seconds_since(t0);
    return r;
  }

 public:
  /// An extra check of a decoded plan: returns the indices (in plan.sequence) of the tasks whose trajectory
  /// it rejects. Such a task's entry/exit pair is removed and the tour solved again, like a pair that fails
  /// the filters (CellPlanning passes the independent plan checker). Cold path; may be empty.
  using PlanVerifier = std::function<std::vector<std::size_t>(const io::PlanDescription&)>;
  /// Sets the plan verifier (not thread-safe: call before planning).
  void set_verifier(PlanVerifier v) { verifier_ = std::move(v); }
  /// A check of an intertask move (the joint-linear move from one task's exit configuration to the next
  /// task's entry configuration): empty when the move is valid, else why not (e.g. "collision of link_3 and
  /// fixture at 40 % of the move"). An invalid move is forbidden in the E-GTSP and the tour solved again,
  /// within PlanOptions::verify_rounds. CellPlanning checks collision along the move. Cold path; may be empty.
  using MoveCheck = std::function<std::string(const Config& from, const Config& to)>;
  /// Sets the intertask move check (not thread-safe: call before planning).
  void set_move_check(MoveCheck c) { move_check_ = std::move(c); }


 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  // The seed of a sampled point: (run seed, contour, end).
  std::uint64_t point_seed(std::size_t contour, int end) const noexcept {
    return Rng::split(Rng::split(options_.seed, 2), 2 * contour + static_cast<std::size_t>(end));
  }

  // How far q is from the reference posture: max over the robot joints of |q_j − ref_j| / v_j, s.
  double posture_distance(const Config& q) const noexcept {
    const auto& v = system_->limits().max_velocity;
    double d = 0;
    for (int j = 0; j < System::kRobotDof; ++j) d = std::max(d, std::abs(q[j] - reference_[j]) / v[j]);
    return d;
  }

  // True when q is within the incidence limits of `process` at `kerf` (the check that makes an open
  // contour's end configurations serve both directions).
  bool admits_at(const Config& q, const Pose& kerf, const geometry::ProcessData& process) const {
    const kinematics::Incidence a = system_->incidence(q, kerf);
    const sampling::RedundancyLimits l = sampling::RedundancyLimits::from(process, system_->scanner().limits());
    return l.admits_incidence(a.travel, a.work, 1e-9) && l.admits_rotation(a.rotation, 1e-9);
  }

  template <class Report>
  void sample_configurations(PreparedType& p, Report& report) const {
    const std::size_t m = p.input.size();
    p.configs_a.assign(m, {});
    p.configs_b.assign(m, {});
    std::vector<sampling::SamplingStats> stats(2 * m);
    const unsigned workers = detail::worker_count(options_.threads, 2 * m);
    std::vector<sampling::SamplingWorkspace<System>> ws(workers);
    std::size_t done = 0;
    report(Step::kConfigurations, 0, 2 * m);
    detail::parallel_for(
        2 * m, workers,
        [&](std::size_t job, unsigned w) {
          const std::size_t c = job / 2;
          const int end = static_cast<int>(job % 2);
          const geometry::Contour& k = end == 0 || p.input[c].closed() ? p.forward[c] : p.backward[c];
          const Pose kerf = k.frame(0);
          const sampling::ConfigurationSampler cs(
              *system_, sampling::RedundancyLimits::from(k.process(), system_->scanner().limits()), filters_);
          sampling::UniformSampler policy(point_seed(c, end));
          std::vector<Config>& out = end == 0 ? p.configs_a[c] : p.configs_b[c];
          out.reserve(options_.samples_per_point);
          // The configurations at an open contour's end serve as entries of one direction and exits of the
          // other: they must be valid for both kerf frames.
          const bool open = !p.input[c].closed();
          const geometry::Contour& other = end == 0 ? p.backward[c] : p.forward[c];
          const Pose kerf_other = other.frame(other.size() - 1);
          auto usable = [&](const Config& q) { return !open || admits_at(q, kerf_other, k.process()); };
          if (options_.postures == Postures::kAll) {
            stats[job] = cs.collect(kerf, options_.samples_per_point, options_.max_draws_per_point, policy, ws[w], out);
            std::erase_if(out, [&](const Config& q) { return !usable(q); });
          } else {
            // One configuration per draw: the IK solution nearest to the reference posture.
            stats[job] = cs.empty_stats();
            std::uint64_t draws = 0;
            while (out.size() < options_.samples_per_point && draws < options_.max_draws_per_point) {
              double best = std::numeric_limits<double>::infinity();
              Config pick;
              // One draw per call: every valid solution of it goes to the sink.
              const sampling::SamplingStats st = cs.sample(
                  kerf, std::numeric_limits<std::size_t>::max(), 1, policy, ws[w],
                  [&](const Config& q, const sampling::RedundancySample&) {
                    if (!usable(q)) return;
                    const double d = posture_distance(q);
                    if (d < best) {
                      best = d;
                      pick = q;
                    }
                  });
              stats[job] += st;
              draws += st.draws;
              if (std::isfinite(best)) out.push_back(pick);
            }
            stats[job].complete = out.size() >= options_.samples_per_point;
          }
        },
        [&](std::size_t) { report(Step::kConfigurations, ++done, 2 * m); });
    p.sampling = sampling::SamplingStats{};
    bool first = true;
    for (std::size_t c = 0; c < m; ++c) {
      ContourSummary& s = p.contours[c];
      s.configs_a = p.configs_a[c].size();
      s.configs_b = p.configs_b[c].size();
      for (int end = 0; end < 2; ++end) {
        const sampling::SamplingStats& st = stats[2 * c + static_cast<std::size_t>(end)];
        if (first) {
          p.sampling = st;
          first = false;
        } else {
          p.sampling += st;
        }
      }
      auto describe = [&](const sampling::SamplingStats& st, const char* where) {
        std::ostringstream o;
        o << "no valid configuration at " << where << " in " << st.draws << " draws (no IK: " << st.no_ik
          << ", outside limits: " << st.outside_limits;
        for (std::size_t i = 0; i < st.filter_count; ++i) o << ", " << st.filter_names[i] << ": " << st.rejected[i];
        o << ")";
        return o.str();
      };
      if (s.configs_a == 0)
        s.reason = describe(stats[2 * c], p.input[c].closed() ? "its entry point (entry set)" : "its first end (A)");
      else if (s.configs_b == 0)
        s.reason = describe(stats[2 * c + 1], p.input[c].closed() ? "its entry point (exit set)" : "its last end (B)");
    }
  }

  template <class Report>
  void build_connectivity(PreparedType& p, Report& report) const {
    const std::size_t m = p.input.size();
    p.conn_forward.resize(m);
    p.conn_backward.resize(m);
    // One job per direction of a contour that has configurations at both ends.
    std::vector<connectivity::ConnectivityJob<Config>> jobs;
    std::vector<std::pair<std::size_t, bool>> owner;  // (contour, reverse)
    for (std::size_t c = 0; c < m; ++c) {
      if (!p.contours[c].reason.empty()) continue;
      connectivity::ConnectivityJob<Config> f;
      f.contour = &p.forward[c];
      f.entries = p.configs_a[c];
      f.exits = p.configs_b[c];
      f.seed = Rng::split(Rng::split(options_.seed, 3), 2 * c);
      jobs.push_back(f);
      owner.emplace_back(c, false);
      if (!p.input[c].closed()) {
        connectivity::ConnectivityJob<Config> b;
        b.contour = &p.backward[c];
        b.entries = p.configs_b[c];
        b.exits = p.configs_a[c];
        b.seed = Rng::split(Rng::split(options_.seed, 3), 2 * c + 1);
        jobs.push_back(b);
        owner.emplace_back(c, true);
      }
    }
    const connectivity::LadderBuilder<System, LadderFilters> builder(*system_, options_.ladder, ladder_filters_);
    report(Step::kConnectivity, 0, jobs.size());
    auto results = connectivity::build_all(builder, std::span<const connectivity::ConnectivityJob<Config>>(jobs),
                                           options_.threads, [&](std::size_t done, std::size_t total) {
                                             report(Step::kConnectivity, done, total);
                                           });
    for (std::size_t j = 0; j < results.size(); ++j) {
      const auto [c, reverse] = owner[j];
      ContourSummary& s = p.contours[c];
      const connectivity::Reachability& R = results[j].matrix();
      s.finite_pairs += R.finite_pairs();
      s.pairs += R.entries() * R.exits();
      (reverse ? s.backward : s.forward) = results[j].report();
      (reverse ? p.conn_backward[c] : p.conn_forward[c]) = std::move(results[j]);
    }
    for (std::size_t c = 0; c < m; ++c) {
      ContourSummary& s = p.contours[c];
      if (!s.reason.empty() || s.finite_pairs > 0) continue;
      s.reason = "no entry configuration reaches an exit configuration while processing";
      if (!s.forward.reason.empty()) s.reason += ": " + s.forward.reason;
      if (!p.input[c].closed() && !s.backward.reason.empty()) s.reason += "; reverse: " + s.backward.reason;
    }
  }

  // A first tour in the order of step 1's Cartesian tour: the free node, then per contour an entry and an
  // exit configuration that the connectivity allows (the solver's cluster optimisation then picks the best
  // ones for that order). Feasible by construction, and on large instances a far better start than random
  // or nearest-neighbour tours. Empty when a contour has no reachable pair (it cannot be planned anyway).
  std::vector<int> step1_tour(const PreparedType& p) const {
    const ConfigGraph<Config, Metric>& g = *p.graph;
    std::vector<int> slot(p.input.size(), -1);  // contour → its position among the planned ones
    for (std::size_t k = 0; k < p.planned.size(); ++k) slot[static_cast<std::size_t>(p.planned[k])] = static_cast<int>(k);
    std::vector<std::size_t> order;
    std::vector<char> seen(p.input.size(), 0);
    for (const std::size_t c : p.entry_points.order)
      if (c < p.input.size() && slot[c] >= 0 && !seen[c]) {
        order.push_back(c);
        seen[c] = 1;
      }
    for (const int c : p.planned)
      if (!seen[static_cast<std::size_t>(c)]) order.push_back(static_cast<std::size_t>(c));
    std::vector<int> tour{g.clusters.back().front()};
    for (const std::size_t c : order) {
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

  std::shared_ptr<const ConfigGraph<Config, Metric>> build_graph(const PreparedType& p) const {
    auto g = std::make_shared<ConfigGraph<Config, Metric>>(metric_);
    const std::size_t m = p.input.size();
    g->open.assign(m, false);
    g->from_a.resize(m);
    g->from_b.resize(m);
    auto bits = [](const connectivity::Reachability& R) {
      ReachBits b;
      b.entries = R.entries();
      b.exits = R.exits();
      b.bits.resize(b.entries * b.exits);
      for (std::size_t e = 0; e < b.entries; ++e)
        for (std::size_t x = 0; x < b.exits; ++x) b.bits[e * b.exits + x] = R.reachable(e, x) ? 1 : 0;
      return b;
    };
    auto add = [&](const Config& q, int c, NodeRole role, End end, std::size_t local) {
      g->clusters.back().push_back(static_cast<int>(g->q.size()));
      g->q.push_back(q);
      g->contour.push_back(c);
      g->role.push_back(role);
      g->end.push_back(end);
      g->local.push_back(static_cast<int>(local));
    };
    std::vector<int> entry_nodes, exit_nodes;
    for (const int ci : p.planned) {
      const auto c = static_cast<std::size_t>(ci);
      const bool open = !p.input[c].closed();
      g->open[c] = open;
      g->from_a[c] = bits(p.conn_forward[c]->matrix());
      if (open) g->from_b[c] = bits(p.conn_backward[c]->matrix());
      const auto& A = p.configs_a[c];
      const auto& B = p.configs_b[c];
      // Entry cluster: closed → the entry set (A); open → A-entries then B-entries.
      g->clusters.emplace_back();
      for (std::size_t i = 0; i < A.size(); ++i) add(A[i], ci, NodeRole::kEntry, End::kA, i);
      if (open)
        for (std::size_t i = 0; i < B.size(); ++i) add(B[i], ci, NodeRole::kEntry, End::kB, i);
      // Exit cluster: closed → the exit set (B, at end A geometrically, but indexed as the matrix's exits);
      // open → A-exits then B-exits.
      g->clusters.emplace_back();
      if (open) {
        for (std::size_t i = 0; i < A.size(); ++i) add(A[i], ci, NodeRole::kExit, End::kA, i);
        for (std::size_t i = 0; i < B.size(); ++i) add(B[i], ci, NodeRole::kExit, End::kB, i);
      } else {
        for (std::size_t i = 0; i < B.size(); ++i) add(B[i], ci, NodeRole::kExit, End::kB, i);
      }
    }
    // For a closed contour, the exit nodes carry End::kB only to tell them apart; reachability is from_a.
    g->clusters.emplace_back();
    add(Config::Zero(), -1, NodeRole::kFree, End::kA, 0);
    // The penalty: (m + 1) times the largest allowed metric edge, plus one.
    for (int v = 0; v < g->node_count(); ++v) {
      const auto r = g->role[static_cast<std::size_t>(v)];
      if (r == NodeRole::kEntry) entry_nodes.push_back(v);
      if (r == NodeRole::kExit) exit_nodes.push_back(v);
    }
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
      const double bound = static_cast<double>(metric_(lo, hi));
      if (!std::isfinite(bound) || bound < 0)
        throw Error("plan: the reconfiguration metric returned " + std::to_string(bound) +
                    " (it must be finite and non-negative)");
      g->max_metric = bound;
      g->penalty = static_cast<double>(p.planned.size() + 1) * g->max_metric + 1.0;
      return g;
    }
    const unsigned workers = detail::worker_count(options_.threads, exit_nodes.size());
    std::vector<double> worst(workers, 0.0);
    detail::parallel_for(
        exit_nodes.size(), workers,
        [&](std::size_t k, unsigned w) {
          const auto x = static_cast<std::size_t>(exit_nodes[k]);
          double mx = worst[w];
          for (const int e : entry_nodes) {
            const auto ee = static_cast<std::size_t>(e);
            if (g->contour[ee] == g->contour[x]) continue;
            const double v = static_cast<double>(metric_(g->q[x], g->q[ee]));
            if (!std::isfinite(v) || v < 0)
              throw Error("plan: the reconfiguration metric returned " + std::to_string(v) +
                          " (it must be finite and non-negative)");
            mx = std::max(mx, v);
          }
          worst[w] = mx;
        },
        [](std::size_t) {});
    g->max_metric = *std::max_element(worst.begin(), worst.end());
    g->penalty = static_cast<double>(p.planned.size() + 1) * g->max_metric + 1.0;
    return g;
  }

  // The (entry node, exit node) pairs of the plan whose trajectories some filter rejects, with the reason.
  std::vector<std::pair<std::pair<int, int>, std::string>> failing_pairs(const PlanResult& r) const {
    std::vector<std::pair<std::pair<int, int>, std::string>> bad;
    if constexpr (Filters::kSize > 0) {
      const auto names = filters_.names();
      for (std::size_t k = 0; k < r.plan.sequence.size(); ++k) {
        const io::PlanTask& t = r.plan.sequence[k];
        for (std::size_t i = 0; i < t.trajectory.size(); ++i) {
          const std::size_t f = filters_.first_rejecting(Config(t.trajectory[i].q));
          if (f == Filters::kSize) continue;
          const int e = r.tour[1 + 2 * k], x = r.tour[2 + 2 * k];
          bad.push_back({{e, x}, "contour \"" + t.contour + "\" sample " + std::to_string(i) + ": " +
                                     std::string(names[f])});
          break;
        }
      }
    }
    if (verifier_) {
      for (const std::size_t k : verifier_(r.plan)) {
        if (k >= r.plan.sequence.size()) continue;
        const std::pair<int, int> pair{r.tour[1 + 2 * k], r.tour[2 + 2 * k]};
        const bool known = std::any_of(bad.begin(), bad.end(), [&](const auto& b) { return b.first == pair; });
        if (!known) bad.push_back({pair, "contour \"" + r.plan.sequence[k].contour + "\": rejected by the plan check"});
      }
    }
    return bad;
  }

  // The intertask moves that the move check rejects, as codes (ConfigGraph::move_code) with the reasons: for
  // every move of the plan that fails, every exit → entry move between the same two contours that fails too
  // (one forbidden move per round would take as many rounds as the obstacle blocks pairs; a cold path:
  // the moves between two contours only, and only where the plan's move fails).
  std::vector<std::pair<std::uint64_t, std::string>> failing_moves(const PlanResult& r,
                                                                   const ConfigGraph<Config, Metric>& g) const {
    std::vector<std::pair<std::uint64_t, std::string>> bad;
    if (!move_check_) return bad;
    for (std::size_t k = 0; k + 1 < r.plan.sequence.size(); ++k) {
      const int x = r.tour[2 + 2 * k], e = r.tour[3 + 2 * k];
      const std::string why = move_check_(g.q[static_cast<std::size_t>(x)], g.q[static_cast<std::size_t>(e)]);
      if (why.empty()) continue;
      const std::string what = "the move from \"" + r.plan.sequence[k].contour + "\" to \"" +
                               r.plan.sequence[k + 1].contour + "\": " + why;
      bad.push_back({ConfigGraph<Config, Metric>::move_code(x, e), what});
      const int cx = g.contour[static_cast<std::size_t>(x)], ce = g.contour[static_cast<std::size_t>(e)];
      std::vector<int> exits, entries;
      for (int v = 0; v < g.node_count(); ++v) {
        const auto sv = static_cast<std::size_t>(v);
        if (g.role[sv] == NodeRole::kExit && g.contour[sv] == cx) exits.push_back(v);
        if (g.role[sv] == NodeRole::kEntry && g.contour[sv] == ce) entries.push_back(v);
      }
      for (const int a : exits)
        for (const int b : entries)
          if ((a != x || b != e) && !move_check_(g.q[static_cast<std::size_t>(a)], g.q[static_cast<std::size_t>(b)]).empty())
            bad.push_back({ConfigGraph<Config, Metric>::move_code(a, b), what});
    }
    return bad;
  }

  // The first forbidden transition of a tour, named.
  std::string forbidden_edge(const PreparedType& p, const ConfigGraph<Config, Metric>& g,
                             const std::vector<int>& tour) const {
    auto name = [&](int v) {
      const auto a = static_cast<std::size_t>(v);
      if (g.role[a] == NodeRole::kFree) return std::string("the start");
      const std::string& id = p.input[static_cast<std::size_t>(g.contour[a])].id();
      const char* what = g.role[a] == NodeRole::kEntry ? "entry" : "exit";
      const char* end = p.input[static_cast<std::size_t>(g.contour[a])].closed() ? ""
                        : g.end[a] == End::kA                                     ? " at end A"
                                                                                  : " at end B";
      return std::string(what) + " configuration " + std::to_string(g.local[a]) + end + " of \"" + id + "\"";
    };
    for (std::size_t k = 0; k < tour.size(); ++k) {
      const int a = tour[k], b = tour[(k + 1) % tour.size()];
      if (g.cost(a, b) >= g.penalty) return name(a) + " → " + name(b);
    }
    return "none";
  }

  PlanResult base_result(const PreparedType& p) const {
    PlanResult r;
    r.status = p.status;
    r.message = p.message;
    r.contours = p.contours;
    r.times = p.times;
    r.sampling = p.sampling;
    r.entry_points = p.entry_points;
    if (p.graph) {
      r.nodes = p.graph->q.size();
      r.clusters = p.graph->clusters.size();
      r.penalty = p.graph->penalty;
    }
    r.plan.solver.name = "memetic";
    r.plan.solver.seed = p.seed;
    return r;
  }

  PlanResult failed(const PreparedType& p) const {
    PlanResult r = base_result(p);
    for (const ContourSummary& s : p.contours)
      if (s.skipped || !s.reason.empty()) r.plan.skipped.push_back({s.id, s.reason});
    return r;
  }

  void fill_metrics(PlanResult& r) const {
    io::PlanDescription& plan = r.plan;
    double process = 0, inner_reconf = 0, inner_travel = 0;
    for (const io::PlanTask& t : plan.sequence) {
      if (!t.trajectory.empty()) process += t.trajectory.back().t - t.trajectory.front().t;
      for (std::size_t i = 1; i < t.trajectory.size(); ++i) {
        inner_reconf += time_(t.trajectory[i - 1].q, t.trajectory[i].q);
        inner_travel += (system_->flange(t.trajectory[i].q).translation() -
                         system_->flange(t.trajectory[i - 1].q).translation())
                            .norm();
      }
    }
    double inter = 0, inter_travel = 0;
    for (std::size_t k = 0; k < plan.intertask.size(); ++k) {
      inter += plan.intertask[k].time;
      inter_travel += cost::flange_travel(*system_, plan.sequence[k].exit, plan.sequence[k + 1].entry,
                                          static_cast<int>(options_.move_samples));
    }
    io::PlanMetrics& mt = plan.metrics;
    mt.process_time = process;
    mt.intertask_time = inter;
    mt.cycle_time = process + inter;
    mt.reconfiguration_time = inner_reconf + inter;
    mt.intertask_share = mt.reconfiguration_time > 0 ? inter / mt.reconfiguration_time : 0.0;
    mt.flange_travel = inner_travel + inter_travel;
    mt.intertask_flange_travel = inter_travel;
    mt.extra["intertask_flange_share"] = mt.flange_travel > 0 ? inter_travel / mt.flange_travel : 0.0;
    mt.extra["gtsp_nodes"] = static_cast<double>(r.nodes);
    mt.extra["gtsp_clusters"] = static_cast<double>(r.clusters);
    mt.extra["gtsp_tour_cost"] = r.tour_cost;
    auto& st = plan.solver.stats;
    st["time_total"] = r.solver.time_total;
    st["time_to_best"] = r.solver.time_to_best;
    st["iterations"] = static_cast<double>(r.solver.iterations);
    st["local_searches"] = static_cast<double>(r.solver.local_searches);
    st["restarts"] = static_cast<double>(r.solver.restarts);
    st["cost"] = r.tour_cost;
    st["penalty"] = r.penalty;
  }

  const System* system_;
  cost::PerJointTime<9> time_;  // the physical time of a move (intertask times, reconfiguration time)
  PlanOptions options_;
  Config reference_;
  Metric metric_;
  Filters filters_;
  LadderFilters ladder_filters_;
  PlanVerifier verifier_;
  MoveCheck move_check_;
};

}  // namespace laserseq::sequencing
