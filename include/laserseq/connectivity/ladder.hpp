#pragma once
/// @file
/// The ladder graph of one contour: which exit configurations can be reached from which entry
/// configurations while the contour is processed, and the joint-space trajectory of any reachable pair.
///
/// The model. Layers sit along the contour about `layer_spacing` apart, the first at σ = 0 (the entry
/// configurations), the last at σ = 1 (the exit configurations). Between two consecutive layers the robot
/// joints move linearly from a to b while the scanner keeps the focus on the contour: at every check point
/// (every contour point, and at most `resolution` apart along the path) the robot joints are interpolated by
/// arc length and the scanner joints are solved in closed form for that point. An edge a → b is valid when
/// at every check point the scanner is in range, the beam is inside the incidence limits (and Z_R inside its
/// range), every filter accepts the configuration, and every joint — the scanner's included — stays within
/// its speed limit, the spot moving at the process speed. A layer node is a configuration valid at its point.
///
/// The sweep. Nodes of a layer come from the configuration sampler (seeded by layer), from "hubs" (the beam
/// at the centre of the incidence limits and the scanner joints at the centre of their ranges, Z_R evenly
/// spread, every IK solution) and from continuation of the neighbouring layer's nodes: robot held (scanner
/// re-solved) and robot translated with the spot (the IK solution of the moved spot frame nearest the node).
/// Candidates in one small cell of joint space are merged and their number is capped. Every node carries the
/// set of entries that reach it as a bit set; an edge a → b is only tested when bits(a) is not already a
/// subset of bits(b), so the whole matrix costs about one sweep. The entry side sweeps forward from σ = 0,
/// the exit side (sets of exits reachable from a node) backward from σ = 1, and they meet at the middle
/// layer: a node reached from entries E that reaches exits X makes every pair of E × X reachable, and so does
/// a straight edge ("bridge") from the entry side's last layer across the middle layer to the exit side's.
/// Only nodes, bit sets and two parent hints per node are kept, never edges; a pair's trajectory is extracted
/// by walking the layers back from where the sides meet, re-checking edges.
///
/// Cost of a finite pair: 0 — moves made while a contour is processed cost no cycle time (docs/design.md, step 3).
///
/// Example:
/// @code
/// namespace lc = laserseq::connectivity;
/// const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
/// const lc::LadderBuilder builder(sys, lc::LadderOptions{});
/// const auto result = builder.build(contour, entries, exits, /*seed=*/7);
/// if (result.matrix().reachable(0, 3)) {
///   const auto traj = result.trajectory(0, 3);   // time-stamped 9-joint configurations
/// } else if (result.matrix().finite_pairs() == 0) {
///   std::puts(result.report().reason.c_str());   // which layer cut every path, and why
/// }
/// @endcode

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/connectivity/concepts.hpp"
#include "laserseq/connectivity/options.hpp"
#include "laserseq/connectivity/detail/bitset.hpp"
#include "laserseq/connectivity/detail/motion.hpp"
#include "laserseq/connectivity/reachability.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/sampling/filters.hpp"
#include "laserseq/sampling/samplers.hpp"

namespace laserseq::connectivity {

namespace detail {

/// Parent hints kept per node.
inline constexpr std::size_t kHints = 2;
/// "No node".
inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

/// One layer of one side of the ladder: nodes, their bit sets (words per node fixed by the side) and parent
/// hints (indices into the previous layer of the same side).
template <class Config>
struct LayerData {
  std::size_t layer = 0;             ///< global layer index
  std::size_t check = 0;             ///< check point index
  std::vector<Config> nodes;         ///< configurations
  std::vector<std::uint64_t> bits;   ///< nodes × words
  std::vector<std::uint32_t> hints;  ///< nodes × kHints, kNone when unused
  /// Bytes held.
  [[nodiscard]] std::size_t bytes() const noexcept {
    return nodes.capacity() * sizeof(Config) + bits.capacity() * sizeof(std::uint64_t) +
           hints.capacity() * sizeof(std::uint32_t);
  }
};

template <class System, class Filters, class Policy>
class LadderRun;

}  // namespace detail

/// The connectivity of one contour: its reachability matrix, its report, and what is needed to extract the
/// trajectory of a reachable pair (the layers' nodes and bit sets). Movable and copyable; the motion model,
/// which refers to the system, is shared between copies, so the system must outlive the result.
/// Thread safety: const members may be called from several threads at once.
template <class System>
class ContourConnectivity {
 public:
  using Config = typename System::Config;  ///< a whole configuration

  /// An empty result (0 × 0 matrix).
  ContourConnectivity() = default;

  /// The result of a build that `why` stopped before it began (empty, `report().interrupted == why`).
  [[nodiscard]] static ContourConnectivity interrupted_result(Interruption why) {
    ContourConnectivity r;
    r.report_.interrupted = why;
    r.report_.reason = std::string("not built: ") + to_string(why);
    return r;
  }

  /// The entries × exits reachability matrix.
  [[nodiscard]] const Reachability& matrix() const noexcept { return matrix_; }
  /// What the build did, and why nothing is reachable when nothing is.
  [[nodiscard]] const ContourReport& report() const noexcept { return report_; }
  /// The σ of each layer (empty for an empty result).
  [[nodiscard]] std::vector<double> layer_sigmas() const {
    std::vector<double> s;
    if (oracle_)
      for (std::size_t i = 0; i < oracle_->path().layers(); ++i) s.push_back(oracle_->path().layer_sigma(i));
    return s;
  }

  /// The trajectory from entry e to exit x, nullopt when the pair is unreachable. Throws laserseq::Error for
  /// an index out of range. Costs a few edge checks per layer.
  [[nodiscard]] std::optional<Trajectory<Config>> trajectory(std::size_t e, std::size_t x) const {
    if (!matrix_.reachable(e, x)) return std::nullopt;
    const auto& path = oracle_->path();
    const std::size_t wf = words_f_, wb = words_b_;
    struct Segment {
      std::vector<std::size_t> ks;
      std::vector<Config> qs;
    };
    std::vector<Segment> front, back;  // front: from the meeting point back to the entry; back: on to the exit
    // Walks the entry side's layers [0, top) from `cur` (at check point cur_check, parents hinted by
    // `hints`) back to the entry, one segment per layer.
    auto walk_front = [&](const Config* cur, std::size_t cur_check, const std::uint32_t* hints, std::size_t top) {
      for (std::size_t li = top; li-- > 0;) {
        const auto& layer = fwd_[li];
        Segment seg;
        const std::size_t p = find_link(layer, wf, e, hints, [&](const Config& q) {
          return oracle_->trace(q, layer.check, *cur, cur_check, seg.ks, seg.qs);
        });
        if (p == detail::kNone) return false;  // cannot happen (see find_link)
        front.push_back(std::move(seg));
        cur = &layer.nodes[p];
        cur_check = layer.check;
        hints = &layer.hints[p * detail::kHints];
      }
      return true;
    };
    // Walks the exit side's layers [0, top) from `cur` on to the exit.
    auto walk_back = [&](const Config* cur, std::size_t cur_check, const std::uint32_t* hints, std::size_t top) {
      for (std::size_t li = top; li-- > 0;) {
        const auto& layer = bwd_[li];
        Segment seg;
        const std::size_t c = find_link(layer, wb, x, hints, [&](const Config& q) {
          return oracle_->trace(*cur, cur_check, q, layer.check, seg.ks, seg.qs);
        });
        if (c == detail::kNone) return false;
        back.push_back(std::move(seg));
        cur = &layer.nodes[c];
        cur_check = layer.check;
        hints = &layer.hints[c * detail::kHints];
      }
      return true;
    };
    // Where the sides meet: a node of the meeting layer with both bits, or else a bridge.
    bool found = false;
    for (std::size_t i = 0; i < meet_f_.nodes.size() && !found; ++i) {
      if (!detail::test(&meet_f_.bits[i * wf], e) || !detail::test(&meet_b_.bits[i * wb], x)) continue;
      front.clear();
      back.clear();
      found = walk_front(&meet_f_.nodes[i], meet_f_.check, &meet_f_.hints[i * detail::kHints], fwd_.size()) &&
              walk_back(&meet_f_.nodes[i], meet_f_.check, &meet_b_.hints[i * detail::kHints], bwd_.size());
    }
    for (std::size_t i = 0; i < bridges_.size() && !found; ++i) {
      const auto [a, b] = bridges_[i];
      const auto& la = fwd_.back();
      const auto& lb = bwd_.back();
      if (!detail::test(&la.bits[a * wf], e) || !detail::test(&lb.bits[b * wb], x)) continue;
      front.clear();
      back.clear();
      Segment seg;
      if (!oracle_->trace(la.nodes[a], la.check, lb.nodes[b], lb.check, seg.ks, seg.qs)) continue;
      front.push_back(std::move(seg));
      found = walk_front(&la.nodes[a], la.check, &la.hints[a * detail::kHints], fwd_.size() - 1) &&
              walk_back(&lb.nodes[b], lb.check, &lb.hints[b * detail::kHints], bwd_.size() - 1);
    }
    if (!found) return std::nullopt;  // cannot happen: the matrix came from these bits and checks
    Trajectory<Config> traj;
    auto append = [&](const Segment& s) {
      for (std::size_t i = 0; i < s.ks.size(); ++i) {
        traj.t.push_back(path.time(s.ks[i]));
        traj.sigma.push_back(path.sigma(s.ks[i]));
        traj.q.push_back(s.qs[i]);
      }
    };
    for (std::size_t i = front.size(); i-- > 0;) append(front[i]);
    for (const auto& s : back) append(s);
    traj.t.push_back(path.time(path.size() - 1));
    traj.sigma.push_back(1.0);
    traj.q.push_back(bwd_.front().nodes[x]);
    return traj;
  }

 private:
  template <class S, class F, class P>
  friend class detail::LadderRun;

  // A node of `layer` whose bit `bit` is set and for which `link(node)` holds: the hinted ones first, then
  // every other in order. One exists whenever the bit was propagated, since a bit only travels along an
  // edge that passed the same (deterministic) check.
  template <class Link>
  static std::size_t find_link(const detail::LayerData<Config>& layer, std::size_t words, std::size_t bit,
                               const std::uint32_t* hints, Link&& link) {
    for (std::size_t h = 0; h < detail::kHints; ++h) {
      const std::uint32_t p = hints[h];
      if (p == detail::kNone || p >= layer.nodes.size()) continue;
      if (detail::test(&layer.bits[p * words], bit) && link(layer.nodes[p])) return p;
    }
    for (std::size_t p = 0; p < layer.nodes.size(); ++p) {
      bool hinted = false;
      for (std::size_t h = 0; h < detail::kHints; ++h) hinted = hinted || hints[h] == p;
      if (!hinted && detail::test(&layer.bits[p * words], bit) && link(layer.nodes[p])) return p;
    }
    return detail::kNone;
  }

  Reachability matrix_;
  ContourReport report_;
  std::shared_ptr<const detail::EdgeOracle<System>> oracle_;
  std::vector<detail::LayerData<Config>> fwd_;  // layers 0 … m−1 (0: the entries, node e = entry e)
  std::vector<detail::LayerData<Config>> bwd_;  // layers L … m+1 (L: the exits, node x = exit x)
  detail::LayerData<Config> meet_f_;            // meeting layer m: nodes, entry bits, hints into fwd_.back()
  detail::LayerData<Config> meet_b_;            // meeting layer m: exit bits, hints into bwd_.back() (no nodes)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bridges_;  // valid edges fwd_.back() → bwd_.back()
  std::size_t words_f_ = 0, words_b_ = 0;
};

/// Builds the ladder graph of contours for one system, with fixed options, filters and sampling policy.
///
/// `Filters` is a `sampling::FilterChain` (joint limits, a collision checker, user predicates) applied to every
/// layer node and at every check point between layers; `Policy` is the `SeededSampler` that draws layer
/// nodes (one per layer, seeded with `Rng::split(seed, layer)`).
///
/// Thread safety: immutable after construction; `build` is const and reentrant — share one builder between
/// threads. It holds a reference to the system, which must outlive it and its results. Determinism: a
/// result depends only on the inputs and the seed, not on `threads` or on what runs beside it.
template <class System, class Filters = sampling::FilterChain<>, class Policy = sampling::UniformSampler>
class LadderBuilder {
  static_assert(LadderSystem<System>, "LadderBuilder: System must model connectivity::LadderSystem");
  static_assert(SeededSampler<Policy>, "LadderBuilder: Policy must model connectivity::SeededSampler");
  static_assert(sampling::ValidityChecker<Filters, typename System::Config>,
                "LadderBuilder: Filters must be a sampling::ValidityChecker (a FilterChain)");

 public:
  using Config = typename System::Config;      ///< a whole configuration
  using Result = ContourConnectivity<System>;  ///< what `build` returns

  /// A builder for `system` (kept by reference) with `options` (validated: throws laserseq::Error) and
  /// `filters`.
  LadderBuilder(const System& system, LadderOptions options, Filters filters = Filters())
      : system_(&system), options_(options), filters_(std::move(filters)) {
    options_.validate("LadderBuilder");
  }

  /// The system.
  [[nodiscard]] const System& system() const noexcept { return *system_; }
  /// The options.
  [[nodiscard]] const LadderOptions& options() const noexcept { return options_; }
  /// The filters.
  [[nodiscard]] const Filters& filters() const noexcept { return filters_; }

  /// The connectivity of `contour` (world frame; processed from σ = 0 to σ = 1 at contour.process().speed,
  /// within its incidence limits and Z_R range) between `entries` (valid at σ = 0) and `exits` (valid at
  /// σ = 1: a closed contour's start point again). With `threads` >= 2 the entry and exit sides are swept at
  /// the same time; the result is the same. Entries or exits that violate a joint limit, the incidence limits
  /// or a filter are unreachable (counted in the report); one that is not finite, or whose focus is further
  /// than `focus_tolerance` from its point, is invalid input: throws laserseq::Error naming the contour and
  /// the index. `stop` is asked before every layer: a build it stops returns an empty matrix with
  /// `report().interrupted` set. An exception of a filter or of the sampling policy is rethrown, after the
  /// second sweep's thread (with `threads` >= 2) has been joined.
  [[nodiscard]] Result build(const geometry::Contour& contour, std::span<const Config> entries,
                             std::span<const Config> exits, std::uint64_t seed, unsigned threads = 1,
                             const StopCondition& stop = {}) const {
    detail::LadderRun<System, Filters, Policy> run(*system_, options_, filters_, contour, seed);
    return run.run(entries, exits, threads, stop);
  }

 private:
  const System* system_;
  LadderOptions options_;
  Filters filters_;
};

}  // namespace laserseq::connectivity

#include "laserseq/connectivity/detail/ladder_run.hpp"
