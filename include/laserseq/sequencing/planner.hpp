#pragma once
/// @file
/// The planning pipeline (docs/design.md, "The pipeline"): contours in the world frame and a remote laser
/// system in, a checked plan out. `Planner` composes the steps, each of which is a free function of its own
/// header that can be run alone or replaced:
///
/// | step | header | function |
/// |---|---|---|
/// | 1. entry points | sequencing/entry_points.hpp | `choose_entry_points`, `process_contours` |
/// | 2. configurations | sequencing/configurations.hpp | `sample_configurations` |
/// | 3. connectivity | sequencing/contour_connectivity.hpp | `build_connectivity` |
/// | 4. E-GTSP | sequencing/egtsp.hpp | `build_config_graph`, `ordered_warm_start`, `config_solver_options` |
/// | 5. decode, metrics | sequencing/decode.hpp | `decode_tour`, `fill_metrics` |
/// | verification | sequencing/verify.hpp | `verify_plan`, `without_failures` |
///
/// `prepare` runs steps 1–3 and builds the E-GTSP; `solve` solves it, decodes, verifies and re-solves;
/// `decode` turns a tour from elsewhere (another solver) into a plan.
///
/// Example:
/// @code
/// const auto sys = laserseq::io::make_system(cell);
/// laserseq::sequencing::Planner planner(sys, laserseq::sequencing::PlanOptions{},
///                                       laserseq::cost::PerJointTime<9>(sys.limits()));
/// std::stop_source cancel;                                    // cancel.request_stop() from another thread
/// laserseq::sequencing::PlanControl control;
/// control.stop = laserseq::StopCondition(cancel.get_token()).with_timeout(5.0);   // and a 5 s deadline
/// const auto result = planner.plan(laserseq::io::contours_in_world(cell, contours), control);
/// if (result.has_plan()) laserseq::io::write_plan("plan.json", result.plan);
/// @endcode

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <iomanip>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "laserseq/connectivity/ladder.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/cost/metrics.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/gtsp/solver.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/sampling/filters.hpp"
#include "laserseq/sampling/samplers.hpp"
#include "laserseq/sequencing/bound.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/configurations.hpp"
#include "laserseq/sequencing/contour_connectivity.hpp"
#include "laserseq/sequencing/decode.hpp"
#include "laserseq/sequencing/detail/guards.hpp"
#include "laserseq/sequencing/egtsp.hpp"
#include "laserseq/sequencing/entry_choice.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/refinement.hpp"
#include "laserseq/sequencing/result.hpp"
#include "laserseq/sequencing/transform.hpp"
#include "laserseq/sequencing/verify.hpp"

namespace laserseq::sequencing {

/// Everything steps 1–3 found and the E-GTSP built from it: the input of `Planner::solve` and
/// `Planner::decode`. Holds the processed contours and their connectivity (which gives any reachable pair's
/// trajectory). Movable; read-only after `prepare`.
template <class System, class Metric>
struct Prepared {
  using Config = typename System::Config;           ///< a configuration
  std::vector<geometry::Contour> input;             ///< the contours as given (world frame)
  EntryPoints entry_points;                         ///< step 1
  ProcessedContours processed;                      ///< the contours as processed
  ConfigurationSets<Config> configurations;         ///< step 2
  ConnectivitySet<System> connectivity;             ///< step 3
  std::vector<ContourSummary> contours;             ///< per contour
  std::vector<int> planned;                         ///< the contours in the E-GTSP
  std::shared_ptr<const ConfigGraph<Config, Metric>> graph;  ///< the E-GTSP's nodes (null when none was built)
  /// kOk when an E-GTSP was built (also after an interruption: over the contours finished by then);
  /// otherwise why not.
  PlanStatus status = PlanStatus::kOk;
  std::string message;                              ///< why not ok
  Interruption interrupted = Interruption::kNone;   ///< what stopped steps 1–3 early, if anything
  std::optional<Step> interrupted_in;               ///< the step it stopped
  StepTimes times;                                  ///< steps 1–3 and the build of step 4
  std::uint64_t seed = 0;                           ///< the seed of the run
  /// The E-GTSP's identity (sequencing::instance_identity, "fnv1a64:…"), empty when none was built: what
  /// an exported instance and a tour of it carry, so that a tour of another run is told apart.
  std::string identity;
  /// A lower bound on every feasible tour of `graph` (sequencing/bound.hpp; PlanOptions::bound).
  TourBound bound;

  /// The configuration E-GTSP (asymmetric). Throws laserseq::Error when none was built.
  [[nodiscard]] ConfigInstance<Config, Metric> instance() const {
    if (!graph) throw Error("Prepared::instance: no E-GTSP was built (" + message + ")");
    return make_instance(graph);
  }
};

/// The pipeline for a `System` (a robot with any number of joints carrying a three-joint scanner),
/// optimising the intertask moves for a reconfiguration `Metric`, drawing configurations with the `Sampler`
/// policy (steps 2 and 3), with `Filters` (a FilterChain: collision, line of sight, user rules) applied to
/// every sampled configuration and every trajectory sample of the plan. The connectivity step may use
/// cheaper `LadderFilters` (e.g. the same chain with collision switched off: a collision query at every
/// millimetre of every edge dominates the run otherwise); the plan's trajectories are then verified with
/// `Filters` at every sample, a pair whose trajectory fails is removed from the E-GTSP and the instance
/// solved again (PlanOptions::verify_rounds).
///
/// Errors: invalid options or input (no contours, duplicate ids, a reference posture of the wrong size)
/// throw laserseq::Error; everything else is a status of the result — an unreachable contour, an infeasible
/// instance, a cancellation or a deadline, and an exception thrown by the user's callback, metric, sampler
/// or filter on any thread (kError, naming it and the step).
///
/// Thread safety: immutable once set up (`set_verifier`, `set_move_check` before planning); `prepare`,
/// `solve`, `decode` and `plan` are const and may run concurrently (each run makes its own workers). The
/// system must outlive the planner and its results.
template <PlanningSystem System, PlanMetric<System> Metric = cost::MoveTime<System::kDof>,
          PlanSampler Sampler = sampling::UniformSampler, PlanFilters<System> Filters = sampling::FilterChain<>,
          PlanFilters<System> LadderFilters = Filters>
class Planner {
 public:
  using Config = typename System::Config;                               ///< a configuration
  using GraphMetric = detail::GuardedMetric<Metric>;                    ///< the metric as the E-GTSP holds it
  using PreparedType = Prepared<System, GraphMetric>;                   ///< what prepare returns
  using CheckFilters = typename detail::Guard<Filters>::type;           ///< Filters behind guards
  using ConnectivityFilters = typename detail::Guard<LadderFilters>::type;  ///< LadderFilters behind guards
  using Policy = detail::GuardedSampler<Sampler>;                       ///< Sampler behind a guard
  using Builder = connectivity::LadderBuilder<System, ConnectivityFilters, Policy>;  ///< step 3's builder
  /// The builder of a contour rebuilt with every filter (PlanOptions::probe_pairs).
  using CheckedBuilder = connectivity::LadderBuilder<System, CheckFilters, Policy>;

  /// A planner whose connectivity step uses `filters` too; throws laserseq::Error for invalid options.
  Planner(const System& system, PlanOptions options, Metric metric, Filters filters = Filters())
    requires std::same_as<Filters, LadderFilters>
      : Planner(system, std::move(options), std::move(metric), filters, filters) {}

  /// A planner whose connectivity step uses `ladder_filters`; throws laserseq::Error for invalid options.
  Planner(const System& system, PlanOptions options, Metric metric, Filters filters, LadderFilters ladder_filters)
      : system_(&system),
        options_(std::move(options)),
        metric_(std::move(metric)),
        filters_(detail::Guard<Filters>::make(filters)),
        builder_(std::make_shared<Builder>(system, (options_.validate("PlanOptions"), options_.ladder),
                                           detail::Guard<LadderFilters>::make(ladder_filters))),
        checked_builder_(std::make_shared<CheckedBuilder>(system, options_.ladder, filters_)) {
    const auto& l = system_->limits();
    if (options_.reference) {
      if (options_.reference->size() != System::kDof)
        throw Error("PlanOptions.reference: " + std::to_string(options_.reference->size()) +
                    " values for a system of " + std::to_string(System::kDof) + " joints");
      reference_ = *options_.reference;
      if (!l.contains(reference_, 1e-9))
        throw Error("PlanOptions.reference: the reference posture is outside the joint limits");
    } else {
      reference_ = middle_posture(*system_);
    }
  }

  /// The options.
  [[nodiscard]] const PlanOptions& options() const noexcept { return options_; }
  /// The system.
  [[nodiscard]] const System& system() const noexcept { return *system_; }
  /// The metric.
  [[nodiscard]] const Metric& metric() const noexcept { return metric_.metric(); }

  /// Sets an extra check of every decoded plan (see PlanVerifier; not thread-safe: call before planning).
  void set_verifier(PlanVerifier v) { verifier_ = std::move(v); }
  /// Sets the intertask move check (see MoveCheck; not thread-safe: call before planning).
  void set_move_check(MoveCheck c) { move_check_ = std::move(c); }

  /// Steps 1–3 and the E-GTSP. `contours` in the world frame, ids unique. Throws laserseq::Error for no
  /// contours or duplicate ids; everything else is a status (see the class comment).
  PreparedType prepare(std::span<const geometry::Contour> contours, const PlanControl& control = {}) const {
    return prepare_with(contours, control, search_stop(control));
  }

  /// Solves the prepared E-GTSP with the built-in solver, decodes the tour and verifies the plan, removing
  /// what fails and solving again (steps 4 and 5).
  PlanResult solve(const PreparedType& p, const PlanControl& control = {}) const {
    return solve_with(p, control, search_stop(control));
  }

  /// Decodes a tour of the prepared E-GTSP (one node per cluster, in visiting order, from any cluster) into
  /// a plan (step 5) and verifies it as a solved one is verified — every trajectory sample through the
  /// filters, the verifier, every move through the move check — but does not re-solve: a plan that fails
  /// gives status kInfeasible naming the first failure, and no plan. Throws laserseq::Error when `tour` is
  /// not a tour of the instance; a tour that uses a forbidden transition gives status kInfeasible with the
  /// transition named.
  PlanResult decode(const PreparedType& p, std::span<const int> tour, const gtsp::SolverStats& stats = {}) const {
    if (p.status != PlanStatus::kOk) return unplanned(p);
    if (const std::string why = gtsp::tour_error(make_instance(p.graph), tour); !why.empty())
      throw Error("plan: the tour is not a tour of the E-GTSP: " + why);
    PlanResult r = base_result(p);
    Failures failures;
    guarded(r, Step::kDecode, [&] {
      UnsmoothedTasks unsmoothed;
      decoded(p, p.connectivity, p.graph, tour, stats, r, unsmoothed);
      if (r.status == PlanStatus::kOk) {
        failures = verify_plan(r.plan, r.tour, *p.graph, filters_, verifier_, move_check_);
        add_unsmoothed(r.plan, r.tour, *p.graph, unsmoothed, failures);
      }
    });
    r.verification.rounds = 1;
    if (r.status == PlanStatus::kOk && !failures.empty()) {
      r.status = PlanStatus::kInfeasible;
      r.message = "the plan of the given tour fails the checks: " + failures.first();
      r.plan.sequence.clear();
      r.plan.intertask.clear();
    }
    record_run(r);
    return r;
  }

  /// `prepare` then `solve`, with one deadline for both (see PlanControl::finish_share).
  PlanResult plan(std::span<const geometry::Contour> contours, const PlanControl& control = {}) const {
    const StopCondition search = search_stop(control);
    const PreparedType p = prepare_with(contours, control, search);
    return solve_with(p, control, search);
  }

 private:
  using Clock = std::chrono::steady_clock;
  using Graph = ConfigGraph<Config, GraphMetric>;
  // Tasks whose trajectory could not be smoothed to the acceleration limits.
  using UnsmoothedTasks = std::vector<sequencing::Unsmoothed>;
  static constexpr const char* kNothingPlannable = "no contour can be processed (all were skipped as unreachable)";
  static double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  // The stop condition of the search steps: the control's, with its deadline moved forward by the share
  // kept for finishing (PlanControl::finish_share; NaN: by whether the system has acceleration limits).
  StopCondition search_stop(const PlanControl& control) const {
    const auto& deadline = control.stop.deadline();
    if (!deadline) return control.stop;
    const double given = std::isnan(control.finish_share)
                             ? (system_->limits().has_acceleration() ? kAcceleratedFinishShare : kFinishShare)
                             : control.finish_share;
    const double share = std::clamp(given, 0.0, 0.5);
    const auto left = *deadline - Clock::now();
    return control.stop.with_deadline(*deadline - std::chrono::duration_cast<Clock::duration>(left * share));
  }

  // Runs f; an exception becomes status kError naming the step (and the extension point, for user code).
  template <class Result, class F>
  static bool guarded(Result& r, Step step, F&& f) {
    try {
      f();
      return true;
    } catch (const UserCodeError& e) {
      r.message = std::string(e.what()) + " (in the " + to_string(step) + " step)";
    } catch (const std::bad_alloc&) {
      r.message = std::string("out of memory in the ") + to_string(step) + " step";
    } catch (const std::exception& e) {
      r.message = std::string("the ") + to_string(step) + " step failed: " + e.what();
    }
    r.status = PlanStatus::kError;
    return false;
  }

  void progress(const PlanControl& control, Step step, std::size_t done, std::size_t total,
                std::string_view what = {}) const {
    detail::report(control.progress, PlanProgress{step, done, total, what});
  }

  // Records the first interruption of a run (in a Prepared or a PlanResult).
  template <class Run>
  static void interrupted(Run& r, Interruption why, Step step) {
    if (why == Interruption::kNone || r.interrupted != Interruption::kNone) return;
    r.interrupted = why;
    r.interrupted_in = step;
  }

  // The status of a run that `why` stopped early.
  static PlanStatus status_of(Interruption why) {
    return why == Interruption::kCancelled ? PlanStatus::kCancelled : PlanStatus::kDeadline;
  }
  // What stopped it, as a result's message begins.
  static std::string stopped_message(Interruption why) {
    return why == Interruption::kCancelled ? "cancelled" : "the deadline passed";
  }

  PreparedType prepare_with(std::span<const geometry::Contour> contours, const PlanControl& control,
                            const StopCondition& search) const {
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

    // 1. Entry points (a work budget: generations, stall).
    auto t0 = Clock::now();
    if (!guarded(p, Step::kEntryPoints, [&] {
          progress(control, Step::kEntryPoints, 0, 1);
          gtsp::SolverOptions so;
          so.time_limit = std::numeric_limits<double>::infinity();
          so.iteration_limit = options_.entry_generations;
          so.stall_limit = options_.entry_stall;
          so.seed = Rng::split(options_.seed, 1);
          // Under a deadline the entry points may take a tenth of the time left: steps 2 and 3 need the rest.
          so.stop = search;
          if (search.deadline())
            so.stop = search.with_deadline(Clock::now() + (*search.deadline() - Clock::now()) / 10);
          p.entry_points = choose_entry_points(contours, options_.entry_candidates, options_.standoff, so);
          // The solver always returns a tour; its own share of the time running out is not the run's
          // deadline: the run is interrupted only when the whole search is.
          if (gtsp::interruption_of(p.entry_points.stats.stop_reason) != Interruption::kNone)
            interrupted(p, search.check(), Step::kEntryPoints);
          p.processed = process_contours(contours, p.entry_points, options_.ladder.resolution);
          for (std::size_t c = 0; c < m; ++c) p.contours[c].entry_sigma = p.entry_points.sigma[c];
          progress(control, Step::kEntryPoints, 1, 1);
        }))
      return p;
    p.times.at(Step::kEntryPoints) = seconds_since(t0);

    // 2. Configurations.
    t0 = Clock::now();
    if (!guarded(p, Step::kConfigurations, [&] {
          p.configurations = sample_configurations<Policy>(
              *system_, filters_, contours, p.processed, options_, reference_, search,
              [&](std::size_t done, std::size_t total) { progress(control, Step::kConfigurations, done, total); });
          interrupted(p, p.configurations.interrupted, Step::kConfigurations);
        }))
      return p;
    p.times.at(Step::kConfigurations) = seconds_since(t0);

    // 3. Connectivity.
    t0 = Clock::now();
    if (!guarded(p, Step::kConnectivity, [&] {
          p.connectivity = build_connectivity(
              *builder_, contours, p.processed, p.configurations, options_.seed, options_.threads, search,
              [&](std::size_t done, std::size_t total) { progress(control, Step::kConnectivity, done, total); });
          drop_too_fast(p.connectivity, p.configurations, p.processed, nullptr);
          interrupted(p, p.connectivity.interrupted, Step::kConnectivity);
        }))
      return p;

    // 3b. Where the cheaper ladder filters let through a trajectory that the plan's checks reject, the
    // contour's connectivity is built again with every filter (PlanOptions::probe_pairs).
    if (!guarded(p, Step::kConnectivity, [&] {
          std::vector<char> redo(m, 0);
          if (options_.probe_pairs > 0) {
            (void)laserseq::detail::parallel_for(
                m, laserseq::detail::worker_count(options_.threads, m), search,
                [&](std::size_t c, unsigned) {
                  if (p.connectivity.finished[c] &&
                      !probe_trajectories(p.connectivity, c, filters_, options_.probe_pairs).empty())
                    redo[c] = 1;
                },
                [](std::size_t) {});
          }
          rebuild_checked(p.input, p.processed, p.configurations, p.connectivity, redo, search, p.contours);
          interrupted(p, p.connectivity.interrupted, Step::kConnectivity);
        }))
      return p;
    p.times.at(Step::kConnectivity) = seconds_since(t0);

    // The contours that go into the E-GTSP; the unreachable ones skipped, or the run ends here.
    std::string unreachable;
    const char* stopped_by = p.interrupted == Interruption::kCancelled ? "the run was cancelled"
                                                                       : "the deadline passed";
    for (std::size_t c = 0; c < m; ++c) {
      ContourSummary& s = p.contours[c];
      summarise_connectivity(p, c);
      const bool sampled = p.configurations.finished[c];
      s.reason = sampled ? p.configurations.reasons[c] : std::string();
      if (sampled && !s.reason.empty()) {
        if (!guarded(p, Step::kConfigurations, [&] { s.reason += at_end(c, p); })) return p;
      }
      if (sampled && s.reason.empty()) {
        if (!p.connectivity.finished[c]) {
          s.unfinished = true;
          s.reason = std::string("not planned: ") + stopped_by + " before its connectivity was built";
        } else {
          s.reason = p.connectivity.reasons[c];
          if (!s.reason.empty() &&
              !guarded(p, Step::kConnectivity, [&] { s.reason += where_cut(c, p.connectivity, p.processed); }))
            return p;
        }
      } else if (!sampled) {
        s.unfinished = true;
        s.reason = std::string("not planned: ") + stopped_by + " before its configurations were sampled";
      }
      if (s.reason.empty())
        p.planned.push_back(static_cast<int>(c));
      else
        unreachable_contour(s, s.unfinished || options_.skip_unreachable, unreachable);
    }
    if (!unreachable.empty()) {
      p.status = PlanStatus::kUnreachable;
      p.message = unreachable;
      return p;
    }
    if (p.planned.empty()) {
      if (p.interrupted != Interruption::kNone) {
        p.status = status_of(p.interrupted);
        p.message = std::string(stopped_by) + " during the " + to_string(*p.interrupted_in) +
                    " step, before any contour could be planned";
      } else {
        p.status = PlanStatus::kUnreachable;
        p.message = kNothingPlannable;
      }
      return p;
    }

    // 4a. The E-GTSP (its penalty bound stops only at the hard deadline: it is needed for any plan).
    t0 = Clock::now();
    if (!guarded(p, Step::kSolve, [&] {
          p.graph = build_config_graph(metric_, contours, p.planned, p.configurations, p.connectivity,
                                       options_.threads, control.stop);
        }))
      return p;
    if (!p.graph) {
      interrupted(p, control.stop.check(), Step::kSolve);
      p.status = status_of(p.interrupted);
      p.message = std::string("stopped while the E-GTSP was built (") + to_string(p.interrupted) + ")";
    } else {
      p.identity = instance_identity(*p.graph, metric_.name());
      if (!guarded(p, Step::kSolve, [&] { p.bound = bound_of(*p.graph, search); })) return p;
    }
    p.times.at(Step::kSolve) = seconds_since(t0);
    return p;
  }

  // PlanOptions::runs: run 0 is `given`'s; run j >= 1 prepares `given`'s contours again and solves them with
  // its own seed (run_seed), on a copy of this planner (the builders shared; the metric, filters and checks
  // copied). The best plan is kept (better_run); a run that fails with kError ends the runs with its result
  // (an exception of the user's code is never dropped); an interruption ends them, and the best plan so far
  // is the result, its status saying so. A prepared instance that failed (an unreachable contour, …) is the
  // result as it is, with no further run. With PlanOptions::pool_runs the runs are then pooled (pool). The
  // step times are summed over the runs.
  PlanResult solve_with(const PreparedType& given, const PlanControl& control, const StopCondition& search) const {
    PlanResult best = solve_run(given, control, search);
    if (options_.runs <= 1 || given.status != PlanStatus::kOk) return best;
    std::vector<RunSummary> runs{run_summary(best, given.seed)};
    std::size_t chosen = 0;
    std::optional<PreparedType> chosen_prepared;  // the kept run's instance (empty: run 0's, `given`)
    std::vector<std::vector<PooledTask>> plans;   // PlanOptions::pool_runs: every run's plan
    PoolSummary pool_summary;
    if (options_.pool_runs) plans.push_back(pooled_tasks(best.plan));
    StepTimes times = best.times;
    Interruption stopped = best.interrupted;
    std::optional<Step> stopped_in = best.interrupted_in;
    std::size_t stopped_run = 0;  // the run interrupted, from 1
    // Run `at`'s result (listed already): its times added, its interruption noted; kept when it failed with
    // kError (its message prefixed with `which`) or is better. True when it is the better plan.
    auto take = [&](PlanResult& r, std::size_t at, const std::string& which) {
      for (std::size_t k = 0; k < times.seconds.size(); ++k) times.seconds[k] += r.times.seconds[k];
      if (r.interrupted != Interruption::kNone) {
        stopped = r.interrupted;
        stopped_in = r.interrupted_in;
        stopped_run = at + 1;
      }
      const bool error = r.status == PlanStatus::kError;
      if (error) r.message = which + ": " + r.message;
      if (!error && !better_run(r, best)) return false;
      best = std::move(r);
      chosen = at;
      return !error;
    };
    for (std::size_t j = 1; j < options_.runs && best.status != PlanStatus::kError && stopped == Interruption::kNone;
         ++j) {
      if (const Interruption why = search.check(); why != Interruption::kNone) {
        stopped = why;
        stopped_in = Step::kEntryPoints;
        stopped_run = j + 1;
        break;
      }
      const Planner run = with_seed(run_seed(given.seed, j));
      const PlanControl within = run_control(control, j);
      PreparedType p = run.prepare_with(given.input, within, search);
      PlanResult r = p.status == PlanStatus::kOk ? run.solve_run(p, within, search) : run.unplanned(p);
      runs.push_back(run_summary(r, run.options_.seed));
      if (options_.pool_runs) plans.push_back(pooled_tasks(r.plan));
      // A kError ends the runs (the loop's condition).
      const std::string which = "run " + std::to_string(j + 1) + " of " + std::to_string(options_.runs) + " (seed " +
                                std::to_string(run.options_.seed) + ")";
      if (take(r, j, which) && options_.pool_runs) chosen_prepared = std::move(p);
    }
    // The pool: only after every run finished, the kept one ok.
    if (options_.pool_runs && stopped == Interruption::kNone && best.status == PlanStatus::kOk) {
      const PreparedType& base = chosen_prepared ? *chosen_prepared : given;
      const Planner pooler = with_seed(base.seed);
      const PlanControl within = run_control(control, options_.runs, true);
      PlanResult r = pooler.pool(base, plans, best.plan, within, search);
      pool_summary = r.pool;
      runs.push_back(run_summary(r, base.seed));
      runs.back().pooled = true;
      take(r, runs.size() - 1, "the pool of the " + std::to_string(options_.runs) + " runs");
    }
    best.times = times;
    best.pool = pool_summary;
    best.runs = std::move(runs);
    best.chosen_run = chosen;
    auto& st = best.plan.solver.stats;
    st["runs"] = static_cast<double>(std::count_if(best.runs.begin(), best.runs.end(),
                                                    [](const RunSummary& s) { return !s.pooled; }));
    st["run_chosen"] = static_cast<double>(chosen);
    if (best.runs[chosen].pooled) st["pooled"] = 1;
    // A later run interrupted: the kept plan is checked, but not every run asked for was made.
    if (stopped != Interruption::kNone && best.interrupted == Interruption::kNone && best.status == PlanStatus::kOk) {
      best.interrupted = stopped;
      best.interrupted_in = stopped_in;
      best.status = status_of(stopped);
      const std::string during = stopped_run > options_.runs
                                     ? "the pool of the runs"
                                     : "run " + std::to_string(stopped_run) + " of " + std::to_string(options_.runs);
      best.message = stopped_message(stopped) + " during " + during + "; the plan is run " +
                     std::to_string(chosen + 1) + "'s, the best checked one by then";
    }
    return best;
  }

  // A copy of this planner for one run: `seed`, a single run.
  Planner with_seed(std::uint64_t seed) const {
    Planner run = *this;
    run.options_.runs = 1;
    run.options_.pool_runs = false;
    run.options_.seed = seed;
    return run;
  }

  // `control` for run j, or the pool (the same stop; the progress says which run).
  static PlanControl run_control(const PlanControl& control, std::size_t j, bool pool = false) {
    PlanControl within = control;
    if (control.progress)
      within.progress = [&control, j, pool](const PlanProgress& p) {
        PlanProgress q = p;
        q.run = j;
        q.pool = pool;
        control.progress(q);
      };
    return within;
  }

  // What the pool takes from a task of a run's plan.
  struct PooledTask {
    std::string contour;
    bool reverse = false;
    double entry_sigma = 0;
    Config entry, exit;
  };

  static std::vector<PooledTask> pooled_tasks(const io::PlanDescription& plan) {
    std::vector<PooledTask> out;
    out.reserve(plan.sequence.size());
    for (const io::PlanTask& t : plan.sequence)  // decoded from this system's configurations
      out.push_back({t.contour, t.direction == geometry::Direction::kReverse, t.entry_sigma, Config(t.entry),
                     Config(t.exit)});
    return out;
  }

  // PlanOptions::pool_runs (on a planner with the seed of `base`, the kept run's prepared instance): `base`
  // with the entry and exit configurations of the runs' `plans` added to its sets — of a closed contour
  // only where its plan started at `base`'s entry point (the configurations hold there alone) — and the
  // ladders of the contours that got some built again (the same seeds; a contour whose new connectivity
  // was stopped or lost every pair keeps what it had); then its E-GTSP and bound, and steps 4b–5 as a run,
  // the first search from the order of `kept`, the kept run's plan. Verification treats the added
  // configurations as sampled ones (a failing pair goes alone, a strike against its contour): treated as step
  // 4c's (every pair of a failing contour that uses one out) the plans were worse with accelerations
  // (plateaus38 seeds 1–3: 5.2799 / 5.8816 / 5.1551 s against 4.1266 / 5.1876 / 4.5639 s) and speed-only
  // too (docs/design.md, "Several runs").
  PlanResult pool(const PreparedType& base, const std::vector<std::vector<PooledTask>>& plans,
                  const io::PlanDescription& kept, const PlanControl& control, const StopCondition& search) const {
    const std::size_t m = base.input.size();
    PreparedType next = base;
    next.times = {};
    PlanResult r = base_result(next);
    const std::map<std::string, std::size_t> index = planned_index(next);
    auto add = [](std::vector<Config>& set, const Config& q) {
      for (const Config& have : set)
        if (have == q) return false;
      set.push_back(q);
      return true;
    };
    std::vector<char> extended(m, 0);
    // Per closed contour, the runs' other entry points with their configurations there (entries, exits).
    std::vector<std::map<double, std::pair<std::vector<Config>, std::vector<Config>>>> elsewhere(m);
    for (const auto& plan : plans)
      for (const PooledTask& t : plan) {
        const auto it = index.find(t.contour);
        if (it == index.end()) continue;
        const std::size_t c = it->second;
        if (next.input[c].closed() && t.entry_sigma != base.entry_points.sigma[c]) {
          auto& at = elsewhere[c][t.entry_sigma];
          r.pool.other_points += static_cast<std::size_t>(add(at.first, t.entry)) + static_cast<std::size_t>(add(at.second, t.exit));
          continue;
        }
        auto& a = next.configurations.a[c];
        auto& b = next.configurations.b[c];
        const bool new_entry = add(t.reverse ? b : a, t.entry);
        const bool new_exit = add(t.reverse ? a : b, t.exit);
        r.pool.configurations += static_cast<std::size_t>(new_entry) + static_cast<std::size_t>(new_exit);
        if (new_entry || new_exit) extended[c] = 1;
      }
    auto t0 = Clock::now();
    const auto counted = counter(control, Step::kConnectivity, "pool: connectivity");
    // A pool that ends early: its times so far.
    auto ended = [&](Step step, Clock::time_point since) {
      next.times.at(step) += seconds_since(since);
      r.times = next.times;
      return r;
    };
    if (!guarded(r, Step::kConnectivity, [&] {
          r.pool.kept_as_were = connect_extended(next, base, extended, search, counted);
        }))
      return ended(Step::kConnectivity, t0);
    r.pool.contours = static_cast<std::size_t>(std::count(extended.begin(), extended.end(), 1));
    if (const Interruption why = search.check(); why != Interruption::kNone) {
      interrupted(r, why, Step::kConnectivity);
      r.status = status_of(why);
      r.message = stopped_message(why) + " while the runs were pooled";
      return ended(Step::kConnectivity, t0);
    }
    next.times.at(Step::kConnectivity) = seconds_since(t0);
    // The kept plan's order: the first search's start.
    std::vector<std::size_t> order;
    for (const io::PlanTask& t : kept.sequence)
      if (const auto it = index.find(t.contour); it != index.end()) order.push_back(it->second);

    // The runs' other entry points, each sampled (K draws, as a step-4b alternative) and given the runs'
    // configurations there, connected with the contour's builder; then every contour's points side by side in
    // one E-GTSP (joint_choice), and each contour planned at the point its tour takes.
    // A stop after `step`: the result says so, with the times so far.
    auto stopped_after = [&](Step step) {
      const Interruption why = search.check();
      if (why == Interruption::kNone) return false;
      interrupted(r, why, step);
      r.status = status_of(why);
      r.message = stopped_message(why) + " while the runs were pooled";
      r.times = next.times;
      return true;
    };
    bool built = false;     // next's E-GTSP built (by joint_choice)
    std::size_t depth = 0;  // the most other points of one contour
    for (const auto& e : elsewhere) depth = std::max(depth, e.size());
    if (depth > 0) {
      std::vector<std::vector<EntryVariant>> blocks(m);
      for (std::size_t v = 0; v < depth; ++v) {
        t0 = Clock::now();
        Variant var{next.processed, {}, {}};
        std::vector<char> only(m, 0);
        std::vector<double> sigma(m, 0.0);
        for (std::size_t c = 0; c < m; ++c) {
          if (elsewhere[c].size() <= v) continue;
          only[c] = 1;
          sigma[c] = std::next(elsewhere[c].begin(), static_cast<std::ptrdiff_t>(v))->first;
          process_from(var, next.input, c, sigma[c]);
        }
        PlanOptions so = options_;
        so.seed = Rng::split(Rng::split(options_.seed, 10), v);
        if (!guarded(r, Step::kConfigurations, [&] {
              var.configs = sample_configurations<Policy>(*system_, filters_, next.input, var.processed, so, reference_,
                                                          search, {}, only);
            }))
          return ended(Step::kConfigurations, t0);
        next.times.at(Step::kConfigurations) += seconds_since(t0);
        if (stopped_after(Step::kConfigurations)) return r;
        t0 = Clock::now();
        std::vector<char> plain(m, 0), checked(m, 0);
        for (std::size_t c = 0; c < m; ++c) {
          if (!only[c] || !var.configs.finished[c]) continue;
          const auto& [entries, exits] = std::next(elsewhere[c].begin(), static_cast<std::ptrdiff_t>(v))->second;
          for (const Config& q : entries) add(var.configs.a[c], q);
          for (const Config& q : exits) add(var.configs.b[c], q);
          (next.contours[c].checked_while_processing ? checked : plain)[c] = 1;
        }
        if (!guarded(r, Step::kConnectivity,
                     [&] { connect_variant(next.input, var, plain, checked, true, search, counted); }))
          return ended(Step::kConnectivity, t0);
        next.times.at(Step::kConnectivity) += seconds_since(t0);
        if (stopped_after(Step::kConnectivity)) return r;
        for (std::size_t c = 0; c < m; ++c) {
          if (!connected(var, c, plain[c] || checked[c])) continue;
          if (blocks[c].empty()) blocks[c].push_back(present_variant(next, c));  // the kept run's point first
          blocks[c].push_back(take_variant(var, c, sigma[c], checked[c] != 0, false));
          ++r.pool.points;
        }
      }
      if (r.pool.points > 0) {
        t0 = Clock::now();
        PreparedType chosen = next;
        gtsp::Solution sol;
        std::size_t moved = 0;
        if (!joint_choice(next, blocks, order, std::numeric_limits<double>::infinity(), control, search, r, chosen,
                          sol, moved))
          return ended(Step::kSolve, t0);
        if (chosen.graph) {  // its E-GTSP is built; its search's order is the first search's start
          r.pool.moved = moved;
          TourNeighbours<Config> nb;
          if (!guarded(r, Step::kSolve, [&] { nb = tour_neighbours(*chosen.graph, sol.tour, m); }))
            return ended(Step::kSolve, t0);
          order.assign(nb.order.begin(), nb.order.end());
          chosen.times = next.times;
          next = std::move(chosen);
          built = true;
        }
        next.times.at(Step::kSolve) += seconds_since(t0);
      }
    }
    t0 = Clock::now();
    if (!built && !guarded(r, Step::kSolve, [&] { build_graph(next, control, search); })) return ended(Step::kSolve, t0);
    if (!next.graph) {
      interrupted(r, control.stop.check(), Step::kSolve);
      r.status = status_of(r.interrupted);
      r.message = std::string("stopped while the pooled E-GTSP was built (") + to_string(r.interrupted) + ")";
      return ended(Step::kSolve, t0);
    }
    next.times.at(Step::kSolve) += seconds_since(t0);
    // The first search from that order; the result reports step 1's.
    next.entry_points.order = order;
    PlanResult out = solve_run(next, control, search);
    out.entry_points.order = base.entry_points.order;
    out.pool = r.pool;
    return out;
  }

  // Of two runs' results, whether `a`'s plan is better than `b`'s: a plan against none, then the complete
  // one, then more contours, then the lower cost (a tie keeps `b`, the earlier run).
  static bool better_run(const PlanResult& a, const PlanResult& b) {
    if (!a.has_plan()) return false;
    if (!b.has_plan()) return true;
    if (a.plan.complete != b.plan.complete) return a.plan.complete;
    if (a.plan.sequence.size() != b.plan.sequence.size()) return a.plan.sequence.size() > b.plan.sequence.size();
    return a.tour_cost < b.tour_cost;
  }

  static RunSummary run_summary(const PlanResult& r, std::uint64_t seed) {
    RunSummary s;
    s.seed = seed;
    s.status = r.status;
    s.seconds = r.times.total();
    if (r.has_plan()) {
      s.tasks = r.plan.sequence.size();
      s.cost = r.tour_cost;
    }
    return s;
  }

  // One run (steps 4 and 5) on `given`. With step 4b, a run whose plan leaves out a contour whose entry point
  // 4b moved (its trajectories failed the checks there, e.g. its smoothed paths with acceleration limits), or
  // that ends unreachable or infeasible after 4b moved entry points, is set against the same run without step
  // 4b, and the better by the runs' rule (better_run: a plan, more contours, then the lower cost) is the
  // result, r.entry_choice.undone saying so: a contour that plans at step 1's point is not lost to a point
  // chosen on the ladder's filters. Not after a stop; an exception in that run is the result, and a stop in
  // it is reported with the plan kept.
  PlanResult solve_run(const PreparedType& given, const PlanControl& control, const StopCondition& search) const {
    PlanResult r = solve_once(given, control, search);
    if (options_.entry_choice.rounds == 0 || given.status != PlanStatus::kOk || search.check() != Interruption::kNone)
      return r;
    const std::map<std::string, std::size_t> index = planned_index(given);
    auto moved = [&](std::size_t c) { return r.contours[c].entry_sigma != given.entry_points.sigma[c]; };
    bool lost = false;
    if (r.status == PlanStatus::kOk) {
      for (const io::SkippedContour& s : r.plan.skipped)
        if (const auto it = index.find(s.contour); it != index.end()) lost = lost || moved(it->second);
    } else if (r.status == PlanStatus::kUnreachable || r.status == PlanStatus::kInfeasible) {
      for (const auto& [id, c] : index) lost = lost || moved(c);
    }
    if (!lost) return r;
    Planner plain = *this;
    plain.options_.entry_choice.rounds = 0;
    PlanResult alt = plain.solve_once(given, control, search);
    const bool take = alt.status == PlanStatus::kError || better_run(alt, r);
    PlanResult& out = take ? alt : r;
    const PlanResult& other = take ? r : alt;
    // Both runs' step 4-5 times (each result holds steps 1-3's of `given` already).
    for (std::size_t k = 0; k < out.times.seconds.size(); ++k)
      out.times.seconds[k] += other.times.seconds[k] - given.times.seconds[k];
    if (take) {
      out.entry_choice = r.entry_choice;
      out.entry_choice.undone = alt.status != PlanStatus::kError;
      if (out.has_plan()) record_entry_choice(out);
    } else if (alt.interrupted != Interruption::kNone && out.status == PlanStatus::kOk) {
      out.interrupted = alt.interrupted;
      out.interrupted_in = alt.interrupted_in;
      out.status = status_of(alt.interrupted);
      out.message = stopped_message(alt.interrupted) +
                    " while the run was planned again without step 4b; the plan is the one with it";
    }
    return out;
  }

  // solve_run without the comparison.
  PlanResult solve_once(const PreparedType& given, const PlanControl& control, const StopCondition& search) const {
    if (given.status != PlanStatus::kOk) return unplanned(given);
    // 4b and 4c. The entry points chosen again, then the refinement, each from the last one's tour: the
    // instance of the last kept round (then its tour is solved already) or `given`.
    std::optional<PreparedType> chosen, refined;
    std::optional<gtsp::Solution> first;
    PlanResult r = base_result(given);
    if (options_.entry_choice.rounds > 0 || options_.refinement.rounds > 0) {
      const gtsp::SolverOptions so = start_options(given, *given.graph, given.planned, search, control);
      auto t0 = Clock::now();
      gtsp::Solution best;
      if (!guarded(r, Step::kSolve, [&] {
            best = solve_sequence(given.graph, options_.sequencer, so, options_.contour_search, options_.threads);
          }))
        return r;
      r.times.at(Step::kSolve) += seconds_since(t0);
      if (options_.entry_choice.rounds > 0 && !choose_entries(given, control, search, r, chosen, best)) return r;
      if (options_.refinement.rounds > 0 &&
          !refine_rounds(chosen ? *chosen : given, control, search, r, refined, best))
        return r;
      first = std::move(best);
      if (chosen || refined) {  // the last instance's figures, with the times and the summaries so far
        PlanResult again = base_result(refined ? *refined : *chosen);
        again.times = r.times;
        again.entry_choice = r.entry_choice;
        again.refinement = r.refinement;
        r = std::move(again);
      }
    }
    // What step 4c's configurations extend: a refined pair that fails verification goes (without_refined).
    const PreparedType& sampled = chosen ? *chosen : given;
    const PreparedType& p = refined ? *refined : sampled;
    gtsp::SolverOptions so = start_options(p, *p.graph, p.planned, search, control);
    ContourSearchLimits search_limits = options_.contour_search;
    std::shared_ptr<const Graph> graph = p.graph;
    // The connectivity of this run: the prepared one until a contour is rebuilt with every filter (then a
    // copy), and the contours in the E-GTSP.
    std::shared_ptr<ConnectivitySet<System>> own;
    const ConnectivitySet<System>* conn = &p.connectivity;
    std::vector<int> planned = p.planned;
    std::vector<int> strikes(p.input.size(), 0);  // per contour: rounds in which its trajectory failed
    bool extra_round = false;  // the round after the last, without the contours that failed in it
    double solve_time = 0;
    // A new E-GTSP (contours left out): the solver starts again from the entry-point order.
    auto restart = [&] { so = start_options(p, *graph, planned, control.stop, control); };
    for (std::size_t round = 0;; ++round) {
      // 4b. Solve.
      auto t0 = Clock::now();
      gtsp::Solution sol;
      // The refinement's last search ran before the loop, its time counted in the step's already.
      const bool searched = first.has_value();
      if (searched) {
        sol = std::move(*first);
        first.reset();
      } else if (!guarded(r, Step::kSolve, [&] { sol = solve_sequence(graph, options_.sequencer, so, search_limits, options_.threads); })) {
        return r;
      }
      const double took = searched ? sol.stats.time_total : seconds_since(t0);
      if (!searched) r.times.at(Step::kSolve) += took;
      r.solver.iterations += sol.stats.iterations;
      r.solver.local_searches += sol.stats.local_searches;
      r.solver.restarts += sol.stats.restarts;
      r.solver.time_to_best = solve_time + sol.stats.time_to_best;
      solve_time += took;
      r.solver.time_total = solve_time;
      r.solver.stop_reason = sol.stats.stop_reason;
      r.verification.rounds = round + 1;
      interrupted(r, gtsp::interruption_of(sol.stats.stop_reason), Step::kSolve);

      // 5. Decode and verify.
      t0 = Clock::now();
      if (!guarded(r, Step::kDecode, [&] { progress(control, Step::kDecode, 0, 1); })) return r;
      PlanResult attempt = r;
      Failures failures;
      UnsmoothedTasks unsmoothed;
      if (!guarded(attempt, Step::kDecode, [&] {
            decoded(p, *conn, graph, sol.tour, r.solver, attempt, unsmoothed);
            if (attempt.status == PlanStatus::kOk) {
              failures = verify_plan(attempt.plan, attempt.tour, *graph, filters_, verifier_, move_check_);
              add_unsmoothed(attempt.plan, attempt.tour, *graph, unsmoothed, failures);
            }
          }))
        return attempt;
      attempt.times.at(Step::kDecode) += seconds_since(t0);
      r.times = attempt.times;
      if (attempt.status != PlanStatus::kOk) return finished(std::move(attempt));  // a forbidden transition
      if (!guarded(attempt, Step::kDecode, [&] { progress(control, Step::kDecode, 1, 1); })) return attempt;
      if (failures.empty()) {
        attempt.verification = r.verification;
        attempt.verification.moves_forbidden = graph->forbidden_moves.size();
        return finished(std::move(attempt));
      }
      // After the deadline (or a cancellation) no more rounds, which would re-smooth every task: the plan is
      // cut before its first failure — every task and move before it passed — and the contours after the
      // cut are not planned.
      if (const Interruption late = control.stop.check(); late != Interruption::kNone) {
        interrupted(attempt, late, Step::kDecode);
        attempt.verification = r.verification;
        cut_before_failure(attempt, *graph, failures,
                           late == Interruption::kCancelled ? "the run was cancelled" : "the deadline passed");
        if (attempt.plan.sequence.empty()) {
          attempt.status = status_of(late);
          attempt.message = stopped_message(late) +
                            " before a plan passed its checks: " + failures.first();
          return attempt;
        }
        return finished(std::move(attempt));
      }
      // The rounds ran out. With skip_unreachable the contours that failed in the last round are left out
      // and one more round is solved without them (a part with a few hard contours still gets a plan of the
      // rest); a plan that fails in that one too is cut before its first failure.
      const bool last = round + 1 >= options_.verify_rounds;
      // A trajectory from or to a refined configuration (step 4c) that fails: the contour's refined
      // configurations go — every pair that uses one — instead of a strike against the contour, whose sampled
      // configurations stay.
      if (refined && !last && !extra_round) {
        graph = without_refined(sampled, graph, attempt.tour, failures, unsmoothed, r.verification.pairs_removed);
        if (failures.pairs.empty() && unsmoothed.empty() && failures.moves.empty()) {
          so.warm_start = sol.tour;
          continue;
        }
      }
      if (extra_round) {
        cut_before_failure(attempt, *graph, failures, "the verification rounds ran out");
        if (!attempt.plan.sequence.empty()) {
          attempt.verification = r.verification;
          attempt.verification.moves_forbidden = graph->forbidden_moves.size();
          return finished(std::move(attempt));
        }
      }
      if (extra_round || (last && !options_.skip_unreachable)) {
        attempt.status = PlanStatus::kInfeasible;
        attempt.message = "after " + std::to_string(round + 1) + " rounds, the plan still fails the checks: " +
                          failures.first();
        attempt.plan.sequence.clear();
        attempt.plan.intertask.clear();
        return attempt;
      }
      // A contour whose trajectory fails in kFailureStrikes rounds is left out (skipped, or named without
      // skip_unreachable) rather than losing one pair per round until the rounds run out for the whole part:
      // one whose smoothed trajectory failed cannot be processed at its speed with the paths its ladder
      // gives; one whose trajectories kept failing a check is named with the last failure.
      std::vector<int> struck;
      std::vector<char> counted(p.input.size(), 0);  // one strike per contour and round
      auto strike = [&](int c, auto&& reason) {
        const auto sc = static_cast<std::size_t>(c);
        if (counted[sc]) return;
        counted[sc] = 1;
        if (++strikes[sc] < kFailureStrikes && !last) return;
        struck.push_back(c);
        r.contours[sc].reason = reason();
      };
      const std::string rounds_out = "when the " + std::to_string(options_.verify_rounds) + " verification rounds ran out";
      for (const sequencing::Unsmoothed& u : unsmoothed) {
        if (u.task >= attempt.plan.sequence.size()) continue;
        const int c = graph->contour[static_cast<std::size_t>(attempt.tour[1 + 2 * u.task])];
        strike(c, [&] {
          return "cannot be processed at its speed: " + u.reason + " (the smoothed paths of " +
                 (strikes[static_cast<std::size_t>(c)] >= kFailureStrikes
                      ? std::to_string(kFailureStrikes) + " of its entry/exit pairs failed)"
                      : std::to_string(strikes[static_cast<std::size_t>(c)]) + " of its entry/exit pairs failed " +
                            rounds_out + ")");
        });
      }
      for (const auto& [pair, why] : failures.pairs) {
        const int c = graph->contour[static_cast<std::size_t>(pair.first)];
        strike(c, [&] {
          return strikes[static_cast<std::size_t>(c)] >= kFailureStrikes
                     ? "its trajectories failed the checks in " + std::to_string(kFailureStrikes) +
                           " rounds of verification (each round without the pairs that failed), the last: " + why
                     : "its trajectories still failed the checks " + rounds_out + ", the last: " + why;
        });
      }
      if (last) extra_round = true;
      if (!struck.empty()) {
        if (without_contours(p, control, struck, *conn, planned, graph, r) == Rebuilt::kStop) return r;
        restart();
        continue;
      }
      // A contour whose trajectory a filter rejected is rebuilt with every filter (once): every pair that
      // passes through the failing stretch goes at once, not one pair per round.
      std::vector<char> redo(p.input.size(), 0);
      for (const int c : failures.filtered_contours)
        if (!r.contours[static_cast<std::size_t>(c)].checked_while_processing) redo[static_cast<std::size_t>(c)] = 1;
      if (std::find(redo.begin(), redo.end(), 1) != redo.end()) {
        if (!own) {
          own = std::make_shared<ConnectivitySet<System>>(p.connectivity);
          conn = own.get();
        }
        const Rebuilt what = rebuild_failing(p, control, redo, *own, planned, graph, failures, r);
        if (what == Rebuilt::kStop) return r;
        if (what == Rebuilt::kResolve) {  // a new E-GTSP: a new start
          restart();
          continue;
        }
      }
      graph = without_failures(*graph, failures, r.verification.pairs_removed);
      so.warm_start = sol.tour;
      // Later rounds: the hard deadline only — unless the search steps' deadline has passed already (then the
      // run is finishing: each round repairs the last tour with the smallest population, or the descent and
      // one kick, not a search that would take the time kept for decoding and verifying).
      const bool finishing = search.deadline() && Clock::now() >= *search.deadline();
      so.stop = finishing ? search : control.stop;
      if (finishing) {
        so.population_size = 2;  // the smallest population: the warm start and one more
        search_limits.kicks = 1;  // the descent from the last tour and one kick
      }
    }
  }

  // The search's options for `g` (over `planned` of `p`) from step 1's order, stopped by `stop`, with the run's
  // progress.
  gtsp::SolverOptions start_options(const PreparedType& p, const Graph& g, const std::vector<int>& planned,
                                    const StopCondition& stop, const PlanControl& control) const {
    gtsp::SolverOptions so = config_solver_options(options_, g, stop);
    so.warm_start = ordered_warm_start(g, planned, p.entry_points.order, p.input.size());
    so.progress = solve_progress(control);
    return so;
  }

  // The solver's progress as the run's (nothing without a callback).
  // A progress callback for a build counted in jobs: "`what` done/total" at `step`.
  auto counter(const PlanControl& control, Step step, std::string what) const {
    return [this, &control, step, what = std::move(what)](std::size_t done, std::size_t total) {
      progress(control, step, done, total, what + " " + std::to_string(done) + "/" + std::to_string(total));
    };
  }

  std::function<bool(const gtsp::Progress&)> solve_progress(const PlanControl& control) const {
    if (!control.progress) return {};
    return [this, &control](const gtsp::Progress& g) {
      const std::string detail = "best " + std::to_string(g.best_cost);
      progress(control, Step::kSolve, static_cast<std::size_t>(g.iteration), 0, detail);
      return true;
    };
  }

  // Steps 4b and 4c: `next`'s E-GTSP, identity and bound built, then searched from `warm(graph)`, a tour of it
  // to start from. `next.graph` stays null (and the solution empty) when the hard stop cut the build.
  template <class Warm>
  gtsp::Solution search_again(PreparedType& next, const PlanControl& control, const StopCondition& search,
                              Warm&& warm) const {
    build_graph(next, control, search);
    if (!next.graph) return {};
    gtsp::SolverOptions again = config_solver_options(options_, *next.graph, search);
    again.warm_start = warm(*next.graph);
    again.progress = solve_progress(control);
    return solve_sequence(next.graph, options_.sequencer, again, options_.contour_search, options_.threads);
  }

  // Step 4b (PlanOptions::entry_choice; sequencing/entry_choice.hpp): from `best`, a solution of `given`'s
  // E-GTSP, per round every closed contour of the tour whose moves cost something is tried at `alternatives`
  // other entry points — per alternative the contours processed from there, configurations sampled there
  // (and the neighbours' robot poses held), their connectivity built with the filters they were built with
  // (probed as in step 3b) — beside its present point with the held poses added. Joint (the default): every
  // variant of every contour in one E-GTSP, searched from the tour's order, each contour planned at the
  // variant its tour takes (joint_choice). Greedy: per contour the variant whose best pair is cheapest between
  // its neighbours in the tour wins, where it beats the present sets; the winners are taken greedily by gain,
  // no two neighbours in the tour (each gain is measured against the other's configurations, so together they
  // would not add up), which makes the tour's order, with the neighbours' configurations kept, cheaper by
  // their gains; then the E-GTSP, its bound and the search from the tour's order. A round whose search does
  // not lower the cost ends the rounds, and its instance is dropped. `chosen` gets the instance of the last kept round (none kept: empty), `best` the last kept
  // search's solution; `r` gets the times and r.entry_choice. False when the run ends (`r` says why).
  bool choose_entries(const PreparedType& given, const PlanControl& control, const StopCondition& search,
                      PlanResult& r, std::optional<PreparedType>& chosen, gtsp::Solution& best) const {
    EntryChoiceSummary& summary = r.entry_choice;
    const EntryChoiceOptions& eo = options_.entry_choice;
    const auto rounds_start = Clock::now();
    summary.before = summary.after = best.cost;
    const std::size_t m = given.input.size();
    const PreparedType* cur = &given;
    auto any = [](const std::vector<char>& mask) { return std::find(mask.begin(), mask.end(), 1) != mask.end(); };
    for (std::size_t round = 0; round < eo.rounds; ++round) {
      if (search.check() != Interruption::kNone || !(best.cost < cur->graph->penalty)) break;
      const TourNeighbours<Config> nb = tour_neighbours(*cur->graph, best.tour, m);
      // The contours tried, and what their present sets give between their neighbours.
      std::vector<char> tried(m, 0);
      std::vector<double> now(m, std::numeric_limits<double>::infinity());
      for (const int ci : cur->planned) {
        const auto c = static_cast<std::size_t>(ci);
        if (!cur->input[c].closed() || nb.position[c] < 0 || !(nb.cost[c] > 0)) continue;
        const auto& f = cur->connectivity.forward[c];
        if (!f) continue;
        tried[c] = 1;
        now[c] = local_cost(cur->graph->metric, std::span<const Config>(cur->configurations.a[c]),
                            std::span<const Config>(cur->configurations.b[c]),
                            [&](std::size_t e, std::size_t x) { return f->matrix().reachable(e, x); }, nb.before[c],
                            nb.after[c]);
      }
      if (!any(tried)) break;
      ++summary.rounds;
      summary.tried += static_cast<std::size_t>(std::count(tried.begin(), tried.end(), 1));
      std::vector<EntryVariant> win(m);                // greedy: per contour the best variant so far
      std::vector<std::vector<EntryVariant>> blocks(m);  // joint: per contour every variant built
      // Joint, shared pieces: the alternatives sampled first, then connected together (connect_pieces).
      const bool pieces = eo.joint && eo.share_pieces && eo.alternatives >= 2;
      std::vector<Variant> alts(pieces ? eo.alternatives + 1 : 0);
      std::vector<std::vector<double>> alt_sigma(alts.size());
      std::vector<std::vector<char>> alt_plain(alts.size()), alt_checked(alts.size());
      for (std::size_t v = 0; v <= eo.alternatives; ++v) {
        auto t0 = Clock::now();
        Variant var{cur->processed, {}, {}};
        std::vector<double> sigma(m, 0.0);
        if (v == 0) {  // the present entry points and sets
          var.configs = cur->configurations;
          for (std::size_t c = 0; c < m; ++c) sigma[c] = cur->entry_points.sigma[c];
        } else {  // the contours tried processed from an alternative, sampled there
          for (std::size_t c = 0; c < m; ++c) {
            if (!tried[c]) continue;
            sigma[c] = alternative_sigma(cur->entry_points.sigma[c], round, eo.alternatives, v - 1);
            process_from(var, cur->input, c, sigma[c]);
          }
          PlanOptions so = options_;
          so.seed = Rng::split(Rng::split(options_.seed, 9), round * (eo.alternatives + 1) + v);
          if (!guarded(r, Step::kConfigurations, [&] {
                var.configs = sample_configurations<Policy>(*system_, filters_, cur->input, var.processed, so, reference_,
                                                            search, {}, tried);
              }))
            return false;
          r.times.at(Step::kConfigurations) += seconds_since(t0);
          t0 = Clock::now();
        }
        if (search.check() != Interruption::kNone) break;
        // The neighbours' robot poses held at the entry point: for entering and for leaving.
        std::vector<char> plain(m, 0), checked(m, 0);
        for (std::size_t c = 0; c < m; ++c) {
          if (!tried[c] || !var.configs.finished[c] || var.configs.a[c].empty() || var.configs.b[c].empty()) continue;
          std::vector<Config> robots;
          if (nb.before[c]) robots.push_back(*nb.before[c]);
          if (nb.after[c]) robots.push_back(*nb.after[c]);
          std::vector<Config> held;
          if (!guarded(r, Step::kSolve, [&] {
                held = held_configurations(*system_, filters_, var.processed.forward[c], std::span<const Config>(robots));
              }))
            return false;
          var.configs.a[c].insert(var.configs.a[c].end(), held.begin(), held.end());
          var.configs.b[c].insert(var.configs.b[c].end(), held.begin(), held.end());
          (cur->contours[c].checked_while_processing ? checked : plain)[c] = 1;
        }
        if (pieces && v > 0) {
          r.times.at(Step::kConnectivity) += seconds_since(t0);  // the held poses; the pieces are timed below
          alts[v] = std::move(var);
          alt_sigma[v] = std::move(sigma);
          alt_plain[v] = std::move(plain);
          alt_checked[v] = std::move(checked);
          continue;
        }
        const auto counted = counter(control, Step::kSolve, "entry points: connectivity");
        if (!guarded(r, Step::kConnectivity,
                     [&] { connect_variant(cur->input, var, plain, checked, v > 0, search, counted); }))
          return false;
        r.times.at(Step::kConnectivity) += seconds_since(t0);
        if (search.check() != Interruption::kNone) break;
        // The variant's best pair per contour, between its neighbours.
        for (std::size_t c = 0; c < m; ++c) {
          if (!connected(var, c, plain[c] || checked[c])) continue;
          if (eo.joint) {
            blocks[c].push_back(take_variant(var, c, sigma[c], checked[c] != 0, v == 0));
            continue;
          }
          const auto& f = *var.conn.forward[c];
          double cost = 0;
          if (!guarded(r, Step::kSolve, [&] {
                cost = local_cost(cur->graph->metric, std::span<const Config>(var.configs.a[c]),
                                  std::span<const Config>(var.configs.b[c]),
                                  [&](std::size_t e, std::size_t x) { return f.matrix().reachable(e, x); },
                                  nb.before[c], nb.after[c]);
              }))
            return false;
          if (!(cost < win[c].cost)) continue;
          win[c] = take_variant(var, c, sigma[c], checked[c] != 0, v == 0);
          win[c].cost = cost;
        }
      }
      if (search.check() != Interruption::kNone) break;
      if (pieces) {
        const auto t0 = Clock::now();
        const auto counted = counter(control, Step::kSolve, "entry points: pieces");
        if (!guarded(r, Step::kConnectivity, [&] {
              summary.pieces += connect_pieces(cur->input, alts, alt_sigma, alt_plain, alt_checked, round, search, counted);
            }))
          return false;
        r.times.at(Step::kConnectivity) += seconds_since(t0);
        if (search.check() != Interruption::kNone) break;
        for (std::size_t v = 1; v < alts.size(); ++v)
          for (std::size_t c = 0; c < m; ++c)
            if (connected(alts[v], c, alt_plain[v][c] || alt_checked[v][c]))
              blocks[c].push_back(take_variant(alts[v], c, alt_sigma[v][c], alt_checked[v][c] != 0, false));
      }
      PreparedType next = *cur;
      std::size_t moved = 0;
      gtsp::Solution sol;
      const std::vector<std::size_t> order(nb.order.begin(), nb.order.end());
      if (eo.joint) {
        // Every variant of every contour tried in one E-GTSP, searched from the tour's order.
        for (std::size_t c = 0; c < m; ++c)
          if (!blocks[c].empty() && !blocks[c].front().present)  // the present sets failed to connect again
            blocks[c].insert(blocks[c].begin(), present_variant(*cur, c));
        if (!joint_choice(*cur, blocks, order, best.cost, control, search, r, next, sol, moved)) return false;
        summary.candidates = 0;
        for (const auto& bl : blocks) summary.candidates += bl.size();
      } else {
        // The winners that gain, greedily by gain, no two neighbours in the tour.
        std::vector<std::size_t> gainers;
        for (std::size_t c = 0; c < m; ++c)
          if (tried[c] && win[c].cost < now[c] * (1 - 1e-9)) gainers.push_back(c);
        std::stable_sort(gainers.begin(), gainers.end(), [&](std::size_t x, std::size_t y) {
          return now[x] - win[x].cost > now[y] - win[y].cost;
        });
        std::vector<char> taken(m, 0);
        auto neighbour_taken = [&](std::size_t c) {
          const int at = nb.position[c];
          for (const int d : {at - 1, at + 1})
            if (d >= 0 && d < static_cast<int>(nb.order.size()) &&
                taken[static_cast<std::size_t>(nb.order[static_cast<std::size_t>(d)])])
              return true;
          return false;
        };
        for (const std::size_t c : gainers) {
          if (neighbour_taken(c)) continue;
          taken[c] = 1;
          if (commit_variant(next, c, std::move(win[c]))) ++moved;
        }
        if (!any(taken)) break;

        // Its E-GTSP, bound and search from the tour's order.
        const auto t0 = Clock::now();
        if (!guarded(r, Step::kSolve, [&] {
              sol = search_again(next, control, search,
                                 [&](const Graph& g) { return ordered_warm_start(g, next.planned, order, m); });
            }))
          return false;
        r.times.at(Step::kSolve) += seconds_since(t0);
      }
      if (!next.graph || !(sol.cost < best.cost * (1 - 1e-9))) break;
      best = std::move(sol);
      summary.after = best.cost;
      ++summary.kept;
      summary.moved += moved;
      chosen = std::move(next);
      cur = &*chosen;
    }
    summary.seconds = seconds_since(rounds_start);
    return true;
  }

  // What one variant of the contours (step 4b's alternative, the pool's other entry points) gives.
  struct Variant {
    ProcessedContours processed;
    ConfigurationSets<Config> configs;
    ConnectivitySet<System> conn;
  };

  // Whether contour c, `marked` for a build in `var`, was built to the end with some reachable pair.
  static bool connected(const Variant& var, std::size_t c, bool marked) {
    return marked && var.conn.finished[c] && var.conn.reasons[c].empty() && var.conn.forward[c];
  }

  // `var`'s connectivity for the contours marked in `plain` (the ladder's filters; with `probe`, as step 3b,
  // a contour whose trajectories fail the plan's checks is built again with every filter and marked in
  // `checked`) and in `checked` (every filter).
  template <class Counted>
  void connect_variant(const std::vector<geometry::Contour>& input, Variant& var, const std::vector<char>& plain,
                       std::vector<char>& checked, bool probe, const StopCondition& search, Counted&& counted) const {
    const std::size_t m = input.size();
    auto any = [](const std::vector<char>& mask) { return std::find(mask.begin(), mask.end(), 1) != mask.end(); };
    var.conn.forward.resize(m);
    var.conn.backward.resize(m);
    var.conn.reasons.assign(m, {});
    var.conn.finished.assign(m, 0);
    if (any(plain)) {
      connect_again(*builder_, input, var.processed, var.configs, var.conn, plain, search, counted);
      std::vector<char> redo(m, 0);
      if (probe && options_.probe_pairs > 0)
        for (std::size_t c = 0; c < m; ++c)
          if (plain[c] && var.conn.finished[c] && !probe_trajectories(var.conn, c, filters_, options_.probe_pairs).empty())
            redo[c] = 1;
      if (any(redo)) connect_again(*checked_builder_, input, var.processed, var.configs, var.conn, redo, search);
      for (std::size_t c = 0; c < m; ++c)
        if (redo[c]) checked[c] = 1;
    }
    if (any(checked)) {
      std::vector<char> rest = checked;
      for (std::size_t c = 0; c < m; ++c)
        if (plain[c]) rest[c] = 0;  // built above already
      if (any(rest)) connect_again(*checked_builder_, input, var.processed, var.configs, var.conn, rest, search);
    }
  }

  // Step 4b's alternatives v >= 1 of `alts` connected together (EntryChoiceOptions::share_pieces): a contour
  // marked (plain[v] or checked[v], the builder as in connect_variant) at two or more of them is cut at those
  // points into pieces in its sense (Contour::piece), each piece built once between the configurations at its
  // ends (a point's entry set, then its exit set), and each point's connectivity is the loop round the pieces
  // (ContourConnectivity::loops). As step 3b, a contour whose loops' trajectories fail the plan's checks is
  // built again with every filter and marked in `checked`. A contour marked at one alternative only gets a
  // ladder of its own there (connect_variant). Deterministic: a piece's seed is its contour's, the round's
  // and its first point's. Returns how many pieces were built (those built again with every filter counted
  // again).
  template <class Counted>
  std::size_t connect_pieces(const std::vector<geometry::Contour>& input, std::vector<Variant>& alts,
                      const std::vector<std::vector<double>>& sigma, std::vector<std::vector<char>>& plain,
                      std::vector<std::vector<char>>& checked, std::size_t round, const StopCondition& search,
                      Counted&& counted) const {
    const std::size_t m = input.size(), nv = alts.size();
    // Per contour its points (alternatives) in the contour's sense; one alone gets a ladder of its own.
    std::vector<std::vector<std::size_t>> at(m);
    std::vector<std::vector<char>> own_plain(nv, std::vector<char>(m, 0)), own_checked = own_plain;
    for (std::size_t c = 0; c < m; ++c) {
      std::vector<std::size_t> vs;
      for (std::size_t v = 1; v < nv; ++v)
        if (plain[v][c] || checked[v][c]) vs.push_back(v);
      std::stable_sort(vs.begin(), vs.end(), [&](std::size_t x, std::size_t y) { return sigma[x][c] < sigma[y][c]; });
      const double close = 10 * input[c].tolerance() / input[c].length();  // Contour::piece needs them apart
      for (const std::size_t v : vs)
        if (at[c].empty() || (sigma[v][c] - sigma[at[c].back()][c] > close &&
                              sigma[at[c].front()][c] + 1 - sigma[v][c] > close))
          at[c].push_back(v);
      const bool shared = at[c].size() >= 2;
      for (const std::size_t v : vs) {  // a point too close to another, or alone: a ladder of its own
        if (shared && std::find(at[c].begin(), at[c].end(), v) != at[c].end()) continue;
        own_plain[v][c] = plain[v][c];
        own_checked[v][c] = checked[v][c];
        plain[v][c] = checked[v][c] = 0;
      }
      if (!shared) at[c].clear();
    }
    for (std::size_t v = 1; v < nv; ++v) {  // before the loops: connect_variant starts the set afresh
      connect_variant(input, alts[v], own_plain[v], own_checked[v], true, search, counted);
      for (std::size_t c = 0; c < m; ++c) {
        plain[v][c] = plain[v][c] || own_plain[v][c];
        checked[v][c] = checked[v][c] || own_checked[v][c];
      }
    }
    // The pieces of the contours in `which`, built with `builder`, then their loops.
    std::size_t count = 0;
    auto build = [&](const auto& builder, const std::vector<char>& which) {
      std::vector<geometry::Contour> cut;  // the pieces, by job
      std::vector<std::vector<Config>> ends;  // per contour and point: its entry set, then its exit set
      std::vector<std::pair<std::size_t, std::size_t>> first;  // per contour built: (contour, its first job)
      for (std::size_t c = 0; c < m; ++c) {
        if (!which[c]) continue;
        first.emplace_back(c, cut.size());
        const std::size_t n = at[c].size();
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t v = at[c][i], w = at[c][(i + 1) % n];
          cut.push_back(input[c].piece(sigma[v][c], sigma[w][c]).resampled(options_.ladder.resolution, 0.0));
          std::vector<Config> e = alts[v].configs.a[c];
          e.insert(e.end(), alts[v].configs.b[c].begin(), alts[v].configs.b[c].end());
          ends.push_back(std::move(e));
        }
      }
      std::vector<connectivity::ConnectivityJob<Config>> jobs;
      for (const auto& [c, j0] : first) {
        const std::size_t n = at[c].size();
        for (std::size_t i = 0; i < n; ++i)
          jobs.emplace_back(cut[j0 + i], ends[j0 + i], ends[j0 + (i + 1) % n],
                            Rng::split(Rng::split(ladder_seed(options_.seed, c, false), 11),
                                       round * nv + at[c][i]));
      }
      if (jobs.empty()) return;
      count += jobs.size();
      auto built = connectivity::build_all(builder, std::span<const connectivity::ConnectivityJob<Config>>(jobs),
                                           options_.threads, counted, search);
      std::vector<char> mask(m, 0);
      for (const auto& [c, j0] : first) {
        const std::size_t n = at[c].size();
        std::vector<connectivity::ContourConnectivity<System>> parts;
        std::vector<connectivity::LoopPoint> points;
        for (std::size_t i = 0; i < n; ++i) {
          parts.push_back(std::move(built[j0 + i]));
          const std::size_t v = at[c][i];
          points.push_back({0, alts[v].configs.a[c].size(), alts[v].configs.a[c].size(), alts[v].configs.b[c].size()});
        }
        auto loops = connectivity::ContourConnectivity<System>::loops(std::move(parts), points);
        for (std::size_t i = 0; i < n; ++i) {
          ConnectivitySet<System>& conn = alts[at[c][i]].conn;
          const Interruption why = loops[i].report().interrupted;
          if (why != Interruption::kNone) {
            if (conn.interrupted == Interruption::kNone) conn.interrupted = why;
            conn.forward[c].reset();
            conn.finished[c] = 0;
            continue;
          }
          conn.finished[c] = 1;
          conn.reasons[c].clear();
          if (loops[i].matrix().finite_pairs() == 0)
            conn.reasons[c] = "no entry configuration reaches an exit configuration while processing: " +
                              loops[i].report().reason;
          conn.forward[c] = std::move(loops[i]);
        }
        mask[c] = 1;
      }
      for (std::size_t v = 1; v < nv; ++v) drop_too_fast(alts[v].conn, alts[v].configs, alts[v].processed, &mask);
    };
    std::vector<char> with_plain(m, 0), with_checked(m, 0);
    for (std::size_t c = 0; c < m; ++c) {
      if (at[c].empty()) continue;
      (checked[at[c].front()][c] ? with_checked : with_plain)[c] = 1;
    }
    auto any = [](const std::vector<char>& mask) { return std::find(mask.begin(), mask.end(), 1) != mask.end(); };
    if (any(with_plain)) {
      build(*builder_, with_plain);
      std::vector<char> redo(m, 0);
      if (options_.probe_pairs > 0)
        for (std::size_t c = 0; c < m; ++c)
          for (const std::size_t v : at[c])
            if (with_plain[c] && alts[v].conn.finished[c] &&
                !probe_trajectories(alts[v].conn, c, filters_, options_.probe_pairs).empty())
              redo[c] = 1;
      for (std::size_t c = 0; c < m; ++c)
        if (redo[c]) {
          with_checked[c] = 1;
          for (const std::size_t v : at[c]) checked[v][c] = 1;
        }
    }
    if (any(with_checked)) build(*checked_builder_, with_checked);
    return count;
  }

  // One variant of a closed contour in step 4b: where it is entered, the contour processed from there, its
  // configuration sets and connectivity; `cost` is what the greedy choice judged it by (its two moves in the
  // tour), `present` marks the contour's present point.
  struct EntryVariant {
    double cost = std::numeric_limits<double>::infinity();
    double sigma = 0;
    std::optional<geometry::Contour> path;
    std::vector<Config> a, b;
    std::optional<connectivity::ContourConnectivity<System>> forward;
    bool checked = false;
    bool present = false;
  };

  // The contours `p` planned, by id.
  static std::map<std::string, std::size_t> planned_index(const PreparedType& p) {
    std::map<std::string, std::size_t> index;
    for (const int c : p.planned) index.emplace(p.input[static_cast<std::size_t>(c)].id(), static_cast<std::size_t>(c));
    return index;
  }

  // Contour c of `p` as the variant of its present point (its sets and connectivity copied).
  static EntryVariant present_variant(const PreparedType& p, std::size_t c) {
    return {0,    p.entry_points.sigma[c],     p.processed.forward[c], p.configurations.a[c], p.configurations.b[c],
            p.connectivity.forward[c], p.contours[c].checked_while_processing, true};
  }

  // Contour c of `var`, entered at `sigma`, as a variant: its sets and connectivity moved out of `var`.
  static EntryVariant take_variant(Variant& var, std::size_t c, double sigma, bool checked, bool present) {
    return {0,       sigma, var.processed.forward[c], std::move(var.configs.a[c]), std::move(var.configs.b[c]),
            std::move(var.conn.forward[c]), checked, present};
  }

  // Contour c of `var` processed from `sigma` (a closed contour: both directions the same path).
  void process_from(Variant& var, const std::vector<geometry::Contour>& input, std::size_t c, double sigma) const {
    var.processed.forward[c] = input[c].rotated_start(sigma).resampled(options_.ladder.resolution, 0.0);
    var.processed.backward[c] = var.processed.forward[c];
  }

  // Contour c of `next` planned from variant `w`; true when that moves its entry point.
  static bool commit_variant(PreparedType& next, std::size_t c, EntryVariant&& w) {
    const bool moved = w.sigma != next.entry_points.sigma[c];
    next.entry_points.sigma[c] = w.sigma;
    next.contours[c].entry_sigma = w.sigma;
    next.processed.forward[c] = *w.path;
    next.processed.backward[c] = std::move(*w.path);
    next.configurations.a[c] = std::move(w.a);
    next.configurations.b[c] = std::move(w.b);
    next.connectivity.forward[c] = std::move(w.forward);
    next.connectivity.finished[c] = 1;
    next.connectivity.reasons[c].clear();
    if (w.checked) next.contours[c].checked_while_processing = true;
    summarise_connectivity(next, c);
    return moved;
  }

  // Step 4b's joint round (EntryChoiceOptions::joint): the variants in `blocks` (per contour; none: its present
  // sets) side by side in one E-GTSP — a contour's sets its variants' one after another, its reachability
  // block-diagonal, so that no pair mixes two entry points — searched from `order`. When its tour costs less than
  // `bar` (and the penalty: no forbidden pair), `next` (a copy of `cur`) gets per contour the variant the tour takes (`moved` counts those at another
  // point), its E-GTSP, identity and bound, and `sol` the same tour in that E-GTSP; otherwise next.graph stays
  // null. False when the run ends (`r` says why).
  bool joint_choice(const PreparedType& cur, std::vector<std::vector<EntryVariant>>& blocks,
                    std::span<const std::size_t> order, double bar, const PlanControl& control,
                    const StopCondition& search, PlanResult& r, PreparedType& next, gtsp::Solution& sol,
                    std::size_t& moved) const {
    const std::size_t m = cur.input.size();
    next.graph.reset();
    std::vector<std::vector<Config>> a = cur.configurations.a, b = cur.configurations.b;
    std::vector<std::vector<std::size_t>> start_a(m), start_b(m);  // where each variant's sets begin
    for (std::size_t c = 0; c < m; ++c) {
      if (blocks[c].empty()) continue;
      a[c].clear();
      b[c].clear();
      for (const EntryVariant& v : blocks[c]) {
        start_a[c].push_back(a[c].size());
        start_b[c].push_back(b[c].size());
        a[c].insert(a[c].end(), v.a.begin(), v.a.end());
        b[c].insert(b[c].end(), v.b.begin(), v.b.end());
      }
    }
    auto reach = [&](std::size_t c) {
      if (blocks[c].empty()) {
        const auto& bw = cur.connectivity.backward[c];
        return std::pair<ReachBits, ReachBits>{reach_bits(cur.connectivity.forward[c]->matrix()),
                                               cur.input[c].closed() || !bw ? ReachBits{} : reach_bits(bw->matrix())};
      }
      std::vector<ReachBits> each;
      for (const EntryVariant& v : blocks[c]) each.push_back(reach_bits(v.forward->matrix()));
      ReachBits rb = block_diagonal(each);
      return std::pair<ReachBits, ReachBits>{std::move(rb), ReachBits{}};
    };
    const auto t0 = Clock::now();
    std::shared_ptr<const Graph> joint;
    if (!guarded(r, Step::kSolve, [&] {
          joint = build_config_graph_from<GraphMetric>(metric_, std::span<const geometry::Contour>(cur.input),
                                                       std::span<const int>(cur.planned), a, b, reach,
                                                       options_.threads, control.stop);
          if (!joint) return;
          gtsp::SolverOptions so = config_solver_options(options_, *joint, search);
          so.warm_start = ordered_warm_start(*joint, cur.planned, order, m);
          so.progress = solve_progress(control);
          sol = solve_sequence(joint, options_.sequencer, so, options_.contour_search, options_.threads);
        }))
      return false;
    // A tour at the penalty uses a forbidden pair (its exit need not lie in its entry's block): not taken.
    if (!joint || !(sol.cost < std::min(bar * (1 - 1e-9), joint->penalty))) {
      r.times.at(Step::kSolve) += seconds_since(t0);
      return true;
    }

    // Per contour the variant its tour takes: the block of its entry configuration.
    std::vector<std::size_t> taken(m, 0);
    for (const int v : sol.tour) {
      const auto s = static_cast<std::size_t>(v);
      const int ci = joint->contour[s];
      if (ci < 0 || joint->role[s] != NodeRole::kEntry || blocks[static_cast<std::size_t>(ci)].empty()) continue;
      const auto& st = start_a[static_cast<std::size_t>(ci)];
      const auto at = std::upper_bound(st.begin(), st.end(), static_cast<std::size_t>(joint->local[s]));
      taken[static_cast<std::size_t>(ci)] = static_cast<std::size_t>(at - st.begin()) - 1;
    }
    for (std::size_t c = 0; c < m; ++c)
      if (!blocks[c].empty() && commit_variant(next, c, std::move(blocks[c][taken[c]]))) ++moved;
    // Its E-GTSP, identity and bound; the tour in it: a node's index in its set less where its variant began,
    // its cost checked. Timed with the search.
    const bool ok = guarded(r, Step::kSolve, [&] {
      build_graph(next, control, search);
      if (!next.graph) return;
      sol.tour = same_nodes(*joint, *next.graph, sol.tour, [&](const Graph& g, std::size_t s) {
        const auto c = static_cast<std::size_t>(g.contour[s]);
        if (g.contour[s] < 0 || blocks[c].empty()) return g.local[s];
        const auto& st = g.end[s] == End::kA ? start_a[c] : start_b[c];
        return g.local[s] - static_cast<int>(st[taken[c]]);
      });
      const double cost = sol.tour.empty() ? std::numeric_limits<double>::infinity()
                                           : gtsp::tour_cost(make_instance(next.graph), sol.tour);
      if (!(std::abs(cost - sol.cost) <= 1e-9 * std::max(1.0, sol.cost)))
        throw Error("step 4b's joint tour did not carry over to the entry points it chose (a defect)");
      sol.cost = cost;
    });
    r.times.at(Step::kSolve) += seconds_since(t0);
    return ok;
  }

  // Step 4c (PlanOptions::refinement): from `best`, a solution of `given`'s E-GTSP, per round refines the tour's
  // configurations (refine_moves), adds them to the configuration sets, builds the connectivity of the
  // contours that got some again (with the filters they were built with) and the E-GTSP and its bound, and
  // searches it from the last tour; a round whose search does not lower the cost ends the rounds, and its
  // instance is dropped. `refined` gets the instance of the last kept round (none kept: empty), `best` the
  // last kept search's solution (of `refined`, or of `given`); `r` gets its times and r.refinement. False
  // when the run ends (`r` says why).
  bool refine_rounds(const PreparedType& given, const PlanControl& control, const StopCondition& search,
                     PlanResult& r, std::optional<PreparedType>& refined, gtsp::Solution& best) const {
    RefinementSummary& summary = r.refinement;
    const auto rounds_start = Clock::now();
    auto t0 = rounds_start;
    summary.before = summary.after = best.cost;
    const std::size_t m = given.input.size();
    const PreparedType* cur = &given;
    for (std::size_t round = 0; round < options_.refinement.rounds; ++round) {
      if (search.check() != Interruption::kNone || !(best.cost < cur->graph->penalty)) break;
      t0 = Clock::now();
      RefinedMoves<Config> more;
      if (!guarded(r, Step::kSolve, [&] {
            more = refine_moves(*system_, filters_, cur->input, cur->processed, *cur->graph, best.tour,
                                options_.refinement, options_.threads, search);
          }))
        return false;
      ++summary.rounds;
      summary.moves = more.moves;
      summary.shortened = more.shortened;
      summary.refined_cost = more.after;
      r.times.at(Step::kSolve) += seconds_since(t0);
      if (more.added() == 0 || search.check() != Interruption::kNone) break;

      // The configurations added, the contours that got some connected again.
      t0 = Clock::now();
      PreparedType next = *cur;
      std::vector<char> extended(m, 0);
      for (const int ci : next.planned) {
        const auto c = static_cast<std::size_t>(ci);
        if (more.a[c].empty() && more.b[c].empty()) continue;
        auto& a = next.configurations.a[c];
        auto& b = next.configurations.b[c];
        a.insert(a.end(), more.a[c].begin(), more.a[c].end());
        b.insert(b.end(), more.b[c].begin(), more.b[c].end());
        extended[c] = 1;
      }
      // Within step 4 (a callback sees the steps in order): the ladders built again, counted.
      const auto counted = counter(control, Step::kSolve, "refinement: connectivity");
      if (!guarded(r, Step::kConnectivity, [&] { connect_extended(next, *cur, extended, search, counted); }))
        return false;
      r.times.at(Step::kConnectivity) += seconds_since(t0);
      if (search.check() != Interruption::kNone) break;

      // Its E-GTSP, bound and search from the last tour.
      t0 = Clock::now();
      gtsp::Solution sol;
      if (!guarded(r, Step::kSolve, [&] {
            sol = search_again(next, control, search,
                               [&](const Graph& g) { return same_nodes(*cur->graph, g, best.tour); });
          }))
        return false;
      r.times.at(Step::kSolve) += seconds_since(t0);
      if (!next.graph || !(sol.cost < best.cost * (1 - 1e-9))) break;
      best = std::move(sol);
      summary.after = best.cost;
      ++summary.kept;
      summary.configurations += more.added();
      refined = std::move(next);
      cur = &*refined;
    }
    summary.seconds = seconds_since(rounds_start);
    return true;
  }

  // The E-GTSP `g` without the pairs of the contours whose failing pairs (in `failures` or `unsmoothed`, of
  // `tour`) use a configuration that step 4c added to `given`'s sets: all the pairs of such a contour that
  // use a refined configuration go (counted in `removed`); those failures are taken out of `failures` and
  // `unsmoothed`, the others stay.
  static std::shared_ptr<const Graph> without_refined(const PreparedType& given, std::shared_ptr<const Graph> graph,
                                                      std::span<const int> tour, Failures& failures,
                                                      UnsmoothedTasks& unsmoothed, std::size_t& removed) {
    const Graph& g = *graph;
    auto sampled = [&](int v) {
      const auto s = static_cast<std::size_t>(v);
      const auto c = static_cast<std::size_t>(g.contour[s]);
      const auto& set = g.end[s] == End::kA ? given.configurations.a[c] : given.configurations.b[c];
      return static_cast<std::size_t>(g.local[s]) < set.size();
    };
    std::vector<char> drop(g.open.size(), 0);
    auto refined_pair = [&](int e, int x) {
      if (sampled(e) && sampled(x)) return false;
      drop[static_cast<std::size_t>(g.contour[static_cast<std::size_t>(e)])] = 1;
      return true;
    };
    std::erase_if(failures.pairs, [&](const auto& f) { return refined_pair(f.first.first, f.first.second); });
    std::erase_if(unsmoothed, [&](const Unsmoothed& u) {
      const std::size_t k = 1 + 2 * u.task;
      return k + 1 < tour.size() && refined_pair(tour[k], tour[k + 1]);
    });
    if (std::none_of(drop.begin(), drop.end(), [](char d) { return d != 0; })) return graph;
    auto copy = std::make_shared<Graph>(g);
    for (std::size_t c = 0; c < drop.size(); ++c) {
      if (!drop[c]) continue;
      const std::size_t na = given.configurations.a[c].size(), nb = given.configurations.b[c].size();
      auto clear = [&](ReachBits& rb, std::size_t entries, std::size_t exits) {
        for (std::size_t e = 0; e < rb.entries; ++e)
          for (std::size_t x = 0; x < rb.exits; ++x)
            if ((e >= entries || x >= exits) && rb.bits[e * rb.exits + x]) {
              rb.bits[e * rb.exits + x] = 0;
              ++removed;
            }
      };
      clear(copy->from_a[c], na, nb);
      if (copy->open[c]) clear(copy->from_b[c], nb, na);
    }
    return copy;
  }

  // `tour` of `from` as the same nodes of `to` (whose configuration sets extend those of `from`: a node is
  // known by its contour, role, end and index in its set).
  static std::vector<int> same_nodes(const Graph& from, const Graph& to, std::span<const int> tour) {
    return same_nodes(from, to, tour, [](const Graph& g, std::size_t s) { return g.local[s]; });
  }
  // The same, a node of `from` known by `local(from, node)` as its index in its set of `to`.
  template <class Local>
  static std::vector<int> same_nodes(const Graph& from, const Graph& to, std::span<const int> tour, Local&& local) {
    std::map<std::tuple<int, int, int, int>, int> index;
    auto key = [](const Graph& g, int v, int at) {
      const auto s = static_cast<std::size_t>(v);
      return std::tuple<int, int, int, int>{g.contour[s], static_cast<int>(g.role[s]), static_cast<int>(g.end[s]), at};
    };
    for (int v = 0; v < to.node_count(); ++v) index.emplace(key(to, v, to.local[static_cast<std::size_t>(v)]), v);
    std::vector<int> out;
    out.reserve(tour.size());
    for (const int v : tour) {
      const auto it = index.find(key(from, v, local(from, static_cast<std::size_t>(v))));
      if (it == index.end()) return {};  // not the same sets: no warm start
      out.push_back(it->second);
    }
    return out;
  }

  // Contour c's summary brought up to date with p's configurations and connectivity.
  static void summarise_connectivity(PreparedType& p, std::size_t c) {
    ContourSummary& s = p.contours[c];
    s.configs_a = p.configurations.a[c].size();
    s.configs_b = p.configurations.b[c].size();
    s.finite_pairs = s.pairs = 0;
    if (const auto& f = p.connectivity.forward[c]) {
      s.forward = f->report();
      s.finite_pairs += s.forward.finite_pairs;
      s.pairs += f->matrix().entries() * f->matrix().exits();
    }
    if (const auto& b = p.connectivity.backward[c]) {
      s.backward = b->report();
      s.finite_pairs += s.backward.finite_pairs;
      s.pairs += b->matrix().entries() * b->matrix().exits();
    }
  }

  // Cuts the decoded plan of `r` (its tour from the free node) before its first failure of `failures`: a
  // task whose pair fails goes with everything after it; a failing move keeps the task before it. The
  // contours cut off are not planned (skipped, unfinished), the tour cost and the metrics are the cut plan's.
  void cut_before_failure(PlanResult& r, const Graph& g, const Failures& failures, const char* stopped_by) const {
    const std::vector<int>& tour = r.tour;
    const std::size_t n = r.plan.sequence.size();
    const std::string* why = nullptr;  // the failure the plan is cut at
    auto pair_fails = [&](std::size_t k) {
      const std::pair<int, int> pair{tour[1 + 2 * k], tour[2 + 2 * k]};
      for (const auto& [p, reason] : failures.pairs)
        if (p == pair) return why = &reason, true;
      return false;
    };
    auto move_fails = [&](std::size_t k) {  // the move after task k
      const std::uint64_t code = Graph::move_code(tour[2 + 2 * k], tour[3 + 2 * k]);
      for (const auto& [m, reason] : failures.moves)
        if (m == code) return why = &reason, true;
      return false;
    };
    std::size_t keep = 0;
    for (; keep < n; ++keep) {
      if (pair_fails(keep)) break;
      if (keep + 1 < n && move_fails(keep)) {
        ++keep;
        break;
      }
    }
    for (std::size_t k = keep; k < n; ++k) {
      ContourSummary& s = r.contours[static_cast<std::size_t>(g.contour[static_cast<std::size_t>(tour[1 + 2 * k])])];
      s.skipped = s.unfinished = true;
      s.reason = std::string("not planned: ") + stopped_by + " before the plan passed its checks there (cut at " +
                 (why ? *why : failures.first()) + ")";
    }
    r.plan.sequence.resize(keep);
    r.plan.intertask.resize(keep > 0 ? keep - 1 : 0);
    r.tour.resize(1 + 2 * keep);
    double cost = 0;
    for (std::size_t i = 0; i < r.tour.size(); ++i) cost += g.cost(r.tour[i], r.tour[(i + 1) % r.tour.size()]);
    r.tour_cost = cost;
    fill_metrics(r.plan, *system_, options_.move_samples, metric_.name(), r.tour_cost);
    r.plan.skipped.clear();
    r.plan.complete = true;
    r.plan.incomplete_reason.clear();
    add_skipped(r.contours, r.plan);
    // The bound was of the whole instance: the cut plan covers less of it.
    r.bound = TourBound{};
    r.plan.metrics.objective_lower_bound = std::numeric_limits<double>::quiet_NaN();
  }

  // The lower bound on `g` (not computed when switched off). Under a deadline it may take a tenth of the
  // time left to `stop`'s (the plan does not need it): stopped in its pass it is not computed, stopped in
  // its ascent it is the best value by then.
  TourBound bound_of(const Graph& g, const StopCondition& stop) const {
    if (!options_.bound.enabled) return {};
    StopCondition own = stop;
    if (const auto& deadline = stop.deadline())
      own = stop.with_deadline(Clock::now() + (*deadline - Clock::now()) / 10);
    return tour_lower_bound(g, options_.bound, options_.threads, own);
  }

  // What became of the E-GTSP after contours were rebuilt with every filter.
  enum class Rebuilt {
    kPatched,  // every rebuilt contour kept some pairs: `graph` is a copy with their new bits
    kResolve,  // some lost every pair (or were cut short): `graph` is a new E-GTSP without them
    kStop,     // the run ends: `r` says why (unreachable without skip_unreachable, an error, a stop)
  };

  // Rebuilds the contours marked in `redo` with every filter, in `own`, and brings the E-GTSP (`graph`,
  // over `planned`) and `failures` up to date with them (see Rebuilt).
  Rebuilt rebuild_failing(const PreparedType& p, const PlanControl& control, const std::vector<char>& redo,
                          ConnectivitySet<System>& own, std::vector<int>& planned, std::shared_ptr<const Graph>& graph,
                          Failures& failures, PlanResult& r) const {
    const auto t0 = Clock::now();
    const bool ok = guarded(r, Step::kConnectivity, [&] {
      rebuild_checked(p.input, p.processed, p.configurations, own, redo, control.stop, r.contours);
    });
    r.times.at(Step::kConnectivity) += seconds_since(t0);
    if (!ok) return Rebuilt::kStop;
    std::vector<int> gone;
    for (std::size_t c = 0; c < redo.size(); ++c) {
      if (!redo[c]) continue;
      ContourSummary& s = r.contours[c];
      if (!own.finished[c]) {
        // Stopped while rebuilding: the contour is not planned (the run reports the interruption).
        interrupted(r, control.stop.check(), Step::kConnectivity);
        s.unfinished = s.skipped = true;
        s.reason = "not planned: the run was stopped while its connectivity was rebuilt with every check";
        gone.push_back(static_cast<int>(c));
        continue;
      }
      if (own.reasons[c].empty()) continue;
      s.reason = own.reasons[c];
      if (!guarded(r, Step::kConnectivity, [&] { s.reason += where_cut(c, own, p.processed); })) return Rebuilt::kStop;
      gone.push_back(static_cast<int>(c));
    }
    if (gone.empty()) {
      // Their new bits in a copy of the E-GTSP; their old failing pairs are superseded.
      auto copy = std::make_shared<Graph>(*graph);
      for (std::size_t c = 0; c < redo.size(); ++c) {
        if (!redo[c]) continue;
        copy->from_a[c] = reach_bits(own.forward[c]->matrix());
        if (copy->open[c]) copy->from_b[c] = reach_bits(own.backward[c]->matrix());
      }
      std::erase_if(failures.pairs, [&](const auto& f) {
        return redo[static_cast<std::size_t>(copy->contour[static_cast<std::size_t>(f.first.first)])] != 0;
      });
      // Removed pairs only raise the optimum; a pair the rebuilt ladders found anew may lower it.
      const bool gained = gained_pairs(*graph, *copy);
      graph = std::move(copy);
      if (gained && !guarded(r, Step::kSolve, [&] { r.bound = bound_of(*graph, control.stop); })) return Rebuilt::kStop;
      return Rebuilt::kPatched;
    }
    return without_contours(p, control, gone, own, planned, graph, r);
  }

  // The contours `gone` (their summaries' reasons set; those still marked unfinished were stopped) left out:
  // skipped, or named as unreachable (the run stops) without skip_unreachable; the E-GTSP built again over
  // the rest of `planned` from `conn`.
  Rebuilt without_contours(const PreparedType& p, const PlanControl& control, const std::vector<int>& gone,
                           const ConnectivitySet<System>& conn, std::vector<int>& planned,
                           std::shared_ptr<const Graph>& graph, PlanResult& r) const {
    std::string unreachable;
    for (const int c : gone) {
      ContourSummary& s = r.contours[static_cast<std::size_t>(c)];
      if (!s.unfinished) unreachable_contour(s, options_.skip_unreachable, unreachable);
    }
    if (!unreachable.empty()) {
      r.status = PlanStatus::kUnreachable;
      r.message = unreachable;
      add_skipped(r.contours, r.plan);
      return Rebuilt::kStop;
    }
    // The E-GTSP again without them (its node numbers change: the failures found refer to the old one).
    std::erase_if(planned, [&](int c) { return std::find(gone.begin(), gone.end(), c) != gone.end(); });
    if (planned.empty()) {
      r.status = PlanStatus::kUnreachable;
      r.message = kNothingPlannable;
      add_skipped(r.contours, r.plan);
      return Rebuilt::kStop;
    }
    std::shared_ptr<const Graph> fresh;
    if (!guarded(r, Step::kSolve, [&] {
          fresh = build_config_graph(metric_, p.input, planned, p.configurations, conn, options_.threads, control.stop);
        }))
      return Rebuilt::kStop;
    if (!fresh) {
      interrupted(r, control.stop.check(), Step::kSolve);
      r.status = status_of(r.interrupted);
      r.message = std::string("stopped while the E-GTSP was built again (") + to_string(r.interrupted) + ")";
      return Rebuilt::kStop;
    }
    graph = std::move(fresh);
    record_graph(*graph, r.graph);
    r.identity = instance_identity(*graph, metric_.name());  // the tour's nodes are this instance's
    // Another instance (fewer contours): the bound of the first does not hold for it.
    if (!guarded(r, Step::kSolve, [&] { r.bound = bound_of(*graph, control.stop); })) return Rebuilt::kStop;
    return Rebuilt::kResolve;
  }

  // True when `after` (the same nodes) allows an entry → exit pair that `before` does not.
  static bool gained_pairs(const Graph& before, const Graph& after) {
    const std::vector<ReachBits>* sides[][2] = {{&before.from_a, &after.from_a}, {&before.from_b, &after.from_b}};
    for (const auto& side : sides)
      for (std::size_t c = 0; c < side[1]->size(); ++c) {
        if (c >= side[0]->size()) return true;
        const ReachBits &a = (*side[0])[c], &b = (*side[1])[c];
        for (std::size_t k = 0; k < b.bits.size(); ++k)
          if (b.bits[k] && (k >= a.bits.size() || !a.bits[k])) return true;
      }
    return false;
  }

  // The figures of an E-GTSP in a result (its metric's name aside).
  static void record_graph(const Graph& g, GraphSummary& out) {
    out.nodes = g.q.size();
    out.clusters = g.clusters.size();
    out.penalty = g.penalty;
    out.max_metric = g.max_metric;
  }

  // A contour that cannot be planned: skipped, or named in `unreachable` (the run's message).
  static void unreachable_contour(ContourSummary& s, bool skip, std::string& unreachable) {
    if (skip) {
      s.skipped = true;
      return;
    }
    if (!unreachable.empty()) unreachable += "; ";
    unreachable += "contour \"" + s.id + "\": " + s.reason;
  }

  // Rebuilds the connectivity of the contours marked in `redo` with every filter, in `conn`, and marks them
  // in `summaries`. The same ladder seeds: deterministic.
  void rebuild_checked(std::span<const geometry::Contour> input, const ProcessedContours& processed,
                       const ConfigurationSets<Config>& configs, ConnectivitySet<System>& conn,
                       const std::vector<char>& redo, const StopCondition& stop,
                       std::vector<ContourSummary>& summaries) const {
    if (std::none_of(redo.begin(), redo.end(), [](char r) { return r != 0; })) return;
    connect_again(*checked_builder_, input, processed, configs, conn, redo, stop);
    for (std::size_t c = 0; c < redo.size(); ++c)
      if (redo[c]) summaries[c].checked_while_processing = true;
  }

  // Builds the connectivity of the contours marked in `mask` again with `builder`, in `conn` (its first
  // interruption kept), then drop_too_fast on them. The same ladder seeds: deterministic.
  template <class Builder>
  void connect_again(const Builder& builder, std::span<const geometry::Contour> input, const ProcessedContours& processed,
                     const ConfigurationSets<Config>& configs, ConnectivitySet<System>& conn,
                     const std::vector<char>& mask, const StopCondition& stop,
                     const std::function<void(std::size_t, std::size_t)>& counted = {}) const {
    ConnectivitySet<System> fresh =
        build_connectivity(builder, input, processed, configs, options_.seed, options_.threads, stop, counted, mask);
    if (conn.interrupted == Interruption::kNone) conn.interrupted = fresh.interrupted;
    for (std::size_t c = 0; c < mask.size(); ++c) {
      if (!mask[c]) continue;
      conn.forward[c] = std::move(fresh.forward[c]);
      conn.backward[c] = std::move(fresh.backward[c]);
      conn.finished[c] = fresh.finished[c];
      conn.reasons[c] = std::move(fresh.reasons[c]);
    }
    drop_too_fast(conn, configs, processed, &mask);
  }

  // The contours marked in `extended`, whose configuration sets in `next` extend those of `before`, connected
  // again with the builder each was built with (every filter for one rebuilt in step 3b); a contour whose new
  // connectivity was stopped or lost every pair gets `before`'s sets and connectivity back. Returns how many
  // did.
  std::size_t connect_extended(PreparedType& next, const PreparedType& before, const std::vector<char>& extended,
                               const StopCondition& stop,
                               const std::function<void(std::size_t, std::size_t)>& counted) const {
    const std::size_t m = extended.size();
    std::vector<char> plain(m, 0), checked(m, 0);
    for (std::size_t c = 0; c < m; ++c)
      if (extended[c]) (next.contours[c].checked_while_processing ? checked : plain)[c] = 1;
    auto any = [](const std::vector<char>& mask) { return std::find(mask.begin(), mask.end(), 1) != mask.end(); };
    if (any(plain))
      connect_again(*builder_, next.input, next.processed, next.configurations, next.connectivity, plain, stop, counted);
    if (any(checked))
      connect_again(*checked_builder_, next.input, next.processed, next.configurations, next.connectivity, checked,
                    stop, counted);
    std::size_t restored = 0;
    for (std::size_t c = 0; c < m; ++c) {
      if (!extended[c]) continue;
      if (next.connectivity.finished[c] && next.connectivity.reasons[c].empty()) {
        summarise_connectivity(next, c);
        continue;
      }
      ++restored;
      next.configurations.a[c] = before.configurations.a[c];
      next.configurations.b[c] = before.configurations.b[c];
      next.connectivity.forward[c] = before.connectivity.forward[c];
      next.connectivity.backward[c] = before.connectivity.backward[c];
      next.connectivity.finished[c] = before.connectivity.finished[c];
      next.connectivity.reasons[c] = before.connectivity.reasons[c];
    }
    return restored;
  }

  // `next`'s E-GTSP, identity and bound (the graph stays null when the hard stop cut its build).
  void build_graph(PreparedType& next, const PlanControl& control, const StopCondition& search) const {
    next.graph = build_config_graph(metric_, next.input, next.planned, next.configurations, next.connectivity,
                                    options_.threads, control.stop);
    if (!next.graph) return;
    next.identity = instance_identity(*next.graph, metric_.name());
    next.bound = bound_of(*next.graph, search);
  }

  // With acceleration limits: removes from `conn` (the contours marked in `only`, or all) the reachable pairs
  // whose robot joints cannot go from the entry to the exit configuration, rest to rest, in the contour's
  // processing time at kPairPaceShare of their accelerations (the smoothing, ContourConnectivity::smooth,
  // could not follow them). A contour that loses every pair gets the reason.
  void drop_too_fast(ConnectivitySet<System>& conn, const ConfigurationSets<Config>& configs,
                     const ProcessedContours& processed, const std::vector<char>* only) const {
    const auto& jl = system_->limits();
    if (!jl.has_acceleration()) return;
    constexpr int kRobot = System::kRobotDof;
    auto time = [&](const Config& x, const Config& y, int& joint) {
      return rest_to_rest_time<kRobot>(jl, x, y, kPairPaceShare, &joint);
    };
    for (std::size_t c = 0; c < conn.forward.size(); ++c) {
      if ((only && !(*only)[c]) || !conn.finished[c] || !conn.reasons[c].empty()) continue;
      const geometry::Contour& k = processed.forward[c];
      const double duration = k.length() / k.process().speed;
      std::size_t before = 0, dropped = 0;
      double least = std::numeric_limits<double>::infinity();
      int least_joint = 0;
      auto side = [&](std::optional<connectivity::ContourConnectivity<System>>& s, const std::vector<Config>& entries,
                      const std::vector<Config>& exits) {
        if (!s) return;
        before += s->matrix().finite_pairs();
        dropped += s->drop_pairs([&](std::size_t e, std::size_t x) {
          int joint = 0;
          const double t = time(entries[e], exits[x], joint);
          if (t < least) {
            least = t;
            least_joint = joint;
          }
          return t > duration;
        });
      };
      side(conn.forward[c], configs.a[c], configs.b[c]);
      if (!processed.forward[c].closed()) side(conn.backward[c], configs.b[c], configs.a[c]);
      if (before > 0 && dropped == before) {
        std::ostringstream s;
        s << std::setprecision(3) << "cannot be processed at its speed: it takes " << duration << " s, and none of its "
          << before << " reachable entry/exit pairs lets the robot go from the entry to the exit within its "
          << "acceleration limits in that time (the closest needs " << least << " s, limited by "
          << connectivity::detail::joint_name(static_cast<std::size_t>(least_joint), kRobot)
          << "; the processing trajectories are smoothed to " << kSmoothingMargin << " of the limits)";
        conn.reasons[c] = s.str();
      }
    }
  }

  // Where contour c's ladder was cut (the layer no entry reaches, or from which no exit is reachable), in mm
  // from where processing starts, and what the filters say of the configurations there.
  std::string where_cut(std::size_t c, const ConnectivitySet<System>& conn, const ProcessedContours& processed) const {
    const bool fwd_cut = conn.forward[c] && conn.forward[c]->report().cut_layer != connectivity::ContourReport::npos;
    const auto& side = fwd_cut ? conn.forward[c] : conn.backward[c];
    if (!side || side->report().cut_layer == connectivity::ContourReport::npos) return {};
    const std::vector<double> sigmas = side->layer_sigmas();
    const std::size_t layer = side->report().cut_layer;
    if (layer >= sigmas.size()) return {};
    const double sigma = sigmas[layer];
    const geometry::Contour& k = fwd_cut ? processed.forward[c] : processed.backward[c];
    const auto limits = sampling::RedundancyLimits::from(k.process(), system_->scanner().limits());
    const std::string what = explain_filters_at<Policy>(*system_, filters_, k.frame_at(sigma), limits,
                                                        Rng::split(ladder_seed(options_.seed, c, !fwd_cut), 7));
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << " — cut " << sigma * k.length() * 1e3
      << " mm along the contour from where processing starts" << (fwd_cut ? "" : " (reverse)");
    if (!what.empty()) o << "; the checks there: " << what;
    return o.str();
  }

  // What the filters say at the end of contour c that has no configuration.
  std::string at_end(std::size_t c, const PreparedType& p) const {
    const bool a = p.configurations.a[c].empty();
    const geometry::Contour& k = a || p.input[c].closed() ? p.processed.forward[c] : p.processed.backward[c];
    const auto limits = sampling::RedundancyLimits::from(k.process(), system_->scanner().limits());
    const std::string what = explain_filters_at<Policy>(*system_, filters_, k.frame(0), limits,
                                                        Rng::split(point_seed(options_.seed, c, a ? 0 : 1), 7));
    return what.empty() ? std::string() : "; the checks there: " + what;
  }

  // The run's typed figures as the plan file's solver record (the io boundary of the statistics).
  // Step 4b's figures in the plan file's solver record.
  static void record_entry_choice(PlanResult& r) {
    if (r.entry_choice.rounds == 0) return;
    auto& st = r.plan.solver.stats;
    st["entry_choice_rounds"] = static_cast<double>(r.entry_choice.rounds);
    st["entry_choice_rounds_kept"] = static_cast<double>(r.entry_choice.kept);
    st["entry_choice_moved"] = static_cast<double>(r.entry_choice.moved);
    if (r.entry_choice.candidates > 0) st["entry_choice_candidates"] = static_cast<double>(r.entry_choice.candidates);
    if (r.entry_choice.pieces > 0) st["entry_choice_pieces"] = static_cast<double>(r.entry_choice.pieces);
    st["entry_choice_before"] = r.entry_choice.before;
    st["entry_choice_after"] = r.entry_choice.after;
    if (r.entry_choice.undone) st["entry_choice_undone"] = 1;
  }

  static void record_run(PlanResult& r) {
    auto& st = r.plan.solver.stats;
    st["iterations"] = static_cast<double>(r.solver.iterations);
    st["local_searches"] = static_cast<double>(r.solver.local_searches);
    st["restarts"] = static_cast<double>(r.solver.restarts);
    st["time_total"] = r.solver.time_total;
    st["time_to_best"] = r.solver.time_to_best;
    st["gtsp_nodes"] = static_cast<double>(r.graph.nodes);
    st["gtsp_clusters"] = static_cast<double>(r.graph.clusters);
    st["penalty"] = r.graph.penalty;
    st["verification_rounds"] = static_cast<double>(r.verification.rounds);
    st["pairs_removed_by_verification"] = static_cast<double>(r.verification.pairs_removed);
    st["moves_forbidden_by_verification"] = static_cast<double>(r.verification.moves_forbidden);
    record_entry_choice(r);
    if (r.refinement.rounds > 0) {
      st["refinement_rounds"] = static_cast<double>(r.refinement.rounds);
      st["refinement_rounds_kept"] = static_cast<double>(r.refinement.kept);
      st["refinement_configurations"] = static_cast<double>(r.refinement.configurations);
      st["refinement_before"] = r.refinement.before;
      st["refinement_after"] = r.refinement.after;
    }
  }

  // The result of a verified (or imported) plan: the status says how the run ended.
  PlanResult finished(PlanResult r) const {
    record_run(r);
    if (r.status != PlanStatus::kOk) return r;
    if (r.interrupted != Interruption::kNone) {
      r.status = status_of(r.interrupted);
      r.message = stopped_message(r.interrupted) +
                  " during the " + to_string(*r.interrupted_in) + " step; the plan is the best checked one found by then" +
                  (r.plan.complete ? "" : ", without the contours not planned by then");
    }
    return r;
  }

  // Decodes `tour` of `g` into r (status kInfeasible for a tour that uses a forbidden transition), with the
  // trajectories of `conn`.

  // The tasks of `unsmoothed` as failing pairs of `failures`, so that their pairs are removed and the tour
  // solved again; the reason is the smoothing's (the cause of what the checks then find). A path that left
  // the limits within kSmoothingEndShare of the start (end) blames the entry (exit): every pair of the
  // contour's direction with that entry (exit) goes.
  static void add_unsmoothed(const io::PlanDescription& plan, std::span<const int> tour, const Graph& g,
                             const UnsmoothedTasks& unsmoothed, Failures& failures) {
    auto add = [&](std::pair<int, int> pair, const std::string& reason, bool replace) {
      const auto known =
          std::find_if(failures.pairs.begin(), failures.pairs.end(), [&](const auto& b) { return b.first == pair; });
      if (known == failures.pairs.end())
        failures.pairs.push_back({pair, reason});
      else if (replace)
        known->second = reason;
    };
    for (const sequencing::Unsmoothed& u : unsmoothed) {
      const std::size_t k = u.task;
      if (k >= plan.sequence.size()) continue;
      const int e = tour[1 + 2 * k], x = tour[2 + 2 * k];
      const std::string reason =
          "contour \"" + plan.sequence[k].contour + "\": cannot be processed at its speed: " + u.reason;
      add({e, x}, reason, true);
      const bool at_start = u.sigma <= kSmoothingEndShare, at_end = u.sigma >= 1 - kSmoothingEndShare;
      if (!at_start && !at_end) continue;
      const auto se = static_cast<std::size_t>(e);
      for (int v = 0; v < g.node_count(); ++v) {
        const auto sv = static_cast<std::size_t>(v);
        if (g.contour[sv] != g.contour[se]) continue;
        if (at_start && g.role[sv] == NodeRole::kExit && g.cost(e, v) == 0.0) add({e, v}, reason, false);
        if (at_end && g.role[sv] == NodeRole::kEntry && g.cost(v, x) == 0.0) add({v, x}, reason, false);
      }
    }
  }

  void decoded(const PreparedType& p, const ConnectivitySet<System>& conn, const std::shared_ptr<const Graph>& graph,
               std::span<const int> tour, const gtsp::SolverStats& stats, PlanResult& r, UnsmoothedTasks& unsmoothed) const {
    const Graph& g = *graph;
    r.solver = stats;
    r.tour = from_free_node(g, tour);
    r.tour_cost = gtsp::tour_cost(make_instance(graph), r.tour);
    if (r.tour_cost >= g.penalty) {
      r.status = PlanStatus::kInfeasible;
      const bool timed = stats.stop_reason == gtsp::StopReason::TimeLimit ||
                         gtsp::interruption_of(stats.stop_reason) != Interruption::kNone;
      r.message = "the best tour found uses a forbidden transition: " + forbidden_transition(g, p.input, r.tour) +
                  " (no entry/exit sequence of the contours was found that the connectivity allows" +
                  (timed ? std::string("; the solver was stopped (") + gtsp::to_string(stats.stop_reason) + ") after " +
                               std::to_string(stats.iterations) + " generations: a longer search may find one)"
                         : ")");
      return;
    }
    io::PlanDescription plan =
        decode_tour(*system_, g, r.tour, p.input, p.entry_points, conn, kMovePathStep, &unsmoothed);
    std::size_t inserted = 0;
    const double deviation = refine_trajectories(plan, r.tour, g, p.processed, *system_,
                                                 options_.interpolation_tolerance, inserted);
    fill_metrics(plan, *system_, options_.move_samples, metric_.name(), r.tour_cost);
    if (r.bound.computed() && std::isfinite(r.bound.value)) plan.metrics.objective_lower_bound = r.bound.value;
    plan.metrics.extra["max_interpolation_deviation"] = deviation;
    plan.metrics.extra["samples_inserted"] = static_cast<double>(inserted);
    plan.metrics.extra[kInterpolationToleranceKey] = options_.interpolation_tolerance;
    add_skipped(r.contours, plan);
    plan.solver = r.plan.solver;
    r.plan = std::move(plan);
  }

  static void add_skipped(const std::vector<ContourSummary>& contours, io::PlanDescription& plan) {
    for (const ContourSummary& s : contours) {
      if (!s.skipped) continue;
      plan.skipped.push_back({s.id, s.reason});
      if (s.unfinished) {
        plan.complete = false;
        if (plan.incomplete_reason.empty()) plan.incomplete_reason = s.reason;
      }
    }
  }

  PlanResult base_result(const PreparedType& p) const {
    PlanResult r;
    r.status = p.status;
    r.message = p.message;
    r.contours = p.contours;
    r.times = p.times;
    r.sampling = p.configurations.total;
    r.entry_points = p.entry_points;
    r.interrupted = p.interrupted;
    r.interrupted_in = p.interrupted_in;
    if (p.graph) record_graph(*p.graph, r.graph);
    r.graph.metric = metric_.name();
    r.bound = p.bound;
    r.identity = p.identity;
    r.plan.joints = kinematics::joint_info(*system_);
    r.plan.solver.name = to_string(options_.sequencer);
    r.plan.solver.seed = p.seed;
    return r;
  }

  PlanResult unplanned(const PreparedType& p) const {
    PlanResult r = base_result(p);
    add_skipped(p.contours, r.plan);
    for (const ContourSummary& s : p.contours)
      if (!s.skipped && !s.reason.empty()) r.plan.skipped.push_back({s.id, s.reason});
    return r;
  }

  const System* system_;
  PlanOptions options_;
  GraphMetric metric_;
  CheckFilters filters_;
  std::shared_ptr<const Builder> builder_;  // shared: results refer to nothing of it, copies are cheap
  std::shared_ptr<const CheckedBuilder> checked_builder_;
  Config reference_;
  PlanVerifier verifier_;
  MoveCheck move_check_;
};

}  // namespace laserseq::sequencing
