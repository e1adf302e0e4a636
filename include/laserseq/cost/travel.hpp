#pragma once
/// @file
/// Cartesian flange travel of a joint-linear move: how far the flange moves in space while the joints
/// interpolate linearly from a to b. The paper's Table 2 reports robot movement this way (metres).

#include <Eigen/Core>
#include <concepts>
#include <string>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"

namespace laserseq::cost {

/// The length of the flange path (`system.flange(q).translation()`, world frame) along the joint-linear
/// move q(s) = a + s·(b − a), s ∈ [0, 1], sampled at `steps` + 1 evenly spaced s and summed as a polyline,
/// m. One step gives the straight distance between the end flange positions; the polyline converges to
/// the arc length from below as `steps` grows (the error falls as 1/steps²). `System` is anything with a
/// `flange(q) -> Pose` member, e.g. kinematics::RemoteLaserSystem. Allocation-free for fixed-size
/// vectors. Throws laserseq::Error when `steps` < 1.
///
/// Example:
/// @code
/// const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
/// double metres = laserseq::cost::flange_travel(sys, q_exit, q_entry, 32);
/// @endcode
template <class System, class A, class B>
requires requires(const System& s, const typename A::PlainObject& q) {
  { s.flange(q) } -> std::convertible_to<Pose>;
}
[[nodiscard]] double flange_travel(const System& system, const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                   int steps = 32) {
  if (steps < 1) throw Error("flange_travel: steps must be at least 1 (value " + std::to_string(steps) + ")");
  using Q = typename A::PlainObject;
  const Q qa = a;
  const Q d = b - a;
  Vec3 prev = system.flange(qa).translation();
  double length = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const Q q = k == steps ? Q(b) : Q(qa + (static_cast<double>(k) / static_cast<double>(steps)) * d);
    const Vec3 p = system.flange(q).translation();
    length += (p - prev).norm();
    prev = p;
  }
  return length;
}

}  // namespace laserseq::cost
