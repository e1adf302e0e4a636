#pragma once
// Test oracles of the connectivity module, written independently of its implementation: the reference
// workpiece, entry/exit sampling, a trajectory checker and a brute-force reachability reference.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <laserseq/connectivity.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <limits>
#include <string>
#include <vector>

namespace ladder_oracle {

namespace lc = laserseq::connectivity;
namespace lg = laserseq::geometry;
namespace ls = laserseq::sampling;
namespace lio = laserseq::io;
using laserseq::Pose;
using laserseq::Vec3;
using Sys = lio::CellSystem;
using Config = Sys::Config;

/// The reference workpiece (examples/plateaus38) in the world frame, contours resampled at 1 mm.
struct Reference {
  lio::CellDescription cell = lio::read_cell(LASERSEQ_SOURCE_DIR "/examples/plateaus38/cell.json");
  Sys sys = lio::make_system(cell);
  /// The contours as given (not resampled).
  std::vector<lg::Contour> raw =
      lio::contours_in_world(cell, lio::read_contours(LASERSEQ_SOURCE_DIR "/examples/plateaus38/contours.json"));
  /// The contours resampled at 1 mm.
  std::vector<lg::Contour> contours = resample(raw);
  /// The raw contour with this id.
  [[nodiscard]] const lg::Contour& raw_contour(const std::string& id) const {
    for (const auto& c : raw)
      if (c.id() == id) return c;
    throw laserseq::Error("no contour " + id);
  }
  /// The resampled contour with this id.
  [[nodiscard]] const lg::Contour& contour(const std::string& id) const {
    for (const auto& c : contours)
      if (c.id() == id) return c;
    throw laserseq::Error("no contour " + id);
  }

 private:
  static std::vector<lg::Contour> resample(std::vector<lg::Contour> cs) {
    for (auto& c : cs) c = c.resampled(0.001);
    return cs;
  }
};

inline const Reference& reference() {
  static const Reference r;
  return r;
}

/// n valid configurations at the kerf frame (all IK solutions of each draw, as the sampler gives them).
inline std::vector<Config> sample_at(const Sys& sys, const lg::Contour& c, const Pose& kerf, std::size_t n,
                                     std::uint64_t seed) {
  const ls::ConfigurationSampler cs(sys, ls::RedundancyLimits::from(c.process(), sys.scanner().limits()));
  ls::SamplingWorkspace<Sys> ws;
  ls::UniformSampler policy(seed);
  std::vector<Config> out;
  cs.collect(kerf, n, 1000000, policy, ws, out);
  return out;
}
/// Entry configurations at σ = 0.
inline std::vector<Config> entries_of(const Sys& sys, const lg::Contour& c, std::size_t n, std::uint64_t seed) {
  return sample_at(sys, c, c.frame(0), n, seed);
}
/// Exit configurations at σ = 1 (a closed contour's start point again).
inline std::vector<Config> exits_of(const Sys& sys, const lg::Contour& c, std::size_t n, std::uint64_t seed) {
  return sample_at(sys, c, c.closed() ? c.frame(0) : c.frame(c.size() - 1), n, seed);
}

/// The kerf frame at σ (Contour::frame_at: a point's own frame, between points a rotation with the
/// segment's direction made perpendicular to the interpolated normal).
inline Pose kerf_at(const lg::Contour& c, double sigma) { return c.frame_at(sigma); }

/// The independent trajectory checker: the trajectory runs from `entry` (t = 0, σ = 0) to `exit` (σ = 1)
/// with samples at most `resolution` apart along the contour; at each sample (σ recomputed from t and the
/// process speed) the focus is on the contour (<= 0.01 mm), the beam within the incidence limits and Z_R
/// range, every joint within its limits, and between samples every joint within its speed limit.
inline void expect_valid_trajectory(const Sys& sys, const lg::Contour& c, const lc::Trajectory<Config>& traj,
                                    const Config& entry, const Config& exit, double resolution = 0.001) {
  const double speed = c.process().speed, length = c.length();
  const auto limits = ls::RedundancyLimits::from(c.process(), sys.scanner().limits());
  ASSERT_GE(traj.size(), 2u);
  ASSERT_EQ(traj.q.size(), traj.size());
  EXPECT_EQ(traj.t.front(), 0.0);
  EXPECT_NEAR(traj.t.back(), length / speed, 1e-9);
  EXPECT_TRUE(traj.q.front() == entry) << "the first configuration is not the entry";
  EXPECT_TRUE(traj.q.back() == exit) << "the last configuration is not the exit";
  const auto& jl = sys.limits();
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const double sigma = std::min(1.0, traj.t[k] * speed / length);
    const Config& q = traj.q[k];
    ASSERT_TRUE(jl.contains(q, 1e-12)) << "sample " << k << ": joint limits";
    const Pose spot = sys.forward(q);
    ASSERT_LE((spot.translation() - c.point_at(sigma)).norm(), 1e-5) << "sample " << k << " (σ " << sigma << ")";
    const auto a = sys.incidence(q, kerf_at(c, sigma));
    ASSERT_TRUE(limits.admits_incidence(a.travel, a.work, 1e-9))
        << "sample " << k << ": incidence " << a.travel << ", " << a.work;
    ASSERT_TRUE(limits.admits_rotation(a.rotation, 1e-9)) << "sample " << k << ": Z_R " << a.rotation;
    if (k == 0) continue;
    const double dt = traj.t[k] - traj.t[k - 1];
    ASSERT_GT(dt, 0.0) << "sample " << k << ": time does not increase";
    ASSERT_LE(dt * speed, resolution + 1e-9) << "sample " << k << ": samples further apart than the resolution";
    for (int j = 0; j < Sys::kDof; ++j)
      ASSERT_LE(std::abs(q[j] - traj.q[k - 1][j]), jl.max_velocity[j] * dt * (1 + 1e-6) + 1e-12)
          << "sample " << k << ": joint " << j << " too fast";
  }
}

/// A sound necessary condition: a pair is impossible when some robot joint would have to move further than
/// its speed allows in the processing time.
inline bool proven_impossible(const Sys& sys, const lg::Contour& c, const Config& e, const Config& x) {
  const double time = c.length() / c.process().speed;
  for (int j = 0; j < Sys::kRobotDof; ++j)
    if (std::abs(e[j] - x[j]) > sys.limits().max_velocity[j] * time * (1 + 1e-6)) return true;
  return false;
}

/// Brute force, independent of the builder: a motion with the robot joints linear from a (at arc length
/// s0) to b (s1) and the scanner solved at every contour point between them and at points at most 1 mm
/// apart, checked like the trajectory checker (focus, scanner range, incidence, Z_R, speeds).
inline bool straight_motion_ok(const Sys& sys, const lg::Contour& c, const Config& a, double s0, const Config& b,
                               double s1, double resolution = 0.001) {
  const double speed = c.process().speed, length = c.length();
  const auto limits = ls::RedundancyLimits::from(c.process(), sys.scanner().limits());
  const auto& jl = sys.limits();
  for (int j = 0; j < Sys::kRobotDof; ++j)
    if (std::abs(b[j] - a[j]) > jl.max_velocity[j] * (s1 - s0) / speed) return false;
  std::vector<double> at;
  const auto n = static_cast<int>(std::ceil((s1 - s0) / resolution - 1e-9));
  for (int i = 1; i < n; ++i) at.push_back(s0 + (s1 - s0) * i / n);
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.arc_length(i) > s0 + 1e-9 && c.arc_length(i) < s1 - 1e-9) at.push_back(c.arc_length(i));
  std::sort(at.begin(), at.end());
  at.push_back(s1);
  Config prev = a;
  double prev_s = s0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double s = at[i];
    Config q = b;
    if (i + 1 < at.size()) {
      const double lambda = (s - s0) / (s1 - s0);
      q.head<6>() = a.head<6>() + lambda * (b.head<6>() - a.head<6>());
      const Pose flange = sys.base() * sys.robot().forward(Eigen::Matrix<double, 6, 1>(q.head<6>()));
      const Vec3 p_head = (flange * sys.scanner().mount()).inverse() * c.point_at(s / length);
      const auto sol = sys.scanner().solve(p_head);
      if (!sol.ok()) return false;
      q.tail<3>() = sol.u;
      const auto inc = sys.incidence(q, kerf_at(c, s / length));
      if (!limits.admits_incidence(inc.travel, inc.work) || !limits.admits_rotation(inc.rotation)) return false;
    }
    for (int j = 6; j < 9; ++j)
      if (std::abs(q[j] - prev[j]) > jl.max_velocity[j] * (s - prev_s) / speed * (1 + 1e-9)) return false;
    prev = q;
    prev_s = s;
  }
  return true;
}

/// The brute-force reference of a short contour: (e, x) is reachable when the straight motion e → x is
/// valid, or e → n → x through one of `middles` (configurations valid at arc length `s_mid`).
inline std::vector<char> brute_force(const Sys& sys, const lg::Contour& c, const std::vector<Config>& entries,
                                     const std::vector<Config>& exits, const std::vector<Config>& middles,
                                     double s_mid) {
  const double len = c.length();
  std::vector<char> r(entries.size() * exits.size(), 0);
  std::vector<char> from_e(entries.size() * middles.size()), to_x(middles.size() * exits.size());
  for (std::size_t e = 0; e < entries.size(); ++e)
    for (std::size_t n = 0; n < middles.size(); ++n)
      from_e[e * middles.size() + n] = straight_motion_ok(sys, c, entries[e], 0.0, middles[n], s_mid) ? 1 : 0;
  for (std::size_t n = 0; n < middles.size(); ++n)
    for (std::size_t x = 0; x < exits.size(); ++x)
      to_x[n * exits.size() + x] = straight_motion_ok(sys, c, middles[n], s_mid, exits[x], len) ? 1 : 0;
  for (std::size_t e = 0; e < entries.size(); ++e) {
    for (std::size_t x = 0; x < exits.size(); ++x) {
      char ok = straight_motion_ok(sys, c, entries[e], 0.0, exits[x], len) ? 1 : 0;
      for (std::size_t n = 0; n < middles.size() && !ok; ++n)
        ok = from_e[e * middles.size() + n] && to_x[n * exits.size() + x];
      r[e * exits.size() + x] = ok;
    }
  }
  return r;
}

}  // namespace ladder_oracle
