#pragma once
/// @file
/// Step 5 of the pipeline: a tour of the configuration E-GTSP into a plan — the order, each task's
/// direction, entry point, entry and exit configurations and processing trajectory (from the
/// connectivity), the intertask moves — and the plan's metrics (the reference paper's Table 2, and the
/// objective the tour minimised). Every time in a plan is physical: processing at the contour's speed, a
/// move its synchronised rest-to-rest time under the system's speed and acceleration limits
/// (sequencing/motion.hpp; the per-joint time max_j |Δq_j| / v_j for limits without accelerations),
/// whatever the metric.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/cost/metrics.hpp"
#include "laserseq/cost/travel.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/gtsp/instance.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/kinematics/joint_info.hpp"
#include "laserseq/sequencing/check.hpp"
#include "laserseq/sequencing/contour_connectivity.hpp"
#include "laserseq/sequencing/detail/focus.hpp"
#include "laserseq/sequencing/motion.hpp"
#include "laserseq/sequencing/move_path.hpp"
#include "laserseq/sequencing/result.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// The share of the acceleration limits the smoothing of processing trajectories aims at (the rest is room
/// for the samples the refinement inserts, which shorten the steps either side, and for a controller's
/// interpolation).
inline constexpr double kSmoothingMargin = 0.7;

/// The share of the acceleration limits at which an entry/exit pair's robot joints must be able to go from
/// the entry to the exit, rest to rest, within the contour's processing time (robot_rest_to_rest_time): the
/// smoothing minimises the mean-square acceleration, whose rest-to-rest peak is 6 d / T² against the
/// time-optimal 4 d / T² (2/3), and the discrete path's ends take a little more — so 0.6 of the smoothing's
/// share. The planner drops the pairs that fail it (drop_too_fast); the refinement keeps its configurations
/// within it (refine_moves).
inline constexpr double kPairPaceShare = 0.6 * kSmoothingMargin;

/// A task whose processing trajectory could not be smoothed to the acceleration limits.
struct Unsmoothed {
  std::size_t task = 0;  ///< index in plan.sequence
  std::string reason;    ///< why not
  double sigma = 0;      ///< where along the contour the smoothed path was not valid; NaN for another failure
};

/// Where a smoothing failure is blamed on the entry (or exit) configuration alone: the smoothed path left
/// the limits within this share of the contour from its start (or end), where the robot must start (or come
/// to) rest.
inline constexpr double kSmoothingEndShare = 0.05;

/// Rounds of verification in which a contour's trajectory may fail before the contour is left out (Planner):
/// as "cannot be processed at its speed" where its smoothed trajectory failed, else named with the last check
/// that failed. Each failure removes one pair (or one entry's or exit's), and a contour whose paths keep
/// failing would use up the rounds of the whole part.
inline constexpr int kFailureStrikes = 10;

/// `tour` (one node per cluster, in visiting order, from any cluster) rotated to start at the free node.
template <class Config, class Metric>
[[nodiscard]] std::vector<int> from_free_node(const ConfigGraph<Config, Metric>& g, std::span<const int> tour) {
  std::size_t start = 0;
  for (std::size_t k = 0; k < tour.size(); ++k)
    if (g.role[static_cast<std::size_t>(tour[k])] == NodeRole::kFree) start = k;
  std::vector<int> r;
  r.reserve(tour.size());
  for (std::size_t k = 0; k < tour.size(); ++k) r.push_back(tour[(start + k) % tour.size()]);
  return r;
}

/// The first forbidden transition of `tour`, named with the contours' ids, or "none".
template <class Config, class Metric>
[[nodiscard]] std::string forbidden_transition(const ConfigGraph<Config, Metric>& g,
                                               std::span<const geometry::Contour> input, std::span<const int> tour) {
  auto name = [&](int v) {
    const auto a = static_cast<std::size_t>(v);
    if (g.role[a] == NodeRole::kFree) return std::string("the start");
    const geometry::Contour& c = input[static_cast<std::size_t>(g.contour[a])];
    const char* what = g.role[a] == NodeRole::kEntry ? "entry" : "exit";
    const char* end = c.closed() ? "" : g.end[a] == End::kA ? " at end A" : " at end B";
    return std::string(what) + " configuration " + std::to_string(g.local[a]) + end + " of \"" + c.id() + "\"";
  };
  for (std::size_t k = 0; k < tour.size(); ++k) {
    const int a = tour[k], b = tour[(k + 1) % tour.size()];
    if (g.cost(a, b) >= g.penalty) return name(a) + " → " + name(b);
  }
  return "none";
}

/// The plan of a feasible tour (rotated to start at the free node, see `from_free_node`) of the E-GTSP of
/// `g` over `input` (world frame): tasks in tour order with their trajectories from `connectivity`, the
/// intertask moves timed by the system's limits (MoveProfile::rest_to_rest: synchronised, with the
/// accelerations when the limits have them) with their joint-linear path sampled at most `move_step` apart
/// in every robot joint and time-stamped by that profile, the joints named. The metrics are left to
/// `fill_metrics`. With acceleration limits every processing trajectory's robot joints are smoothed
/// (ContourConnectivity::smooth, to kSmoothingMargin of the limits); a task whose trajectory cannot be
/// smoothed keeps the ladder's and is listed in `unsmoothed` (task index, why), for the verification to
/// remove its pair. Throws laserseq::Error when the tour uses a pair the connectivity cannot give a
/// trajectory for (an internal error) or is not in that form.
template <class System, class Metric>
io::PlanDescription decode_tour(const System& system, const ConfigGraph<typename System::Config, Metric>& g,
                                std::span<const int> tour, std::span<const geometry::Contour> input,
                                const EntryPoints& entry, const ConnectivitySet<System>& connectivity,
                                double move_step = kMovePathStep,
                                std::vector<Unsmoothed>* unsmoothed = nullptr) {
  using Config = typename System::Config;
  if (tour.empty() || g.role[static_cast<std::size_t>(tour.front())] != NodeRole::kFree || tour.size() % 2 == 0)
    throw Error("decode_tour: the tour must start at the free node and visit an entry and an exit per contour");
  io::PlanDescription plan;
  plan.joints = kinematics::joint_info(system);
  const bool accelerated = system.limits().has_acceleration();
  const Eigen::VectorXd amax =
      accelerated ? Eigen::VectorXd(system.limits().max_acceleration.template head<System::kRobotDof>())
                  : Eigen::VectorXd();
  for (std::size_t k = 1; k + 1 < tour.size(); k += 2) {
    const auto e = static_cast<std::size_t>(tour[k]), x = static_cast<std::size_t>(tour[k + 1]);
    const auto c = static_cast<std::size_t>(g.contour[e]);
    const bool from_a = g.end[e] == End::kA;
    const auto& conn = from_a ? connectivity.forward[c] : connectivity.backward[c];
    const geometry::Contour& contour = input[c];
    if (!conn) throw Error("decode_tour: internal error: no connectivity for contour \"" + contour.id() + "\"");
    const auto le = static_cast<std::size_t>(g.local[e]), lx = static_cast<std::size_t>(g.local[x]);
    // With accelerations: the ladder path whose robot joints change least (else any), then smoothed.
    auto traj = accelerated ? conn->calm_trajectory(le, lx, amax) : std::nullopt;
    if (!traj) traj = conn->trajectory(le, lx);
    if (!traj) throw Error("decode_tour: internal error: no trajectory for a reachable pair of contour \"" + contour.id() + "\"");
    if (accelerated) {
      double where = 0;
      std::string why = conn->smooth(*traj, amax, kSmoothingMargin, &where);
      if (!why.empty() && unsmoothed) unsmoothed->push_back({plan.sequence.size(), std::move(why), where});
    }
    io::PlanTask task;
    task.contour = contour.id();
    task.direction = from_a ? geometry::Direction::kForward : geometry::Direction::kReverse;
    task.entry_sigma = contour.closed() ? entry.sigma[c] : (from_a ? 0.0 : 1.0);
    task.entry = g.q[e];
    task.exit = g.q[x];
    task.trajectory.reserve(traj->q.size());
    for (std::size_t i = 0; i < traj->q.size(); ++i) task.trajectory.push_back({traj->t[i], traj->q[i]});
    plan.sequence.push_back(std::move(task));
  }
  for (std::size_t k = 0; k + 1 < plan.sequence.size(); ++k) {
    io::IntertaskMove mv;
    mv.from = plan.sequence[k].contour;
    mv.to = plan.sequence[k + 1].contour;
    const Config& qa = g.q[static_cast<std::size_t>(tour[2 + 2 * k])];
    const Config& qb = g.q[static_cast<std::size_t>(tour[3 + 2 * k])];
    const MoveProfile move = MoveProfile::rest_to_rest(qa, qb, system.limits());
    mv.time = move.duration();
    mv.trajectory = move_path(move, System::kRobotDof, move_step);
    plan.intertask.push_back(std::move(mv));
  }
  return plan;
}

/// The largest distance, over joint-linear interpolation between configurations a and b (at
/// kInterpolationProbes of the step, as the plan checker measures it), of the spot from the segment
/// [pa, pb] (world frame).
template <class System>
double interpolation_deviation(const System& system, const typename System::Config& a,
                               const typename System::Config& b, const Vec3& pa, const Vec3& pb) {
  double worst = 0;
  const Vec3 ab = pb - pa;
  const double len2 = ab.squaredNorm();
  for (const double s : kInterpolationProbes) {
    const Vec3 p = system.forward(((1 - s) * a + s * b).eval()).translation();
    const double t = len2 > 0 ? std::clamp(ab.dot(p - pa) / len2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, (p - (pa + t * ab)).norm());
  }
  return worst;
}

/// Refines the processing trajectories of `plan` (decoded from `tour` of `g`) so that joint-linear
/// interpolation between consecutive samples keeps the spot within `tolerance` (m) of the contour: where it
/// does not, a sample is inserted half way — the robot joints half way (they move linearly along the
/// contour in the connectivity model; with acceleration limits, where the trajectory was smoothed, on the
/// parabola of the sample accelerations either side instead of the chord: the chord's midpoint would add
/// a third to the accelerations there), the scanner joints solved for the contour point half way — and both
/// halves are refined again, at most `max_depth` times. `processed` are the contours as the connectivity
/// processed them (sequencing::process_contours). The time of an inserted sample is half way too (the
/// spot moves at the process speed). Returns the largest deviation left and adds the samples inserted to
/// `inserted`. tolerance 0: nothing is refined (the deviation is still measured).
template <class System, class Metric>
double refine_trajectories(io::PlanDescription& plan, std::span<const int> tour,
                           const ConfigGraph<typename System::Config, Metric>& g, const ProcessedContours& processed,
                           const System& system, double tolerance, std::size_t& inserted, int max_depth = 8) {
  using Config = typename System::Config;
  constexpr int kRobot = System::kRobotDof;
  const bool accelerated = system.limits().has_acceleration();
  double worst = 0;
  for (std::size_t k = 0; k < plan.sequence.size(); ++k) {
    io::PlanTask& task = plan.sequence[k];
    const auto e = static_cast<std::size_t>(tour[1 + 2 * k]);
    const auto c = static_cast<std::size_t>(g.contour[e]);
    const geometry::Contour& path = g.end[e] == End::kA ? processed.forward[c] : processed.backward[c];
    const double length = path.length();
    if (task.trajectory.size() < 2 || !(length > 0)) continue;
    // σ of each sample from its time (the spot moves at the process speed from σ = 0 at t = 0).
    const double speed = path.process().speed;
    auto sigma_of = [&](double t) { return std::clamp(t * speed / length, 0.0, 1.0); };
    // A sample with the contour point its spot is meant to be at.
    struct Sample {
      double t;
      Config q;
      Vec3 p;
    };
    auto sample = [&](const io::TrajectoryPoint& tp) { return Sample{tp.t, Config(tp.q), path.point_at(sigma_of(tp.t))}; };
    std::vector<io::TrajectoryPoint> out;
    out.reserve(task.trajectory.size());
    // With acceleration limits: the robot joints' accelerations at the samples (the checker's measure), and
    // those of the original interval being refined (between samples lo and lo + 1).
    const Eigen::MatrixXd acc = accelerated ? sample_accelerations(task.trajectory) : Eigen::MatrixXd();
    std::size_t lo = 0;
    // Appends the refined samples after a (excluded) up to b (included).
    auto refine = [&](auto&& self, const Sample& a, const Sample& b, int depth) -> void {
      const double dev = interpolation_deviation(system, a.q, b.q, a.p, b.p);
      if (dev > tolerance && tolerance > 0 && depth < max_depth) {
        const double tm = 0.5 * (a.t + b.t);
        Sample m{tm, Config(0.5 * (a.q + b.q)), path.point_at(sigma_of(tm))};
        if (accelerated) {  // q(t_m) = chord − (t_m − t_a)(t_b − t_m) q''(t_m) / 2, q'' linear between the samples
          const double t0 = task.trajectory[lo].t, t1 = task.trajectory[lo + 1].t;
          const double f = t1 > t0 ? (tm - t0) / (t1 - t0) : 0.5;
          const Eigen::VectorXd qdd = (1 - f) * acc.col(static_cast<Eigen::Index>(lo)) +
                                      f * acc.col(static_cast<Eigen::Index>(lo + 1));
          m.q.template head<kRobot>() -= (0.5 * (tm - a.t) * (b.t - tm)) * qdd.template head<kRobot>();
        }
        if (detail::focus_on(system, m.q, m.p)) {
          ++inserted;
          self(self, a, m, depth + 1);
          self(self, m, b, depth + 1);
          return;
        }
      }
      worst = std::max(worst, dev);
      out.push_back({b.t, b.q});
    };
    out.push_back(task.trajectory.front());
    Sample prev = sample(task.trajectory.front());
    for (std::size_t i = 1; i < task.trajectory.size(); ++i) {
      Sample next = sample(task.trajectory[i]);
      lo = i - 1;
      refine(refine, prev, next, 0);
      prev = std::move(next);
    }
    task.trajectory = std::move(out);
  }
  return worst;
}

/// The plan's metrics (io::PlanMetrics, the reference paper's Table 2): process time (the tasks'
/// durations), intertask time (Σ move times), cycle time, reconfiguration time (the per-joint time of every
/// step within the tasks plus the intertask time) and its intertask share, the flange travel within the
/// tasks and along the joint-linear intertask moves (sampled at `move_samples` points), and the objective:
/// `objective` under `metric_name`.
template <class System>
void fill_metrics(io::PlanDescription& plan, const System& system, std::size_t move_samples,
                  const std::string& metric_name, double objective) {
  const cost::PerJointTime<System::kDof> time(system.limits());
  using Config = typename System::Config;
  double process = 0, inner_reconf = 0, inner_travel = 0;
  for (const io::PlanTask& t : plan.sequence) {
    if (!t.trajectory.empty()) process += t.trajectory.back().t - t.trajectory.front().t;
    if (t.trajectory.empty()) continue;
    Config a = t.trajectory.front().q;
    Vec3 pa = system.flange(a).translation();
    for (std::size_t i = 1; i < t.trajectory.size(); ++i) {
      const Config b = t.trajectory[i].q;
      const Vec3 pb = system.flange(b).translation();
      inner_reconf += time(a, b);
      inner_travel += (pb - pa).norm();
      a = b;
      pa = pb;
    }
  }
  double inter = 0, inter_travel = 0;
  for (std::size_t k = 0; k < plan.intertask.size(); ++k) {
    inter += plan.intertask[k].time;
    inter_travel += cost::flange_travel(system, Config(plan.sequence[k].exit), Config(plan.sequence[k + 1].entry),
                                        static_cast<int>(move_samples));
  }
  io::PlanMetrics& mt = plan.metrics;
  mt.objective_metric = metric_name;
  mt.objective = objective;
  mt.process_time = process;
  mt.intertask_time = inter;
  mt.cycle_time = process + inter;
  mt.reconfiguration_time = inner_reconf + inter;
  mt.intertask_share = mt.reconfiguration_time > 0 ? inter / mt.reconfiguration_time : 0.0;
  mt.flange_travel = inner_travel + inter_travel;
  mt.intertask_flange_travel = inter_travel;
}

}  // namespace laserseq::sequencing
