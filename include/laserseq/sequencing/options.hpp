#pragma once
/// @file
/// Options of the planning pipeline (docs/design.md, "The pipeline"): entry points, configurations,
/// connectivity, the E-GTSP and its solver, and how a run is controlled (progress, cancellation, deadline).
/// Light: no template of the pipeline is included, so that a facade's header can hold them.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "laserseq/connectivity/options.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"

namespace laserseq::sequencing {

/// The steps of the pipeline, in order.
enum class Step {
  kEntryPoints,     ///< 1. one entry point per closed contour (an E-GTSP on Cartesian distance)
  kConfigurations,  ///< 2. K configurations at every entry and exit point
  kConnectivity,    ///< 3. entry × exit reachability per contour
  kSolve,           ///< 4. the configuration E-GTSP: build and solve (and re-solve after verification)
  kDecode,          ///< 5. the tour into a plan, with trajectories, metrics and verification
};

/// Every step, in order.
inline constexpr std::array<Step, 5> kSteps{Step::kEntryPoints, Step::kConfigurations, Step::kConnectivity,
                                            Step::kSolve, Step::kDecode};

/// Name of a step ("entry points", …).
[[nodiscard]] inline const char* to_string(Step s) noexcept {
  switch (s) {
    case Step::kEntryPoints:
      return "entry points";
    case Step::kConfigurations:
      return "configurations";
    case Step::kConnectivity:
      return "connectivity";
    case Step::kSolve:
      return "E-GTSP solve";
    case Step::kDecode:
      return "decode";
  }
  return "unknown";
}

/// What the pipeline reports while it runs: the step, how much of it is done (`done` of `total` units:
/// points, contours, …) and a short detail. Called on the thread that runs the pipeline (never
/// concurrently); keep it cheap. An exception it throws ends the run with status kError naming it.
struct PlanProgress {
  Step step = Step::kEntryPoints;  ///< the running step
  std::size_t done = 0;            ///< units done
  std::size_t total = 0;           ///< units in the step
  std::string_view detail;         ///< e.g. "contour c07" or "best 0.7333"
  std::size_t run = 0;             ///< the run, from 0 (PlanOptions::runs); the pool: `runs`
  bool pool = false;               ///< the pool of the runs reports (PlanOptions::pool_runs)
};

/// Progress callback of the pipeline (see PlanProgress).
using PlanProgressFn = std::function<void(const PlanProgress&)>;

/// PlanControl::finish_share when it is NaN, for a system without acceleration limits and with them (where
/// decoding smooths every trajectory and verification takes more rounds): with these, plateaus38 at a 1 s
/// deadline ended after 0.92–0.93 s speed-only and 0.73–0.75 s with accelerations (3 runs each, beside
/// other builds; a verification that fails after the deadline cuts the plan, no further round).
inline constexpr double kFinishShare = 0.1;
inline constexpr double kAcceleratedFinishShare = 0.35;  ///< see kFinishShare

/// How a planning run is controlled from outside: progress reports, a cancellation token and a deadline
/// (both in `stop`). Cancelling stops every step and worker thread at its next check (tens of
/// milliseconds); the result then carries the best checked plan found so far, when there is one. A deadline
/// stops the search steps early enough to leave `finish_share` of the time for decoding and verifying what
/// they found.
struct PlanControl {
  PlanProgressFn progress;  ///< may be empty
  StopCondition stop;       ///< cancellation token and deadline (default: never)
  /// Of the time from the start of a run to its deadline, the share reserved for building the E-GTSP from
  /// what steps 1–3 finished, solving it briefly, decoding and verifying the plan; in [0, 0.5], or NaN (the
  /// default) for kFinishShare without acceleration limits and kAcceleratedFinishShare with them (decoding
  /// then smooths every trajectory, and verification takes more rounds).
  double finish_share = std::numeric_limits<double>::quiet_NaN();
};

/// Which of a draw's IK solutions (elbow, shoulder and wrist branches, ±2π copies of the wide joints) become
/// configurations.
enum class Postures {
  /// One per draw: the solution nearest to the reference posture (max_j |q_j − ref_j| / v_j over the robot
  /// joints). Configurations then share one branch, so that more entry/exit pairs connect and the moves
  /// between contours are shorter; K configurations cost K draws.
  kNearest,
  kAll,  ///< every valid solution of every draw (K configurations may come from a few draws)
};

/// Whether a contour's entry and exit configurations share robot poses (sequencing::share_robot_poses):
/// half of each end's set is the other end's first half with the robot joints kept and the scanner solved
/// for this end, so that every pair (e, its twin) lets the robot hold still while the scanner processes the
/// contour — the only pairs a short contour has when the robot must start and stop at rest within its
/// acceleration limits in a fraction of a second.
enum class SharedPoses {
  kWithAccelerations,  ///< when the system's limits give accelerations (the default)
  kAlways,             ///< always
  kNever,              ///< never: both ends' sets drawn independently
};

/// Options of the lower bound on the configuration E-GTSP (sequencing/bound.hpp). Plain data; check with
/// `validate`.
struct BoundOptions {
  bool enabled = true;  ///< compute it (the planner: once the E-GTSP is built)
  /// Subgradient iterations of its Lagrangian ascent (a work budget: the bound does not depend on the
  /// machine); 0: the relaxation alone. The default: plateaus38's bound 0.6942 s (400: 0.6886 s).
  std::size_t iterations = 1000;
  /// For a metric that declares kMonotone, what is evaluated exactly. Up to `ascent_contours` contours:
  /// the move costs between each contour and the `neighbours` contours nearest to it in joint space (by the
  /// per-joint bounds of their configurations), the others bounded below by the metric across those
  /// bounds' gap — the bound stays valid but weakens (plateaus38 with 16: 0.627 s instead of 0.694 s: the
  /// bounds are wide). Above it (Held–Karp): the cheapest move to each contour's `neighbours` nearest (by
  /// the metric between the means of its exits and their entries) exactly, to the others capped at the
  /// dearest of those — a pruned scan that stops at the cap (the dense part's 380 contours: bound 3.4947 s,
  /// the same as every pair exact, in 2.4 s instead of 9.3 s; with the gap bound it was 0). 0: every pair
  /// exactly (always so for other metrics). The default keeps the reference parts exact.
  std::size_t neighbours = 48;
  /// Price in subtour cuts during the ascent (relax and cut; sequencing/bound.hpp): plateaus38 0.694 s
  /// with them, 0.639 s without.
  bool subtour_cuts = true;
  /// Above this many contours the Held–Karp bound of the contour graph replaces the ascent: the ascent's
  /// tables cost O(reachable pairs · contours) and its iterations O(contours³) (plateaus38's 38 contours:
  /// 0.1 s for 1,000 iterations; 380 would take minutes), Held–Karp's O(contours²) — weaker (plateaus38:
  /// 0.649 s against 0.694 s).
  std::size_t ascent_contours = 120;
  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(std::string_view where = "BoundOptions") const {
    if (iterations > 1'000'000) throw Error(std::string(where) + ": iterations must be at most 1000000");
  }
};

/// Which search step 4 runs.
enum class Sequencer {
  /// The contour search (sequencing/contour_search.hpp): moves on the order of the contours, the best
  /// configurations of an order found exactly. The default: plateaus38 seeds 1–5, mean intertask time
  /// 0.7299 s against the memetic solver's 0.7445 s (docs/design.md, "Step 4: the contour search").
  kContourSearch,
  /// The memetic E-GTSP solver on the configuration E-GTSP's nodes (gtsp/solver.hpp), as the reference
  /// paper solves it with GLKH.
  kMemetic,
};

/// The name of a sequencer: "contour search" or "memetic" (the plan file's solver name).
[[nodiscard]] constexpr const char* to_string(Sequencer s) noexcept {
  return s == Sequencer::kMemetic ? "memetic" : "contour search";
}

/// The work budget of the contour search (sequencing/contour_search.hpp), in kicks (a perturbation of the
/// order and the descent after it): a count, not seconds, so that the plan does not depend on the machine.
/// Plain data; check with `validate`.
struct ContourSearchLimits {
  std::int64_t kicks = 0;    ///< kicks at most per chain; 0 for no limit
  std::int64_t stall = 200;  ///< a chain stops after this many kicks without a better tour; 0 for never
  /// Independent searches from the same start, each with its own seed, run on the pipeline's threads; the
  /// best tour wins. The plan does not depend on the thread count.
  std::size_t chains = 2;
  /// Insertion places tried per contour: next to its `neighbours` nearest contours; 0 (or at least the
  /// number of contours) for every place.
  std::size_t neighbours = 16;
  /// Memory for the tables of moves between contours that follow each other in the orders searched (each
  /// exits × entries doubles, computed once), bytes; beyond it the metric is evaluated again for every
  /// move. Speed only: the search is the same with any value.
  std::size_t table_memory = std::size_t{256} << 20;
  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(std::string_view where = "ContourSearchLimits") const {
    if (kicks < 0 || stall < 0) throw Error(std::string(where) + ": kicks and stall must be >= 0 (0 for none)");
  }
};

/// How the configurations of a solved tour are refined (sequencing/refinement.hpp, step 4c). Plain data; check with
/// `validate`. Work budgets only (rounds, evaluations): the plan does not depend on the machine.
struct RefinementOptions {
  /// Rounds of refine → connectivity of the contours that got configurations → search again from the last
  /// tour; the rounds stop early when one does not lower the tour's cost. 0: no refinement.
  std::size_t rounds = 2;
  /// Metric evaluations per move (each places both configurations: two scanner solutions and limit checks).
  std::size_t evaluations = 400;
  /// The margin kept inside the scanner's joint ranges and the incidence limits, as a fraction of each range
  /// (of the cone's half-angle), in [0, 0.5). Whether processing can start from a refined configuration is
  /// the ladder's to decide (one it cannot connect is not used); the margin only keeps the optimum off the
  /// rim. Measured on plateaus38 seeds 1–5, mean intertask time (2 rounds): 0.05 → 0.315 s, 0.02 → 0.243 s,
  /// 0.01 → 0.216 s, 0 → 0.207 s; with acceleration limits (seeds 1–3) 6.39, 6.32 (0.01) and 6.47 s (0).
  double margin = 0.01;
  /// How far a robot joint may move from its configuration, in seconds at its speed limit, at most (the box
  /// the optimiser searches: also at most the move's own cost, which bounds what it can gain).
  double reach = 0.5;
  /// Besides the tour's moves, the moves from each task to the tasks within this many places of it in the
  /// tour (other than its successor), each from the cheapest pair of the two contours: refined pairs for
  /// the orders a search could make next. 0: the tour's moves only.
  std::size_t window = 0;

  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(std::string_view where = "RefinementOptions") const {
    auto fail = [&](const std::string& what) { throw Error(std::string(where) + ": " + what); };
    if (rounds > 64) fail("rounds must lie in [0, 64]");
    if (evaluations < 10 || evaluations > 1'000'000) fail("evaluations must lie in [10, 1000000]");
    if (!(margin >= 0 && margin < 0.5)) fail("margin must lie in [0, 0.5)");
    if (!(reach > 0) || !std::isfinite(reach)) fail("reach must be finite and > 0 s");
    if (window > 64) fail("window must lie in [0, 64]");
  }
};

/// How a closed contour's entry point is chosen again with the configurations (step 4b, PlanOptions::entry_choice,
/// docs/design.md "Step 4b"). Plain data; check with `validate`.
struct EntryChoiceOptions {
  /// Rounds of: per closed contour of the solved tour, `alternatives` other entry points tried (configurations
  /// sampled there, the contour's connectivity built from it), chosen as `joint` says (in one search, or the
  /// best for the contour's two moves in the tour where it beats the present one, then the search again). The
  /// rounds stop early when one does not lower the tour's cost. 0: step 1's entry points are kept.
  std::size_t rounds = 0;
  /// Entry points tried per closed contour and round besides its present one (each costs a sampling and a
  /// connectivity build of the contours tried). 0: only the present one, with the neighbours' poses held.
  std::size_t alternatives = 3;
  /// How a round chooses. true (the default): every variant of every contour tried goes into one E-GTSP side
  /// by side (a contour's sets are its variants' sets one after another, its reachability block-diagonal: a
  /// pair never mixes two entry points), which the search solves from the tour's order; each contour is then
  /// planned at the variant its tour takes. The search sees every contour's candidates at once, so it can
  /// move the order and neighbours together. false: per contour, the variant whose best pair is cheapest
  /// between its neighbours in the tour, taken greedily by gain (no two neighbours in the tour), then the
  /// search (docs/design.md, "Step 4b", measures the two).
  bool joint = true;
  /// How the joint choice connects a contour's alternatives (with `joint` and at least 2 alternatives).
  /// false (the default): a ladder of its own from each alternative. true: together — the contour cut at its
  /// alternative points into pieces, each piece's connectivity built once between the configurations at its
  /// two ends (a point's entry set, then its exit set), and each alternative's reachability the chains of
  /// reachable pairs round the contour through the configurations at the other points
  /// (connectivity::ContourConnectivity::loops). The pieces share the contour's layers, but a ladder's work
  /// is mostly at its ends, and every point is the end of two pieces: with 3 or 4 alternatives it takes as
  /// long, with 6 the run's connectivity takes 15–22 % less (2.0–2.4 s on plateaus38), for the same plans
  /// within the seeds' spread
  /// (docs/design.md, "Step 4b").
  bool share_pieces = false;

  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(std::string_view where = "EntryChoiceOptions") const {
    auto fail = [&](const std::string& what) { throw Error(std::string(where) + ": " + what); };
    if (rounds > 64) fail("rounds must lie in [0, 64]");
    if (alternatives > 64) fail("alternatives must lie in [0, 64]");
  }
};

/// Options of the pipeline. Plain data; check with `validate`. Every budget that decides the plan is
/// counted in work (draws, generations, rounds), never in seconds, so that the same input and seed give the
/// same plan on any machine and under any load; wall-clock limits are safety nets (`time_limit`, and the
/// deadline of PlanControl) that the result reports when they bite.
struct PlanOptions {
  // 1. Entry points.
  std::size_t entry_candidates = 100;   ///< N evenly spaced candidate entry points per closed contour
  double standoff = 0.5;                ///< projection of the candidates along the normal, m
  std::int64_t entry_generations = 0;   ///< generation limit of the entry-point E-GTSP, 0 for none
  std::int64_t entry_stall = 20;        ///< it stops after this many generations without improvement

  // 2. Configurations.
  std::size_t samples_per_point = 100;           ///< K configurations at every entry and exit point
  std::uint64_t max_draws_per_point = 200'000;   ///< draw budget per point (fewer than K found: the rest is dropped)
  Postures postures = Postures::kNearest;        ///< which IK solutions of a draw are kept
  /// The reference posture of Postures::kNearest (one value per joint of the system; the scanner's are
  /// ignored); empty: the middle of the robot's joint ranges.
  std::optional<Eigen::VectorXd> reference;
  SharedPoses shared_poses = SharedPoses::kWithAccelerations;  ///< entry and exit sets sharing robot poses

  // 3. Connectivity.
  connectivity::LadderOptions ladder;  ///< layers, resolution (the trajectory step, m), samples per layer
  /// Contours no configuration pair can process: false → the plan fails (status kUnreachable, naming them);
  /// true → they are left out and listed in the plan's `skipped`.
  bool skip_unreachable = false;
  /// Reachable pairs per contour direction whose trajectory is checked with every filter right after step 3
  /// (it matters when the connectivity step uses cheaper filters, e.g. no collision). A contour with a
  /// failing one — or whose trajectory fails the plan's verification later — gets its connectivity rebuilt
  /// with every filter at every motion check, so that every pair left can be processed, or the contour is
  /// unreachable with the reason (the bodies that collide, where along the contour). 0: no probe (the
  /// verification still rebuilds).
  std::size_t probe_pairs = 2;

  /// Largest distance (m) of the spot from the contour while the joints move linearly from one trajectory
  /// sample to the next: the plan's trajectories get samples inserted where it is larger (where the joints
  /// move fast, e.g. near the wrist singularity). 0: no refinement (samples at `ladder.resolution` only).
  double interpolation_tolerance = 2e-5;

  // 4. E-GTSP.
  /// The search: the contour search (its budget in `contour_search`) or the memetic solver (its budget in
  /// iteration_limit, stall_limit and population_size).
  Sequencer sequencer = Sequencer::kContourSearch;
  ContourSearchLimits contour_search;  ///< the contour search's budget
  /// Step 4b: closed contours' entry points chosen again with the configurations, after the first search
  /// (sequencing/entry_choice.hpp).
  EntryChoiceOptions entry_choice;
  /// Step 4c: the tour's configurations refined within their redundancy, the contours that got refined
  /// ones connected again and the search repeated (sequencing/refinement.hpp).
  RefinementOptions refinement;
  std::int64_t iteration_limit = 0;  ///< memetic solver: generation limit per solve, 0 for none
  /// Memetic solver: it stops after this many generations without a better tour (0: never; then give an
  /// iteration limit). The default keeps the plan quality of a 3 s search on the reference workpiece.
  std::int64_t stall_limit = 3;
  /// Memetic solver: tours in its population (0: the solver picks from the instance size, 13 for the reference
  /// workpiece). The search starts from the entry-point order, polished, which on the reference workpiece is
  /// the best tour of every seed tried; filling a large population then costs most of the solve (a
  /// population of 4: the same plans as 13 for seeds 1–5, the solve 3× faster).
  int population_size = 4;
  /// A wall-clock safety net per solve, s (infinity for none): when it bites the plan depends on the
  /// machine's speed and load, and the result says so (solver stop reason "time limit").
  double time_limit = std::numeric_limits<double>::infinity();
  /// Rounds of solve → verify the plan's trajectories with every filter → remove the failing pairs; the
  /// last round's plan must pass (otherwise status kInfeasible; with skip_unreachable the contours that
  /// failed in it are left out and one more round solved without them). Matters when the connectivity step
  /// uses cheaper checks than the configurations (CellPlanning: collision only at the sampled points), and
  /// with acceleration limits, where a decoded trajectory cannot be smoothed (measured: sheet 2 rounds,
  /// plateaus38 2–6, walls 4–5, pipe 17).
  std::size_t verify_rounds = 32;
  /// Intertask moves sampled along the joint-linear path for the flange-travel metric.
  std::size_t move_samples = 32;

  /// The lower bound on the E-GTSP reported with the plan (PlanResult::bound).
  BoundOptions bound;

  // Everywhere.
  std::uint64_t seed = 1;  ///< seed of every randomised step
  /// Independent runs of the whole pipeline (steps 1–5), run after run: the first with `seed`, run j with
  /// `run_seed(seed, j)`; the plan of the best one is kept (more contours planned, then the lower cost) and
  /// PlanResult::runs lists them all. The plan's draws decide more than its search: on plateaus38 the
  /// standard deviation of the intertask time over seeds is no smaller with Halton or stratified draws, 10×
  /// the search, 6 refinement rounds or K = 200 (docs/design.md, "Several runs"); over seeds 1–10, with 3
  /// refinement rounds, window 4 and margin 0, it goes 0.0162 → 0.0115 s with 3 runs and 0.0103 s with 5
  /// (mean 0.1762 → 0.1531 s; 58.9 s a plan against 11.7 s for one run). 1 … 64.
  std::size_t runs = 1;
  /// With several runs: pool them. The kept run's prepared instance gets the entry and exit configurations
  /// of every run's plan (where that run processed the contour from the same entry point), its ladders are
  /// built again, and it is searched (steps 4b–5) from the kept plan's order; the pooled plan is kept where it
  /// beats every run's (docs/design.md, "Several runs"). On plateaus38, seeds 1–10, with 3 refinement rounds,
  /// window 4 and margin 0: 3 pooled runs give a mean of 0.1229 s and a standard deviation of 0.0078 s in
  /// 48 s a plan, against 0.1531 s and 0.0103 s in 59 s for 5 runs without the pool. Needs runs >= 2.
  bool pool_runs = false;
  unsigned threads = 0;    ///< worker threads of steps 2 and 3; 0 = hardware concurrency

  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(std::string_view where = "PlanOptions") const {
    auto fail = [&](const std::string& what) { throw Error(std::string(where) + ": " + what); };
    if (entry_candidates < 1) fail("entry_candidates must be at least 1");
    if (!(standoff >= 0) || !std::isfinite(standoff)) fail("standoff must be finite and >= 0 m");
    if (entry_generations < 0 || entry_stall < 0) fail("entry_generations and entry_stall must be >= 0");
    if (entry_generations == 0 && entry_stall == 0)
      fail("give entry_generations or entry_stall, or the entry-point solver never stops");
    if (samples_per_point < 1) fail("samples_per_point must be at least 1");
    if (max_draws_per_point < samples_per_point) fail("max_draws_per_point must be at least samples_per_point");
    if (reference && !reference->allFinite()) fail("reference must be finite");
    if (!(time_limit > 0)) fail("time_limit must be positive (infinity for none)");
    if (iteration_limit < 0 || stall_limit < 0) fail("iteration_limit and stall_limit must be >= 0");
    if (population_size < 0 || population_size == 1) fail("population_size must be 0 (auto) or at least 2");
    if (sequencer == Sequencer::kMemetic && !std::isfinite(time_limit) && iteration_limit == 0 && stall_limit == 0)
      fail("with no time limit, give an iteration_limit or a stall_limit, or the solver never stops");
    if (sequencer == Sequencer::kContourSearch && !std::isfinite(time_limit) && contour_search.kicks == 0 &&
        contour_search.stall == 0)
      fail("with no time limit, give contour_search.kicks or contour_search.stall, or the search never stops");
    contour_search.validate(std::string(where) + ".contour_search");
    entry_choice.validate(std::string(where) + ".entry_choice");
    refinement.validate(std::string(where) + ".refinement");
    if (move_samples < 1 || move_samples > 1'000'000) fail("move_samples must lie in [1, 1000000]");
    if (verify_rounds < 1) fail("verify_rounds must be at least 1");
    if (!(interpolation_tolerance >= 0) || !std::isfinite(interpolation_tolerance))
      fail("interpolation_tolerance must be finite and >= 0 m");
    ladder.validate(std::string(where) + ".ladder");
    bound.validate(std::string(where) + ".bound");
    if (runs < 1 || runs > 64) fail("runs must lie in [1, 64]");
    if (pool_runs && runs < 2) fail("pool_runs needs runs of at least 2 (one run has nothing to pool)");
  }
};

/// The seed of run `j` of PlanOptions::runs (run 0: `seed` itself). A plan of run j is the plan of a single
/// run (`runs` = 1) with this seed.
[[nodiscard]] inline std::uint64_t run_seed(std::uint64_t seed, std::size_t j) noexcept {
  return j == 0 ? seed : Rng::split(Rng::split(seed, 11), j);
}

}  // namespace laserseq::sequencing
