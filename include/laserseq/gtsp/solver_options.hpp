#pragma once
/// @file
/// The E-GTSP solver's options, statistics and result (gtsp/solver.hpp holds the solver), apart from it so
/// that result types can hold them without the solver's templates.

#include <chrono>
#include <cstdint>
#include <ctime>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "laserseq/core/stop.hpp"

namespace laserseq::gtsp {

/// What the solver reports to the progress callback.
struct Progress {
  std::int64_t iteration = 0;  ///< Generations completed.
  double elapsed = 0.0;        ///< Seconds since the solver started.
  double best_cost = 0.0;      ///< Cost of the best tour so far.
};

/// Solver options. Check them with `is_valid`; `solve` throws `Error` for invalid ones.
struct SolverOptions {
  /// Time limit in seconds (checked between local-search runs), on `clock`. Infinity for none.
  double time_limit = 10.0;
  /// What the time limit and the reported times measure.
  enum class Clock {
    Wall,       ///< elapsed real time (the default: what a cell controller waits for)
    ThreadCpu,  ///< CPU time of the solver's thread, for benchmarks on a loaded machine (POSIX only)
  } clock = Clock::Wall;
  /// Maximum number of generations; 0 for none. With an iteration limit and an infinite time limit
  /// the result is fully determined by the seed; with a time limit, a slower machine may stop earlier.
  std::int64_t iteration_limit = 0;
  /// Stop after this many generations without a new best tour; 0 for never.
  std::int64_t stall_limit = 0;
  /// Seed of the solver's random-number generator.
  std::uint64_t seed = 1;
  /// Stop as soon as a tour of at most this cost is found (for example a known optimum).
  double target = -std::numeric_limits<double>::infinity();
  /// A tour to start from (one node per cluster, in visiting order); empty for none.
  std::vector<int> warm_start;
  /// Clusters the moves should try next to each cluster before those the solver finds itself: empty, or
  /// one list per cluster (cluster indices, most promising first). The solver's own lists come from the
  /// least cost between the clusters' nodes — all of them up to 25 million cost evaluations, evenly spread
  /// representatives beyond — so a caller that knows its instance's structure (a cluster whose only
  /// cheap successor is one other cluster, say) names it here.
  std::vector<std::vector<int>> neighbour_hints;
  /// Number of tours in the population; 0 picks one from the instance size.
  int population_size = 0;
  /// Generations without a new best tour after which the population is restarted around the best.
  int restart_after = 0;  ///< 0 picks one from the instance size.
  /// The local search's gain criterion, on symmetric instances: a 2-opt or or-opt move is tried only where
  /// its new edge from the cluster it starts at costs less than the move can gain (the edge it replaces,
  /// for 2-opt; what taking the segment out saves, for or-opt), the neighbour lists scanned in order of
  /// distance up to there. Exact for 2-opt where the lists' least costs are (n² up to 25 million, see
  /// neighbour_hints), a heuristic for or-opt (an improving move can be skipped); at equal time the solver
  /// polishes 1.9-2.5 times as many tours (GTSPLIB-style instances of 1,173-3,038 nodes). Cluster insertion
  /// tries every neighbour either way, and asymmetric instances every move (on a random asymmetric instance
  /// the criterion gave a tour 2.2 % dearer in as many generations). Off, the solver is as before 2026-12-24.
  bool gain_criterion = true;
  /// Called at every new best tour and once per generation; return false to stop the solver. Runs on
  /// the solver's thread; an exception it throws propagates out of `solve`.
  std::function<bool(const Progress&)> progress;
  /// A cancellation token and deadline, asked wherever the time limit is (and while the neighbour lists
  /// are built): when it says stop, the solver returns its best tour so far with the stop reason
  /// Cancelled or Deadline. Unlike `time_limit`, its deadline is a point in time, shared by every step of
  /// a pipeline.
  StopCondition stop;

  /// True when the options are usable; otherwise writes the reason to `*why` (when given).
  [[nodiscard]] bool is_valid(std::string* why = nullptr) const;
};

/// Seconds on `clock` (SolverOptions::Clock) from an arbitrary origin: what a solver's time limit and
/// reported times are measured with. ThreadCpu falls back to wall time where POSIX thread CPU clocks are
/// missing.
[[nodiscard]] inline double clock_seconds(SolverOptions::Clock clock) noexcept {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  if (clock == SolverOptions::Clock::ThreadCpu) {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
#else
  (void)clock;
#endif
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Why the solver stopped.
enum class StopReason { TimeLimit, IterationLimit, StallLimit, Target, Callback, Cancelled, Deadline };

/// The interruption a stop reason stands for: kCancelled or kDeadline when the solver's StopCondition
/// stopped it, kNone for every limit of its own.
[[nodiscard]] constexpr Interruption interruption_of(StopReason r) noexcept {
  if (r == StopReason::Cancelled) return Interruption::kCancelled;
  if (r == StopReason::Deadline) return Interruption::kDeadline;
  return Interruption::kNone;
}

/// Human-readable name of a stop reason.
[[nodiscard]] inline const char* to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::TimeLimit:
      return "time limit";
    case StopReason::IterationLimit:
      return "iteration limit";
    case StopReason::StallLimit:
      return "stall limit";
    case StopReason::Target:
      return "target reached";
    case StopReason::Callback:
      return "stopped by callback";
    case StopReason::Cancelled:
      return "cancelled";
    case StopReason::Deadline:
      return "deadline";
  }
  return "unknown";
}

/// Statistics of one solver run.
struct SolverStats {
  std::int64_t iterations = 0;                     ///< Generations completed.
  std::int64_t local_searches = 0;                 ///< Local-search runs (one per tour improved).
  std::int64_t restarts = 0;                       ///< Population restarts.
  double time_to_best = 0.0;                       ///< Seconds until the returned tour was found.
  double time_total = 0.0;                         ///< Seconds in all.
  StopReason stop_reason = StopReason::TimeLimit;  ///< Why the run ended.
};

/// A solver result: the tour (one node per cluster, in visiting order, closed implicitly), its cost
/// (recomputed from the instance), and statistics.
struct Solution {
  std::vector<int> tour;
  double cost = std::numeric_limits<double>::infinity();
  SolverStats stats;
};

inline bool SolverOptions::is_valid(std::string* why) const {
  auto fail = [why](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(time_limit > 0.0)) return fail("time_limit must be positive (infinity for none)");
  if (iteration_limit < 0) return fail("iteration_limit must be >= 0 (0 for none)");
  if (stall_limit < 0) return fail("stall_limit must be >= 0 (0 for none)");
  if (population_size < 0 || population_size == 1) return fail("population_size must be 0 (auto) or >= 2");
  if (restart_after < 0) return fail("restart_after must be >= 0 (0 for auto)");
  if (target != target) return fail("target is NaN");
  return true;
}

}  // namespace laserseq::gtsp
