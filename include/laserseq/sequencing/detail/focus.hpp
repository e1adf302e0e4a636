#pragma once
/// @file
/// Internal: the scanner joints that put the focus on a world point for given robot joints.

#include "laserseq/core/types.hpp"

namespace laserseq::sequencing::detail {

/// Sets the scanner joints of `q` (its robot joints kept) so that the focus is on `point` (world frame);
/// false, q unchanged, when the scanner cannot reach it. What the refinement, the shared end poses and the
/// program's clamped tasks do with the robot fixed.
template <class System>
bool focus_on(const System& system, typename System::Config& q, const Vec3& point) {
  const Pose head = system.flange(q) * system.scanner().mount();
  const auto sol = system.scanner().solve(head.inverse(Eigen::Isometry) * point);
  if (!sol.ok()) return false;
  q.template tail<System::kDof - System::kRobotDof>() = sol.u;
  return true;
}

}  // namespace laserseq::sequencing::detail
