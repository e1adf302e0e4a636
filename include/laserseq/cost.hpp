#pragma once
/// @file
/// Umbrella header of the cost module: reconfiguration metrics between configurations.
///
/// Design, in brief:
/// - The extension point is the concept `CostMetric<M, Config>` (cost/concepts.hpp): `m(a, b) -> double`,
///   const, pure, non-negative, zero on identical configurations, symmetric when it says so
///   (`kSymmetric` or `symmetric()`, read through `is_symmetric`).
/// - Built-in metrics (cost/metrics.hpp): `PerJointTime` (default, max_j |Δq_j| / v_j), `TrapezoidalTime`
///   (rest-to-rest with speed and acceleration limits), `WeightedDistance` (weighted L2 or L1).
/// - `flange_travel` (cost/travel.hpp): the Cartesian flange path length of a joint-linear move.
/// - `check_metric_properties` (cost/properties.hpp) checks a metric's contract; the typed GoogleTest
///   suites of laserseq/testing/metric_conformance.hpp run it in an integrator's tests.

#include "laserseq/cost/concepts.hpp"
#include "laserseq/cost/metrics.hpp"
#include "laserseq/cost/properties.hpp"
#include "laserseq/cost/travel.hpp"
