#pragma once
/// @file
/// Step 3 of the pipeline: per contour with configurations at both ends, the connectivity of processing it
/// — from end A (closed: the entry set to the exit set) and, for an open contour, from end B too — with a
/// `connectivity::LadderBuilder` (its filters and sampling policy are the pipeline's), in parallel over
/// contours.
///
/// Example (a precomputed or differently built connectivity can replace this step: fill the set yourself):
/// @code
/// const laserseq::connectivity::LadderBuilder<Sys, Filters, laserseq::sampling::HaltonSampler> builder(sys, {}, filters);
/// auto conn = laserseq::sequencing::build_connectivity(builder, contours, processed, configs, /*seed=*/1, /*threads=*/2);
/// @endcode

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/connectivity/build_all.hpp"
#include "laserseq/connectivity/ladder.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/configurations.hpp"
#include "laserseq/sequencing/entry_points.hpp"

namespace laserseq::sequencing {

/// What step 3 found, per contour.
template <class System>
struct ConnectivitySet {
  /// Processing from end A (closed: entry set → exit set; open: A-configurations → B-configurations), empty
  /// where the contour was not built.
  std::vector<std::optional<connectivity::ContourConnectivity<System>>> forward;
  /// Open contours: processing from end B (B-configurations → A-configurations).
  std::vector<std::optional<connectivity::ContourConnectivity<System>>> backward;
  /// Per contour: why no entry reaches an exit (the ladder's reason), empty otherwise.
  std::vector<std::string> reasons;
  /// Per contour: built to the end (false where it was not built, or the run was stopped before).
  std::vector<char> finished;
  Interruption interrupted = Interruption::kNone;  ///< what stopped the step early, if anything
};

/// The seed of a contour direction's ladder: (run seed, contour, direction).
[[nodiscard]] inline std::uint64_t ladder_seed(std::uint64_t seed, std::size_t contour, bool reverse) noexcept {
  return Rng::split(Rng::split(seed, 3), 2 * contour + (reverse ? 1u : 0u));
}

/// Builds the connectivity of every contour that has configurations at both ends in `configs` and is
/// finished there (the others stay empty, not finished), with `builder` on `threads` workers; the results
/// do not depend on the thread count. `stop` is asked before every contour and every layer;
/// `progress(done, total)` runs on the calling thread. The objects `builder`, `processed` and `configs`
/// refer to must outlive the result (its trajectories are extracted from them).
///
/// `only` (empty: every contour) restricts the build to the contours whose entry is non-zero, e.g. to
/// rebuild some with stricter filters (the others are left empty and not finished).
template <PlanningSystem System, class Filters, class Policy>
ConnectivitySet<System> build_connectivity(const connectivity::LadderBuilder<System, Filters, Policy>& builder,
                                           std::span<const geometry::Contour> input,
                                           const ProcessedContours& processed,
                                           const ConfigurationSets<typename System::Config>& configs,
                                           std::uint64_t seed, unsigned threads, const StopCondition& stop = {},
                                           const std::function<void(std::size_t, std::size_t)>& progress = {},
                                           std::span<const char> only = {}) {
  using Config = typename System::Config;
  const std::size_t m = input.size();
  ConnectivitySet<System> out;
  out.forward.resize(m);
  out.backward.resize(m);
  out.reasons.assign(m, {});
  out.finished.assign(m, 0);
  // One job per direction of a contour that has configurations at both ends.
  std::vector<connectivity::ConnectivityJob<Config>> jobs;
  std::vector<std::pair<std::size_t, bool>> owner;  // (contour, reverse)
  for (std::size_t c = 0; c < m; ++c) {
    if (!configs.finished[c] || configs.a[c].empty() || configs.b[c].empty()) continue;
    if (!only.empty() && (c >= only.size() || only[c] == 0)) continue;
    jobs.emplace_back(processed.forward[c], configs.a[c], configs.b[c], ladder_seed(seed, c, false));
    owner.emplace_back(c, false);
    if (!input[c].closed()) {
      jobs.emplace_back(processed.backward[c], configs.b[c], configs.a[c], ladder_seed(seed, c, true));
      owner.emplace_back(c, true);
    }
  }
  if (progress) progress(0, jobs.size());
  auto results = connectivity::build_all(builder, std::span<const connectivity::ConnectivityJob<Config>>(jobs),
                                         threads, progress, stop);
  std::vector<char> cut(m, 0);
  for (std::size_t j = 0; j < results.size(); ++j) {
    const auto [c, reverse] = owner[j];
    if (results[j].report().interrupted != Interruption::kNone) {
      cut[c] = 1;
      if (out.interrupted == Interruption::kNone) out.interrupted = results[j].report().interrupted;
    }
    (reverse ? out.backward[c] : out.forward[c]) = std::move(results[j]);
  }
  for (std::size_t c = 0; c < m; ++c) {
    if (!out.forward[c] || cut[c]) continue;
    out.finished[c] = 1;
    const bool open = !input[c].closed();
    const std::size_t pairs =
        out.forward[c]->matrix().finite_pairs() + (open ? out.backward[c]->matrix().finite_pairs() : 0);
    if (pairs > 0) continue;
    std::string& why = out.reasons[c];
    why = "no entry configuration reaches an exit configuration while processing";
    if (!out.forward[c]->report().reason.empty()) why += ": " + out.forward[c]->report().reason;
    if (open && !out.backward[c]->report().reason.empty()) why += "; reverse: " + out.backward[c]->report().reason;
  }
  return out;
}

/// Checks the trajectories of up to `pairs` reachable entry/exit pairs of each direction of contour c
/// (spread over the matrix: the first, the last, then between) at every sample with `filters`, the checks
/// the plan is verified with. Returns the first failure ("sample 43 (σ 0.52): collision of a3 and wall S"),
/// or empty when every probed trajectory passes. Cold path: a few trajectory extractions per contour.
template <class System, class Filters>
std::string probe_trajectories(const ConnectivitySet<System>& conn, std::size_t c, const Filters& filters,
                               std::size_t pairs) {
  if (pairs == 0) return {};
  for (const auto* side : {&conn.forward[c], &conn.backward[c]}) {
    if (!*side) continue;
    const connectivity::ContourConnectivity<System>& cc = **side;
    const connectivity::Reachability& r = cc.matrix();
    std::vector<std::pair<std::size_t, std::size_t>> found;
    for (std::size_t e = 0; e < r.entries(); ++e)
      for (std::size_t x = 0; x < r.exits(); ++x)
        if (r.reachable(e, x)) found.emplace_back(e, x);
    if (found.empty()) continue;
    const std::size_t n = std::min(pairs, found.size());
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = n == 1 ? 0 : k * (found.size() - 1) / (n - 1);
      const auto traj = cc.trajectory(found[i].first, found[i].second);
      if (!traj) continue;
      for (std::size_t s = 0; s < traj->q.size(); ++s) {
        if (filters(traj->q[s])) continue;
        std::string why = "sample " + std::to_string(s) + " (σ " + std::to_string(traj->sigma[s]).substr(0, 5) + ")";
        if constexpr (requires { filters.explain(traj->q[s]); }) why += ": " + filters.explain(traj->q[s]);
        return why;
      }
    }
  }
  return {};
}

}  // namespace laserseq::sequencing
