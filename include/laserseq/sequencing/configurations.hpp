#pragma once
/// @file
/// Step 2 of the pipeline: K configurations at every entry and exit point — at end A and end B of every
/// processed contour (a closed contour's B set is its exit set, at its entry point again) — drawn with a
/// seeded sampling policy, solved by the robot's IK, kept when every validity filter accepts them.
///
/// Example (one step on its own, e.g. to look at the configurations a custom sampler gives):
/// @code
/// namespace sq = laserseq::sequencing;
/// const auto entry = sq::choose_entry_points(contours, 100, 0.5, {});
/// const auto processed = sq::process_contours(contours, entry, 0.001);
/// const auto sets = sq::sample_configurations<laserseq::sampling::HaltonSampler>(
///     system, laserseq::sampling::FilterChain<>(), contours, processed, laserseq::sequencing::PlanOptions{},
///     sq::middle_posture(system));
/// @endcode

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "laserseq/core/detail/counts.hpp"
#include "laserseq/core/detail/parallel.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/sampling/configuration_sampler.hpp"
#include "laserseq/sampling/redundancy.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/detail/focus.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/options.hpp"

namespace laserseq::sequencing {

/// What step 2 found: per contour the configurations at end A and end B, with the sampler's counts.
template <class Config>
struct ConfigurationSets {
  std::vector<std::vector<Config>> a;           ///< per contour: at end A (closed: the entry set)
  std::vector<std::vector<Config>> b;           ///< per contour: at end B (closed: the exit set, at end A again)
  std::vector<sampling::SamplingStats> stats;   ///< per point: [2c] end A, [2c + 1] end B of contour c
  sampling::SamplingStats total;                ///< every point
  /// Per contour: why it has no configuration at one of its ends (the sampler's counts), empty otherwise.
  std::vector<std::string> reasons;
  /// Per contour: both ends sampled to the end (false where the run was stopped before).
  std::vector<char> finished;
  Interruption interrupted = Interruption::kNone;  ///< what stopped the step early, if anything
};

/// The seed of a sampled point: (run seed, contour, end) — the same whatever the thread count.
[[nodiscard]] inline std::uint64_t point_seed(std::uint64_t seed, std::size_t contour, int end) noexcept {
  return Rng::split(Rng::split(seed, 2), 2 * contour + static_cast<std::size_t>(end));
}

/// The middle of the system's joint ranges (the default reference posture of Postures::kNearest).
template <class System>
[[nodiscard]] typename System::Config middle_posture(const System& system) {
  const auto& l = system.limits();
  return 0.5 * (l.lower + l.upper);
}

namespace detail {

// How far q is from the reference posture: max over the robot joints of |q_j − ref_j| / v_j, s.
template <class System>
double posture_distance(const System& system, const typename System::Config& q,
                        const typename System::Config& reference) noexcept {
  const auto& v = system.limits().max_velocity;
  double d = 0;
  for (int j = 0; j < System::kRobotDof; ++j) d = std::max(d, std::abs(q[j] - reference[j]) / v[j]);
  return d;
}

// True when q is within the incidence limits `l` at `kerf` (what makes an open contour's end
// configurations serve both directions).
template <class System>
bool admits_at(const System& system, const typename System::Config& q, const Pose& kerf,
               const sampling::RedundancyLimits& l) {
  const kinematics::Incidence a = system.incidence(q, kerf);
  return l.admits_incidence(a.travel, a.work, 1e-9) && l.admits_rotation(a.rotation, 1e-9);
}

inline std::string no_configuration(const sampling::SamplingStats& st, const char* where) {
  std::ostringstream o;
  o << "no valid configuration at " << where << " in " << st.draws << " draws (no IK: " << st.no_ik
    << ", outside limits: " << st.outside_limits;
  for (std::size_t i = 0; i < st.filter_count; ++i) o << ", " << st.filter_names[i] << ": " << st.rejected[i];
  o << ")";
  return o.str();
}

// Draws at most this many samples between two looks at the stop condition.
inline constexpr std::uint64_t kDrawsPerCheck = 4096;

// The configuration with the robot joints of `q` and the focus on `kerf`'s origin (world frame), the scanner
// solved; true when it is valid there: joint limits, the incidence limits at `kerf` (and at `also`, when
// given: an open contour's end serves both directions) and the filters.
template <class System, class Filters>
bool hold_robot_at(const System& system, const Filters& filters, const typename System::Config& q, const Pose& kerf,
                   const Pose* also, const sampling::RedundancyLimits& limits, typename System::Config& out) {
  out = q;
  if (!focus_on(system, out, kerf.translation())) return false;
  const auto& jl = system.limits();
  for (int j = 0; j < System::kDof; ++j)
    if (!(out[j] >= jl.lower[j] && out[j] <= jl.upper[j])) return false;
  if ((system.forward(out).translation() - kerf.translation()).norm() > 1e-9) return false;
  if (!admits_at(system, out, kerf, limits) || (also && !admits_at(system, out, *also, limits))) return false;
  return filters(out);
}

}  // namespace detail

/// Makes the two ends of a contour share robot poses (PlanOptions::shared_poses): with h = ⌊min(|a|, |b|) / 2⌋,
/// the last h configurations of each end are replaced by the other end's first h with the robot joints kept
/// and the scanner solved for this end (kept only where that is valid: joint limits, incidence, the filters;
/// else the sampled configuration stays). So every pair of one end's first h and its twin needs no robot
/// motion between entry and exit. A closed contour's ends are one point (the same kerf frame): its twins are
/// the configurations themselves. `a_kerf` / `b_kerf`: the kerf frames at end A and end B (world frame) as
/// the sets were sampled, and for an open contour the other direction's frames there (`a_other`,
/// `b_other`), which its end configurations must admit too. Returns how many twins replaced a sample.
template <PlanningSystem System, class Filters>
std::size_t share_robot_poses(const System& system, const Filters& filters, const sampling::RedundancyLimits& limits,
                              const Pose& a_kerf, const Pose* a_other, const Pose& b_kerf, const Pose* b_other,
                              std::vector<typename System::Config>& a, std::vector<typename System::Config>& b) {
  using Config = typename System::Config;
  const std::size_t h = std::min(a.size(), b.size()) / 2;
  if (h == 0) return 0;
  const std::vector<Config> a0 = a, b0 = b;
  std::size_t replaced = 0;
  Config q;
  for (std::size_t i = 0; i < h; ++i) {
    if (detail::hold_robot_at(system, filters, b0[i], a_kerf, a_other, limits, q)) {
      a[a0.size() - h + i] = q;
      ++replaced;
    }
    if (detail::hold_robot_at(system, filters, a0[i], b_kerf, b_other, limits, q)) {
      b[b0.size() - h + i] = q;
      ++replaced;
    }
  }
  return replaced;
}

/// Why the filters reject what could otherwise be processed at `kerf` (world frame): draws with `Policy`
/// (seeded with `seed`) up to `draws` configurations that are valid but for the filters (IK, joint limits,
/// incidence), asks the filters of each, and counts their explanations (sampling::explain_rejection),
/// most frequent first: "collision of a3 and wall S ×31, beam blocked by clamp ×9 (of 40 configurations
/// valid but for the checks)". Empty when no draw is valid even without the filters, or every one passes
/// them. Cold path: the diagnosis of an unreachable contour.
template <PlanSampler Policy, PlanningSystem System, class Filters>
std::string explain_filters_at(const System& system, const Filters& filters, const Pose& kerf,
                               const sampling::RedundancyLimits& limits, std::uint64_t seed,
                               std::uint64_t draws = 4000, std::size_t configurations = 60) {
  using Config = typename System::Config;
  const sampling::ConfigurationSampler<System> cs(system, limits);
  Policy policy(seed);
  sampling::SamplingWorkspace<System> ws;
  std::vector<Config> found;
  (void)cs.collect(kerf, configurations, draws, policy, ws, found);
  laserseq::detail::NamedCounts counts;
  for (const Config& q : found) {
    std::string why;
    if constexpr (requires { filters.explain(q); }) {
      why = filters.explain(q);
    } else {
      if (filters(q)) continue;
      why = "rejected by the filters";
    }
    if (!why.empty()) laserseq::detail::count_one(counts, why);
  }
  if (counts.empty()) return {};
  return laserseq::detail::most_frequent_first(std::move(counts), 3) + " (of " + std::to_string(found.size()) +
         " configurations valid but for the checks)";
}

/// Samples the configurations of every contour (see the file comment): `options.samples_per_point` per
/// point within `options.max_draws_per_point` draws, with the `Policy` seeded per point
/// (`point_seed(options.seed, contour, end)`), the IK solutions filtered by `filters` and chosen by
/// `options.postures` (nearest to `reference`, or all). At an open contour's ends only configurations valid
/// for both directions are kept. On `options.threads` workers, the same result for any count. `stop` is
/// asked between points and every few thousand draws; `progress(done, total)` runs on the calling thread.
/// `only` (empty: every contour) restricts the sampling to the contours whose entry is non-zero (the others
/// are left empty and not finished; a sampled contour's seeds do not depend on which others are sampled).
template <PlanSampler Policy, PlanningSystem System, class Filters>
ConfigurationSets<typename System::Config> sample_configurations(
    const System& system, const Filters& filters, std::span<const geometry::Contour> input,
    const ProcessedContours& processed, const PlanOptions& options, const typename System::Config& reference,
    const StopCondition& stop = {}, const std::function<void(std::size_t, std::size_t)>& progress = {},
    std::span<const char> only = {}) {
  using Config = typename System::Config;
  const std::size_t m = input.size();
  ConfigurationSets<Config> out;
  out.a.assign(m, {});
  out.b.assign(m, {});
  out.stats.assign(2 * m, {});
  out.reasons.assign(m, {});
  out.finished.assign(m, 0);
  std::vector<char> point_done(2 * m, 0);
  std::vector<std::uint64_t> reverse_refused(2 * m, 0);
  const unsigned workers = laserseq::detail::worker_count(options.threads, 2 * m);
  std::vector<sampling::SamplingWorkspace<System>> ws(workers);
  std::size_t done = 0;
  if (progress) progress(0, 2 * m);
  const laserseq::detail::ParallelRun run = laserseq::detail::parallel_for(
      2 * m, workers, stop,
      [&](std::size_t job, unsigned w) {
        const std::size_t c = job / 2;
        const int end = static_cast<int>(job % 2);
        if (!only.empty() && (c >= only.size() || only[c] == 0)) return;  // not asked for: not finished
        const geometry::Contour& k = end == 0 || input[c].closed() ? processed.forward[c] : processed.backward[c];
        const Pose kerf = k.frame(0);
        const sampling::RedundancyLimits limits = sampling::RedundancyLimits::from(k.process(), system.scanner().limits());
        const sampling::ConfigurationSampler<System, Filters> cs(system, limits, filters);
        Policy policy(point_seed(options.seed, c, end));
        std::vector<Config>& found = end == 0 ? out.a[c] : out.b[c];
        found.reserve(options.samples_per_point);
        // The configurations at an open contour's end serve as entries of one direction and exits of the
        // other: they must be valid for both kerf frames. A closed contour's start point is its entry and its
        // exit: its configurations must be valid for the frames just after and just before it too (at a
        // corner they are not the point's own).
        const bool open = !input[c].closed();
        const geometry::Contour& other = end == 0 ? processed.backward[c] : processed.forward[c];
        const Pose kerf_other = open ? other.frame(other.size() - 1) : k.side_frame(0, true);
        const Pose kerf_before = k.side_frame(0, false);  // closed: the path arriving at the entry point
        std::uint64_t& refused = reverse_refused[job];  // valid here, but not in the other direction
        auto usable = [&](const Config& q) {
          const bool ok = detail::admits_at(system, q, kerf_other, limits) &&
                          (open || detail::admits_at(system, q, kerf_before, limits));
          if (!ok) ++refused;
          return ok;
        };
        sampling::SamplingStats& st = out.stats[job];
        st = cs.empty_stats();
        // Nothing the budget could change: one reason for every draw, or every valid configuration refused
        // by the other direction (a range that does not hold under reversal, such as a fixed Z_R).
        auto hopeless = [&] {
          return found.empty() && (st.hopeless() || (st.draws >= sampling::SamplingStats::kHopelessDraws &&
                                                     st.valid > 0 && refused == st.valid));
        };
        std::uint64_t draws = 0;
        bool stopped = false;
        if (options.postures == Postures::kAll) {
          // In chunks of draws (the same draws as one call), looking at the stop condition between them.
          while (found.size() < options.samples_per_point && draws < options.max_draws_per_point && !hopeless()) {
            if (stop.stop_requested()) {
              stopped = true;
              break;
            }
            const std::uint64_t chunk = std::min(detail::kDrawsPerCheck, options.max_draws_per_point - draws);
            const std::size_t before = found.size();
            st += cs.collect(kerf, options.samples_per_point - found.size(), chunk, policy, ws[w], found);
            found.erase(std::remove_if(found.begin() + static_cast<std::ptrdiff_t>(before), found.end(),
                                       [&](const Config& q) { return !usable(q); }),
                        found.end());
            draws += chunk;
          }
        } else {
          // One configuration per draw: the IK solution nearest to the reference posture.
          while (found.size() < options.samples_per_point && draws < options.max_draws_per_point && !hopeless()) {
            if (draws % detail::kDrawsPerCheck == 0 && stop.stop_requested()) {
              stopped = true;
              break;
            }
            double best = std::numeric_limits<double>::infinity();
            Config pick;
            // One draw per call: every valid solution of it goes to the sink.
            const sampling::SamplingStats one = cs.sample(
                kerf, std::numeric_limits<std::size_t>::max(), 1, policy, ws[w],
                [&](const Config& q, const sampling::RedundancySample&) {
                  if (!usable(q)) return;
                  const double d = detail::posture_distance(system, q, reference);
                  if (d < best) {
                    best = d;
                    pick = q;
                  }
                });
            st += one;
            draws += one.draws;
            if (std::isfinite(best)) found.push_back(pick);
          }
        }
        st.complete = found.size() >= options.samples_per_point;
        point_done[job] = stopped ? 0 : 1;
      },
      [&](std::size_t) {
        if (progress) progress(++done, 2 * m);
      });
  out.interrupted = run.interrupted;
  const bool share = options.shared_poses == SharedPoses::kAlways ||
                     (options.shared_poses == SharedPoses::kWithAccelerations && system.limits().has_acceleration());
  bool first = true;
  for (std::size_t c = 0; c < m; ++c) {
    if (!only.empty() && (c >= only.size() || only[c] == 0)) continue;
    out.finished[c] = point_done[2 * c] && point_done[2 * c + 1];
    for (std::size_t j = 2 * c; j < 2 * c + 2; ++j) {
      if (!point_done[j]) continue;
      if (first) {
        out.total = out.stats[j];
        first = false;
      } else {
        out.total += out.stats[j];
      }
    }
    if (!out.finished[c]) {
      if (out.interrupted == Interruption::kNone) out.interrupted = stop.check();
      continue;
    }
    const bool closed = input[c].closed();
    if (share && !out.a[c].empty() && !out.b[c].empty()) {
      const geometry::Contour& f = processed.forward[c];
      const sampling::RedundancyLimits limits = sampling::RedundancyLimits::from(f.process(), system.scanner().limits());
      if (closed) {
        const Pose after = f.side_frame(0, true), before = f.side_frame(0, false);
        (void)share_robot_poses(system, filters, limits, f.frame(0), &after, f.frame(0), &before, out.a[c], out.b[c]);
      } else {
        const geometry::Contour& r = processed.backward[c];
        const Pose a_other = r.frame(r.size() - 1), b_other = r.frame(0);
        (void)share_robot_poses(system, filters, limits, f.frame(0), &a_other, f.frame(f.size() - 1), &b_other,
                                out.a[c], out.b[c]);
      }
    }
    for (std::size_t j = 2 * c; j < 2 * c + 2; ++j) {
      if (!(j == 2 * c ? out.a[c] : out.b[c]).empty()) continue;
      const char* where = closed ? (j == 2 * c ? "its entry point (entry set)" : "its entry point (exit set)")
                                 : (j == 2 * c ? "its first end (A)" : "its last end (B)");
      out.reasons[c] = detail::no_configuration(out.stats[j], where);
      if (!closed && reverse_refused[j] > 0 && reverse_refused[j] == out.stats[j].valid)
        out.reasons[c] += ": all " + std::to_string(reverse_refused[j]) +
                          " valid configurations fail the limits of the other direction (an open contour's end "
                          "serves both; its rotation_deg or incidence range does not hold when reversed)";
      break;
    }
  }
  return out;
}

}  // namespace laserseq::sequencing
