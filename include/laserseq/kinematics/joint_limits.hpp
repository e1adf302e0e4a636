#pragma once
/// @file
/// Joint position, speed and (optional) acceleration limits of a kinematic model.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>

#include "laserseq/core/error.hpp"

namespace laserseq::kinematics {

/// The limits of an N-joint model, SI units (rad or m, rad/s or m/s, rad/s² or m/s²).
/// A plain value type: immutable once built into a model, so it may be shared between threads.
template <int N>
struct JointLimits {
  static_assert(N > 0, "JointLimits needs a compile-time joint count");
  /// A joint vector of this model.
  using Vector = Eigen::Matrix<double, N, 1>;

  Vector lower = Vector::Constant(-std::numbers::pi);  ///< lowest position of each joint
  Vector upper = Vector::Constant(std::numbers::pi);   ///< highest position of each joint
  Vector max_velocity = Vector::Ones();                ///< speed limit of each joint, > 0
  /// Acceleration limits, all > 0; all zero (the default) when unknown. (A plain vector rather than a
  /// std::optional: GCC's -Wmaybe-uninitialized misfires on copies of an empty optional Eigen vector.)
  Vector max_acceleration = Vector::Zero();

  /// True when acceleration limits are given.
  [[nodiscard]] bool has_acceleration() const noexcept { return !max_acceleration.isZero(0.0); }

  /// Limits given in degrees and degrees per second (datasheet units), converted to rad and rad/s.
  static JointLimits from_degrees(const std::array<double, N>& lower_deg, const std::array<double, N>& upper_deg,
                                  const std::array<double, N>& velocity_deg_s) {
    JointLimits l;
    constexpr double k = std::numbers::pi / 180.0;
    for (int j = 0; j < N; ++j) {
      l.lower[j] = lower_deg[j] * k;
      l.upper[j] = upper_deg[j] * k;
      l.max_velocity[j] = velocity_deg_s[j] * k;
    }
    l.validate("JointLimits::from_degrees");
    return l;
  }

  /// Symmetric limits ±range on every joint, with one speed for all.
  static JointLimits symmetric(double range, double velocity) {
    JointLimits l;
    l.lower.setConstant(-range);
    l.upper.setConstant(range);
    l.max_velocity.setConstant(velocity);
    l.validate("JointLimits::symmetric");
    return l;
  }

  /// True when every joint of q lies in [lower - tol, upper + tol] (false for NaN).
  template <class Derived>
  [[nodiscard]] bool contains(const Eigen::MatrixBase<Derived>& q, double tol = 0.0) const noexcept {
    for (int j = 0; j < N; ++j) {
      if (!(q[j] >= lower[j] - tol && q[j] <= upper[j] + tol)) return false;
    }
    return true;
  }

  /// Throws laserseq::Error naming `where`, the joint and the value when a limit is NaN or infinite, a lower
  /// limit exceeds its upper one, or a speed or acceleration is not positive.
  void validate(std::string_view where) const {
    auto fail = [&](int j, std::string_view what, double value) {
      std::ostringstream s;
      s << where << ": joint " << (j + 1) << ": " << what << " (value " << value << ")";
      throw Error(s.str());
    };
    for (int j = 0; j < N; ++j) {
      if (!std::isfinite(lower[j])) fail(j, "lower limit is not finite", lower[j]);
      if (!std::isfinite(upper[j])) fail(j, "upper limit is not finite", upper[j]);
      if (lower[j] > upper[j]) fail(j, "lower limit exceeds upper limit", lower[j]);
      if (!(max_velocity[j] > 0.0) || !std::isfinite(max_velocity[j]))
        fail(j, "speed limit must be positive and finite", max_velocity[j]);
      if (has_acceleration() && (!(max_acceleration[j] > 0.0) || !std::isfinite(max_acceleration[j])))
        fail(j, "acceleration limit must be positive and finite (or all zero: unknown)", max_acceleration[j]);
    }
  }
};

/// Concatenates the limits of two models (robot then scanner), e.g. for the 9 joints of the system.
template <int A, int B>
JointLimits<A + B> concatenate(const JointLimits<A>& a, const JointLimits<B>& b) {
  JointLimits<A + B> l;
  l.lower << a.lower, b.lower;
  l.upper << a.upper, b.upper;
  l.max_velocity << a.max_velocity, b.max_velocity;
  if (a.has_acceleration() && b.has_acceleration()) l.max_acceleration << a.max_acceleration, b.max_acceleration;
  return l;
}

}  // namespace laserseq::kinematics
