#pragma once
/// @file
/// A plan as one continuous program on a controller cycle (io/program.hpp): from the home configuration a
/// move to the first task's entry, every task (laser on) and intertask move (laser off), and a move back
/// home, every joint sampled at t = 0, cycle, 2·cycle, … with its velocity and acceleration, the spot, the
/// incidence and the scanner's field coordinates beside it.
///
/// - Moves are rest-to-rest along the joint-linear path, all joints synchronised, timed by
///   sequencing::MoveProfile (time-optimal trapezoid under the acceleration limits when the system has
///   them, per-joint speed otherwise). An intertask move takes the longer of the plan's time and the
///   profile's (a plan timed without accelerations may be faster than the robot; the report counts those).
/// - Tasks follow a cubic spline per joint through the plan's samples (C²: no acceleration spikes at the
///   samples, which joint-linear interpolation resampled at a few ms would have; exact at every sample). With
///   acceleration limits the robot joints follow a second spline, clamped at rest at the task's ends as the
///   moves either side are (no velocity jump where the laser switches), and the scanner is solved at every
///   cycle for the spot of the natural one (below), so the spot keeps its path and timing; otherwise every
///   joint follows the natural spline.
///   An interval between two samples is joint-linear instead, as the plan defines, where the spline would
///   exceed a joint's speed limit (the plan keeps joints at their limits) or where at a cycle it puts the spot
///   farther than the interpolation tolerance from the polyline through the samples' spots (the contour to the
///   plan's position tolerance, since the samples include every contour vertex). The report counts both.
///   With acceleration limits only the spot takes the joint-linear path there (the scanner solved for it):
///   the robot joints stay on their spline, which a joint-linear interval would kink.
/// - A controller interpolates between cycles: at a sharp corner the cycles straddle the vertex and cut it. A
///   task whose program would pass a sample farther than the interpolation tolerance is retimed so that those
///   samples fall on cycles (each stretch between them rounded up to whole cycles: the task only slows), unless
///   that would slow it by more than `max_retime`; then its misses are reported.
/// - Every segment starts on a cycle: its duration is rounded up to whole cycles (a move is slowed to fill
///   them — its profile stretched in time, so its speeds and accelerations only drop —, a task arrives at
///   its exit before the cycle that starts the next move). So every task's entry configuration is a cycle,
///   the laser switches on cycles, and the program ends exactly on a cycle; the report gives the time added.
///
/// The program checker (sequencing/program_check.hpp) verifies the result without this code.
///
/// Example:
/// @code
/// const auto plan = laserseq::io::read_plan("plan.json");
/// const auto cell = *plan.cell.cell;
/// laserseq::sequencing::ProgramOptions options;
/// options.cycle = 0.004;
/// const auto result = laserseq::sequencing::make_program(plan, cell, laserseq::io::read_contours("c.json"), options);
/// laserseq::io::write_program_files(laserseq::io::ProgramWriters::with_builtins().at("csv"), result.program,
///                                   "program.csv");
/// @endcode

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/io/program.hpp"
#include "laserseq/kinematics/joint_info.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/detail/focus.hpp"
#include "laserseq/sequencing/motion.hpp"

namespace laserseq::sequencing {

/// How a program is built. Plain data; validate() throws naming the field.
struct ProgramOptions {
  double cycle = 0.004;  ///< s, the controller cycle: finite, in (0, 1] (KUKA: 0.004 RSI/IPO_FAST, 0.012 IPO)
  /// The most cycles a program may have (memory: about 300 bytes a cycle for 9 joints): 10⁶ is 66 min at 4 ms.
  std::size_t max_cycles = 1'000'000;
  /// m, how far the spline may put the spot from the samples' polyline at a cycle before the task falls back to
  /// joint-linear interpolation; NaN: the plan's interpolation tolerance (metrics.extra), or 2e-5 m for a plan
  /// that records none or 0.
  double interpolation_tolerance = std::numeric_limits<double>::quiet_NaN();
  bool spline = true;  ///< false: every task joint-linear between its samples (the plan's own definition)
  /// The most a task may be slowed, as a share of its duration, to put the samples the cycles would pass too
  /// far from (sharp corners) on cycles; a task that would need more keeps its times and its misses are
  /// reported (ProgramReport::missed_samples). 0: never retime.
  double max_retime = 0.02;

  /// Throws laserseq::Error naming `where` and the field for a value out of range.
  void validate(const std::string& where) const {
    if (!std::isfinite(cycle) || !(cycle > 0) || cycle > 1.0)
      throw Error(where + ": cycle must be finite and in (0, 1] s (value " + std::to_string(cycle) + ")");
    if (cycle < 1e-6) throw Error(where + ": cycle must be at least 1 µs (value " + std::to_string(cycle) + ")");
    if (max_cycles < 1) throw Error(where + ": max_cycles must be at least 1");
    if (!std::isnan(interpolation_tolerance) && !(interpolation_tolerance > 0 && std::isfinite(interpolation_tolerance)))
      throw Error(where + ": interpolation_tolerance must be positive and finite, or NaN for the plan's");
    if (!(max_retime >= 0) || !std::isfinite(max_retime))
      throw Error(where + ": max_retime must be finite and >= 0 (value " + std::to_string(max_retime) + ")");
  }
};

/// What the builder did besides the program.
struct ProgramReport {
  /// Contours with intervals interpolated joint-linearly (the spline too fast for a joint, or off the path).
  std::vector<std::string> linear_tasks;
  std::size_t intervals = 0;         ///< sample intervals of all tasks
  std::size_t linear_for_speed = 0;  ///< of them joint-linear because the spline exceeds a speed limit there
  std::size_t linear_for_path = 0;   ///< of them joint-linear because the spline leaves the path at a cycle
  /// Of them joint-linear because the spline takes a joint past its position limit at a cycle (a trajectory
  /// that runs along a limit: the samples are within it, the cubic between them overshoots).
  std::size_t linear_for_limits = 0;
  /// m, the largest spot distance from the samples' polyline at a cycle on a spline interval
  double max_spline_deviation = 0;
  double interpolation_tolerance = 0;     ///< m, the tolerance the tasks were held to
  /// Contours retimed so that samples the cycles would pass too far from (sharp corners) fall on cycles.
  std::vector<std::string> retimed_tasks;
  double retimed_by = 0;         ///< s, the time that added to those tasks in all
  double max_slowdown = 1;       ///< the largest factor a stretch of a retimed task was slowed by (1: none)
  /// Samples the program passes farther than the tolerance from (tasks that would need more than
  /// max_retime to put them on cycles: a cycle too long for the contour's curvature)
  std::size_t missed_samples = 0;
  double max_sample_miss = 0;    ///< m, the largest distance of a sample's spot from the program's path
  std::size_t moves_lengthened = 0;       ///< intertask moves whose profile is longer than the plan's time
  double lengthened_by = 0;               ///< s, Σ of those differences
  double rounding = 0;                    ///< s, time added by rounding every segment up to whole cycles
  double unrounded_duration = 0;          ///< s, Σ of the segments' own durations
};

/// A program and its report.
struct ProgramResult {
  io::Program program;   ///< the program
  ProgramReport report;  ///< how it was built
};

namespace detail {

// A cubic spline per joint through (t_k, q_k): second derivatives M from the tridiagonal system, with natural
// ends (M = 0). With joints marked in `at_rest`, a second set of second derivatives clamps those joints at
// rest, their velocity zero at the first and the last sample (the moves either side are rest to rest: a
// robot joint that left the task at speed would jump in velocity at the laser switch); eval_at_rest gives
// it. make_program takes the robot joints from that one and solves the scanner for the natural spline's
// spot, so that the spot keeps the natural spline's path and timing while the robot starts from rest.
class TaskSpline {
 public:
  // `linear`: joint-linear throughout. Otherwise the spline, and joint-linear on every interval where the
  // spline's speed (either spline's) exceeds `max_velocity` for some joint (its extremes over an interval are
  // at the ends or where the acceleration, linear in t, is zero), where the plan's samples keep a joint at
  // its limit.
  TaskSpline(const std::vector<io::TrajectoryPoint>& samples, double t_first, bool linear,
             const Eigen::VectorXd& max_velocity, const std::vector<bool>& at_rest = {})
      : samples_(&samples), t0_(t_first) {
    const auto& s_ = *samples_;
    const std::size_t n = s_.size();
    const Eigen::Index dof = s_.front().q.size();
    m_.assign(n, Eigen::VectorXd::Zero(dof));
    linear_.assign(n - 1, linear || n < 3);
    fast_ = linear_;
    if (linear || n < 3) return;
    clamp_ = Eigen::ArrayXd::Zero(dof);
    for (Eigen::Index j = 0; j < dof; ++j)
      clamp_[j] = static_cast<std::size_t>(j) < at_rest.size() && at_rest[static_cast<std::size_t>(j)] ? 1.0 : 0.0;
    solve(Eigen::ArrayXd::Zero(dof), m_);
    if ((clamp_ > 0).any()) solve(clamp_, m_rest_);
    for (std::size_t i = 0; i + 1 < n; ++i)
      linear_[i] = too_fast(i, m_, max_velocity) || (!m_rest_.empty() && too_fast(i, m_rest_, max_velocity));
    fast_ = linear_;
  }
  // Moves `at` to the interval holding τ, as eval would, without evaluating.
  void seek(double tau, std::size_t& at) const {
    const auto& s_ = *samples_;
    const double t = t0_ + tau;
    while (at + 2 < s_.size() && s_[at + 1].t <= t) ++at;
  }
  // Interval i (samples i → i + 1) joint-linear from now on.
  void make_linear(std::size_t i) { linear_.at(i) = true; }
  [[nodiscard]] bool linear(std::size_t i) const { return linear_.at(i); }
  [[nodiscard]] std::size_t intervals() const noexcept { return linear_.size(); }
  [[nodiscard]] std::size_t linear_intervals() const noexcept {
    return static_cast<std::size_t>(std::count(linear_.begin(), linear_.end(), true));
  }
  [[nodiscard]] double duration() const noexcept { return samples_->back().t - t0_; }
  // Whether some joints are clamped at rest (eval_at_rest differs from eval).
  [[nodiscard]] bool clamped() const noexcept { return !m_rest_.empty(); }
  // The largest |acceleration| / limit of the clamped joints on their spline (0 when none is clamped or
  // `limit` is empty): at the samples, where a cubic's acceleration has its extremes, on spline intervals.
  [[nodiscard]] double acceleration_ratio(const Eigen::VectorXd& limit) const {
    if (m_rest_.empty() || limit.size() == 0) return 0.0;
    double worst = 0;
    for (std::size_t i = 0; i + 1 < m_rest_.size(); ++i) {
      if (fast_[i]) continue;
      for (Eigen::Index j = 0; j < limit.size() && j < m_rest_[i].size(); ++j) {
        if (!(clamp_[j] > 0) || !(limit[j] > 0)) continue;
        worst = std::max({worst, std::abs(m_rest_[i][j]) / limit[j], std::abs(m_rest_[i + 1][j]) / limit[j]});
      }
    }
    return worst;
  }
  // Position, velocity, acceleration at τ (from the task's start) on the natural spline; τ beyond the end
  // holds the exit at rest.
  void eval(double tau, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd, std::size_t& at) const {
    eval_with(m_, linear_, tau, q, qd, qdd, at);
  }
  // The same on the spline whose `at_rest` joints are clamped (eval when none is), joint-linear only where a
  // spline is too fast: make_linear (the natural spline off the path) does not apply to it — make_program
  // solves the scanner for eval's spot, the robot keeps its smooth path.
  void eval_at_rest(double tau, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd, std::size_t& at) const {
    eval_with(m_rest_.empty() ? m_ : m_rest_, fast_, tau, q, qd, qdd, at);
  }

 private:
  // Row i: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (Δ_i / h_i − Δ_{i-1} / h_{i-1}); a
  // clamped end (clamp = 1): 2 h₀ M₀ + h₀ M₁ = 6 Δ₀ / h₀, h M_{n−2} + 2 h M_{n−1} = −6 Δ / h (the last
  // step's); a natural one (clamp = 0): M = 0. Thomas' algorithm, per joint (the end rows differ).
  void solve(const Eigen::ArrayXd& clamp, std::vector<Eigen::VectorXd>& m) const {
    const auto& s_ = *samples_;
    const std::size_t n = s_.size();
    const Eigen::Index dof = clamp.size();
    auto step = [&](std::size_t i) { return s_[i + 1].t - s_[i].t; };
    auto rate = [&](std::size_t i) -> Eigen::ArrayXd { return ((s_[i + 1].q - s_[i].q) / step(i)).array(); };
    std::vector<Eigen::ArrayXd> c(n, Eigen::ArrayXd::Zero(dof)), d(n, Eigen::ArrayXd::Zero(dof));
    c[0] = clamp * 0.5;  // row 0 divided by its diagonal: clamped b = 2 h₀, c = h₀; natural b = 1, c = 0
    d[0] = clamp * (3.0 / step(0)) * rate(0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = step(i - 1), h1 = step(i);
      const Eigen::ArrayXd rhs = 6.0 * (rate(i) - rate(i - 1));
      const Eigen::ArrayXd b = 2.0 * (h0 + h1) - h0 * c[i - 1];
      c[i] = h1 / b;
      d[i] = (rhs - h0 * d[i - 1]) / b;
    }
    const double hl = step(n - 2);  // row n − 1: clamped a = h, b = 2 h; natural a = 0, b = 1
    const Eigen::ArrayXd b = clamp * (2.0 * hl - hl * c[n - 2]) + (1.0 - clamp);
    d[n - 1] = clamp * (-6.0 * rate(n - 2) - hl * d[n - 2]) / b;
    m.assign(n, Eigen::VectorXd::Zero(dof));
    m[n - 1] = d[n - 1].matrix();
    for (std::size_t i = n - 1; i-- > 0;) m[i] = (d[i] - c[i] * m[i + 1].array()).matrix();
  }
  // Whether the spline of second derivatives m is faster than max_velocity on interval i for some joint.
  bool too_fast(std::size_t i, const std::vector<Eigen::VectorXd>& m, const Eigen::VectorXd& max_velocity) const {
    const auto& s_ = *samples_;
    const double h = s_[i + 1].t - s_[i].t;
    for (Eigen::Index j = 0; j < m[i].size(); ++j) {
      const double ma = m[i][j], mb = m[i + 1][j], slope = (s_[i + 1].q[j] - s_[i].q[j]) / h;
      // q'(u) = slope − ma (h/3 − u + u²/(2h)) − mb (h/6 − u²/(2h)), u ∈ [0, h] from the interval's start.
      auto speed = [&](double u) { return slope - ma * (h / 3 - u + u * u / (2 * h)) - mb * (h / 6 - u * u / (2 * h)); };
      double top = std::max(std::abs(speed(0)), std::abs(speed(h)));
      if (ma != mb) {
        const double u = ma * h / (ma - mb);
        if (u > 0 && u < h) top = std::max(top, std::abs(speed(u)));
      }
      if (top > max_velocity[j]) return true;
    }
    return false;
  }
  void eval_with(const std::vector<Eigen::VectorXd>& m, const std::vector<bool>& linear, double tau,
                 Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd, std::size_t& at) const {
    const auto& s_ = *samples_;
    const double t = t0_ + tau;
    if (t >= s_.back().t) {
      q = s_.back().q;
      qd.setZero(q.size());
      qdd.setZero(q.size());
      return;
    }
    while (at + 2 < s_.size() && s_[at + 1].t <= t) ++at;
    const auto& a = s_[at];
    const auto& b = s_[at + 1];
    const double h = b.t - a.t, u = t - a.t, w = b.t - t;
    if (linear[at]) {
      q = a.q + (b.q - a.q) * (u / h);
      qd = (b.q - a.q) / h;
      qdd.setZero(q.size());
      return;
    }
    const Eigen::VectorXd& ma = m[at];
    const Eigen::VectorXd& mb = m[at + 1];
    q = ma * (w * w * w / (6 * h)) + mb * (u * u * u / (6 * h)) + (a.q / h - ma * (h / 6)) * w +
        (b.q / h - mb * (h / 6)) * u;
    qd = -ma * (w * w / (2 * h)) + mb * (u * u / (2 * h)) - (a.q / h - ma * (h / 6)) + (b.q / h - mb * (h / 6));
    qdd = ma * (w / h) + mb * (u / h);
  }

  const std::vector<io::TrajectoryPoint>* samples_;
  double t0_;
  std::vector<bool> linear_, fast_;  // per interval: joint-linear; of them, those where a spline is too fast
  std::vector<Eigen::VectorXd> m_, m_rest_;
  Eigen::ArrayXd clamp_;  // per joint: 1 where clamped at rest
};

inline double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp(ab.dot(p - a) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Whole cycles that hold `duration` (a duration within 1e-9 of a multiple is that multiple).
inline std::size_t cycles_for(double duration, double cycle) {
  if (!(duration > 0)) return 0;
  if (!(duration / cycle < 1e12))  // before the cast: no program has that many cycles (max_cycles refuses it)
    throw Error("make_program: a segment of " + std::to_string(duration) + " s has more cycles than any program");
  return static_cast<std::size_t>(std::ceil(duration / cycle - 1e-9));
}

// The world-frame normal of the contour point nearest to p (a window search from `hint`), or NaN.
inline Vec3 nearest_normal(const geometry::Contour& c, const Vec3& p, std::size_t& hint) {
  const std::size_t n = c.size();
  std::size_t best = hint;
  double best_d = std::numeric_limits<double>::infinity();
  const bool full = hint >= n;
  const std::size_t lo = full ? 0 : (hint > 40 ? hint - 40 : 0), hi = full ? n : std::min(n, hint + 41);
  for (std::size_t i = lo; i < hi; ++i) {
    const double d = (c.point(i) - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  if (!full && (best == lo || best + 1 == hi) && !(lo == 0 && hi == n)) {  // at the window's edge: search everything
    hint = n;
    return nearest_normal(c, p, hint);
  }
  hint = best;
  return c.normal(best);
}

// How a task is interpolated (make_program's step per task): a spline on the plan's times, joint-linear where
// it is too fast or off the path, retimed at its corners. `Spot` maps a configuration to the world spot.
template <class Spot>
struct TaskInterpolation {
  Spot spot;
  Eigen::VectorXd max_velocity;
  double cycle, tolerance, max_retime;
  std::vector<bool> at_rest;  // per joint: the spline clamped at rest at the task's ends (TaskSpline)
  Eigen::VectorXd max_acceleration;  // per joint, or empty: the limits of the clamped joints' accelerations
  Eigen::VectorXd lower, upper;      // per joint: the position limits

  struct Stats {
    std::size_t intervals = 0, fast = 0, off_path = 0, off_limits = 0;
    double deviation = 0;
  };

  // The spline on `traj` with its joint-linear intervals: where it is too fast for a joint (the spline's
  // constructor), and where it puts the spot at a cycle farther than the tolerance from the samples' polyline
  // (the plan's own interpolation there).
  TaskSpline spline_on(const std::vector<io::TrajectoryPoint>& traj, const std::vector<Vec3>& knots, bool linear,
                       Stats& stats) const {
    TaskSpline spline(traj, traj.front().t, linear, max_velocity, at_rest);
    stats = Stats{};
    stats.intervals = spline.intervals();
    stats.fast = spline.linear_intervals();
    Eigen::VectorXd q, qd, qdd;
    std::size_t at = 0;
    const std::size_t cycles = cycles_for(spline.duration(), cycle);
    for (std::size_t k = 0; k < cycles; ++k) {
      spline.eval(static_cast<double>(k) * cycle, q, qd, qdd, at);
      if (spline.linear(at)) continue;
      if ((q.array() < lower.array()).any() || (q.array() > upper.array()).any()) {
        spline.make_linear(at);
        ++stats.off_limits;
        continue;
      }
      const Vec3 x = spot(q);
      double d = segment_distance(x, knots[at], knots[at + 1]);
      if (at > 0) d = std::min(d, segment_distance(x, knots[at - 1], knots[at]));
      if (at + 2 < knots.size()) d = std::min(d, segment_distance(x, knots[at + 1], knots[at + 2]));
      if (d > tolerance)
        spline.make_linear(at);
      else
        stats.deviation = std::max(stats.deviation, d);
    }
    stats.off_path = spline.linear_intervals() - stats.fast - stats.off_limits;
    return spline;
  }

  // The samples the program passes farther than the tolerance from — their spot against the program's path,
  // the cycles' spots joined by straight lines as a controller interpolates between cycles, near the sample's
  // time — and the largest miss.
  std::vector<std::size_t> misses(const TaskSpline& spline, const std::vector<io::TrajectoryPoint>& traj,
                                  const std::vector<Vec3>& knots, double& worst) const {
    const std::size_t cycles = cycles_for(spline.duration(), cycle);
    std::vector<Vec3> path(cycles + 1);
    Eigen::VectorXd q, qd, qdd;
    std::size_t at = 0;
    for (std::size_t k = 0; k <= cycles; ++k) {
      spline.eval(static_cast<double>(k) * cycle, q, qd, qdd, at);
      path[k] = spot(q);
    }
    std::vector<std::size_t> out;
    worst = 0;
    for (std::size_t j = 0; j < traj.size(); ++j) {
      const auto k = static_cast<std::size_t>(std::floor((traj[j].t - traj.front().t) / cycle + 1e-9));
      double d = cycles == 0 ? (knots[j] - path[0]).norm() : std::numeric_limits<double>::infinity();
      for (std::size_t i = k > 1 ? k - 1 : 0; i < std::min(k + 2, cycles); ++i)
        d = std::min(d, segment_distance(knots[j], path[i], path[i + 1]));
      worst = std::max(worst, d);
      if (d > tolerance) out.push_back(j);
    }
    return out;
  }

  // `traj` with the samples `corners` (sorted) on cycles: each stretch between them rounded up to whole cycles
  // (the task only slows), the rest shifted; returns the largest slow-down factor.
  double retime(const std::vector<io::TrajectoryPoint>& traj, const std::vector<std::size_t>& corners,
                std::vector<io::TrajectoryPoint>& out) const {
    out = traj;
    const double t0 = traj.front().t;
    double a = 0, a_new = 0, slowest = 1;
    std::size_t from = 0;
    for (const std::size_t c : corners) {
      const double b = traj[c].t - t0;
      if (!(b > a)) continue;
      const double b_new = a_new + static_cast<double>(cycles_for(b - a, cycle)) * cycle;
      const double f = (b_new - a_new) / (b - a);
      slowest = std::max(slowest, f);
      for (std::size_t j = from; j <= c; ++j) out[j].t = a_new + (traj[j].t - t0 - a) * f;
      out[c].t = b_new;
      from = c + 1;
      a = b;
      a_new = b_new;
    }
    for (std::size_t j = from; j < traj.size(); ++j) out[j].t = a_new + (traj[j].t - t0 - a);
    return slowest;
  }

  // The task's interpolant: the spline on the plan's times, or, when the program would pass a sample too far
  // from it (a sharp corner, where the cycles straddle the vertex), on times that put those samples on
  // cycles (`storage` holds them; the spline points into it). Rounds: a rebuilt spline may pass other samples
  // too far; their union is put on cycles, from the plan's times each round. A task that would be slowed by
  // more than max_retime keeps its times and its misses are reported.
  TaskSpline task(const io::PlanTask& t, bool linear, std::vector<io::TrajectoryPoint>& storage,
                  ProgramReport& report) const {
    const auto& traj = t.trajectory;
    std::vector<Vec3> knots;
    knots.reserve(traj.size());
    for (const auto& x : traj) knots.push_back(spot(x.q));
    Stats stats;
    TaskSpline spline = spline_on(traj, knots, linear, stats);
    const double steep = spline.acceleration_ratio(max_acceleration);
    double worst = 0, slowest = 1;
    std::vector<std::size_t> missed = misses(spline, traj, knots, worst), corners;
    for (int round = 0; round < 4 && !missed.empty(); ++round) {
      corners.insert(corners.end(), missed.begin(), missed.end());
      std::sort(corners.begin(), corners.end());
      corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
      slowest = retime(traj, corners, storage);
      spline = spline_on(storage, knots, linear, stats);
      missed = misses(spline, storage, knots, worst);
    }
    const double span = traj.back().t - traj.front().t;
    // Not retimed either where that would make a clamped robot joint accelerate beyond its limit (a stretch
    // slowed changes the robot's speed at its ends) or beyond what the plan's times need.
    if (!corners.empty() && (spline.duration() - span > max_retime * span ||
                             spline.acceleration_ratio(max_acceleration) > std::max(1.0, steep) + 1e-9)) {
      storage.clear();
      spline = spline_on(traj, knots, linear, stats);
      missed = misses(spline, traj, knots, worst);
      corners.clear();
    }
    if (!corners.empty()) {
      report.retimed_tasks.push_back(t.contour);
      report.retimed_by += spline.duration() - span;
      report.max_slowdown = std::max(report.max_slowdown, slowest);
    }
    report.intervals += stats.intervals;
    report.linear_for_speed += stats.fast;
    report.linear_for_path += stats.off_path;
    report.linear_for_limits += stats.off_limits;
    report.max_spline_deviation = std::max(report.max_spline_deviation, stats.deviation);
    if (stats.fast + stats.off_path + stats.off_limits > 0 && !linear) report.linear_tasks.push_back(t.contour);
    report.missed_samples += missed.size();
    report.max_sample_miss = std::max(report.max_sample_miss, worst);
    return spline;
  }
};

}  // namespace detail

/// The program of `plan` on `system` from and back to `home`, on the cycle of `options` (see the file
/// comment). `world_contours` (world frame) give the incidence while the laser is on; a task whose contour
/// is not among them (or an empty list) gets NaN incidence. Throws laserseq::Error for invalid options, a
/// plan whose configurations do not have the system's joint count, a task with fewer than two samples or
/// decreasing times, or a program longer than options.max_cycles.
template <PlanningSystem System>
ProgramResult make_program(const System& system, const io::PlanDescription& plan,
                           const std::vector<geometry::Contour>& world_contours, const Eigen::VectorXd& home,
                           const ProgramOptions& options = {}) {
  options.validate("make_program");
  constexpr int kDof = System::kDof;
  using Config = typename System::Config;
  if (home.size() != kDof) throw Error("make_program: the home configuration has " + std::to_string(home.size()) +
                                       " values for " + std::to_string(kDof) + " joints");
  if (!home.allFinite()) throw Error("make_program: the home configuration is not finite");
  const double cycle = options.cycle;
  ProgramResult result;
  ProgramReport& report = result.report;
  double tol = options.interpolation_tolerance;
  if (std::isnan(tol)) {
    const auto it = plan.metrics.extra.find("interpolation_tolerance");
    tol = it != plan.metrics.extra.end() && it->second > 0 ? it->second : 2e-5;
  }
  report.interpolation_tolerance = tol;
  io::Program& program = result.program;
  program.joints = kinematics::joint_info(system);
  program.cycle = cycle;
  std::map<std::string, const geometry::Contour*> contour_of;
  for (const auto& c : world_contours) contour_of.emplace(c.id(), &c);

  // The segments and what moves them: a move profile (time-scaled) or a task interpolant.
  struct Piece {
    io::ProgramSegment seg;
    std::size_t first = 0, cycles = 0;  // first cycle index, whole cycles
    std::optional<MoveProfile> profile;
    double scale = 1;  // profile time per program time
    std::size_t task = io::ProgramSample::npos;
  };
  std::vector<Piece> pieces;
  std::vector<detail::TaskSpline> splines;
  splines.reserve(plan.sequence.size());
  std::size_t total = 0;
  auto add_move = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, double plan_time, std::string from,
                      std::string to, bool intertask) {
    Piece p{};
    p.seg.kind = io::ProgramSegment::Kind::kMove;
    p.seg.from = std::move(from);
    p.seg.to = std::move(to);
    p.profile = MoveProfile::rest_to_rest(a, b, system.limits());
    const double own = p.profile->duration();
    if (intertask && own > plan_time * (1 + 1e-9) + 1e-12) {
      ++report.moves_lengthened;
      report.lengthened_by += own - plan_time;
    }
    const double d = std::max(own, intertask ? plan_time : 0.0);
    p.seg.duration = d;
    p.cycles = detail::cycles_for(d, cycle);
    p.scale = p.cycles > 0 ? own / (static_cast<double>(p.cycles) * cycle) : 1.0;
    p.first = total;
    total += p.cycles;
    pieces.push_back(std::move(p));
  };
  auto check_config = [&](const Eigen::VectorXd& q, const std::string& what) {
    if (q.size() != kDof)
      throw Error("make_program: " + what + " has " + std::to_string(q.size()) + " joint values for " +
                  std::to_string(kDof) + " joints");
  };
  auto spot = [&](const Eigen::VectorXd& q) -> Vec3 { return system.forward(Config(q)).translation(); };
  // With acceleration limits the robot joints start and end every task at rest, as the moves either side do
  // and as the planner smoothed them (ContourConnectivity::smooth); the scanner's joints keep the spot moving.
  std::vector<bool> at_rest(static_cast<std::size_t>(kDof), false);
  if (system.limits().has_acceleration())
    for (int j = 0; j < System::kRobotDof; ++j) at_rest[static_cast<std::size_t>(j)] = true;
  const detail::TaskInterpolation<decltype(spot)> interpolation{spot, system.limits().max_velocity, cycle, tol,
                                                                options.max_retime, std::move(at_rest),
                                                                system.limits().max_acceleration,
                                                                system.limits().lower, system.limits().upper};
  const auto& seq = plan.sequence;
  // Retimed tasks' samples (sized once: the splines point into them).
  std::vector<std::vector<io::TrajectoryPoint>> retimed(seq.size());

  if (!seq.empty() && plan.intertask.size() + 1 < seq.size())
    throw Error("make_program: the plan has " + std::to_string(plan.intertask.size()) + " intertask moves for " +
                std::to_string(seq.size()) + " tasks");
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const io::PlanTask& t = seq[i];
    const std::string name = "task " + std::to_string(i) + " (contour \"" + t.contour + "\")";
    if (t.trajectory.size() < 2) throw Error("make_program: " + name + " has fewer than two trajectory samples");
    for (std::size_t k = 0; k < t.trajectory.size(); ++k) {
      check_config(t.trajectory[k].q, name + " sample " + std::to_string(k));
      if (k > 0 && !(t.trajectory[k].t >= t.trajectory[k - 1].t))
        throw Error("make_program: " + name + ": the times decrease at sample " + std::to_string(k));
    }
    bool linear = !options.spline;
    for (std::size_t k = 1; k < t.trajectory.size() && !linear; ++k)
      linear = !(t.trajectory[k].t - t.trajectory[k - 1].t > 1e-12);  // repeated times: no spline
    if (i == 0) add_move(home, t.trajectory.front().q, 0, "home", t.contour, false);
    splines.push_back(interpolation.task(t, linear, retimed[i], report));
    Piece p{};
    p.seg.kind = io::ProgramSegment::Kind::kTask;
    p.seg.contour = t.contour;
    p.seg.task = i;
    p.task = i;
    p.seg.duration = splines.back().duration();
    p.cycles = detail::cycles_for(p.seg.duration, cycle);
    p.first = total;
    total += p.cycles;
    pieces.push_back(std::move(p));
    if (i + 1 < seq.size()) {
      check_config(seq[i + 1].trajectory.front().q, "task " + std::to_string(i + 1));
      add_move(t.trajectory.back().q, seq[i + 1].trajectory.front().q, plan.intertask[i].time, t.contour,
               seq[i + 1].contour, true);
    } else {
      add_move(t.trajectory.back().q, home, 0, t.contour, "home", false);
    }
    if (total + 1 > options.max_cycles)
      throw Error("make_program: the program needs more than max_cycles = " + std::to_string(options.max_cycles) +
                  " cycles of " + std::to_string(cycle) + " s (a longer cycle, or a larger max_cycles)");
  }
  for (auto& p : pieces) {
    p.seg.t0 = static_cast<double>(p.first) * cycle;
    p.seg.t1 = static_cast<double>(p.first + p.cycles) * cycle;
    report.unrounded_duration += p.seg.duration;
  }
  report.rounding = static_cast<double>(total) * cycle - report.unrounded_duration;

  const auto& scanner = system.scanner();
  // A task's configuration at τ when its robot joints are clamped at rest: the robot joints from the clamped
  // spline, the scanner solved for the natural spline's spot (where it cannot be — outside its range — the
  // natural spline's scanner joints); the scanner joints' velocity and acceleration by differences of that
  // over ±0.1 ms (one-sided at the task's ends).
  constexpr int kScan = kDof - System::kRobotDof;
  // (q, and the clamped spline's qd and qdd) at τ, the scanning starting from interval `at`.
  auto place = [&](const detail::TaskSpline& sp, double tau, std::size_t at, Eigen::VectorXd& q,
                   Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
    Eigen::VectorXd natural, nd, ndd;
    std::size_t a1 = at;
    sp.eval(tau, natural, nd, ndd, a1);
    sp.eval_at_rest(tau, q, qd, qdd, at);
    Config c(q);
    c.template tail<kScan>() = natural.template tail<kScan>();  // where the scanner cannot reach: the natural's
    (void)detail::focus_on(system, c, system.forward(Config(natural)).translation());
    q = c;
  };
  auto at_rest_sample = [&](const detail::TaskSpline& sp, double tau, io::ProgramSample& out, std::size_t& at) {
    constexpr double kStep = 1e-4;
    // The three times of the differences, τ among them: central, or forward at the start, backward at the end.
    int self = 1;  // which of the three is τ
    if (tau - kStep < 0)
      self = 0;
    else if (tau + kStep > sp.duration())
      self = 2;
    const double t0 = tau - self * kStep;
    sp.seek(std::max(0.0, tau - 2 * kStep), at);  // no later cycle looks earlier than this
    Eigen::VectorXd q[3], xd, xdd;
    for (int i = 0; i < 3; ++i) {
      if (i == self)
        place(sp, tau, at, q[i], out.qd, out.qdd);
      else
        place(sp, t0 + i * kStep, at, q[i], xd, xdd);
    }
    out.q = q[self];
    const auto tail = [&](int i) { return q[i].template tail<kScan>(); };
    const double h2 = 2 * kStep;
    if (self == 1)
      out.qd.template tail<kScan>() = (tail(2) - tail(0)) / h2;
    else if (self == 0)
      out.qd.template tail<kScan>() = (-3 * tail(0) + 4 * tail(1) - tail(2)) / h2;
    else
      out.qd.template tail<kScan>() = (3 * tail(2) - 4 * tail(1) + tail(0)) / h2;
    out.qdd.template tail<kScan>() = (tail(2) - 2 * tail(1) + tail(0)) / (kStep * kStep);
  };
  // The cycles.
  program.samples.resize(total + 1);
  std::size_t piece = 0, at = 0, hint = static_cast<std::size_t>(-1);
  for (std::size_t k = 0; k <= total; ++k) {
    while (piece + 1 < pieces.size() && k >= pieces[piece].first + pieces[piece].cycles) {
      ++piece;
      at = 0;
      hint = static_cast<std::size_t>(-1);
    }
    io::ProgramSample& s = program.samples[k];
    s.t = static_cast<double>(k) * cycle;
    if (pieces.empty()) {
      s.q = home;
      s.qd.setZero(kDof);
      s.qdd.setZero(kDof);
    } else {
      const Piece& p = pieces[piece];
      s.segment = piece;
      const double tau = static_cast<double>(k - p.first) * cycle;
      if (p.task != io::ProgramSample::npos) {
        const detail::TaskSpline& sp = splines[p.task];
        if (sp.clamped())
          at_rest_sample(sp, tau, s, at);
        else
          sp.eval(tau, s.q, s.qd, s.qdd, at);
        s.laser_on = tau < p.seg.duration - 1e-12;
      } else {
        const double u = tau * p.scale;
        s.q = p.profile->position(u);
        s.qd = p.profile->velocity(u) * p.scale;
        s.qdd = p.profile->acceleration(u) * (p.scale * p.scale);
      }
    }
    const Config q(s.q);
    const Pose spot_frame = system.forward(q);
    s.spot = spot_frame.translation();
    s.field = ((system.flange(q) * scanner.mount()).inverse(Eigen::Isometry) * s.spot).template head<2>();
    if (s.laser_on) {
      const auto c = contour_of.find(seq[pieces[piece].task].contour);
      if (c != contour_of.end()) {
        const Vec3 n = detail::nearest_normal(*c->second, s.spot, hint);
        s.incidence = std::acos(std::clamp(-spot_frame.linear().col(2).dot(n), -1.0, 1.0));
      }
    }
  }
  for (auto& p : pieces) program.segments.push_back(std::move(p.seg));
  return result;
}

/// make_program for a cell description: its system (io::make_system), its home (io::home_configuration) and
/// `contours` in the workpiece frame, as read from the contour file.
ProgramResult make_program(const io::PlanDescription& plan, const io::CellDescription& cell,
                           const std::vector<geometry::Contour>& contours, const ProgramOptions& options = {});

}  // namespace laserseq::sequencing
