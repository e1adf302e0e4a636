#pragma once
// Private: the motion model of the ladder — configurations at check points (robot joints given, scanner
// joints solved), the check of one edge between layers at every check point, and why checks fail.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/connectivity/detail/path.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sampling/redundancy.hpp"

namespace laserseq::connectivity::detail {

/// Why a configuration or an edge is not valid.
enum class FailureKind : std::uint8_t {
  kJointSpeed,  ///< index = joint
  kScanner,     ///< index = kinematics::ScanStatus
  kIncidence,   ///< beam outside the incidence limits
  kRotation,    ///< Z_R outside its range
  kFilter,      ///< index = filter
  kNoSolution,  ///< a translated robot pose has no IK solution within one step
  kLimits,      ///< a joint outside its position limits (entries and exits only); index = joint
  kFocus,       ///< the focus is not on the contour point (entries and exits only)
};

/// The outcome of a check: ok, or the first reason it failed.
struct Verdict {
  bool ok = true;                              ///< passed
  FailureKind kind = FailureKind::kJointSpeed;  ///< why not, when !ok
  std::uint8_t index = 0;                      ///< joint, scanner status or filter
  /// A pass.
  static constexpr Verdict pass() noexcept { return {}; }
  /// A failure.
  static constexpr Verdict fail(FailureKind k, std::size_t i = 0) noexcept {
    return {false, k, static_cast<std::uint8_t>(i)};
  }
};

/// The name of joint j (robot joints a1…, then φ1, φ2, δ).
inline std::string joint_name(std::size_t j, std::size_t robot_dof) {
  if (j < robot_dof) return "a" + std::to_string(j + 1);
  static constexpr std::array<std::string_view, 3> kScanner{"φ1", "φ2", "δ"};
  const std::size_t s = j - robot_dof;
  return s < 3 ? std::string(kScanner[s]) : "scanner joint " + std::to_string(s + 1);
}

/// Failures counted by reason.
struct FailureCounts {
  static constexpr std::size_t kMaxJoints = 16;   ///< joints counted separately
  static constexpr std::size_t kMaxFilters = 8;   ///< filters counted separately
  std::array<std::uint64_t, kMaxJoints> joint_speed{};  ///< per joint
  std::array<std::uint64_t, 6> scanner{};               ///< per kinematics::ScanStatus
  std::array<std::uint64_t, kMaxFilters> filter{};      ///< per filter
  std::array<std::uint64_t, kMaxJoints> limits{};       ///< per joint
  std::uint64_t incidence = 0, rotation = 0, no_solution = 0, focus = 0;  ///< the others

  /// Counts one failure.
  void add(const Verdict& v) noexcept {
    if (v.ok) return;
    const std::size_t i = v.index;
    switch (v.kind) {
      case FailureKind::kJointSpeed:
        ++joint_speed[std::min(i, kMaxJoints - 1)];
        break;
      case FailureKind::kScanner:
        ++scanner[std::min<std::size_t>(i, 5)];
        break;
      case FailureKind::kIncidence:
        ++incidence;
        break;
      case FailureKind::kRotation:
        ++rotation;
        break;
      case FailureKind::kFilter:
        ++filter[std::min(i, kMaxFilters - 1)];
        break;
      case FailureKind::kNoSolution:
        ++no_solution;
        break;
      case FailureKind::kLimits:
        ++limits[std::min(i, kMaxJoints - 1)];
        break;
      case FailureKind::kFocus:
        ++focus;
        break;
    }
  }
  /// Adds another count.
  FailureCounts& operator+=(const FailureCounts& o) noexcept {
    for (std::size_t i = 0; i < kMaxJoints; ++i) joint_speed[i] += o.joint_speed[i];
    for (std::size_t i = 0; i < kMaxJoints; ++i) limits[i] += o.limits[i];
    for (std::size_t i = 0; i < scanner.size(); ++i) scanner[i] += o.scanner[i];
    for (std::size_t i = 0; i < kMaxFilters; ++i) filter[i] += o.filter[i];
    incidence += o.incidence;
    rotation += o.rotation;
    no_solution += o.no_solution;
    focus += o.focus;
    return *this;
  }
  /// All failures.
  [[nodiscard]] std::uint64_t total() const noexcept {
    std::uint64_t t = incidence + rotation + no_solution + focus;
    for (auto v : joint_speed) t += v;
    for (auto v : limits) t += v;
    for (auto v : scanner) t += v;
    for (auto v : filter) t += v;
    return t;
  }
  /// The reasons, most frequent first, e.g. "joint a1 speed ×412, mirror 1 out of range ×30".
  template <class Names>
  [[nodiscard]] std::string describe(std::size_t robot_dof, std::size_t dof, const Names& filter_names) const {
    std::vector<std::pair<std::uint64_t, std::string>> items;
    for (std::size_t j = 0; j < std::min(dof, kMaxJoints); ++j) {
      if (joint_speed[j] != 0) items.emplace_back(joint_speed[j], "joint " + joint_name(j, robot_dof) + " speed");
      if (limits[j] != 0) items.emplace_back(limits[j], "joint " + joint_name(j, robot_dof) + " outside its limits");
    }
    for (std::size_t s = 0; s < scanner.size(); ++s)
      if (scanner[s] != 0)
        items.emplace_back(scanner[s], std::string(kinematics::to_string(static_cast<kinematics::ScanStatus>(s))));
    if (incidence != 0) items.emplace_back(incidence, "incidence outside the limits");
    if (rotation != 0) items.emplace_back(rotation, "Z_R outside its range");
    if (no_solution != 0) items.emplace_back(no_solution, "no IK solution within one step");
    if (focus != 0) items.emplace_back(focus, "focus not on the contour");
    std::size_t fi = 0;
    for (const auto& n : filter_names) {
      if (fi < kMaxFilters && filter[fi] != 0) items.emplace_back(filter[fi], "rejected by '" + std::string(n) + "'");
      ++fi;
    }
    std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string s;
    for (const auto& [n, what] : items) {
      if (!s.empty()) s += ", ";
      s += what + " ×" + std::to_string(n);
    }
    return s.empty() ? std::string("nothing tested") : s;
  }
};

/// A filter's rejection index: `first_rejecting` of a FilterChain, or 0/1 for a plain checker.
template <class Filters, class Q>
std::size_t first_rejecting(const Filters& f, const Q& q) {
  if constexpr (requires { f.first_rejecting(q); }) {
    return f.first_rejecting(q);
  } else {
    return f(q) ? 1 : 0;
  }
}
/// `first_rejecting` with the poses the caller knows (see sampling::KnownPoses).
template <class Filters, class Q>
std::size_t first_rejecting(const Filters& f, const Q& q, const sampling::KnownPoses& known) {
  if constexpr (requires { f.first_rejecting(q, known); }) {
    return f.first_rejecting(q, known);
  } else {
    return sampling::check_with(f, q, known) ? 1 : 0;
  }
}
/// The number of filters (1 for a plain checker).
template <class Filters>
constexpr std::size_t filter_count() noexcept {
  if constexpr (requires { Filters::kSize; })
    return Filters::kSize;
  else
    return 1;
}
/// The filters' names.
template <class Filters>
std::vector<std::string_view> filter_names(const Filters& f) {
  std::vector<std::string_view> n;
  if constexpr (requires { f.names(); }) {
    for (auto s : f.names()) n.push_back(s);
  } else if constexpr (requires { f.name(); }) {
    n.push_back(f.name());
  } else {
    n.push_back("validity check");
  }
  return n;
}

/// The part of the motion model that a result keeps for extracting trajectories (cold path, virtual).
template <class System>
class EdgeOracle {
 public:
  using Config = typename System::Config;  ///< a whole configuration
  EdgeOracle() = default;
  EdgeOracle(const EdgeOracle&) = delete;
  EdgeOracle& operator=(const EdgeOracle&) = delete;
  virtual ~EdgeOracle() = default;
  /// The check points.
  [[nodiscard]] virtual const PathSamples& path() const noexcept = 0;
  /// Checks the edge lo (check point klo) → hi (khi > klo) and appends its check points and configurations
  /// (klo included, khi excluded) to ks and qs; true when valid.
  virtual bool trace(const Config& lo, std::size_t klo, const Config& hi, std::size_t khi,
                     std::vector<std::size_t>& ks, std::vector<Config>& qs) const = 0;
};

/// The motion model of one contour: immutable, shared by the threads of a build.
template <class System, class Filters>
class MotionModel final : public EdgeOracle<System> {
 public:
  static constexpr int kDof = System::kDof;            ///< all joints
  static constexpr int kRobotDof = System::kRobotDof;  ///< robot joints
  using Config = typename System::Config;              ///< a whole configuration
  using RobotJoints = Eigen::Matrix<double, kRobotDof, 1>;  ///< robot joints

  /// The model of `path` for `system` (kept by pointer), within `limits`, with `filters`.
  MotionModel(const System& system, PathSamples path, const sampling::RedundancyLimits& limits, Filters filters,
              double speed_tolerance)
      : sys_(&system), path_(std::move(path)), limits_(limits), filters_(std::move(filters)) {
    const auto& jl = sys_->limits();
    for (int j = 0; j < kDof; ++j) vmax_[j] = jl.max_velocity[j] * (1.0 + speed_tolerance);
    mount_inv_ = sys_->scanner().mount().inverse(Eigen::Isometry);
    mount_r_ = sys_->scanner().mount().linear();
    const Pose base_inv = sys_->base().inverse(Eigen::Isometry);
    point_b_.reserve(path_.size());
    kerf_rb_.reserve(path_.size());
    for (const Pose& k : path_.kerf) {
      point_b_.push_back(base_inv * k.translation());
      kerf_rb_.push_back(base_inv.linear() * k.linear());
    }
    full_rotation_ = limits_.rotation_max - limits_.rotation_min >= 2 * std::numbers::pi - 1e-12;
    const auto& inc = limits_.incidence;
    cone_ = inc.shape == geometry::IncidenceLimits::Shape::kCone;
    cos_cone_ = std::cos(inc.cone);
    tan_ = {std::tan(inc.travel_min), std::tan(inc.travel_max), std::tan(inc.work_min), std::tan(inc.work_max)};
  }

  /// The check points.
  [[nodiscard]] const PathSamples& path() const noexcept override { return path_; }
  /// The system.
  [[nodiscard]] const System& system() const noexcept { return *sys_; }
  /// The filters.
  [[nodiscard]] const Filters& filters() const noexcept { return filters_; }
  /// The redundancy limits (incidence, Z_R, scanner).
  [[nodiscard]] const sampling::RedundancyLimits& limits() const noexcept { return limits_; }
  /// Joint j's speed limit with the tolerance.
  [[nodiscard]] double vmax(int j) const noexcept { return vmax_[j]; }
  /// The time between check points ka and kb, s.
  [[nodiscard]] double dt(std::size_t ka, std::size_t kb) const noexcept {
    return std::abs(path_.arc[kb] - path_.arc[ka]) / path_.speed;
  }

  /// The configuration with robot joints `r` whose focus is on check point k (scanner joints solved), and
  /// its checks: scanner range, incidence, Z_R, filters. Writes q even on failure (scanner part undefined).
  template <class R>
  Verdict place(const Eigen::MatrixBase<R>& r, std::size_t k, Config& q) const {
    q.template head<kRobotDof>() = r;
    return place_at(sys_->robot().forward(q.template head<kRobotDof>()), k, q);
  }

  /// `place` for the robot joints already in q, whose flange pose in the robot base frame is `flange`.
  Verdict place_at(const Pose& flange, std::size_t k, Config& q) const {
    const Eigen::Matrix3d& fr = flange.linear();
    const Vec3 pf = fr.transpose() * (point_b_[k] - flange.translation());
    const auto s = sys_->scanner().solve(mount_inv_ * pf);
    if (!s.ok()) return Verdict::fail(FailureKind::kScanner, static_cast<std::size_t>(s.status));
    q.template tail<3>() = s.u;
    if (full_rotation_) {
      Vec3 d_flange;  // the beam direction in the flange frame (only the direction: no pose product needed)
      if constexpr (requires { sys_->scanner().head_beam(s.u); }) {
        d_flange = mount_r_ * sys_->scanner().head_beam(s.u).linear().col(2);
      } else {
        d_flange = sys_->scanner().beam(s.u).linear().col(2);
      }
      if (!direction_ok(kerf_rb_[k].transpose() * (fr * d_flange))) return Verdict::fail(FailureKind::kIncidence);
    } else {
      const Eigen::Matrix3d bw = sys_->base().linear() * fr * sys_->scanner().beam(s.u).linear();
      if (const Verdict v = check_beam(bw, k); !v.ok) return v;
    }
    if constexpr (filter_count<Filters>() > 0) {
      // The flange and the spot are known here: a filter that only needs them (the beam's line of sight)
      // skips its own forward kinematics.
      const sampling::KnownPoses known{sys_->base() * flange, sys_->base() * point_b_[k]};
      const std::size_t bad = first_rejecting(filters_, q, known);
      if (bad < filter_count<Filters>()) return Verdict::fail(FailureKind::kFilter, bad);
    }
    return Verdict::pass();
  }

  /// Checks a configuration given from outside (an entry or exit) at check point k: joint limits, focus
  /// within `focus_tolerance` of the point (its distance in `focus_error`), incidence, Z_R and filters.
  Verdict check(const Config& q, std::size_t k, double focus_tolerance, double& focus_error) const {
    focus_error = 0;
    const auto& jl = sys_->limits();
    for (int j = 0; j < kDof; ++j)
      if (!(q[j] >= jl.lower[j] && q[j] <= jl.upper[j])) return Verdict::fail(FailureKind::kLimits, j);
    const Pose spot = sys_->forward(q);
    focus_error = (spot.translation() - path_.kerf[k].translation()).norm();
    if (!(focus_error <= focus_tolerance)) return Verdict::fail(FailureKind::kFocus);
    if (const Verdict v = check_beam(spot.linear(), k); !v.ok) return v;
    if constexpr (filter_count<Filters>() > 0) {
      const std::size_t bad = first_rejecting(filters_, q);
      if (bad < filter_count<Filters>()) return Verdict::fail(FailureKind::kFilter, bad);
    }
    return Verdict::pass();
  }

  /// Checks the edge a (check point ka) → b (kb), in either order, at every check point between them: robot
  /// joints linear, scanner joints solved, every joint within its speed limit, scanner in range, beam within
  /// the incidence limits, filters. `sink(k, q)` sees every check point from the lower end to the upper end
  /// (both included) while the edge is valid so far.
  template <class Sink>
  Verdict edge(const Config& a, std::size_t ka, const Config& b, std::size_t kb, Sink&& sink) const {
    if (ka > kb) return ordered(b, kb, a, ka, sink);
    return ordered(a, ka, b, kb, sink);
  }
  /// `edge` without a sink.
  Verdict edge(const Config& a, std::size_t ka, const Config& b, std::size_t kb) const {
    return edge(a, ka, b, kb, [](std::size_t, const Config&) {});
  }

  /// True when every robot joint can move from a to b in the time between check points ka and kb.
  [[nodiscard]] bool robot_step_ok(const Config& a, const Config& b, double dt) const noexcept {
    for (int j = 0; j < kRobotDof; ++j)
      if (!(std::abs(b[j] - a[j]) <= vmax_[j] * dt)) return false;
    return true;
  }

  /// `edge` from lo to hi (klo < khi), appending the check points and configurations it passed (khi excluded).
  bool trace(const Config& lo, std::size_t klo, const Config& hi, std::size_t khi, std::vector<std::size_t>& ks,
             std::vector<Config>& qs) const override {
    const std::size_t start = ks.size();
    const Verdict v = edge(lo, klo, hi, khi, [&](std::size_t k, const Config& q) {
      if (k == khi) return;
      ks.push_back(k);
      qs.push_back(q);
    });
    if (!v.ok) {
      ks.resize(start);
      qs.resize(start);
    }
    return v.ok;
  }

 private:
  // The incidence check of a beam direction d in the kerf frame, without atan2: α = atan2(−d_x, −d_z) and
  // β = atan2(d_y, hypot(d_x, d_z)) lie in (−90°, 90°) exactly when −d_z > 0, where both increase with
  // −d_x / −d_z and d_y / hypot(d_x, d_z); the cone limit is cos α · cos β = −d_z / |d| >= cos(cone).
  [[nodiscard]] bool direction_ok(const Vec3& d) const noexcept {
    const double mz = -d.z();
    if (cone_) return mz >= cos_cone_ * d.norm();
    const double h = std::sqrt(d.x() * d.x() + d.z() * d.z());
    return mz > 0 && -d.x() >= tan_[0] * mz && -d.x() <= tan_[1] * mz && d.y() >= tan_[2] * h && d.y() <= tan_[3] * h;
  }

  // The incidence (and Z_R) check of a beam orientation in the world frame.
  Verdict check_beam(const Eigen::Matrix3d& beam_world, std::size_t k) const noexcept {
    if (full_rotation_) {
      if (!direction_ok(path_.kerf[k].linear().transpose() * beam_world.col(2)))
        return Verdict::fail(FailureKind::kIncidence);
      return Verdict::pass();
    }
    Pose bw = Pose::Identity();
    bw.linear() = beam_world;
    const kinematics::Incidence a = kinematics::incidence_angles(path_.kerf[k], bw);
    if (!limits_.admits_incidence(a.travel, a.work)) return Verdict::fail(FailureKind::kIncidence);
    if (!limits_.admits_rotation(a.rotation)) return Verdict::fail(FailureKind::kRotation);
    return Verdict::pass();
  }

  template <class Sink>
  Verdict ordered(const Config& lo, std::size_t klo, const Config& hi, std::size_t khi, Sink& sink) const {
    const double a0 = path_.arc[klo];
    const double ds = path_.arc[khi] - a0;
    const double speed = path_.speed;
    for (int j = 0; j < kRobotDof; ++j)
      if (!(std::abs(hi[j] - lo[j]) <= vmax_[j] * (ds / speed))) return Verdict::fail(FailureKind::kJointSpeed, j);
    sink(klo, lo);
    const RobotJoints r0 = lo.template head<kRobotDof>();
    const RobotJoints dr = hi.template head<kRobotDof>() - r0;
    const bool held = dr.isZero(0.0);  // the robot stands still: one flange pose for every check point
    const Pose held_flange = held ? sys_->robot().forward(r0) : Pose::Identity();
    Eigen::Vector3d prev = lo.template tail<3>();
    double prev_arc = a0;
    Config q = lo;
    for (std::size_t k = klo + 1; k < khi; ++k) {
      const double lambda = (path_.arc[k] - a0) / ds;
      const Verdict at = held ? place_at(held_flange, k, q) : place(r0 + lambda * dr, k, q);
      if (!at.ok) return at;
      if (const Verdict v = scanner_step(prev, q.template tail<3>(), (path_.arc[k] - prev_arc) / speed); !v.ok)
        return v;
      sink(k, static_cast<const Config&>(q));
      prev = q.template tail<3>();
      prev_arc = path_.arc[k];
    }
    if (const Verdict v = scanner_step(prev, hi.template tail<3>(), (path_.arc[khi] - prev_arc) / speed); !v.ok)
      return v;
    sink(khi, hi);
    return Verdict::pass();
  }

  template <class U>
  Verdict scanner_step(const Eigen::Vector3d& from, const Eigen::MatrixBase<U>& to, double dt) const noexcept {
    for (int j = 0; j < 3; ++j)
      if (!(std::abs(to[j] - from[j]) <= vmax_[kRobotDof + j] * dt))
        return Verdict::fail(FailureKind::kJointSpeed, static_cast<std::size_t>(kRobotDof + j));
    return Verdict::pass();
  }

  const System* sys_;
  PathSamples path_;
  sampling::RedundancyLimits limits_;
  Filters filters_;
  std::array<double, kDof> vmax_{};
  Pose mount_inv_;
  Eigen::Matrix3d mount_r_;
  std::vector<Vec3> point_b_;             // check points in the robot base frame
  std::vector<Eigen::Matrix3d> kerf_rb_;  // kerf rotations in the robot base frame
  bool full_rotation_ = true;
  bool cone_ = false;
  double cos_cone_ = 1;
  std::array<double, 4> tan_{};  // tan of travel min, max, work min, max
};

}  // namespace laserseq::connectivity::detail
