#pragma once
/// @file
/// Extension points of the sampling module: `RedundancySampler` and `ValidityChecker`.

#include <concepts>

#include "laserseq/core/types.hpp"
#include "laserseq/sampling/redundancy.hpp"

namespace laserseq::sampling {

/// A source of redundancy samples q_PS within given limits.
///
/// Contract:
/// - `s.next(limits)` returns the next `RedundancySample`; it should lie inside `limits` (the configuration
///   sampler counts and skips samples that do not, as "outside limits").
/// - The whole sequence is fixed by how the sampler was constructed (its seed): the same seed gives the
///   same samples.
/// - `next` runs once per draw in the hot loop: no allocation, no virtual call. A sampler holds state
///   (generator, index), so it is *not* thread-safe: give each thread its own, seeded with
///   `laserseq::Rng::split(seed, thread_or_task)`.
/// Most samplers generate points of [0, 1)^6 and let `RedundancyLimits::map_unit` place them.
///
/// Example:
/// @code
/// struct Perpendicular {   // always α = β = 0, Z_R and scanner joints random
///   laserseq::Rng rng{1};
///   laserseq::sampling::RedundancySample next(const laserseq::sampling::RedundancyLimits& l) noexcept {
///     auto s = l.map_unit({0.5, 0.5, rng.uniform01(), rng.uniform01(), rng.uniform01(), rng.uniform01()});
///     s.travel = s.work = 0.0;
///     return s;
///   }
/// };
/// static_assert(laserseq::sampling::RedundancySampler<Perpendicular>);
/// @endcode
template <class S>
concept RedundancySampler = requires(S& s, const RedundancyLimits& limits) {
  { s.next(limits) } -> std::same_as<RedundancySample>;
};

/// A check on a whole configuration (joint limits, collision, beam line of sight, a user rule).
///
/// Contract: `f(q)` is `const`, returns true when q is acceptable, should not throw (an exception ends the
/// planning run with an error naming the filter, on whichever thread it was thrown), and is safe to call from
/// several threads at once on one shared checker (keep per-thread scratch out of it, or make it
/// `thread_local`/mutable-free). An optional `std::string_view name() const` names it in rejection reports.
///
/// Example:
/// @code
/// struct WristNotFlipped {
///   bool operator()(const Eigen::Matrix<double, 9, 1>& q) const noexcept { return q[4] > 0.0; }
///   std::string_view name() const noexcept { return "wrist not flipped"; }
/// };
/// static_assert(laserseq::sampling::ValidityChecker<WristNotFlipped, Eigen::Matrix<double, 9, 1>>);
/// @endcode
template <class F, class Config>
concept ValidityChecker = requires(const F& f, const Config& q) {
  { f(q) } -> std::convertible_to<bool>;
};

/// What a caller that asks about a configuration may already know of it, in the world frame: the flange
/// pose and the point the beam is focused on. The connectivity step knows both at every motion-check step
/// (it has just solved the scanner for that point from that flange pose).
struct KnownPoses {
  Pose flange = Pose::Identity();  ///< the robot flange, world frame
  Vec3 spot = Vec3::Zero();        ///< the focal spot, world frame
};

/// A ValidityChecker that can also answer from KnownPoses, skipping the forward kinematics it would do
/// from q alone (a beam line-of-sight check needs only the two points). `f(q, known)` must give the same
/// verdict as `f(q)` when `known` is what q gives (up to the focus tolerance of the caller).
template <class F, class Config>
concept PoseAwareChecker = ValidityChecker<F, Config> && requires(const F& f, const Config& q, const KnownPoses& k) {
  { f(q, k) } -> std::convertible_to<bool>;
};

/// Asks `f` about q, from `known` when `f` can use it.
template <class F, class Config>
[[nodiscard]] bool check_with(const F& f, const Config& q, const KnownPoses& known) {
  if constexpr (PoseAwareChecker<F, Config>)
    return static_cast<bool>(f(q, known));
  else
    return static_cast<bool>(f(q));
}

/// True when filter F declares `static constexpr bool kIgnoresScannerJoints = true`: its verdict on a
/// configuration (asked with the known poses where it takes them, see check_with) does not depend on the
/// configuration's scanner joints — e.g. a beam line-of-sight check that answers from the flange pose and
/// the spot alone, or a collision check of rigid link and head shapes. The connectivity step's motion
/// check then gives it the scanner joints within a few ulp of the solved ones instead of solving them to
/// the bit (two std::atan2 calls per check point); its verdicts, and so every result, are the same. A
/// wrapper of a filter declares what the filter declares.
template <class F>
[[nodiscard]] constexpr bool ignores_scanner_joints() noexcept {
  if constexpr (requires { F::kIgnoresScannerJoints; })
    return static_cast<bool>(F::kIgnoresScannerJoints);
  else
    return false;
}

}  // namespace laserseq::sampling
