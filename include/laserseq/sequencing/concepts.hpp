#pragma once
/// @file
/// Extension points of the planning pipeline: what `Planner` needs from its system, metric, sampling policy
/// and validity filters. Each template parameter of the pipeline is constrained by one of these, so that a
/// type that misses a requirement is named at the point of use ("constraints not satisfied …
/// PlanningSystem / PlanMetric / PlanSampler / PlanFilters") rather than deep inside the pipeline.
///
/// Example (what the defaults satisfy):
/// @code
/// using Sys = laserseq::io::CellSystem;
/// static_assert(laserseq::sequencing::PlanningSystem<Sys>);
/// static_assert(laserseq::sequencing::PlanMetric<laserseq::cost::PerJointTime<9>, Sys>);
/// static_assert(laserseq::sequencing::PlanSampler<laserseq::sampling::HaltonSampler>);
/// static_assert(laserseq::sequencing::PlanFilters<laserseq::sampling::FilterChain<>, Sys>);
/// @endcode

#include <concepts>
#include <cstddef>

#include "laserseq/connectivity/concepts.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/cost/concepts.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sampling/concepts.hpp"

namespace laserseq::sequencing {

/// A robot carrying a three-joint scanner (φ1, φ2, δ), any number of robot joints — a 6-axis arm (9 in
/// all), an arm on a linear track (10), a 7-axis arm (10) — e.g. `kinematics::RemoteLaserSystem<R, S>`.
///
/// Contract: everything `connectivity::LadderSystem` asks (limits, base, robot forward kinematics, the
/// spot frame `forward(q)`, the scanner, a complete robot inverse), plus `flange(q)` (the flange in the
/// world frame) and `incidence(q, kerf)` (the beam's angles relative to a kerf frame). All `const` and safe
/// to call from several threads at once on one shared system.
template <class S>
concept PlanningSystem = connectivity::LadderSystem<S> &&
                         requires(const S& s, const typename S::Config& q, const Pose& kerf) {
                           { s.flange(q) } -> std::convertible_to<Pose>;
                           { s.incidence(q, kerf) } -> std::convertible_to<kinematics::Incidence>;
                         };

/// A reconfiguration metric over the system's configurations (see cost::CostMetric for the contract): the
/// cost the configuration E-GTSP minimises over the intertask moves. An optional `name()` names it in the
/// plan's objective.
template <class M, class System>
concept PlanMetric = cost::CostMetric<M, typename System::Config>;

/// A redundancy-sampling policy the pipeline can seed per point and per layer (connectivity::SeededSampler:
/// `P(seed)` and `next(limits)`): uniform, Halton, stratified (`sampling::StratifiedGrid<m>`), or the user's.
template <class P>
concept PlanSampler = connectivity::SeededSampler<P>;

/// Validity filters on whole configurations that report which one rejected (a `sampling::FilterChain` of
/// checkers: joint rules, collision, line of sight, user predicates).
template <class F, class System>
concept PlanFilters = sampling::ValidityChecker<F, typename System::Config> &&
                      requires(const F& f, const typename System::Config& q) {
                        { F::kSize } -> std::convertible_to<std::size_t>;
                        { f.first_rejecting(q) } -> std::convertible_to<std::size_t>;
                        f.names();
                      };

}  // namespace laserseq::sequencing
