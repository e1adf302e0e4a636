#pragma once
// Private: the motion model of the ladder — configurations at check points (robot joints given, scanner
// joints solved), the check of one edge between layers at every check point, and why checks fail.

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "laserseq/connectivity/detail/path.hpp"
#include "laserseq/core/detail/counts.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/detail/fast_math.hpp"
#include "laserseq/kinematics/detail/pose_math.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sampling/concepts.hpp"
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
    laserseq::detail::NamedCounts items;
    for (std::size_t j = 0; j < std::min(dof, kMaxJoints); ++j) {
      if (joint_speed[j] != 0) items.emplace_back("joint " + joint_name(j, robot_dof) + " speed", joint_speed[j]);
      if (limits[j] != 0) items.emplace_back("joint " + joint_name(j, robot_dof) + " outside its limits", limits[j]);
    }
    for (std::size_t s = 0; s < scanner.size(); ++s)
      if (scanner[s] != 0)
        items.emplace_back(std::string(kinematics::to_string(static_cast<kinematics::ScanStatus>(s))), scanner[s]);
    if (incidence != 0) items.emplace_back("incidence outside the limits", incidence);
    if (rotation != 0) items.emplace_back("Z_R outside its range", rotation);
    if (no_solution != 0) items.emplace_back("no IK solution within one step", no_solution);
    if (focus != 0) items.emplace_back("focus not on the contour", focus);
    std::size_t fi = 0;
    for (const auto& n : filter_names) {
      if (fi < kMaxFilters && filter[fi] != 0) items.emplace_back("rejected by '" + std::string(n) + "'", filter[fi]);
      ++fi;
    }
    const std::string s = laserseq::detail::most_frequent_first(std::move(items));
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
/// sampling::ignores_scanner_joints of every filter of a chain (of the checker itself when it is not a chain).
template <class Filters>
constexpr bool all_ignore_scanner_joints() noexcept {
  if constexpr (requires(const Filters& f) { f.filters(); }) {
    using Tuple = std::remove_cvref_t<decltype(std::declval<const Filters&>().filters())>;
    return []<class... Fs>(std::type_identity<std::tuple<Fs...>>) {
      return (sampling::ignores_scanner_joints<Fs>() && ...);
    }(std::type_identity<Tuple>{});
  } else {
    return sampling::ignores_scanner_joints<Filters>();
  }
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

/// Signed margins of a configuration at a check point (EdgeOracle::margins): each a fraction of its limit's
/// range, >= 0 within the limit.
struct Margins {
  std::array<double, 32> v{};  ///< the margins
  int count = 0;               ///< how many of v are set
};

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
  /// The configuration with the robot joints of `robot` whose focus is on check point k (scanner joints
  /// solved) in q, and whether it is valid there (joint limits, scanner range, incidence, Z_R, filters).
  virtual Verdict place_robot(const Config& robot, std::size_t k, Config& q) const = 0;
  /// The signed margins of the configuration with the robot joints of `robot` at check point k, each a
  /// fraction of its limit's range (>= 0 within it): the robot joints' position limits, the scanner joints'
  /// (solved without their limits), the incidence's and Z_R's — not the filters'. False when they cannot be
  /// told: a scanner without `solve_unlimited`, or the point behind the head. Continuous in the robot
  /// joints, for moving a configuration back within the limits.
  virtual bool margins(const Config& robot, std::size_t k, Margins& g) const = 0;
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
    points_.reserve(path_.size());
    for (const Pose& k : path_.kerf) {
      CheckPoint c;
      c.base = base_inv * k.translation();
      c.world = sys_->base() * c.base;  // what the filters are given as the spot (not k.translation())
      c.kerf_rb = base_inv.linear() * k.linear();
      points_.push_back(c);
    }
    // Intervals between consecutive check points where no scanner joint can exceed its speed limit,
    // whatever its values within its range (so that the quick edge check need not know them).
    const auto& sl = sys_->scanner().limits();
    tight_steps_.assign(path_.size(), 0);
    for (std::size_t k = 1; k < path_.size(); ++k) {
      bool free = true;
      const double dt = (path_.arc[k] - path_.arc[k - 1]) / path_.speed;  // as `ordered` computes it
      for (int j = 0; j < 3; ++j)
        free = free && (sl.upper[j] - sl.lower[j]) + kStepSlack <= vmax_[kRobotDof + j] * dt;
      tight_steps_[k] = tight_steps_[k - 1] + (free ? 0 : 1);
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
    Eigen::Vector3d u;
    if (const Verdict v = scan_at(flange, k, u); !v.ok) return v;
    q.template tail<3>() = u;
    return filter_at(flange, k, q);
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

  /// Scratch of `edge_ok`: the check points whose filters are still to be asked. One per thread.
  struct EdgeScratch {
    struct Point {
      Config q;          // the configuration at the check point (scanner joints once known)
      Pose flange;       // its flange pose, robot base frame
      Vec3 head;         // the check point in the head frame (what the scanner joints are solved for)
      std::size_t k;     // the check point
      bool solved;       // q's scanner joints are known
    };
    std::vector<Point> points;
  };

  /// The joint speed bounds of the pre-check of an edge between check points ka and kb: robot joint j may
  /// move by at most bound[j] (the same values `edge` compares with).
  [[nodiscard]] std::array<double, kRobotDof> step_bounds(std::size_t ka, std::size_t kb) const noexcept {
    const std::size_t klo = std::min(ka, kb), khi = std::max(ka, kb);
    const double ds = path_.arc[khi] - path_.arc[klo];
    std::array<double, kRobotDof> bound{};
    for (int j = 0; j < kRobotDof; ++j) bound[j] = vmax_[j] * (ds / path_.speed);
    return bound;
  }

  /// `edge(a, ka, b, kb).ok`, checked in a cheaper order: the scanner, the incidence and every joint speed at
  /// every check point first, then the filters (the expensive part) at every check point of an edge that
  /// passed the rest. Same answer, but no reason; `s` is scratch.
  bool edge_ok(const Config& a, std::size_t ka, const Config& b, std::size_t kb, EdgeScratch& s) const {
    if (ka > kb) return ordered_ok(b, kb, a, ka, s);
    return ordered_ok(a, ka, b, kb, s);
  }

  Verdict place_robot(const Config& robot, std::size_t k, Config& q) const override {
    const auto& jl = sys_->limits();
    for (int j = 0; j < kRobotDof; ++j)
      if (!(robot[j] >= jl.lower[j] && robot[j] <= jl.upper[j])) return Verdict::fail(FailureKind::kLimits, j);
    return place(robot.template head<kRobotDof>(), k, q);
  }

  bool margins(const Config& robot, std::size_t k, Margins& g) const override {
    g.count = 0;
    auto add = [&](double value, double lo, double hi) {
      const double range = hi - lo;
      g.v[static_cast<std::size_t>(g.count++)] = (value - lo) / range;
      g.v[static_cast<std::size_t>(g.count++)] = (hi - value) / range;
    };
    const auto& jl = sys_->limits();
    for (int j = 0; j < kRobotDof; ++j) add(robot[j], jl.lower[j], jl.upper[j]);
    if constexpr (requires(const Scanner& sc, const Vec3& p, Eigen::Vector3d& u) {
                    { sc.solve_unlimited(p, u) } -> std::convertible_to<bool>;
                  }) {
      const Pose flange = sys_->robot().forward(robot.template head<kRobotDof>());
      const Vec3 head = mount_inv_ * (flange.inverse(Eigen::Isometry) * points_[k].base);
      Eigen::Vector3d u;
      if (!sys_->scanner().solve_unlimited(head, u)) return false;
      const auto& sl = sys_->scanner().limits();
      for (int j = 0; j < 3; ++j) add(u[j], sl.lower[j], sl.upper[j]);
      Pose bw = Pose::Identity();
      bw.linear() = sys_->base().linear() * flange.linear() * sys_->scanner().beam(u).linear();
      const kinematics::Incidence a = kinematics::incidence_angles(path_.kerf[k], bw);
      const auto& inc = limits_.incidence;
      if (cone_) {
        const double total = std::acos(std::clamp(std::cos(a.travel) * std::cos(a.work), -1.0, 1.0));
        g.v[static_cast<std::size_t>(g.count++)] = (inc.cone - total) / inc.cone;
      } else {
        add(a.travel, inc.travel_min, inc.travel_max);
        add(a.work, inc.work_min, inc.work_max);
      }
      if (!full_rotation_) {  // Z_R taken into the range as admits_rotation takes it
        const double lo = limits_.rotation_min, hi = limits_.rotation_max;
        add(lo + std::remainder(a.rotation - lo - 0.5 * (hi - lo), 2 * std::numbers::pi) + 0.5 * (hi - lo), lo, hi);
      }
      return true;
    } else {
      (void)k;
      return false;
    }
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

  // The scanner joints (in u) for check point k and a flange pose (robot base frame), and the beam's
  // incidence (and Z_R) there.
  Verdict scan_at(const Pose& flange, std::size_t k, Eigen::Vector3d& u) const {
    namespace kd = kinematics::detail;
    const CheckPoint& p = points_[k];
    // The products are written out (kinematics/detail/pose_math.hpp) with the sums in the order of the
    // Eigen expressions they stand for, noted beside them.
    const Vec3 pf = kd::inverse_transform_eigen3(flange, p.base);  // fr.transpose() * (p.base - flange.translation())
    const auto s = sys_->scanner().solve(kd::transform_eigen3(mount_inv_, pf));  // mount_inv_ * pf
    if (!s.ok()) return Verdict::fail(FailureKind::kScanner, static_cast<std::size_t>(s.status));
    u = s.u;
    if (full_rotation_) {
      Vec3 d_flange;  // the beam direction in the flange frame (only the direction: no pose product needed)
      if constexpr (requires { sys_->scanner().head_beam_direction(s.u); }) {
        d_flange = kd::mul_eigen3(mount_r_, sys_->scanner().head_beam_direction(s.u));  // mount_r_ * d
      } else if constexpr (requires { sys_->scanner().head_beam(s.u); }) {
        d_flange = mount_r_ * sys_->scanner().head_beam(s.u).linear().col(2);
      } else {
        d_flange = sys_->scanner().beam(s.u).linear().col(2);
      }
      // p.kerf_rb.transpose() * (fr * d_flange), fr = flange.linear() as a Matrix3d
      if (!direction_ok(kd::mul_transposed_eigen3(p.kerf_rb, kd::rotate_eigen3(flange, d_flange))))
        return Verdict::fail(FailureKind::kIncidence);
    } else {
      const Eigen::Matrix3d fr = flange.linear();
      const Eigen::Matrix3d bw = sys_->base().linear() * fr * sys_->scanner().beam(s.u).linear();
      if (const Verdict v = check_beam(bw, k); !v.ok) return v;
    }
    return Verdict::pass();
  }

  // The filters on q at check point k, whose flange pose (robot base frame) is `flange`.
  Verdict filter_at(const Pose& flange, std::size_t k, const Config& q) const {
    if constexpr (filter_count<Filters>() > 0) {
      // The flange and the spot are known here: a filter that only needs them (the beam's line of sight)
      // skips its own forward kinematics.
      const sampling::KnownPoses known{kinematics::detail::compose(sys_->base(), flange), points_[k].world};
      const std::size_t bad = first_rejecting(filters_, q, known);
      if (bad < filter_count<Filters>()) return Verdict::fail(FailureKind::kFilter, bad);
    } else {
      (void)flange;
      (void)k;
      (void)q;
    }
    return Verdict::pass();
  }

  // Slack of the free-step test (rad or m): covers end configurations a rounding outside the scanner range.
  static constexpr double kStepSlack = 1e-9;
  // The scanner has `quick_solve` (TwoMirrorScanner).
  using Scanner = std::remove_cvref_t<decltype(std::declval<const System&>().scanner())>;
  static constexpr bool kQuickScanner = requires(const Scanner& sc, const Vec3& p) {
    sc.quick_solve(p).direction;
    Scanner::kQuickDirectionError;
  };

  // direction_ok(d*) for a d* known only to lie within `err` (each coordinate) of d, or of d scaled (the
  // test does not depend on |d|, err scaled alike): 1 when it holds for certain, 0 when it fails for
  // certain, 2 when d is too close to a limit to tell. Every condition of direction_ok is tested with a
  // margin of 100 times what `err` can move it by.
  [[nodiscard]] [[gnu::always_inline]] int direction_within(const Vec3& d, double err) const noexcept {
    const double m = 100.0 * err;
    const double mz = -d.z();
    if (cone_) {
      const double g = mz - cos_cone_ * d.norm(), t = 2.0 * m * (1.0 + cos_cone_);
      return g > t ? 1 : (g < -t ? 0 : 2);
    }
    const double h = std::sqrt(d.x() * d.x() + d.z() * d.z());
    const double g[5] = {mz, -d.x() - tan_[0] * mz, tan_[1] * mz + d.x(), d.y() - tan_[2] * h, tan_[3] * h - d.y()};
    const double t[5] = {m, m * (1.0 + std::abs(tan_[0])), m * (1.0 + std::abs(tan_[1])),
                         2.0 * m * (1.0 + std::abs(tan_[2])), 2.0 * m * (1.0 + std::abs(tan_[3]))};
    bool fail = false, sure = true;
    for (int i = 0; i < 5; ++i) {
      fail = fail | (g[i] < -t[i]);
      sure = sure & (g[i] > t[i]);
    }
    return fail ? 0 : (sure ? 1 : 2);
  }

  // True when every scanner step of the edge lo (klo) → hi (khi) is within its speed limit whatever the
  // scanner joints in between, as long as they are within their range (as `solve` returns them).
  [[nodiscard]] bool steps_free(const Config& lo, std::size_t klo, const Config& hi, std::size_t khi) const noexcept {
    if (tight_steps_[khi] != tight_steps_[klo]) return false;
    const auto& sl = sys_->scanner().limits();
    constexpr double kEnd = 0.25 * kStepSlack;
    for (int j = 0; j < 3; ++j) {
      const double a = lo[kRobotDof + j], b = hi[kRobotDof + j];
      if (!(a >= sl.lower[j] - kEnd && a <= sl.upper[j] + kEnd && b >= sl.lower[j] - kEnd && b <= sl.upper[j] + kEnd))
        return false;
    }
    return true;
  }

  // The quick look at check point k for a flange pose (robot base frame): the check point in the head frame,
  // and 0 when the edge fails there for certain, 1 when the scanner range and the incidence pass for
  // certain, 2 when only solving the scanner joints can tell (or the scanner has no quick_solve). No
  // branch: a caller's two looks overlap.
  struct Look {
    Vec3 head;
    int verdict;
  };
  [[nodiscard]] [[gnu::always_inline]] Look look(std::size_t k, const Pose& flange) const noexcept {
    namespace kd = kinematics::detail;
    Look l;
    l.head = kd::transform_eigen3(mount_inv_, kd::inverse_transform_eigen3(flange, points_[k].base));
    if constexpr (kQuickScanner) {
      const auto qs = sys_->scanner().quick_solve(l.head);
      using Kind = typename std::remove_cvref_t<decltype(qs)>::Kind;
      const Vec3 d = kd::mul_transposed_eigen3(points_[k].kerf_rb,
                                               kd::rotate_eigen3(flange, kd::mul_eigen3(mount_r_, qs.direction)));
      // The direction is within kQuickDirectionError · scale of the solved one per coordinate; the three
      // rotations can move that into one coordinate (×√3): 2× covers it.
      const int v = direction_within(d, 2.0 * Scanner::kQuickDirectionError * qs.scale);
      l.verdict = qs.kind == Kind::kOut ? 0 : (qs.kind == Kind::kUnsure ? 2 : v);
    } else {
      l.verdict = 2;
    }
    return l;
  }

#if defined(__GNUC__) && !defined(LASERSEQ_NO_VECTOR_EXTENSIONS)
  // The scanner has quick_solve2 too (lanes).
  static constexpr bool kQuickScanner2 =
      kQuickScanner && requires(const Scanner& sc, kinematics::detail::Double2 v) { sc.quick_solve2(v, v, v).kind; };

  // `look` of check points k (flange pose fa) and k + 1 (fb) at once, lane by lane: the same head points
  // (the same operations on each lane) and the same verdicts.
  [[gnu::always_inline]] void look2(std::size_t k, const Pose& fa, const Pose& fb, Look& la, Look& lb) const noexcept {
    using V = kinematics::detail::Double2;
    const auto& A = fa.matrix();
    const auto& B = fb.matrix();
    const auto f = [&](int i, int j) { return V{A(i, j), B(i, j)}; };
    const CheckPoint& c0 = points_[k];
    const CheckPoint& c1 = points_[k + 1];
    // kd::inverse_transform_eigen3(flange, base), then kd::transform_eigen3(mount_inv_, ·), lane by lane.
    const V x = V{c0.base[0], c1.base[0]} - f(0, 3), y = V{c0.base[1], c1.base[1]} - f(1, 3),
            z = V{c0.base[2], c1.base[2]} - f(2, 3);
    V pf[3], h[3];
    for (int i = 0; i < 3; ++i) pf[i] = f(0, i) * x + f(1, i) * y + f(2, i) * z;
    const auto& M = mount_inv_.matrix();
    for (int i = 0; i < 3; ++i) h[i] = M(i, 3) + (M(i, 0) * pf[0] + M(i, 1) * pf[1] + M(i, 2) * pf[2]);
    const auto qs = sys_->scanner().quick_solve2(h[0], h[1], h[2]);
    // The direction into the kerf frame (kerf_rb^T · flange · mount · D), as in `look`.
    const auto& R = mount_r_;
    const V d[3] = {qs.dx, qs.dy, qs.dz};
    V df[3], db[3], dk[3];
    for (int i = 0; i < 3; ++i) df[i] = R(i, 0) * d[0] + R(i, 1) * d[1] + R(i, 2) * d[2];
    for (int i = 0; i < 3; ++i) db[i] = f(i, 0) * df[0] + f(i, 1) * df[1] + f(i, 2) * df[2];
    const auto& K0 = c0.kerf_rb;
    const auto& K1 = c1.kerf_rb;
    for (int i = 0; i < 3; ++i)
      dk[i] = V{K0(0, i), K1(0, i)} * db[0] + V{K0(1, i), K1(1, i)} * db[1] + V{K0(2, i), K1(2, i)} * db[2];
    // direction_within, lane by lane.
    const V m = (100.0 * 2.0 * Scanner::kQuickDirectionError) * qs.scale;
    const V mz = -dk[2];
    int v[2];
    if (cone_) {
      const V g = mz - cos_cone_ * kinematics::detail::sqrt_lanes(dk[0] * dk[0] + dk[1] * dk[1] + dk[2] * dk[2]);
      const V t = (2.0 * (1.0 + cos_cone_)) * m;
      for (int i = 0; i < 2; ++i) v[i] = g[i] > t[i] ? 1 : (g[i] < -t[i] ? 0 : 2);
    } else {
      const V hh = kinematics::detail::sqrt_lanes(dk[0] * dk[0] + dk[2] * dk[2]);
      const V g[5] = {mz, -dk[0] - tan_[0] * mz, tan_[1] * mz + dk[0], dk[1] - tan_[2] * hh, tan_[3] * hh - dk[1]};
      const double w[5] = {1.0, 1.0 + std::abs(tan_[0]), 1.0 + std::abs(tan_[1]), 2.0 * (1.0 + std::abs(tan_[2])),
                           2.0 * (1.0 + std::abs(tan_[3]))};
      for (int i = 0; i < 2; ++i) {
        bool fail = false, sure = true;
        for (int c = 0; c < 5; ++c) {
          const double t = w[c] * m[i];
          fail = fail | (g[c][i] < -t);
          sure = sure & (g[c][i] > t);
        }
        v[i] = fail ? 0 : (sure ? 1 : 2);
      }
    }
    using Kind = typename Scanner::QuickSolution::Kind;
    Look* out[2] = {&la, &lb};
    for (int i = 0; i < 2; ++i) {
      out[i]->head = Vec3(h[0][i], h[1][i], h[2][i]);
      out[i]->verdict = qs.kind[i] == Kind::kOut ? 0 : (qs.kind[i] == Kind::kUnsure ? 2 : v[i]);
    }
  }
#else
  static constexpr bool kQuickScanner2 = false;
  void look2(std::size_t, const Pose&, const Pose&, Look&, Look&) const noexcept {}
#endif

  // `ordered` without a sink or a reason, the filters last (see edge_ok). With a scanner that has
  // `quick_solve` (and Z_R unrestricted), the scanner joints between the ends are not computed at all when
  // no speed limit can be at stake (steps_free): the scanner range and the incidence are told from the check
  // point in the head frame, and only a point too close to a limit to tell, or one whose filters are to be
  // asked, has its scanner joints solved (atan2). The same verdicts as `ordered` either way.
  bool ordered_ok(const Config& lo, std::size_t klo, const Config& hi, std::size_t khi, EdgeScratch& s) const {
    constexpr bool kFilters = filter_count<Filters>() > 0;
    const double a0 = path_.arc[klo];
    const double ds = path_.arc[khi] - a0;
    const double speed = path_.speed;
    for (int j = 0; j < kRobotDof; ++j)
      if (!(std::abs(hi[j] - lo[j]) <= vmax_[j] * (ds / speed))) return false;
    const RobotJoints r0 = lo.template head<kRobotDof>();
    const RobotJoints dr = hi.template head<kRobotDof>() - r0;
    const bool held = dr.isZero(0.0);
    const Pose held_flange = held ? sys_->robot().forward(r0) : Pose::Identity();
    Eigen::Vector3d prev = lo.template tail<3>();
    double prev_arc = a0;
    if constexpr (kFilters) s.points.clear();
    bool quick = false;
    if constexpr (kQuickScanner) quick = full_rotation_ && steps_free(lo, klo, hi, khi);
    Config q = lo;
    // The rest of the checks at check point k, q's robot joints set, after `look` (quick) or alone: false
    // when one fails.
    const auto finish = [&](std::size_t k, const Pose& flange, const Look& l) {
      if (l.verdict == 0) return false;
      const bool solved = !quick || l.verdict == 2;  // unsure: solved, as `ordered` would
      if (solved) {
        Eigen::Vector3d u;
        if (!scan_at(flange, k, u).ok) return false;
        if (!quick && !scanner_step(prev, u, (path_.arc[k] - prev_arc) / speed).ok) return false;
        q.template tail<3>() = u;
        prev = u;
        prev_arc = path_.arc[k];
      }
      if constexpr (kFilters) s.points.push_back({q, flange, l.head, k, solved});
      return true;
    };
    const Look none{Vec3::Zero(), 2};
    const auto at = [&](std::size_t k, const Pose& flange) {
      return finish(k, flange, quick ? look(k, flange) : none);
    };
    std::size_t k = klo + 1;
    if constexpr (requires(RobotJoints r, Pose f) { sys_->robot().forward2(r, r, f, f); }) {
      // Two check points per pass, their flange poses computed together (the same bits as one by one) and,
      // when quick, their looks too.
      if (!held) {
        RobotJoints ra, rb;
        Pose fa, fb;
        for (; k + 1 < khi; k += 2) {
          ra = r0 + ((path_.arc[k] - a0) / ds) * dr;
          rb = r0 + ((path_.arc[k + 1] - a0) / ds) * dr;
          sys_->robot().forward2(ra, rb, fa, fb);
          Look la = none, lb = none;
          if (quick) {  // both before either's branches: they overlap
            if constexpr (kQuickScanner2) {
              look2(k, fa, fb, la, lb);
            } else {
              la = look(k, fa);
              lb = look(k + 1, fb);
            }
          }
          q.template head<kRobotDof>() = ra;
          if (!finish(k, fa, la)) return false;
          q.template head<kRobotDof>() = rb;
          if (!finish(k + 1, fb, lb)) return false;
        }
      }
    }
    for (; k < khi; ++k) {
      const double lambda = (path_.arc[k] - a0) / ds;
      if (!held) q.template head<kRobotDof>() = r0 + lambda * dr;
      if (!at(k, held ? held_flange : sys_->robot().forward(q.template head<kRobotDof>()))) return false;
    }
    if (!quick && !scanner_step(prev, hi.template tail<3>(), (path_.arc[khi] - prev_arc) / speed).ok) return false;
    if constexpr (kFilters) {
      for (auto& p : s.points) {
        if (!p.solved) {
          if constexpr (all_ignore_scanner_joints<Filters>() &&
                        requires(const Scanner& sc) { sc.quick_joints(p.head); }) {
            p.q.template tail<3>() = sys_->scanner().quick_joints(p.head);  // within a few ulp: not read
          } else {  // the scanner joints the filters are given: solve's, to the bit
            const auto sol = sys_->scanner().solve(p.head);
            assert(sol.ok());             // quick_solve told it succeeds
            if (!sol.ok()) return false;  // (cannot happen)
            p.q.template tail<3>() = sol.u;
          }
        }
        if (!filter_at(p.flange, p.k, p.q).ok) return false;
      }
    } else {
      (void)s;
    }
    return true;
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
  // What a check at one check point reads.
  struct CheckPoint {
    Vec3 base;                // the point in the robot base frame
    Vec3 world;               // base · `base`: the spot in the world frame as the filters are given it
    Eigen::Matrix3d kerf_rb;  // the kerf rotation in the robot base frame
  };
  std::vector<CheckPoint> points_;  // one per check point
  std::vector<std::uint32_t> tight_steps_;  // intervals up to check point k that are not free (see constructor)
  bool full_rotation_ = true;
  bool cone_ = false;
  double cos_cone_ = 1;
  std::array<double, 4> tan_{};  // tan of travel min, max, work min, max
};

}  // namespace laserseq::connectivity::detail
