// The independent plan checker: forward kinematics, contour geometry and joint limits only — nothing of
// the planner — so that a plan can be trusted without trusting the code that made it.
#include "laserseq/sequencing/check_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

#include "laserseq/core/error.hpp"
#include "laserseq/io/cell_system.hpp"
#include "laserseq/kinematics/incidence.hpp"

namespace laserseq::sequencing {

namespace {

using Config = io::PlanConfig;
constexpr std::size_t npos = Violation::npos;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr std::size_t kKinds = static_cast<std::size_t>(ViolationKind::kJointAcceleration) + 1;

// A number for a message: 4 significant digits.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
// The joints being checked (names and kinds for messages), set once per check_plan call.
struct JointText {
  const PlanKinematics* k = nullptr;
  [[nodiscard]] bool prismatic(Eigen::Index j) const {
    return k->joints[static_cast<std::size_t>(j)].type == kinematics::JointType::kPrismatic;
  }
  // A joint value with its unit (degrees for revolute joints, m for prismatic ones).
  [[nodiscard]] std::string value(Eigen::Index j, double v) const {
    return prismatic(j) ? num(v) + " m" : num(v * kDeg) + "°";
  }
  [[nodiscard]] std::string speed(Eigen::Index j, double v) const {
    return prismatic(j) ? num(v) + " m/s" : num(v * kDeg) + "°/s";
  }
  [[nodiscard]] std::string acceleration(Eigen::Index j, double v) const {
    return prismatic(j) ? num(v) + " m/s²" : num(v * kDeg) + "°/s²";
  }
  [[nodiscard]] const std::string& name(Eigen::Index j) const { return k->joints[static_cast<std::size_t>(j)].name; }
};

bool close_rel(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b)) + 1e-12;
}

// Collects violations, keeping the first `max` of them.
class Sink {
 public:
  Sink(CheckReport& r, std::size_t max) : r_(r), max_(max) {}
  void add(ViolationKind kind, std::size_t task, std::size_t sample, std::string what, bool intertask = false) {
    if (r_.violations.size() < max_) {
      r_.violations.push_back(Violation{task, sample, std::move(what), kind, intertask});
    } else {
      ++r_.omitted;
    }
  }

 private:
  CheckReport& r_;
  std::size_t max_;
};

// One violation per kind and task (or move), at the worst sample, with the count of samples.
class Tally {
 public:
  template <class Message>
  void note(ViolationKind kind, std::size_t sample, double severity, Message&& message) {
    Entry& e = e_[static_cast<std::size_t>(kind)];
    ++e.count;
    if (e.count == 1 || severity > e.worst) {
      e.worst = severity;
      e.sample = sample;
      e.what = message();
    }
  }
  void flush(Sink& sink, std::size_t task, const std::string& prefix, bool intertask) {
    for (std::size_t k = 0; k < kKinds; ++k) {
      Entry& e = e_[k];
      if (e.count == 0) continue;
      std::string what = prefix + ", sample " + std::to_string(e.sample) + ": " + e.what;
      if (e.count > 1) what += " (worst of " + std::to_string(e.count) + " samples)";
      sink.add(static_cast<ViolationKind>(k), task, e.sample, std::move(what), intertask);
      e = Entry{};
    }
  }

 private:
  struct Entry {
    std::size_t count = 0;
    double worst = 0;
    std::size_t sample = npos;
    std::string what;
  };
  std::array<Entry, kKinds> e_{};
};

// The largest excess of q beyond the limits (<= tol when inside), and the joint.
std::pair<double, Eigen::Index> limit_excess(const PlanKinematics& l, const Config& q) {
  double worst = -kInf;
  Eigen::Index at = 0;
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    const double e = std::max(l.lower[j] - q[j], q[j] - l.upper[j]);
    if (e > worst) {
      worst = e;
      at = j;
    }
  }
  return {worst, at};
}

std::string limit_message(const JointText& jt, const PlanKinematics& l, const Config& q, Eigen::Index j) {
  const bool low = q[j] < l.lower[j];
  return "joint " + jt.name(j) + " = " + jt.value(j, q[j]) +
         (low ? " below its lower limit " : " above its upper limit ") + jt.value(j, low ? l.lower[j] : l.upper[j]);
}

// Checks joint speeds between two samples; returns the largest ratio |Δq_j| / (v_j Δt).
double speed_ratio(const PlanKinematics& l, const Config& a, const Config& b, double dt, Eigen::Index& at) {
  double worst = 0;
  at = 0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double d = std::abs(b[j] - a[j]);
    const double r = dt > 0 ? d / (l.max_velocity[j] * dt) : (d > 0 ? kInf : 0.0);
    if (r > worst) {
      worst = r;
      at = j;
    }
  }
  return worst;
}

// The largest |a_j − b_j| and its joint.
std::pair<double, Eigen::Index> config_difference(const Config& a, const Config& b) {
  double worst = -1;
  Eigen::Index at = 0;
  if (a.size() != b.size()) return {std::numeric_limits<double>::quiet_NaN(), 0};
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double d = std::abs(a[j] - b[j]);
    if (std::isnan(d)) return {d, j};
    if (d > worst) {
      worst = d;
      at = j;
    }
  }
  return {worst, at};
}

std::string difference_message(const JointText& jt, const Config& a, const Config& b, Eigen::Index j) {
  if (a.size() != b.size()) return std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " joint values";
  return "joint " + jt.name(j) + " " + jt.value(j, a[j]) + " vs " + jt.value(j, b[j]);
}

// The shortest time of a move with every joint synchronised on the straight joint-space line, from rest to
// rest: τ_v = max_j |Δq_j| / v_j, τ_a = max_j |Δq_j| / a_j; a triangle 2·sqrt(τ_a) when τ_v² <= τ_a, else a
// trapezoid τ_v + τ_a / τ_v. Written here again (not the planner's cost::synchronized_move_time).
double synchronised_time(const PlanKinematics& l, const Config& a, const Config& b) {
  double tv = 0, ta = 0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double d = std::abs(b[j] - a[j]);
    tv = std::max(tv, d / l.max_velocity[j]);
    ta = std::max(ta, d / l.max_acceleration[j]);
  }
  if (!(ta > 0)) return tv;
  return tv * tv <= ta ? 2 * std::sqrt(ta) : tv + ta / tv;
}

// The per-joint time max_j |b_j − a_j| / v_j of a move, and its limiting joint.
std::pair<double, Eigen::Index> per_joint_time(const PlanKinematics& l, const Config& a, const Config& b) {
  double worst = 0;
  Eigen::Index at = 0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double t = std::abs(b[j] - a[j]) / l.max_velocity[j];
    if (t > worst || std::isnan(t)) {
      worst = t;
      at = j;
      if (std::isnan(t)) break;
    }
  }
  return {worst, at};
}

// The contour as processed: from the entry point, in the task's direction.
struct Path {
  geometry::Contour c;
  double length;
  std::size_t segments;
  // Segment k: points k → k+1 (mod n), arc [start(k), end(k)].
  [[nodiscard]] double start(std::size_t k) const { return c.arc_length(k); }
  [[nodiscard]] double end(std::size_t k) const { return k + 1 == c.size() ? length : c.arc_length(k + 1); }
  [[nodiscard]] const Vec3& a(std::size_t k) const { return c.points()[k]; }
  [[nodiscard]] const Vec3& b(std::size_t k) const { return c.points()[k + 1 == c.size() ? 0 : k + 1]; }
};

Path make_path(const geometry::Contour& c, const io::PlanTask& t) {
  geometry::Contour p = c;
  if (c.closed()) {
    p = c.rotated_start(t.entry_sigma);
    if (t.direction == geometry::Direction::kReverse) p = p.reversed();
  } else if (t.direction == geometry::Direction::kReverse) {
    p = c.reversed();
  }
  const double len = p.length();
  const std::size_t n = p.segment_count();
  return Path{std::move(p), len, n};
}

// Where a point projects onto a segment, no earlier than arc `from`.
struct Projection {
  double distance = kInf;
  double s = 0;  // arc length along the path
  std::size_t segment = 0;
};

Projection project(const Path& path, std::size_t k, const Vec3& p, double from) {
  const Vec3& a = path.a(k);
  const Vec3& b = path.b(k);
  const Vec3 ab = b - a;
  const double s0 = path.start(k), s1 = path.end(k), len = s1 - s0;
  const double t_min = std::clamp((from - s0) / len, 0.0, 1.0);
  const double t = std::clamp(ab.dot(p - a) / ab.squaredNorm(), t_min, 1.0);
  return Projection{(p - (a + t * ab)).norm(), s0 + t * len, k};
}

// The first place ahead of (segment, from) within `tol` of p, the closest of a run of such segments.
std::optional<Projection> project_ahead(const Path& path, std::size_t segment, double from, const Vec3& p, double tol) {
  for (std::size_t k = segment; k < path.segments; ++k) {
    const Projection q = project(path, k, p, from);
    if (q.distance > tol) continue;
    Projection best = q;
    for (std::size_t m = k + 1; m < path.segments; ++m) {
      const Projection r = project(path, m, p, from);
      if (r.distance > tol) break;
      if (r.distance < best.distance) best = r;
    }
    return best;
  }
  return std::nullopt;
}

// The closest place anywhere on the path.
Projection project_anywhere(const Path& path, const Vec3& p) {
  Projection best;
  for (std::size_t k = 0; k < path.segments; ++k) {
    const Projection q = project(path, k, p, -kInf);
    if (q.distance < best.distance) best = q;
  }
  return best;
}

// The kerf frame at arc s (a point's own frame within `snap` of it), x along the processing direction.
Pose kerf_at(const Path& path, const Projection& q, double snap) {
  const std::size_t k = q.segment;
  if (q.s - path.start(k) <= snap) return path.c.frame(k);
  if (path.end(k) - q.s <= snap) return path.c.frame(k + 1 == path.c.size() ? 0 : k + 1);
  return path.c.frame_at(q.s / path.length);
}

// Z_R inside [lo, hi] (mod 2π) with slack.
bool rotation_admitted(double r, double lo, double hi, double tol) {
  constexpr double two_pi = 2 * std::numbers::pi;
  double x = std::fmod(r - lo, two_pi);
  if (x < 0) x += two_pi;
  return x <= hi - lo + tol || x >= two_pi - tol;
}

struct Checker {
  const io::PlanDescription& plan;
  const CheckOptions& o;
  const PlanKinematics& sys;
  const std::vector<geometry::Contour>& world;
  JointText jt;
  CheckReport& r;
  Sink sink;
  std::map<std::string, std::size_t> index;  // contour id → index in `world`

  [[nodiscard]] std::string task_name(std::size_t i) const {
    return "task " + std::to_string(i) + " (contour \"" + plan.sequence[i].contour + "\")";
  }
  [[nodiscard]] std::string move_name(std::size_t i) const {
    const auto& m = plan.intertask[i];
    return "move " + std::to_string(i) + " (\"" + m.from + "\" → \"" + m.to + "\")";
  }

  void coverage() {
    std::map<std::string, std::size_t> processed, skipped;
    for (std::size_t i = 0; i < plan.sequence.size(); ++i) {
      const std::string& id = plan.sequence[i].contour;
      if (!index.contains(id)) {
        sink.add(ViolationKind::kUnknownContour, i, npos,
                 task_name(i) + ": the contour set has no contour \"" + id + "\"");
        continue;
      }
      const auto [it, fresh] = processed.emplace(id, i);
      if (!fresh)
        sink.add(ViolationKind::kDuplicateContour, i, npos,
                 task_name(i) + ": contour \"" + id + "\" is processed twice (tasks " + std::to_string(it->second) +
                     " and " + std::to_string(i) + ")");
    }
    for (std::size_t k = 0; k < plan.skipped.size(); ++k) {
      const std::string& id = plan.skipped[k].contour;
      if (!index.contains(id)) {
        sink.add(ViolationKind::kUnknownContour, npos, npos,
                 "skipped[" + std::to_string(k) + "]: the contour set has no contour \"" + id + "\"");
        continue;
      }
      if (const auto p = processed.find(id); p != processed.end())
        sink.add(ViolationKind::kDuplicateContour, p->second, npos,
                 "contour \"" + id + "\" is both processed (task " + std::to_string(p->second) +
                     ") and skipped (skipped[" + std::to_string(k) + "])");
      const auto [it, fresh] = skipped.emplace(id, k);
      if (!fresh)
        sink.add(ViolationKind::kDuplicateContour, npos, npos,
                 "contour \"" + id + "\" is skipped twice (skipped[" + std::to_string(it->second) + "] and skipped[" +
                     std::to_string(k) + "])");
    }
    for (const auto& c : world)
      if (!processed.contains(c.id()) && !skipped.contains(c.id()))
        sink.add(ViolationKind::kMissingContour, npos, npos,
                 "contour \"" + c.id() + "\" is neither processed nor skipped");
  }

  // Joint limits, finiteness and speeds of a trajectory; shared by tasks and moves.
  // True when q has one value per joint.
  [[nodiscard]] bool sized(const Config& q) const { return q.size() == sys.lower.size(); }

  void joints(const std::vector<io::TrajectoryPoint>& traj, Tally& tally) {
    const PlanKinematics& l = sys;
    for (std::size_t k = 0; k < traj.size(); ++k) {
      const Config& q = traj[k].q;
      if (!sized(q)) {
        tally.note(ViolationKind::kBadConfiguration, k, 1.0, [&] {
          return std::to_string(q.size()) + " joint values, not one per joint (" + std::to_string(sys.lower.size()) + ")";
        });
        continue;
      }
      if (!q.allFinite() || !std::isfinite(traj[k].t)) {
        tally.note(ViolationKind::kBadConfiguration, k, 1.0,
                   [] { return std::string("configuration or time is not finite"); });
        continue;
      }
      const auto [excess, j] = limit_excess(l, q);
      if (excess > o.joint_tolerance)
        tally.note(ViolationKind::kJointLimit, k, excess, [&, jj = j] { return limit_message(jt, l, q, jj); });
      if (k == 0 || !sized(traj[k - 1].q) || !traj[k - 1].q.allFinite() || !std::isfinite(traj[k - 1].t)) continue;
      const double dt = traj[k].t - traj[k - 1].t;
      if (dt < 0) {
        tally.note(ViolationKind::kTiming, k, -dt, [&] {
          return "time " + num(traj[k].t) + " s is before the previous sample's " + num(traj[k - 1].t) + " s";
        });
        continue;
      }
      Eigen::Index at = 0;
      const double ratio = speed_ratio(l, traj[k - 1].q, q, dt, at);
      r.max_speed_ratio = std::max(r.max_speed_ratio, ratio);
      if (ratio > 1 + o.speed_tolerance)
        tally.note(ViolationKind::kJointSpeed, k, ratio, [&] {
          const double d = std::abs(q[at] - traj[k - 1].q[at]);
          return "joint " + jt.name(at) + " moves " + jt.value(at, d) + " in " + num(dt) + " s since sample " +
                 std::to_string(k - 1) + ": " + (dt > 0 ? jt.speed(at, d / dt) : std::string("infinitely fast")) +
                 ", " + num(ratio) + " × its limit " + jt.speed(at, l.max_velocity[at]);
        });
    }
  }

  [[nodiscard]] bool accelerated() const { return sys.max_acceleration.size() == sys.lower.size(); }

  // Joint accelerations at every sample of a task, which starts and ends at rest (the moves either side
  // are rest to rest): at sample k the change of the mean velocity of the steps either side over half their
  // length; at the ends the change from rest over half the first (last) step, as a constant acceleration
  // from rest at the end sample covers the step.
  void accelerations(const std::vector<io::TrajectoryPoint>& traj, Tally& tally) {
    const std::size_t n = traj.size();
    for (std::size_t k = 0; k < n; ++k) {
      if (!sized(traj[k].q) || !traj[k].q.allFinite()) return;
    }
    auto step = [&](std::size_t k, Eigen::Index j) {  // velocity of step k → k+1, and its length
      const double h = traj[k + 1].t - traj[k].t;
      return std::pair{h > 0 ? (traj[k + 1].q[j] - traj[k].q[j]) / h : 0.0, h};
    };
    for (std::size_t k = 0; k < n; ++k) {
      double worst = 0, value = 0;
      Eigen::Index at = 0;
      for (Eigen::Index j = 0; j < sys.lower.size(); ++j) {
        const auto [vin, hin] = k == 0 ? std::pair{0.0, 0.0} : step(k - 1, j);
        const auto [vout, hout] = k + 1 == n ? std::pair{0.0, 0.0} : step(k, j);
        const double span = 0.5 * (hin + hout);
        if (!(span > 0)) continue;
        const double a = (vout - vin) / span;
        const double ratio = std::abs(a) / sys.max_acceleration[j];
        if (ratio > worst) {
          worst = ratio;
          value = a;
          at = j;
        }
      }
      r.max_acceleration_ratio = std::max(r.max_acceleration_ratio, worst);
      if (worst > 1 + o.acceleration_tolerance)
        tally.note(ViolationKind::kJointAcceleration, k, worst, [&, at = at, value = value, worst = worst] {
          return "joint " + jt.name(at) + " accelerates at " + jt.acceleration(at, std::abs(value)) + " (" +
                 num(worst) + " × its limit " + jt.acceleration(at, sys.max_acceleration[at]) + ")" +
                 (k == 0 || k + 1 == n ? " from or to rest at the task's end" : "");
        });
    }
  }

  void task(std::size_t i) {
    const io::PlanTask& t = plan.sequence[i];
    const auto it = index.find(t.contour);
    if (it == index.end()) return;  // reported by coverage()
    const geometry::Contour& contour = world[it->second];
    const std::string name = task_name(i);
    ++r.tasks;
    if (!sized(t.entry) || !sized(t.exit)) {
      sink.add(ViolationKind::kBadConfiguration, i, npos,
               name + ": the entry or exit configuration does not have one value per joint (" +
                   std::to_string(sys.lower.size()) + ")");
      return;
    }
    if (!t.entry.allFinite() || !t.exit.allFinite())
      sink.add(ViolationKind::kBadConfiguration, i, npos, name + ": the entry or exit configuration is not finite");
    if (!contour.closed()) {
      const bool forward = t.direction == geometry::Direction::kForward;
      const double expected = forward ? 0.0 : 1.0;
      if (!(std::abs(t.entry_sigma - expected) <= 1e-9))
        sink.add(ViolationKind::kEntry, i, npos,
                 name + ": an open contour processed " + (forward ? "forward" : "in reverse") +
                     " starts at σ = " + num(expected) + ", not at entry_sigma " + num(t.entry_sigma));
    }
    const auto& traj = t.trajectory;
    if (traj.size() < 2) {
      sink.add(ViolationKind::kNoTrajectory, i, npos,
               name + ": " + std::to_string(traj.size()) + " trajectory samples; at least 2 are needed to verify it");
      return;
    }
    r.samples += traj.size();
    Tally tally;
    joints(traj, tally);
    if (accelerated()) accelerations(traj, tally);

    // The first and last samples: the entry and exit configurations, the first at time 0.
    if (const auto [d, j] = config_difference(traj.front().q, t.entry); !(d <= o.joint_tolerance))
      sink.add(ViolationKind::kEntry, i, 0,
               name + ", sample 0: differs from the entry configuration (" +
                   difference_message(jt, traj.front().q, t.entry, j) + ")");
    if (const auto [d, j] = config_difference(traj.back().q, t.exit); !(d <= o.joint_tolerance))
      sink.add(ViolationKind::kExit, i, traj.size() - 1,
               name + ", sample " + std::to_string(traj.size() - 1) + ": differs from the exit configuration (" +
                   difference_message(jt, traj.back().q, t.exit, j) + ")");
    if (std::abs(traj.front().t) > 1e-9)
      sink.add(ViolationKind::kTiming, i, 0,
               name + ", sample 0: at t = " + num(traj.front().t) + " s (times count from the task's start: 0)");

    // The spot along the contour.
    const Path path = make_path(contour, t);
    const geometry::ProcessData& proc = contour.process();
    const double tol = o.position_tolerance;
    const double snap = 0.1 * tol;
    std::size_t segment = 0;
    double s_prev = 0;
    bool have_prev = false;  // the previous sample is on the contour (its s and error are known)
    double e_prev = 0;
    Vec3 p_prev = Vec3::Zero();
    for (std::size_t k = 0; k < traj.size(); ++k) {
      const Config& q = traj[k].q;
      if (!sized(q) || !q.allFinite()) {
        have_prev = false;
        continue;
      }
      const Pose beam = sys.spot(q);
      const Vec3 p = beam.translation();
      if (k == 0) {
        const double d0 = (p - path.a(0)).norm();
        if (d0 > tol)
          sink.add(ViolationKind::kEntry, i, 0,
                   name + ", sample 0: the focus is " + num(d0) +
                       " m from the entry point at σ = " + num(t.entry_sigma) + " (tolerance " + num(tol) + " m)");
      }
      const auto ahead = project_ahead(path, segment, s_prev, p, tol);
      if (!ahead) {
        const Projection any = project_anywhere(path, p);
        r.max_position_error = std::max(r.max_position_error, any.distance);
        if (any.distance > tol) {
          tally.note(ViolationKind::kOffContour, k, any.distance, [&] {
            return "the focus is " + num(any.distance) + " m from the contour (tolerance " + num(tol) + " m)";
          });
        } else {
          tally.note(ViolationKind::kBackwards, k, s_prev - any.s, [&] {
            return "the focus is back at arc length " + num(any.s) + " m after the previous samples reached " +
                   num(s_prev) + " m (of " + num(path.length) + " m)";
          });
        }
        have_prev = false;
        continue;
      }
      const Projection& at = *ahead;
      r.max_position_error = std::max(r.max_position_error, at.distance);

      // Incidence at the local kerf frame.
      const Pose kerf = kerf_at(path, at, snap);
      const double total = kinematics::incidence_angle(kerf, beam);
      r.max_incidence = std::max(r.max_incidence, total);
      const auto& lim = proc.incidence;
      const kinematics::Incidence inc = kinematics::incidence_angles(kerf, beam);
      if (lim.shape == geometry::IncidenceLimits::Shape::kCone) {
        if (total > lim.cone + o.angle_tolerance)
          tally.note(ViolationKind::kIncidence, k, total - lim.cone, [&] {
            return "incidence " + num(total * kDeg) + "° outside the cone of " + num(lim.cone * kDeg) + "°";
          });
      } else {
        const double ex = std::max({lim.travel_min - inc.travel, inc.travel - lim.travel_max, lim.work_min - inc.work,
                                    inc.work - lim.work_max});
        if (ex > o.angle_tolerance)
          tally.note(ViolationKind::kIncidence, k, ex, [&] {
            return "travel angle " + num(inc.travel * kDeg) + "° (limits " + num(lim.travel_min * kDeg) + "° … " +
                   num(lim.travel_max * kDeg) + "°), work angle " + num(inc.work * kDeg) + "° (limits " +
                   num(lim.work_min * kDeg) + "° … " + num(lim.work_max * kDeg) + "°)";
          });
      }
      if (!proc.full_rotation() &&
          !rotation_admitted(inc.rotation, proc.rotation_min, proc.rotation_max, o.angle_tolerance))
        tally.note(ViolationKind::kIncidence, k, o.angle_tolerance, [&] {
          return "rotation about the beam Z_R " + num(inc.rotation * kDeg) + "° outside " +
                 num(proc.rotation_min * kDeg) + "° … " + num(proc.rotation_max * kDeg) + "°";
        });

      // Between the previous sample and this one, joints interpolated linearly: near the segments between.
      if (have_prev && std::isfinite(o.interpolation_tolerance)) {
        const Config& qp = traj[k - 1].q;
        double dev = 0;
        for (const double f : kInterpolationProbes) {
          const Vec3 pm = sys.spot(((1 - f) * qp + f * q).eval()).translation();
          double d = kInf;
          for (std::size_t m = segment; m <= at.segment && m < path.segments; ++m)
            d = std::min(d, project(path, m, pm, -kInf).distance);
          dev = std::max(dev, d);
        }
        r.max_interpolation_error = std::max(r.max_interpolation_error, dev);
        if (dev > o.interpolation_tolerance)
          tally.note(ViolationKind::kInterpolation, k, dev, [&] {
            return "between samples " + std::to_string(k - 1) + " and " + std::to_string(k) +
                   ", with the joints interpolated linearly, the focus is " + num(dev) +
                   " m from the contour (tolerance " + num(o.interpolation_tolerance) + " m)";
          });
      }

      // Progress and timing from the previous sample.
      if (have_prev) {
        const double ds = at.s - s_prev;
        if (ds > o.max_gap)
          tally.note(ViolationKind::kGap, k, ds, [&] {
            return "an arc-length step of " + num(ds) + " m since sample " + std::to_string(k - 1) + " (limit " +
                   num(o.max_gap) + " m)";
          });
        const double dt = traj[k].t - traj[k - 1].t;
        const double chord = (p - p_prev).norm();
        const double lo = std::min(chord, ds), hi = std::max(chord, ds);
        const double slack = (at.distance + e_prev) / proc.speed + 1e-12;
        const double t_lo = lo / proc.speed * (1 - o.time_tolerance) - slack;
        const double t_hi = hi / proc.speed * (1 + o.time_tolerance) + slack;
        if (dt >= 0 && (dt < t_lo || dt > t_hi))
          tally.note(ViolationKind::kTiming, k, std::abs(dt - ds / proc.speed) / std::max(dt, ds / proc.speed), [&] {
            return "Δt " + num(dt) + " s since sample " + std::to_string(k - 1) + ", but " + num(ds) + " m at " +
                   num(proc.speed) + " m/s take " + num(ds / proc.speed) + " s";
          });
      }
      segment = at.segment;
      s_prev = std::max(s_prev, at.s);
      e_prev = at.distance;
      p_prev = p;
      have_prev = true;
    }
    tally.flush(sink, i, name, false);
    if (path.length - s_prev > tol)
      sink.add(ViolationKind::kIncomplete, i, traj.size() - 1,
               name + ": the trajectory stops " + num(path.length - s_prev) + " m before the end of the contour (at " +
                   num(s_prev) + " m of " + num(path.length) + " m)");
  }

  void moves() {
    const std::size_t n = plan.sequence.size();
    const std::size_t expected = n == 0 ? 0 : n - 1;
    if (plan.intertask.size() != expected)
      sink.add(ViolationKind::kIntertask, npos, npos,
               "the plan has " + std::to_string(plan.intertask.size()) + " intertask moves for " + std::to_string(n) +
                   " tasks (expected " + std::to_string(expected) + ")");
    const std::size_t m = std::min(plan.intertask.size(), expected);
    for (std::size_t i = 0; i < m; ++i) {
      const io::IntertaskMove& mv = plan.intertask[i];
      const io::PlanTask& from = plan.sequence[i];
      const io::PlanTask& to = plan.sequence[i + 1];
      const std::string name = move_name(i);
      ++r.moves;
      if (mv.from != from.contour || mv.to != to.contour)
        sink.add(ViolationKind::kIntertask, i, npos,
                 name + ": does not join task " + std::to_string(i) + " (\"" + from.contour + "\") to task " +
                     std::to_string(i + 1) + " (\"" + to.contour + "\")",
                 true);
      if (!std::isfinite(mv.time) || mv.time < 0) {
        sink.add(ViolationKind::kIntertaskTime, i, npos, name + ": time " + num(mv.time) + " s is not a duration",
                 true);
      } else if (sized(from.exit) && sized(to.entry) && from.exit.allFinite() && to.entry.allFinite()) {
        const auto [tspeed, j] = per_joint_time(sys, from.exit, to.entry);
        const double tmin = accelerated() ? synchronised_time(sys, from.exit, to.entry) : tspeed;
        if (tmin > 0) r.min_intertask_margin = std::min(r.min_intertask_margin, mv.time / tmin);
        if (mv.time < tmin * (1 - o.speed_tolerance) - 1e-12) {
          const double d = std::abs(to.entry[j] - from.exit[j]);
          sink.add(ViolationKind::kIntertaskTime, i, npos,
                   name + ": takes " + num(mv.time) + " s, less than the " +
                       (accelerated() ? "synchronised rest-to-rest time with the acceleration limits "
                                      : "per-joint time ") +
                       num(tmin) + " s from the exit of task " + std::to_string(i) + " to the entry of task " +
                       std::to_string(i + 1) + " (joint " + jt.name(j) + " moves " + jt.value(j, d) +
                       " at most " + jt.speed(j, sys.max_velocity[j]) + ")",
                   true);
        }
      }
      const auto& traj = mv.trajectory;
      if (traj.empty()) continue;
      r.samples += traj.size();
      Tally tally;
      joints(traj, tally);
      tally.flush(sink, i, name, true);
      if (const auto [d, j] = config_difference(traj.front().q, from.exit); !(d <= o.joint_tolerance))
        sink.add(ViolationKind::kIntertask, i, 0,
                 name + ", sample 0: differs from the exit of task " + std::to_string(i) + " (" +
                     difference_message(jt, traj.front().q, from.exit, j) + ")",
                 true);
      if (const auto [d, j] = config_difference(traj.back().q, to.entry); !(d <= o.joint_tolerance))
        sink.add(ViolationKind::kIntertask, i, traj.size() - 1,
                 name + ", sample " + std::to_string(traj.size() - 1) + ": differs from the entry of task " +
                     std::to_string(i + 1) + " (" + difference_message(jt, traj.back().q, to.entry, j) + ")",
                 true);
      if (std::abs(traj.front().t) > 1e-9)
        sink.add(ViolationKind::kTiming, i, 0,
                 name + ", sample 0: at t = " + num(traj.front().t) + " s (times count from the move's start: 0)",
                 true);
      if (std::isfinite(mv.time) && traj.back().t > mv.time * (1 + 1e-9) + 1e-9)
        sink.add(ViolationKind::kIntertaskTime, i, traj.size() - 1,
                 name + ", sample " + std::to_string(traj.size() - 1) + ": at t = " + num(traj.back().t) +
                     " s, after the move's time " + num(mv.time) + " s",
                 true);
    }
  }

  void metrics() {
    double process = 0, inter = 0;
    for (const auto& t : plan.sequence)
      if (!t.trajectory.empty()) process += t.trajectory.back().t - t.trajectory.front().t;
    for (const auto& mv : plan.intertask) inter += mv.time;
    const io::PlanMetrics& m = plan.metrics;
    const double tol = o.metrics_tolerance;
    auto check = [&](const char* field, double value, double expected, const char* what) {
      if (std::isnan(value) || close_rel(value, expected, tol)) return;
      sink.add(ViolationKind::kMetrics, npos, npos,
               std::string("metrics.") + field + " is " + num(value) + ", but " + what + " " + num(expected));
    };
    check("process_time", m.process_time, process, "the task durations add up to");
    check("intertask_time", m.intertask_time, inter, "the intertask move times add up to");
    check("cycle_time", m.cycle_time, process + inter, "process and intertask times add up to");
    if (!std::isnan(m.reconfiguration_time)) {
      if (m.reconfiguration_time < inter * (1 - tol) - 1e-12)
        sink.add(ViolationKind::kMetrics, npos, npos,
                 "metrics.reconfiguration_time is " + num(m.reconfiguration_time) +
                     " s, less than the intertask move times alone (" + num(inter) + " s)");
      if (!std::isnan(m.intertask_share) && !std::isnan(m.intertask_time))
        check("intertask_share", m.intertask_share,
              m.reconfiguration_time > 0 ? m.intertask_time / m.reconfiguration_time : 0.0,
              "intertask_time / reconfiguration_time is");
    }
    if (!std::isnan(m.flange_travel) && !std::isnan(m.intertask_flange_travel) &&
        m.intertask_flange_travel > m.flange_travel * (1 + tol) + 1e-12)
      sink.add(ViolationKind::kMetrics, npos, npos,
               "metrics.intertask_flange_travel " + num(m.intertask_flange_travel) + " m exceeds flange_travel " +
                   num(m.flange_travel) + " m");
  }
};

void validate(const CheckOptions& o) {
  auto require = [](double v, bool positive, const char* name) {
    if (!std::isfinite(v) || v < 0 || (positive && v == 0))
      throw Error(std::string("CheckOptions: ") + name + " must be finite and " + (positive ? "> 0" : ">= 0") +
                  " (value " + num(v) + ")");
  };
  require(o.position_tolerance, false, "position_tolerance");
  require(o.angle_tolerance, false, "angle_tolerance");
  require(o.joint_tolerance, false, "joint_tolerance");
  require(o.speed_tolerance, false, "speed_tolerance");
  require(o.max_gap, true, "max_gap");
  require(o.time_tolerance, false, "time_tolerance");
  require(o.metrics_tolerance, false, "metrics_tolerance");
  require(o.acceleration_tolerance, false, "acceleration_tolerance");
  if (!(o.interpolation_tolerance >= 0))
    throw Error("CheckOptions: interpolation_tolerance must be >= 0 (infinity: not checked; value " +
                num(o.interpolation_tolerance) + ")");
}

}  // namespace

std::string_view to_string(ViolationKind kind) noexcept {
  switch (kind) {
    case ViolationKind::kUnknownContour:
      return "unknown contour";
    case ViolationKind::kDuplicateContour:
      return "duplicate contour";
    case ViolationKind::kMissingContour:
      return "missing contour";
    case ViolationKind::kNoTrajectory:
      return "no trajectory";
    case ViolationKind::kBadConfiguration:
      return "bad configuration";
    case ViolationKind::kEntry:
      return "entry";
    case ViolationKind::kExit:
      return "exit";
    case ViolationKind::kIncomplete:
      return "incomplete";
    case ViolationKind::kOffContour:
      return "off contour";
    case ViolationKind::kBackwards:
      return "backwards";
    case ViolationKind::kGap:
      return "gap";
    case ViolationKind::kIncidence:
      return "incidence";
    case ViolationKind::kJointLimit:
      return "joint limit";
    case ViolationKind::kJointSpeed:
      return "joint speed";
    case ViolationKind::kTiming:
      return "timing";
    case ViolationKind::kIntertask:
      return "intertask";
    case ViolationKind::kIntertaskTime:
      return "intertask time";
    case ViolationKind::kMetrics:
      return "metrics";
    case ViolationKind::kJoints:
      return "joints";
    case ViolationKind::kInterpolation:
      return "interpolation";
    case ViolationKind::kJointAcceleration:
      return "joint acceleration";
  }
  return "unknown";
}

bool CheckReport::has(ViolationKind kind) const noexcept { return count(kind) > 0; }

std::size_t CheckReport::count(ViolationKind kind) const noexcept {
  return static_cast<std::size_t>(
      std::count_if(violations.begin(), violations.end(), [kind](const Violation& v) { return v.kind == kind; }));
}

std::string CheckReport::summary() const {
  std::ostringstream s;
  const std::size_t total = violations.size() + omitted;
  if (ok()) {
    s << (complete ? "plan OK" : "plan OK (incomplete: it leaves out contours not planned before the run stopped)");
  } else {
    s << "plan FAILED: " << total << (total == 1 ? " violation" : " violations");
  }
  s << "\n  contours             " << contours << " (" << tasks << " processed, " << skipped.size() << " skipped)";
  s << "\n  intertask moves      " << moves;
  s << "\n  samples checked      " << samples;
  s << "\n  max position error   " << num(max_position_error) << " m (tolerance " << num(options.position_tolerance)
    << " m)";
  if (std::isfinite(options.interpolation_tolerance))
    s << "\n  max interpolation    " << num(max_interpolation_error) << " m between samples (tolerance "
      << num(options.interpolation_tolerance) << " m)";
  else
    s << "\n  max interpolation    not checked (the plan was not refined)";
  s << "\n  max incidence        " << num(max_incidence * kDeg) << "°";
  s << "\n  max joint speed      " << num(max_speed_ratio) << " × the limit";
  if (accelerations_checked)
    s << "\n  max acceleration     " << num(max_acceleration_ratio) << " × the limit (processing)";
  else
    s << "\n  max acceleration     not checked (no acceleration limits)";
  if (std::isfinite(min_intertask_margin))
    s << "\n  min intertask time   " << num(min_intertask_margin)
      << (accelerations_checked ? " × the synchronised time" : " × the per-joint time");
  s << '\n';
  if (!skipped.empty()) {
    s << "skipped contours:\n";
    for (const auto& c : skipped)
      s << "  " << c.contour << ": " << (c.reason.empty() ? "(no reason given)" : c.reason) << '\n';
  }
  if (!violations.empty()) {
    s << "violations:\n";
    for (const auto& v : violations) s << "  [" << to_string(v.kind) << "] " << v.what << '\n';
    if (omitted > 0) s << "  … and " << omitted << " more\n";
  }
  return s.str();
}

CheckReport check_plan(const io::PlanDescription& plan, const std::vector<geometry::Contour>& world_contours,
                       const PlanKinematics& kinematics, const CheckOptions& options) {
  validate(options);
  const auto n = static_cast<Eigen::Index>(kinematics.joints.size());
  if (n == 0 || kinematics.lower.size() != n || kinematics.upper.size() != n || kinematics.max_velocity.size() != n ||
      !kinematics.spot)
    throw Error("check_plan: the kinematics need one name, limit and speed per joint and a spot function");
  if (kinematics.max_acceleration.size() != 0) {
    if (kinematics.max_acceleration.size() != n)
      throw Error("check_plan: the kinematics need one acceleration limit per joint, or none");
    for (Eigen::Index j = 0; j < n; ++j)
      if (!(kinematics.max_acceleration[j] > 0) || !std::isfinite(kinematics.max_acceleration[j]))
        throw Error("check_plan: acceleration limit " + std::to_string(j + 1) + " must be positive and finite");
  }
  CheckReport report;
  report.accelerations_checked = kinematics.max_acceleration.size() == n;
  report.options = options;
  report.contours = world_contours.size();
  report.skipped = plan.skipped;
  report.complete = plan.complete;
  Checker c{plan, options, kinematics, world_contours, JointText{&kinematics}, report, Sink(report, options.max_violations), {}};
  for (std::size_t i = 0; i < c.world.size(); ++i)
    if (!c.index.emplace(c.world[i].id(), i).second)
      throw Error("check_plan: two contours have the id \"" + c.world[i].id() + "\" (ids must be unique)");
  // The plan's joints must be the system's: their count, names and kinds.
  const std::vector<kinematics::JointInfo> joints = io::plan_joints(plan);
  if (joints != kinematics.joints) {
    std::string a, b;
    for (const auto& j : joints) a += (a.empty() ? "" : ", ") + j.name;
    for (const auto& j : kinematics.joints) b += (b.empty() ? "" : ", ") + j.name;
    c.sink.add(ViolationKind::kJoints, npos, npos,
               "the plan's joints (" + a + ") are not the system's (" + b + ")" +
                   (joints.size() == kinematics.joints.size() ? " (names or kinds differ)" : ""));
    if (joints.size() != kinematics.joints.size()) return report;
  }
  c.coverage();
  for (std::size_t i = 0; i < plan.sequence.size(); ++i) c.task(i);
  c.moves();
  c.metrics();
  return report;
}

CheckReport check_plan(const io::PlanDescription& plan, const std::vector<geometry::Contour>& contours,
                       const io::CellDescription& cell, const CheckOptions& options) {
  const io::CellSystem system = io::make_system(cell);
  return check_plan(plan, io::contours_in_world(cell, contours), plan_kinematics(system), options);
}

}  // namespace laserseq::sequencing
