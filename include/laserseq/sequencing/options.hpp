#pragma once
/// @file
/// Options of the planning pipeline (DESIGN.md, "The pipeline"): entry points, configurations,
/// connectivity, the E-GTSP and its solver.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "laserseq/connectivity.hpp"
#include "laserseq/core/error.hpp"

namespace laserseq::sequencing {

/// The steps of the pipeline, in order.
enum class Step {
  kEntryPoints,     ///< 1. one entry point per closed contour (an E-GTSP on Cartesian distance)
  kConfigurations,  ///< 2. K configurations at every entry and exit point
  kConnectivity,    ///< 3. entry × exit reachability per contour
  kSolve,           ///< 4. the configuration E-GTSP: build and solve
  kDecode,          ///< 5. the tour into a plan, with trajectories and metrics
};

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
/// points, contours, …) and a short detail. Called on the calling thread of `Planner::plan` (never
/// concurrently); keep it cheap.
struct PlanProgress {
  Step step = Step::kEntryPoints;  ///< the running step
  std::size_t done = 0;            ///< units done
  std::size_t total = 0;           ///< units in the step
  std::string_view detail;         ///< e.g. "contour c07" or "best cost 12.4 s"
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

/// Options of `Planner`. Plain data; check with `validate`.
struct PlanOptions {
  // 1. Entry points.
  std::size_t entry_candidates = 100;  ///< N evenly spaced candidate entry points per closed contour
  double standoff = 0.5;               ///< projection of the candidates along the normal, m
  double entry_time_limit = 0.5;       ///< time limit of the entry-point E-GTSP, s

  // 2. Configurations.
  std::size_t samples_per_point = 100;           ///< K configurations at every entry and exit point
  std::uint64_t max_draws_per_point = 200'000;   ///< draw budget per point (fewer than K found: the rest is dropped)
  Postures postures = Postures::kNearest;        ///< which IK solutions of a draw are kept
  /// The reference posture of Postures::kNearest (9 joints; the scanner joints are ignored); empty: the
  /// middle of the robot's joint ranges.
  std::optional<Eigen::Matrix<double, 9, 1>> reference;

  // 3. Connectivity.
  connectivity::LadderOptions ladder;  ///< layers, resolution (the trajectory step, m), samples per layer
  /// Contours no configuration pair can process: false → the plan fails (status kUnreachable, naming them);
  /// true → they are left out and listed in the plan's `skipped`.
  bool skip_unreachable = false;

  // 4. E-GTSP.
  double time_limit = 3.0;              ///< solver time limit, s (wall clock)
  std::int64_t iteration_limit = 0;     ///< solver generation limit, 0 for none (with time_limit = ∞: reproducible)
  std::int64_t stall_limit = 0;         ///< stop after this many generations without improvement, 0 for never
  /// Rounds of solve → verify the plan's trajectories with every filter → remove the failing pairs; the
  /// last round's plan must pass (otherwise status kInfeasible). Matters when the connectivity step uses
  /// cheaper checks than the configurations (CellPlanning: collision only at the sampled points).
  std::size_t verify_rounds = 8;
  /// Intertask moves sampled along the joint-linear path for the flange-travel metric.
  std::size_t move_samples = 32;

  // Everywhere.
  std::uint64_t seed = 1;  ///< seed of every randomised step
  unsigned threads = 0;    ///< worker threads of steps 2 and 3; 0 = hardware concurrency

  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(std::string_view where = "PlanOptions") const {
    auto fail = [&](const std::string& what) { throw Error(std::string(where) + ": " + what); };
    if (entry_candidates < 1) fail("entry_candidates must be at least 1");
    if (!(standoff >= 0) || !std::isfinite(standoff)) fail("standoff must be finite and >= 0 m");
    if (!(entry_time_limit > 0)) fail("entry_time_limit must be positive");
    if (samples_per_point < 1) fail("samples_per_point must be at least 1");
    if (max_draws_per_point < samples_per_point) fail("max_draws_per_point must be at least samples_per_point");
    if (!(time_limit > 0)) fail("time_limit must be positive (infinity for none)");
    if (iteration_limit < 0 || stall_limit < 0) fail("iteration_limit and stall_limit must be >= 0");
    if (!std::isfinite(time_limit) && iteration_limit == 0 && stall_limit == 0)
      fail("with no time limit, give an iteration_limit or a stall_limit, or the solver never stops");
    if (move_samples < 1 || move_samples > 1'000'000) fail("move_samples must lie in [1, 1000000]");
    if (verify_rounds < 1) fail("verify_rounds must be at least 1");
    ladder.validate(std::string(where) + ".ladder");
  }
};

}  // namespace laserseq::sequencing
