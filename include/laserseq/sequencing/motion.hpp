#pragma once
/// @file
/// Timing of motion under joint speed and acceleration limits (docs/design.md, "Motion"): the rest-to-rest
/// move between two configurations as a plan times it — along the straight joint-space line, every joint
/// synchronised (all start and stop together), time-optimal under the tightest joint's limits — and the
/// accelerations of a time-stamped trajectory, measured the way the plan checker measures them.
///
/// Example:
/// @code
/// const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
/// const auto move = laserseq::sequencing::MoveProfile::rest_to_rest(q_exit, q_entry, sys.limits());
/// for (double t = 0; t < move.duration(); t += 0.004) send(move.position(t), move.velocity(t));
/// @endcode

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/cost/metrics.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/kinematics/joint_limits.hpp"

namespace laserseq::sequencing {

/// The time of the rest-to-rest move of the first `kJoints` joints from a to b, synchronised and
/// time-optimal (cost::synchronized_move_time) at their speed limits and at `share` of their acceleration
/// limits; `limiting`, when given, gets the joint whose acceleration bounds it most.
template <int kJoints, class Limits, class A, class B>
[[nodiscard]] double rest_to_rest_time(const Limits& limits, const A& a, const B& b, double share,
                                       int* limiting = nullptr) {
  double tv = 0, ta = -1;
  for (int j = 0; j < kJoints; ++j) {
    const double d = std::abs(b[j] - a[j]);
    tv = std::max(tv, d / limits.max_velocity[j]);
    const double t = d / (share * limits.max_acceleration[j]);
    if (t > ta) {
      ta = t;
      if (limiting) *limiting = j;
    }
  }
  return cost::synchronized_move_time(tv, ta);
}

/// A rest-to-rest move a → b along the straight line in joint space: q(t) = a + s(t)·(b − a), with the path
/// fraction s going from 0 to 1. With acceleration limits s follows the time-optimal trapezoid (or triangle)
/// of the tightest joint — ṡ ≤ min_j v_j / |Δq_j|, |s̈| ≤ min_j a_j / |Δq_j| — so that its duration is
/// cost::synchronized_move_time and no joint exceeds its speed or acceleration; without them s is linear
/// (every joint at constant speed, the slowest at its limit: the per-joint time), and the speed steps at
/// the ends are left to the controller. A zero-length move takes no time. A plain value; cheap to copy.
class MoveProfile {
 public:
  /// The move a → b under `max_velocity` and `max_acceleration` (one per joint; an empty or all-zero
  /// `max_acceleration`: speed limits only). Throws laserseq::Error for vectors of different sizes, a limit
  /// that is not positive and finite, or a configuration that is not finite.
  static MoveProfile rest_to_rest(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                                  const Eigen::Ref<const Eigen::VectorXd>& max_velocity,
                                  const Eigen::Ref<const Eigen::VectorXd>& max_acceleration) {
    const Eigen::Index n = a.size();
    const bool accelerated = max_acceleration.size() > 0 && !max_acceleration.isZero(0.0);
    if (b.size() != n || max_velocity.size() != n || (max_acceleration.size() != 0 && max_acceleration.size() != n))
      throw Error("MoveProfile: the configurations and the limits must have one value per joint");
    MoveProfile m;
    m.a_ = a;
    m.d_ = b - a;
    double tau_v = 0, tau_a = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!std::isfinite(a[j]) || !std::isfinite(b[j])) throw Error("MoveProfile: a configuration is not finite");
      if (!(max_velocity[j] > 0) || !std::isfinite(max_velocity[j]))
        throw Error("MoveProfile: joint " + std::to_string(j + 1) + ": speed limit must be positive and finite");
      if (accelerated && (!(max_acceleration[j] > 0) || !std::isfinite(max_acceleration[j])))
        throw Error("MoveProfile: joint " + std::to_string(j + 1) + ": acceleration limit must be positive and finite");
      const double d = std::abs(m.d_[j]);
      tau_v = std::max(tau_v, d / max_velocity[j]);
      if (accelerated) tau_a = std::max(tau_a, d / max_acceleration[j]);
    }
    m.accelerated_ = accelerated;
    m.duration_ = cost::synchronized_move_time(tau_v, tau_a);
    if (!(m.duration_ > 0)) {
      m.duration_ = 0;
      return m;
    }
    if (!accelerated || !(tau_a > 0)) {
      m.accelerated_ = false;
      m.peak_ = 1.0 / m.duration_;
      m.ramp_ = 0;
      return m;
    }
    m.rate_ = 1.0 / tau_a;  // s̈ of the tightest joint
    if (tau_v * tau_v <= tau_a) {
      m.ramp_ = 0.5 * m.duration_;  // triangle
      m.peak_ = m.rate_ * m.ramp_;
    } else {
      m.peak_ = 1.0 / tau_v;
      m.ramp_ = m.peak_ / m.rate_;
    }
    return m;
  }

  /// The move a → b within a model's joint limits (with its accelerations when it has them).
  template <int N>
  static MoveProfile rest_to_rest(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                                  const kinematics::JointLimits<N>& limits) {
    return rest_to_rest(a, b, limits.max_velocity, limits.has_acceleration() ? Eigen::VectorXd(limits.max_acceleration)
                                                                             : Eigen::VectorXd());
  }

  /// The duration, s.
  [[nodiscard]] double duration() const noexcept { return duration_; }
  /// True when timed with acceleration limits (a trapezoid or a triangle; false also for a zero-length move).
  [[nodiscard]] bool accelerated() const noexcept { return accelerated_; }
  /// The time spent accelerating (and again braking), s; 0 without acceleration limits.
  [[nodiscard]] double ramp_time() const noexcept { return ramp_; }
  /// True when the path fraction never reaches a cruise (a triangle profile).
  [[nodiscard]] bool triangular() const noexcept { return accelerated_ && 2 * ramp_ >= duration_ * (1 - 1e-12); }

  /// The path fraction s(t) in [0, 1] (t clamped to [0, duration]).
  [[nodiscard]] double fraction(double t) const noexcept {
    if (!(duration_ > 0)) return 1.0;
    t = std::clamp(t, 0.0, duration_);
    if (!accelerated_) return t / duration_;
    if (t <= ramp_) return 0.5 * rate_ * t * t;
    if (t >= duration_ - ramp_) {
      const double r = duration_ - t;
      return 1.0 - 0.5 * rate_ * r * r;
    }
    return 0.5 * rate_ * ramp_ * ramp_ + peak_ * (t - ramp_);
  }
  /// ṡ(t), 1/s (0 outside [0, duration]; without acceleration limits constant inside).
  [[nodiscard]] double fraction_rate(double t) const noexcept {
    if (!(duration_ > 0) || t < 0 || t > duration_) return 0.0;
    if (!accelerated_) return peak_;
    if (t <= ramp_) return rate_ * t;
    if (t >= duration_ - ramp_) return rate_ * (duration_ - t);
    return peak_;
  }
  /// s̈(t), 1/s² (0 outside the ramps and without acceleration limits).
  [[nodiscard]] double fraction_acceleration(double t) const noexcept {
    if (!accelerated_ || !(duration_ > 0) || t < 0 || t > duration_) return 0.0;
    if (t < ramp_) return rate_;
    if (t > duration_ - ramp_) return -rate_;
    return 0.0;
  }
  /// The time at which the path fraction is s (s clamped to [0, 1]): the inverse of `fraction`.
  [[nodiscard]] double time_at(double s) const noexcept {
    if (!(duration_ > 0)) return 0.0;
    s = std::clamp(s, 0.0, 1.0);
    if (!accelerated_) return s * duration_;
    const double s_ramp = 0.5 * rate_ * ramp_ * ramp_;
    if (s <= s_ramp) return std::sqrt(2.0 * s / rate_);
    if (s >= 1.0 - s_ramp) return duration_ - std::sqrt(2.0 * std::max(0.0, 1.0 - s) / rate_);
    return ramp_ + (s - s_ramp) / peak_;
  }

  /// The configuration at time t.
  [[nodiscard]] Eigen::VectorXd position(double t) const { return a_ + fraction(t) * d_; }
  /// The joint velocities at time t.
  [[nodiscard]] Eigen::VectorXd velocity(double t) const { return fraction_rate(t) * d_; }
  /// The joint accelerations at time t.
  [[nodiscard]] Eigen::VectorXd acceleration(double t) const { return fraction_acceleration(t) * d_; }
  /// The start configuration.
  [[nodiscard]] const Eigen::VectorXd& start() const noexcept { return a_; }
  /// b − a.
  [[nodiscard]] const Eigen::VectorXd& displacement() const noexcept { return d_; }

 private:
  MoveProfile() = default;
  Eigen::VectorXd a_, d_;
  double duration_ = 0, ramp_ = 0, peak_ = 0, rate_ = 0;
  bool accelerated_ = false;
};

/// The acceleration of every joint at every sample of a time-stamped trajectory, as the plan checker measures
/// it: at sample i, (v_{i+½} − v_{i−½}) / ((t_{i+1} − t_{i−1}) / 2) with v_{i±½} the mean velocities of the
/// steps either side; at the ends the trajectory is at rest at its first and last sample (the moves before
/// and after a task are rest to rest), so there the change from rest over half the first (last) step —
/// 2 (q₁ − q₀) / h₀², the constant acceleration from rest at t₀ that covers the first step. Samples with
/// equal times are skipped (a zero step is a repeated sample). One column per sample.
[[nodiscard]] inline Eigen::MatrixXd sample_accelerations(std::span<const io::TrajectoryPoint> traj) {
  const std::size_t n = traj.size();
  if (n == 0) return {};
  const Eigen::Index dof = traj.front().q.size();
  Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(dof, static_cast<Eigen::Index>(n));
  if (n < 2) return acc;
  // The velocity of step i (samples i → i+1) and its length; zero-length steps carry the previous velocity.
  std::vector<Eigen::VectorXd> v(n - 1);
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = traj[i + 1].t - traj[i].t;
    v[i] = h[i] > 0 ? Eigen::VectorXd((traj[i + 1].q - traj[i].q) / h[i]) : Eigen::VectorXd::Zero(dof);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool first = i == 0, last = i + 1 == n;
    const Eigen::VectorXd vin = first ? Eigen::VectorXd::Zero(dof) : v[i - 1];
    const Eigen::VectorXd vout = last ? Eigen::VectorXd::Zero(dof) : v[i];
    const double hin = first ? 0.0 : h[i - 1], hout = last ? 0.0 : h[i];
    const double span = 0.5 * (hin + hout);
    if (span > 0) acc.col(static_cast<Eigen::Index>(i)) = (vout - vin) / span;
  }
  return acc;
}

}  // namespace laserseq::sequencing
