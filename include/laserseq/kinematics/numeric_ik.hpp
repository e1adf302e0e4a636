#pragma once
/// @file
/// Numeric inverse kinematics of a `SerialChain` through NLopt, for robots that have no closed form:
/// several deterministic starts, a bound-constrained local NLopt solve from each, a Newton polish, and
/// every distinct solution within tolerance (with its ±2π copies inside the limits).

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <nlopt.hpp>
#include <span>
#include <string>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/detail/periodic.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/serial_chain.hpp"
#include "laserseq/kinematics/solution_set.hpp"

namespace laserseq::kinematics {

/// Settings of the numeric IK. `validate()` throws laserseq::Error for nonsense values.
struct NumericIkOptions {
  int starts = 32;                       ///< random starting configurations per call (uniform in the limits)
  std::uint64_t seed = 1;                ///< seed of the starts: every call uses the same starts (deterministic)
  int max_evaluations = 200;             ///< NLopt objective evaluations per start
  int polish_iterations = 20;            ///< Newton steps after NLopt
  double position_tolerance = 1e-10;     ///< m, a solution must meet the position this closely
  double orientation_tolerance = 1e-10;  ///< rad, and the orientation this closely
  double distinct_tolerance = 1e-6;      ///< rad (or m): solutions closer than this (mod 2π) are one
  nlopt::algorithm algorithm = nlopt::LD_SLSQP;  ///< a gradient-based NLopt algorithm with bounds

  /// Throws laserseq::Error when a count is negative or a tolerance is not positive.
  void validate() const {
    if (starts < 1 || max_evaluations < 1 || polish_iterations < 0)
      throw Error("NumericIkOptions: starts and max_evaluations must be >= 1, polish_iterations >= 0");
    if (!(position_tolerance > 0) || !(orientation_tolerance > 0) || !(distinct_tolerance > 0))
      throw Error("NumericIkOptions: tolerances must be positive");
  }
};

/// A `RobotModel` made of a `SerialChain` and the numeric IK.
///
/// `inverse` returns every distinct solution it finds from its starts (it cannot prove it found all; raise
/// `starts` for more confidence), each within the tolerances and the limits. It allocates (NLopt does) and
/// takes tens of microseconds to milliseconds: use a closed form where one exists. The robot itself is
/// immutable and may be shared between threads; the per-thread scratch is a `Workspace`.
///
/// Example:
/// @code
/// laserseq::kinematics::NumericIkRobot<6> robot(laserseq::kinematics::kr120r2500pro_chain());
/// auto ws = robot.make_workspace();                    // one per thread
/// laserseq::kinematics::NumericIkRobot<6>::Solutions sols;
/// robot.inverse(pose, sols, ws);
/// @endcode
template <int N>
class NumericIkRobot {
 public:
  static constexpr int kDof = N;  ///< joints
  static constexpr int kLinks = N + 1;  ///< link frames, the base link included (the chain's)
  /// A joint vector.
  using Joints = Eigen::Matrix<double, N, 1>;
  /// The container `inverse` appends into.
  using Solutions = SolutionSet<N, 64>;

  /// Per-thread scratch: the NLopt problem and its vectors. Not thread-safe; one per thread.
  class Workspace {
   public:
    /// Scratch for `robot`.
    explicit Workspace(const NumericIkRobot& robot) : opt_(robot.options_.algorithm, N), x_(N) {
      std::vector<double> lo(N), hi(N);
      for (int j = 0; j < N; ++j) {
        lo[static_cast<std::size_t>(j)] = robot.limits().lower[j];
        hi[static_cast<std::size_t>(j)] = robot.limits().upper[j];
      }
      opt_.set_lower_bounds(lo);
      opt_.set_upper_bounds(hi);
      opt_.set_maxeval(robot.options_.max_evaluations);
      opt_.set_xtol_rel(1e-10);
      opt_.set_ftol_abs(1e-24);
    }

   private:
    friend class NumericIkRobot;
    nlopt::opt opt_;
    std::vector<double> x_;
    SolutionSet<N, 64> found_;
  };

  /// A robot from a chain; throws laserseq::Error for invalid options.
  explicit NumericIkRobot(SerialChain<N> chain, const NumericIkOptions& options = {})
      : chain_(std::move(chain)), options_(options) {
    options_.validate();
    Rng rng(options_.seed);
    starts_.resize(static_cast<std::size_t>(options_.starts));
    for (auto& s : starts_) {
      for (int j = 0; j < N; ++j) s[j] = rng.uniform(limits().lower[j], limits().upper[j]);
    }
  }

  /// The chain.
  [[nodiscard]] const SerialChain<N>& chain() const noexcept { return chain_; }
  /// The options.
  [[nodiscard]] const NumericIkOptions& options() const noexcept { return options_; }
  /// The joint limits.
  [[nodiscard]] const JointLimits<N>& limits() const noexcept { return chain_.limits(); }
  /// True when joint j is revolute.
  [[nodiscard]] bool revolute(int j) const noexcept { return chain_.revolute(j); }
  /// A fresh workspace for this robot.
  [[nodiscard]] Workspace make_workspace() const { return Workspace(*this); }

  /// The flange pose in the base frame.
  template <class Derived>
  [[nodiscard]] Pose forward(const Eigen::MatrixBase<Derived>& q) const noexcept {
    return chain_.forward(q);
  }
  /// The chain's link frames (a LinkFrameModel: a collision world can be built for this robot).
  template <class Derived>
  [[nodiscard]] std::array<Pose, N + 1> link_frames(const Eigen::MatrixBase<Derived>& q) const noexcept {
    return chain_.link_frames(q);
  }
  /// The flange in the last link's frame.
  [[nodiscard]] const Pose& tip() const noexcept { return chain_.tip(); }

  /// Appends every distinct solution found (with ±2π copies in the limits); returns how many. Allocates a
  /// workspace; prefer the overload taking one in loops.
  template <std::size_t Cap>
  int inverse(const Pose& pose, SolutionSet<N, Cap>& out) const {
    Workspace ws(*this);
    return inverse(pose, out, ws);
  }

  /// Same, with caller-owned scratch. `hints` are tried before the random starts (e.g. the previous
  /// configuration along a path).
  template <std::size_t Cap>
  int inverse(const Pose& pose, SolutionSet<N, Cap>& out, Workspace& ws, std::span<const Joints> hints = {}) const {
    if (!detail::is_finite(pose)) return 0;
    ws.found_.clear();
    Target target{this, pose.translation(), pose.linear()};
    ws.opt_.set_min_objective(&NumericIkRobot::objective, &target);
    auto try_start = [&](const Joints& start) {
      for (int j = 0; j < N; ++j) ws.x_[static_cast<std::size_t>(j)] = start[j];
      double f = 0;
      try {
        ws.opt_.optimize(ws.x_, f);
      } catch (const std::exception&) {
        // Round-off or a failed line search: x still holds the last point, which the polish may rescue.
      }
      Joints q;
      for (int j = 0; j < N; ++j) q[j] = ws.x_[static_cast<std::size_t>(j)];
      if (!polish(pose, q)) return;
      for (const auto& s : ws.found_) {
        if (distance(s, q) < options_.distinct_tolerance) return;
      }
      ws.found_.push_back(q);
    };
    for (const auto& h : hints) try_start(h);
    for (const auto& s : starts_) try_start(s);
    int n = 0;
    for (const auto& q : ws.found_) n += detail::append_with_copies<N>(q, limits(), chain_.revolute_mask(), out);
    return n;
  }

  /// Newton (least-squares) refinement of q towards `pose`; true when q meets the tolerances.
  bool polish(const Pose& pose, Joints& q) const noexcept {
    Pose fk;
    typename SerialChain<N>::Jacobian jac;
    for (int it = 0; it <= options_.polish_iterations; ++it) {
      chain_.forward_jacobian(q, fk, jac);
      Eigen::Matrix<double, 6, 1> e;
      e.template head<3>() = pose.translation() - fk.translation();
      e.template tail<3>() = detail::log_rotation(pose.linear() * fk.linear().transpose());
      if (!e.allFinite()) return false;
      const bool ok = e.template head<3>().norm() <= 0.01 * options_.position_tolerance &&
                      e.template tail<3>().norm() <= 0.01 * options_.orientation_tolerance;
      if (ok || it == options_.polish_iterations) break;
      // Minimum-norm step, lightly damped so that a singular configuration does not blow it up.
      const Eigen::Matrix<double, 6, 6> a = jac * jac.transpose() + 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
      q += jac.transpose() * a.ldlt().solve(e);
    }
    const Pose fk2 = chain_.forward(q);
    return (fk2.translation() - pose.translation()).norm() <= options_.position_tolerance &&
           detail::log_rotation(pose.linear() * fk2.linear().transpose()).norm() <= options_.orientation_tolerance;
  }

 private:
  struct Target {
    const NumericIkRobot* robot;
    Vec3 p;
    Eigen::Matrix3d r;
  };

  // f = |p − p*|² + Σ_i |R_i − R*_i|² (columns), with its exact gradient from the geometric Jacobian.
  static double objective(unsigned n, const double* x, double* grad, void* data) {
    const auto& t = *static_cast<const Target*>(data);
    (void)n;  // always N
    const Eigen::Map<const Joints> q(x);
    Pose fk;
    typename SerialChain<N>::Jacobian jac;
    t.robot->chain_.forward_jacobian(q, fk, jac);
    const Vec3 dp = fk.translation() - t.p;
    const Eigen::Matrix3d r = fk.linear();
    double f = dp.squaredNorm() + (r - t.r).squaredNorm();
    if (grad != nullptr) {
      Vec3 w = Vec3::Zero();
      for (int i = 0; i < 3; ++i) w += r.col(i).cross(t.r.col(i));
      for (int j = 0; j < N; ++j) {
        grad[j] = 2.0 * dp.dot(jac.template block<3, 1>(0, j)) - 2.0 * w.dot(jac.template block<3, 1>(3, j));
      }
    }
    return f;
  }

  double distance(const Joints& a, const Joints& b) const noexcept {
    double d = 0;
    for (int j = 0; j < N; ++j) {
      const double dj = revolute(j) ? std::abs(detail::wrap_angle(a[j] - b[j])) : std::abs(a[j] - b[j]);
      d = dj > d ? dj : d;
    }
    return d;
  }

  SerialChain<N> chain_;
  NumericIkOptions options_;
  std::vector<Joints> starts_;
};

static_assert(RobotModel<NumericIkRobot<6>>);
static_assert(LinkFrameModel<NumericIkRobot<6>>);

}  // namespace laserseq::kinematics
