#pragma once
// Private: enumeration of the 2π copies of revolute joints inside their limits.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/solution_set.hpp"

namespace laserseq::kinematics::detail {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kInvTwoPi = 1.0 / kTwoPi;
/// Copies considered per joint: enough for ranges up to 6π (±540°).
inline constexpr int kMaxCopiesPerJoint = 3;
/// Slack at a limit, so that a solution exactly on a limit is not lost to rounding; such a value is clamped.
inline constexpr double kLimitSlack = 1e-12;

/// How many 2π copies of a joint with range [lo, hi] can lie inside it at most.
inline int max_copies(double lo, double hi) noexcept {
  const double n = std::floor((hi - lo) * kInvTwoPi) + 1.0;
  return n > kMaxCopiesPerJoint ? kMaxCopiesPerJoint : static_cast<int>(n);
}

/// floor(x) for |x| < 2^62, without a library call and without a branch.
inline double floor_small(double x) noexcept {
  const double t = static_cast<double>(static_cast<long long>(x));
  return t - (t > x ? 1.0 : 0.0);
}

/// The lowest value v + 2π·k, k an integer, that is >= lo − slack (|v| < 1e6).
inline double lowest_copy(double v, double lo) noexcept {
  return v - kTwoPi * floor_small((v - lo + kLimitSlack) * kInvTwoPi);
}

/// True when some 2π copy of joint value v (revolute) lies in [lo, hi] (up to the slack).
inline bool has_copy_in(double v, double lo, double hi) noexcept {
  if (!(std::abs(v) < 1e6)) return false;  // NaN, inf, or nonsense
  return lowest_copy(v, lo) <= hi + kLimitSlack;
}

/// The values each joint can take among the 2π copies of a solution, and their cartesian product.
template <int N>
struct CopyCandidates {
  double value[N][kMaxCopiesPerJoint];  ///< candidates of each joint, in increasing order
  int count[N];                         ///< how many of them

  /// Joint j is revolute with value v: keeps every v + 2π·k in [lo, hi]; false when there is none.
  bool set_revolute(int j, double v, double lo, double hi) noexcept {
    if (!(std::abs(v) < 1e6)) return false;  // NaN, inf, or nonsense
    const double x = lowest_copy(v, lo);
    const double top = hi + kLimitSlack;
    count[j] = (x <= top) + (x + kTwoPi <= top) + (x + 2 * kTwoPi <= top);
    value[j][0] = x < lo ? lo : (x > hi ? hi : x);
    value[j][1] = x + kTwoPi > hi ? hi : x + kTwoPi;
    value[j][2] = x + 2 * kTwoPi > hi ? hi : x + 2 * kTwoPi;
    return count[j] > 0;
  }
  /// Joint j is prismatic with value v: keeps v if it is in [lo, hi].
  bool set_fixed(int j, double v, double lo, double hi) noexcept {
    count[j] = (v >= lo - kLimitSlack && v <= hi + kLimitSlack) ? 1 : 0;
    value[j][0] = v < lo ? lo : (v > hi ? hi : v);
    return count[j] > 0;
  }
  /// Appends the cartesian product of the candidates; returns how many were appended.
  template <std::size_t Cap>
  int append_all(SolutionSet<N, Cap>& out) const noexcept {
    // Written straight into the output slots, element by element: building a vector and copying it would
    // reload just-stored doubles as packed values (a store-forwarding stall).
    int idx[N] = {};
    int appended = 0;
    for (;;) {
      auto* slot = out.append_slot();
      if (slot == nullptr) break;
      for (int j = 0; j < N; ++j) (*slot)[j] = value[j][idx[j]];
      ++appended;
      int j = 0;  // odometer step
      while (j < N && ++idx[j] == count[j]) idx[j++] = 0;
      if (j == N) break;
    }
    return appended;
  }
};

/// Appends to `out` every vector q + 2π·k (k an integer vector, nonzero only on joints whose bit is set in
/// `revolute_mask`) inside `limits`; returns how many were appended. Joints not in the mask are only
/// checked. A non-finite q appends nothing. Values within the rounding slack of a limit are clamped onto it.
template <int N, std::size_t Cap, class Vec>
inline int append_with_copies(const Vec& q, const JointLimits<N>& limits, std::uint32_t revolute_mask,
                              SolutionSet<N, Cap>& out) noexcept {
  CopyCandidates<N> c;
  for (int j = 0; j < N; ++j) {
    const bool ok = ((revolute_mask >> j) & 1u) ? c.set_revolute(j, q[j], limits.lower[j], limits.upper[j])
                                                : c.set_fixed(j, q[j], limits.lower[j], limits.upper[j]);
    if (!ok) return 0;
  }
  return c.append_all(out);
}

/// Wraps an angle into [-π, π).
inline double wrap_angle(double a) noexcept { return a - kTwoPi * std::floor((a + std::numbers::pi) * kInvTwoPi); }

}  // namespace laserseq::kinematics::detail
