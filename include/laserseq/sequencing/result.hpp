#pragma once
/// @file
/// What the planning pipeline returns (docs/design.md, "The pipeline"): how a run ended, what it found out
/// per contour, per step and per solve, and the plan. Plain data, light to include (no template of the
/// pipeline), so that a facade's header can return it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "laserseq/connectivity/reachability.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/gtsp/solver_options.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/sampling/stats.hpp"
#include "laserseq/sequencing/options.hpp"

namespace laserseq::sequencing {

/// How a planning run ended.
enum class PlanStatus {
  kOk,           ///< a checked plan of every contour (less those skipped as unreachable on request)
  kUnreachable,  ///< a contour cannot be processed (no configuration at a point, or no entry/exit pair)
  kInfeasible,   ///< the best tour found uses a forbidden transition, or no plan passed the verification
  kCancelled,    ///< the cancellation token was triggered; `plan` is the best checked plan so far, if any
  kDeadline,     ///< the deadline passed; `plan` is the best checked plan found by then, if any
  kError,        ///< a user's callback, sampler, metric or filter threw, or an internal error: see `message`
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
    case PlanStatus::kCancelled:
      return "cancelled";
    case PlanStatus::kDeadline:
      return "deadline";
    case PlanStatus::kError:
      return "error";
  }
  return "unknown";
}

/// Step 1: the chosen entry points.
struct EntryPoints {
  std::vector<double> sigma;        ///< per contour: σ of the entry (closed), 0 (open: decided in step 4)
  std::vector<std::size_t> order;   ///< the contours in the order of the Cartesian tour
  double length = 0;                ///< length of that tour (stand-off points, no return), m
  gtsp::SolverStats stats;          ///< the solver's run
  std::size_t nodes = 0;            ///< nodes of the E-GTSP
};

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
  /// Why it is unreachable, or why it was not planned (the run was stopped before its steps finished);
  /// empty otherwise.
  std::string reason;
  /// The run was stopped before this contour's configurations or connectivity were complete.
  bool unfinished = false;
  /// Its connectivity was rebuilt with every filter at every motion check (a trajectory of the cheaper
  /// connectivity failed them: PlanOptions::probe_pairs).
  bool checked_while_processing = false;
};

/// Wall time per step, s.
struct StepTimes {
  std::array<double, kSteps.size()> seconds{};  ///< indexed by Step
  /// All steps.
  [[nodiscard]] double total() const noexcept { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }
  /// One step.
  [[nodiscard]] double operator[](Step s) const noexcept { return seconds[static_cast<std::size_t>(s)]; }
  /// One step, to add to.
  [[nodiscard]] double& at(Step s) noexcept { return seconds[static_cast<std::size_t>(s)]; }
};

/// The configuration E-GTSP of a run.
struct GraphSummary {
  std::size_t nodes = 0;          ///< nodes (the free node included)
  std::size_t clusters = 0;       ///< clusters
  double penalty = 0;             ///< the cost of a forbidden transition
  double max_metric = 0;          ///< the largest allowed exit → entry metric, or a bound of it
  std::string metric;             ///< the name of the reconfiguration metric (the objective)
};

/// A lower bound on the configuration E-GTSP (sequencing/bound.hpp): no feasible tour of the instance it
/// was computed for — the sampled configurations at the fixed entry points, the reachable pairs — costs
/// less than `value` (the metric summed over the intertask moves, the objective's unit). Not a bound on
/// the continuous problem (other entry points or configurations).
struct TourBound {
  double value = std::numeric_limits<double>::quiet_NaN();    ///< the bound; NaN when not computed
  double relaxed = std::numeric_limits<double>::quiet_NaN();  ///< the relaxation before the ascent (λ = 0)
  std::string method;           ///< how it was computed ("lagrangian contour pairs")
  std::size_t contours = 0;     ///< contours of the E-GTSP it bounds
  std::size_t iterations = 0;   ///< ascent iterations run
  std::size_t cuts = 0;         ///< subtour cuts priced in by the ascent
  std::size_t exact_pairs = 0;  ///< ordered contour pairs whose moves were evaluated exactly (the rest bounded)
  double seconds = 0;           ///< wall time of its computation
  /// True when computed.
  [[nodiscard]] bool computed() const noexcept { return !std::isnan(value); }
  /// (cost − value) / cost for a tour of that cost: the share by which the tour can at most exceed the
  /// optimum of the instance; NaN when not computed or the cost is not positive.
  [[nodiscard]] double gap(double cost) const noexcept {
    if (!computed() || !(cost > 0)) return std::numeric_limits<double>::quiet_NaN();
    return std::max(0.0, (cost - value) / cost);
  }
};

/// The verify → re-solve loop of a run.
struct VerificationSummary {
  std::size_t rounds = 0;           ///< solves (1 when the first plan passed)
  std::size_t pairs_removed = 0;    ///< entry/exit pairs whose trajectories failed, removed
  std::size_t moves_forbidden = 0;  ///< exit → entry moves that failed the move check, forbidden
};

/// Step 4b, the entry points chosen again (PlanOptions::entry_choice).
struct EntryChoiceSummary {
  std::size_t rounds = 0;    ///< rounds run (alternatives tried, the search again)
  std::size_t kept = 0;      ///< rounds whose search lowered the tour's cost (their instance is planned)
  std::size_t tried = 0;     ///< contours tried, summed over the rounds
  std::size_t moved = 0;     ///< contours whose entry point the kept rounds changed
  /// EntryChoiceOptions::joint: the variants (entry points with their sets) in the last joint E-GTSP built,
  /// summed over its contours; 0 otherwise.
  std::size_t candidates = 0;
  /// EntryChoiceOptions::share_pieces: the pieces built (contours cut at their alternative points), summed
  /// over the rounds; 0 otherwise.
  std::size_t pieces = 0;
  /// The run's plan left out a contour whose entry point the rounds moved (its trajectories failed the checks
  /// there), and the same run without step 4b planned more contours (or as many at a lower cost): that plan
  /// is the result, at step 1's entry points; the figures above are the rounds' all the same.
  bool undone = false;
  /// The tour's cost before the first round; NaN when no round ran.
  double before = std::numeric_limits<double>::quiet_NaN();
  /// The tour's cost after the last kept round's search; NaN when no round ran.
  double after = std::numeric_limits<double>::quiet_NaN();
  double seconds = 0;        ///< wall time of the rounds (the first search not included)
};

/// Step 4c, the refinement of the tour's configurations (PlanOptions::refinement).
struct RefinementSummary {
  std::size_t rounds = 0;          ///< rounds run (refine the tour's moves, connect, search again)
  std::size_t kept = 0;            ///< rounds whose search lowered the tour's cost (their instance is planned)
  std::size_t configurations = 0;  ///< configurations the kept rounds added
  std::size_t moves = 0;           ///< intertask moves refined in the last round
  std::size_t shortened = 0;       ///< of them, the moves a refined pair shortened
  /// The last round's tour with every move at its refined pair, connectable or not: what the round's search
  /// would reach if the ladders connected every refined configuration (NaN when no round ran).
  double refined_cost = std::numeric_limits<double>::quiet_NaN();
  /// The tour's cost before the first round; NaN when no round ran.
  double before = std::numeric_limits<double>::quiet_NaN();
  /// The tour's cost after the last kept round's search; NaN when no round ran.
  double after = std::numeric_limits<double>::quiet_NaN();
  double seconds = 0;              ///< wall time of the rounds (the first search not included)
};

/// One run of PlanOptions::runs.
struct RunSummary {
  std::uint64_t seed = 0;                 ///< its seed (run_seed)
  PlanStatus status = PlanStatus::kOk;    ///< how it ended
  std::size_t tasks = 0;                  ///< contours its plan processes (0: no plan)
  /// Its plan's objective (PlanResult::tour_cost); NaN without a plan.
  double cost = std::numeric_limits<double>::quiet_NaN();
  double seconds = 0;                     ///< its steps' wall time (StepTimes::total)
  /// The pool of the runs before it (PlanOptions::pool_runs: their plans' configurations added to the kept
  /// run's instance, searched again), not a run of its own seed; `seed` is the kept run's.
  bool pooled = false;
};

/// The pool of the runs (PlanOptions::pool_runs): what it added to the kept run's instance (its time and
/// plan are its RunSummary's, PlanResult::runs.back()).
struct PoolSummary {
  std::size_t configurations = 0;  ///< configurations of the runs' plans added to the kept run's sets
  /// Configurations of the runs' plans at another entry point of a closed contour than the kept run's (they
  /// hold there alone): each such point goes into the pooled E-GTSP beside the kept one (`points`).
  std::size_t other_points = 0;
  /// Those other entry points that were sampled and connected there (a point whose contour found no pair
  /// there is not counted), each beside the kept one in the pooled E-GTSP.
  std::size_t points = 0;
  /// Contours the pooled joint search chose one of them for (the pool's own step 4b and its verification
  /// may still change a contour's point).
  std::size_t moved = 0;
  std::size_t contours = 0;        ///< contours connected again (they got configurations)
  std::size_t kept_as_were = 0;    ///< of them, those whose new connectivity was stopped or lost every pair
};

/// The result of a planning run. Plain data.
struct PlanResult {
  PlanStatus status = PlanStatus::kOk;  ///< how it ended
  std::string message;                  ///< what went wrong (naming the contour, the step, the extension point), empty when ok
  /// The plan: complete and checked when ok; after a cancellation or a deadline the best checked plan found
  /// so far (`plan.complete` false when it leaves contours out), or no task at all. The cell reference is
  /// left to the caller (CellPlanning embeds the cell).
  io::PlanDescription plan;
  std::vector<ContourSummary> contours;  ///< per input contour
  StepTimes times;                       ///< wall time per step
  GraphSummary graph;                    ///< the E-GTSP
  /// The objective: the decoded tour's cost under the metric (Σ metric over the intertask moves).
  double tour_cost = 0;
  /// The E-GTSP tour (from the free node): a tour of the prepared E-GTSP (Prepared::graph), or, when step 4b
  /// or 4c kept a round (entry_choice.kept or refinement.kept > 0), of the instance it built (other entry
  /// points, configuration sets extended) — then `identity` names that instance, and the tour cannot be
  /// decoded with the prepared one.
  std::vector<int> tour;
  /// The identity of the E-GTSP `tour` belongs to (sequencing::instance_identity), empty when none was built.
  std::string identity;
  /// A lower bound on tour_cost's instance (every feasible tour costs at least its value): computed when the
  /// E-GTSP is built (PlanOptions::bound_iterations), again when verification left contours out.
  TourBound bound;
  gtsp::SolverStats solver;              ///< the solver's runs, summed over the verification rounds
  VerificationSummary verification;      ///< the verify → re-solve loop
  EntryChoiceSummary entry_choice;       ///< step 4b
  RefinementSummary refinement;          ///< step 4c
  /// PlanOptions::runs: every run, in order, when there were several (empty for one). The result is run
  /// `chosen_run`'s — its plan, tour, bound and summaries — with `times` summed over the runs.
  std::vector<RunSummary> runs;
  std::size_t chosen_run = 0;            ///< the run whose plan this is
  /// PlanOptions::pool_runs: what the pool added (zero when there was none), whether or not its plan was
  /// kept (then runs.back().pooled, and chosen_run names it).
  PoolSummary pool;
  sampling::SamplingStats sampling;      ///< step 2 in all
  EntryPoints entry_points;              ///< step 1
  Interruption interrupted = Interruption::kNone;  ///< what stopped the run early, if anything
  std::optional<Step> interrupted_in;    ///< the step it stopped in
  /// True when a plan of every contour was found and checked, without interruption.
  [[nodiscard]] bool ok() const noexcept { return status == PlanStatus::kOk; }
  /// True when `plan` holds a checked plan (complete or not).
  [[nodiscard]] bool has_plan() const noexcept {
    return (status == PlanStatus::kOk || status == PlanStatus::kCancelled || status == PlanStatus::kDeadline) &&
           !plan.sequence.empty();
  }
};

}  // namespace laserseq::sequencing
