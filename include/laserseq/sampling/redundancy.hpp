#pragma once
/// @file
/// The redundancy vector q_PS = [β, α, Z_R, φ1, φ2, δ] of a remote laser cell and the limits it is sampled in.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/geometry/process.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/kinematics/joint_limits.hpp"

namespace laserseq::sampling {

/// Number of redundant parameters of the remote laser cell (β, α, Z_R, φ1, φ2, δ).
inline constexpr int kRedundancyDim = 6;

/// A point of the unit cube [0, 1)^6, the common currency of the sequence-based samplers.
using UnitPoint = std::array<double, kRedundancyDim>;

/// One redundancy sample q_PS = [β, α, Z_R, φ1, φ2, δ], SI units (rad, rad, rad, rad, rad, m).
/// A plain value type.
struct RedundancySample {
  double work = 0;                         ///< β, work angle about the (tilted) kerf x axis, rad
  double travel = 0;                       ///< α, travel angle about the kerf y axis, rad
  double rotation = 0;                     ///< Z_R, rotation about the beam, rad
  Eigen::Vector3d scanner = Eigen::Vector3d::Zero();  ///< (φ1, φ2) mechanical, rad, and δ, m

  /// The incidence angles (α, β, Z_R) of the sample, for `kinematics::beam_frame`.
  [[nodiscard]] kinematics::Incidence incidence() const noexcept { return {travel, work, rotation}; }
  /// q_PS in its documented order [β, α, Z_R, φ1, φ2, δ].
  [[nodiscard]] Eigen::Matrix<double, 6, 1> vector() const noexcept {
    Eigen::Matrix<double, 6, 1> v;
    v << work, travel, rotation, scanner;
    return v;
  }
};

/// Where q_PS may lie: incidence limits (a box on (α, β) or a cone about the inward normal), the Z_R range
/// and the scanner joint ranges. A plain value type, immutable in use: share it between threads.
///
/// `map_unit` turns a point of [0, 1)^6 into a sample inside the limits: for a box, β and α are affine in
/// u[0] and u[1]; for a cone, u[0] and u[1] pick a beam direction uniformly in *solid angle* over the cap
/// (u[0] the polar coordinate, u[1] the azimuth), so uniform points give uniform beam directions. Z_R and
/// the scanner joints are affine in u[2] … u[5].
struct RedundancyLimits {
  geometry::IncidenceLimits incidence;             ///< box on (α, β) or cone, rad
  double rotation_min = -std::numbers::pi;         ///< lowest Z_R, rad
  double rotation_max = std::numbers::pi;          ///< highest Z_R, rad
  Eigen::Vector3d scanner_lower = Eigen::Vector3d::Zero();  ///< lowest (φ1, φ2, δ)
  Eigen::Vector3d scanner_upper = Eigen::Vector3d::Zero();  ///< highest (φ1, φ2, δ)

  /// Limits from a contour's process data and the scanner's joint limits. Throws laserseq::Error when
  /// either is invalid.
  static RedundancyLimits from(const geometry::ProcessData& process, const kinematics::JointLimits<3>& scanner) {
    process.validate("RedundancyLimits::from process");
    scanner.validate("RedundancyLimits::from scanner limits");
    RedundancyLimits l;
    l.incidence = process.incidence;
    l.rotation_min = process.rotation_min;
    l.rotation_max = process.rotation_max;
    l.scanner_lower = scanner.lower;
    l.scanner_upper = scanner.upper;
    return l;
  }

  /// Throws laserseq::Error naming `where` for bad incidence limits, a bad Z_R range or scanner range.
  void validate(std::string_view where) const {
    geometry::ProcessData p;
    p.incidence = incidence;
    p.rotation_min = rotation_min;
    p.rotation_max = rotation_max;
    p.validate(where);
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(scanner_lower[j]) || !std::isfinite(scanner_upper[j]) || scanner_lower[j] > scanner_upper[j])
        throw Error(std::string(where) + ": scanner joint " + std::to_string(j + 1) +
                    " range must be finite with lower <= upper");
    }
  }

  /// The sample for a point u of [0, 1)^6 (see the class comment). Allocation-free.
  [[nodiscard]] RedundancySample map_unit(const UnitPoint& u) const noexcept {
    RedundancySample s;
    if (incidence.shape == geometry::IncidenceLimits::Shape::kCone) {
      // Uniform on the spherical cap of half-angle θ around the inward normal: cos t uniform in [cos θ, 1].
      const double cos_t = 1.0 - u[0] * (1.0 - std::cos(incidence.cone));
      const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
      const double psi = 2.0 * std::numbers::pi * u[1];
      // Beam direction in the kerf frame d = (−cos β sin α, sin β, −cos β cos α).
      const double dx = sin_t * std::cos(psi), dy = sin_t * std::sin(psi);
      s.work = std::asin(std::clamp(dy, -1.0, 1.0));
      s.travel = std::atan2(-dx, cos_t);
    } else {
      s.work = incidence.work_min + (incidence.work_max - incidence.work_min) * u[0];
      s.travel = incidence.travel_min + (incidence.travel_max - incidence.travel_min) * u[1];
    }
    s.rotation = rotation_min + (rotation_max - rotation_min) * u[2];
    for (int j = 0; j < 3; ++j)
      s.scanner[j] = scanner_lower[j] + (scanner_upper[j] - scanner_lower[j]) * u[static_cast<std::size_t>(3 + j)];
    return s;
  }

  /// True when the sample lies inside every limit, each widened by `tol` (rad or m). Z_R is compared
  /// modulo 2π when the range is narrower than a full turn.
  [[nodiscard]] bool admits(const RedundancySample& s, double tol = 0.0) const noexcept {
    if (!admits_incidence(s.travel, s.work, tol)) return false;
    if (!admits_rotation(s.rotation, tol)) return false;
    for (int j = 0; j < 3; ++j)
      if (!(s.scanner[j] >= scanner_lower[j] - tol && s.scanner[j] <= scanner_upper[j] + tol)) return false;
    return true;
  }

  /// True when (α, β) lies inside the incidence limits widened by `tol` rad.
  [[nodiscard]] bool admits_incidence(double travel, double work, double tol = 0.0) const noexcept {
    if (incidence.shape == geometry::IncidenceLimits::Shape::kCone)
      return std::cos(travel) * std::cos(work) >= std::cos(incidence.cone + tol);
    return travel >= incidence.travel_min - tol && travel <= incidence.travel_max + tol &&
           work >= incidence.work_min - tol && work <= incidence.work_max + tol;
  }

  /// True when Z_R lies in the range widened by `tol` rad (modulo 2π).
  [[nodiscard]] bool admits_rotation(double rotation, double tol = 0.0) const noexcept {
    constexpr double kTwoPi = 2 * std::numbers::pi;
    if (rotation_max - rotation_min >= kTwoPi - 1e-12) return std::isfinite(rotation);
    const double r = rotation_min + std::remainder(rotation - rotation_min - 0.5 * (rotation_max - rotation_min), kTwoPi) +
                     0.5 * (rotation_max - rotation_min);
    return r >= rotation_min - tol && r <= rotation_max + tol;
  }
};

}  // namespace laserseq::sampling
