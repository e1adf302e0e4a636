#pragma once
/// @file
/// The E-GTSP solver: a memetic algorithm (a population of tours improved by GTSP-aware local search,
/// recombined by an ordered crossover on the cluster sequence, with restarts on stagnation).
///
/// The local search combines
/// - cluster optimisation: the best node of every cluster for a fixed cluster order, exactly, by
///   shortest paths through the cluster sequence (a layered graph, started from the smallest cluster);
/// - 2-opt on the tour, with O(1) evaluation of reversed segments also for asymmetric costs (prefix
///   sums of the forward and backward edge costs);
/// - cluster insertion: remove a cluster and reinsert it at its best position with its best node;
/// - or-opt: move a segment of 2 or 3 clusters elsewhere, in either orientation;
/// and the population is seeded with random and nearest-neighbour tours, or the caller's warm start.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/gtsp/instance.hpp"
#include "laserseq/gtsp/solver_options.hpp"

namespace laserseq::gtsp {

/// Solves `inst`. Single-threaded; `inst` is only read, so several solves may share one instance.
/// Deterministic for a given seed when stopped by an iteration or stall limit. Throws `Error` for
/// invalid options or a warm start that is not a tour of the instance.
template <CostFunction Cost>
Solution solve(const Instance<Cost>& inst, const SolverOptions& options = {});

}  // namespace laserseq::gtsp

#include "laserseq/gtsp/detail/memetic.hpp"
