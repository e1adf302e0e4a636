#pragma once
/// @file
/// Process data of a contour: speed, incidence-angle limits and the range of the rotation about the beam.
/// Angles follow docs/design.md (Conventions): travel angle α about the kerf y axis, work angle β about the
/// tilted kerf x axis, Z_R about the beam.

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>

#include "laserseq/core/error.hpp"

namespace laserseq::geometry {

/// Degrees to radians.
inline constexpr double deg_to_rad(double deg) noexcept { return deg * (std::numbers::pi / 180.0); }
/// Radians to degrees.
inline constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }

/// The incidence angles a process tolerates: a box in (α, β), or a cone about the inward normal.
struct IncidenceLimits {
  /// How the limits are expressed.
  enum class Shape {
    kTravelWork,  ///< α in [travel_min, travel_max] and β in [work_min, work_max]
    kCone,        ///< the total angle between beam and inward normal at most `cone`
  };
  Shape shape = Shape::kTravelWork;    ///< which of the two forms applies
  double travel_min = deg_to_rad(-6);  ///< lowest travel angle α, rad
  double travel_max = deg_to_rad(6);   ///< highest travel angle α, rad
  double work_min = deg_to_rad(-6);    ///< lowest work angle β, rad
  double work_max = deg_to_rad(6);     ///< highest work angle β, rad
  double cone = deg_to_rad(6);         ///< cone half-angle, rad (used when shape == kCone)

  /// Symmetric box limits |α| <= travel, |β| <= work (rad).
  static IncidenceLimits symmetric(double travel, double work) noexcept {
    IncidenceLimits l;
    l.travel_min = -travel;
    l.travel_max = travel;
    l.work_min = -work;
    l.work_max = work;
    return l;
  }
  /// A cone of half-angle `half_angle` (rad) about the inward normal.
  static IncidenceLimits cone_of(double half_angle) noexcept {
    IncidenceLimits l;
    l.shape = Shape::kCone;
    l.cone = half_angle;
    return l;
  }

  /// True when travel angle α and work angle β (rad) are inside the limits.
  [[nodiscard]] bool admits(double travel, double work) const noexcept {
    if (shape == Shape::kCone) return std::cos(travel) * std::cos(work) >= std::cos(cone);  // angle to -normal
    return travel >= travel_min && travel <= travel_max && work >= work_min && work <= work_max;
  }

  /// Throws laserseq::Error naming `where` when an angle is not finite, lower > upper, or an angle reaches
  /// ±90° (the beam would graze the surface).
  void validate(std::string_view where) const {
    constexpr double kRight = std::numbers::pi / 2;
    auto check_range = [&](const char* name, double lo, double hi) {
      if (!std::isfinite(lo) || !std::isfinite(hi)) fail(where, std::string(name) + " limits must be finite", lo, hi);
      if (lo > hi) fail(where, std::string(name) + " lower limit exceeds upper limit", lo, hi);
      if (!(lo > -kRight && hi < kRight)) fail(where, std::string(name) + " limits must lie inside ±90°", lo, hi);
    };
    if (shape == Shape::kCone) {
      if (!(cone >= 0 && cone < kRight)) fail(where, "cone half-angle must lie in [0°, 90°)", cone, cone);
    } else {
      check_range("travel angle", travel_min, travel_max);
      check_range("work angle", work_min, work_max);
    }
  }

 private:
  [[noreturn]] static void fail(std::string_view where, const std::string& what, double lo, double hi) {
    std::ostringstream s;
    s << where << ": " << what << " (" << rad_to_deg(lo) << "° … " << rad_to_deg(hi) << "°)";
    throw Error(s.str());
  }
};

/// What a contour needs from the process: its speed, incidence limits and the range of Z_R.
struct ProcessData {
  double speed = 0.1;                       ///< processing speed of the spot along the contour, m/s
  IncidenceLimits incidence;                ///< default ±6° travel and work (remote fusion cutting)
  double rotation_min = -std::numbers::pi;  ///< lowest Z_R, rad (default: full circle, the beam is round)
  double rotation_max = std::numbers::pi;   ///< highest Z_R, rad

  /// Throws laserseq::Error naming `where` for a non-positive or infinite speed, bad incidence limits, or a
  /// Z_R range that is empty, not finite or wider than a full turn.
  void validate(std::string_view where) const {
    if (!(speed > 0) || !std::isfinite(speed)) {
      std::ostringstream s;
      s << where << ": speed must be positive and finite (value " << speed << " m/s)";
      throw Error(s.str());
    }
    incidence.validate(where);
    if (!std::isfinite(rotation_min) || !std::isfinite(rotation_max) || rotation_min > rotation_max ||
        rotation_max - rotation_min > 2 * std::numbers::pi + 1e-12) {
      std::ostringstream s;
      s << where << ": Z_R range must be finite, lower <= upper and at most 360° wide (" << rad_to_deg(rotation_min)
        << "° … " << rad_to_deg(rotation_max) << "°)";
      throw Error(s.str());
    }
  }

  /// True when Z_R may take every value (the range spans a full turn).
  [[nodiscard]] bool full_rotation() const noexcept {
    return rotation_max - rotation_min >= 2 * std::numbers::pi - 1e-12;
  }
};

}  // namespace laserseq::geometry
