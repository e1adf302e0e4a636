#pragma once
/// @file
/// Incidence angles of the beam relative to a kerf frame (docs/design.md, Conventions).
///
/// Kerf frame K: z = surface normal out of the material, x = cutting direction, y = z × x. Beam frame B:
/// z along the beam (into the material). With all angles zero the beam frame is K turned by π about x
/// (beam z = −normal, beam x = cutting direction). In general
/// `K_R_B = Ry(α) · Rx(β) · Rx(π) · Rz(Z_R)`:
/// travel angle α about the kerf y axis (tilt within the plane of normal and cutting direction; α > 0
/// leans the beam so that it propagates against the cutting direction), then work angle β about the tilted
/// x axis (sideways tilt out of that plane), then Z_R about the beam. So the beam direction in K is
/// `(−cos β sin α, sin β, −cos β cos α)`.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"

namespace laserseq::kinematics {

/// The three angles of a beam frame relative to a kerf frame, rad.
struct Incidence {
  double travel = 0;    ///< α, about the kerf y axis
  double work = 0;      ///< β, about the (tilted) kerf x axis
  double rotation = 0;  ///< Z_R, about the beam
};

/// The beam frame at the kerf point with the given angles (origin = kerf origin).
inline Pose beam_frame(const Pose& kerf, const Incidence& a) noexcept {
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(a.travel, Vec3::UnitY()) * Eigen::AngleAxisd(a.work, Vec3::UnitX()) *
       Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()) * Eigen::AngleAxisd(a.rotation, Vec3::UnitZ()))
          .toRotationMatrix();
  return detail::make_pose(kerf.linear() * r, kerf.translation());
}

/// The angles of a beam orientation relative to a kerf frame (positions are ignored). β lies in [−π/2, π/2],
/// α and Z_R in (−π, π].
inline Incidence incidence_angles(const Pose& kerf, const Pose& beam) noexcept {
  const Eigen::Matrix3d kb = kerf.linear().transpose() * beam.linear();
  const Vec3 d = kb.col(2);
  Incidence a;
  a.work = std::atan2(d.y(), std::sqrt(d.x() * d.x() + d.z() * d.z()));
  a.travel = std::atan2(-d.x(), -d.z());
  const Eigen::Matrix3d base = (Eigen::AngleAxisd(a.travel, Vec3::UnitY()) * Eigen::AngleAxisd(a.work, Vec3::UnitX()) *
                                Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()))
                                   .toRotationMatrix();
  const Eigen::Matrix3d rz = base.transpose() * kb;
  a.rotation = std::atan2(rz(1, 0), rz(0, 0));
  return a;
}

/// The total incidence angle: between the beam and the inward normal (0 = perpendicular incidence).
inline double incidence_angle(const Pose& kerf, const Pose& beam) noexcept {
  const double c = -kerf.linear().col(2).dot(beam.linear().col(2));
  const double s = kerf.linear().col(2).cross(beam.linear().col(2)).norm();
  return std::atan2(s, c);
}

}  // namespace laserseq::kinematics
