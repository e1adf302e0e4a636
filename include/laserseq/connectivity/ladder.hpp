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

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Sparse>

#include "laserseq/connectivity/concepts.hpp"
#include "laserseq/connectivity/options.hpp"
#include "laserseq/connectivity/detail/bitset.hpp"
#include "laserseq/connectivity/detail/loop_oracle.hpp"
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

/// Rounds of ContourConnectivity::smooth: smoothing, then moving the samples that are not valid back within
/// the limits.
inline constexpr int kSmoothingRounds = 16;
/// How many times its correction ContourConnectivity::smooth adds to an invalid sample's target: the
/// smoothing spreads a correction over the samples beside it, so that one correction would come back short.
inline constexpr double kOvershoot = 2.0;

/// One point of a closed contour where ContourConnectivity::loops enters it: the contour's entry set there
/// is rows [first_entry, first_entry + entries) of the piece starting there, its exit set columns
/// [first_exit, first_exit + exits) of the piece ending there. A plain value type.
struct LoopPoint {
  std::size_t first_entry = 0;  ///< the entry set's first row in the piece that starts here
  std::size_t entries = 0;      ///< the entry set's size
  std::size_t first_exit = 0;   ///< the exit set's first column in the piece that ends here
  std::size_t exits = 0;        ///< the exit set's size
};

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

  /// The connectivity of a closed contour entered at each of n points, from the n open pieces between them
  /// (Contour::piece: piece k from point k to point k + 1, the last back to point 0), built once and shared
  /// by the n results — the work the candidate entry points of one contour have in common. Piece k's exits
  /// must be piece k + 1's entries (the same configurations in the same order: the configurations at point
  /// k + 1); `points[k]` says which of them are the entry and the exit set at point k. In result k an entry
  /// reaches an exit when a chain of reachable pairs leads from it round the contour through one
  /// configuration at each other point (the boolean product of the pieces' matrices), and its trajectory is
  /// the pieces' trajectories along the chain (the lowest-numbered configuration at each point that
  /// continues it). A result's check points are the pieces' one after another (their path is its path, where
  /// two meet the later one's first point). Its report: layers and cut_layer along the loop, meet_layer npos
  /// (no meeting layer of its own), nodes, edges, samples, seconds and bytes the pieces' sums — shared by the
  /// n results, so not to be added up over them — plus its own path in bytes; with no reachable pair, the
  /// reason names the piece that has none (its own text, in the piece's numbering of layers and σ), or says
  /// that the chains do not close. Any piece interrupted: every result is.
  /// Throws laserseq::Error for pieces that do not join (sizes, configurations, process speed), an empty
  /// piece, or a point's sets outside its pieces.
  [[nodiscard]] static std::vector<ContourConnectivity> loops(std::vector<ContourConnectivity> pieces,
                                                              std::span<const LoopPoint> points) {
    const std::size_t n = pieces.size();
    auto fail = [](const std::string& what) { throw Error("ContourConnectivity::loops: " + what); };
    if (n == 0) fail("no piece");
    if (points.size() != n) fail(std::to_string(points.size()) + " points for " + std::to_string(n) + " pieces");
    for (const auto& p : pieces)
      if (p.report_.interrupted != Interruption::kNone)
        return std::vector<ContourConnectivity>(n, interrupted_result(p.report_.interrupted));
    for (std::size_t k = 0; k < n; ++k) {
      const ContourConnectivity& a = pieces[k];
      const ContourConnectivity& b = pieces[(k + 1) % n];
      const std::string name = "piece " + std::to_string(k);
      if (!a.oracle_ || a.fwd_.empty() || a.bwd_.empty()) fail(name + " is empty (not built)");
      if (!b.oracle_ || b.fwd_.empty()) fail("piece " + std::to_string((k + 1) % n) + " is empty (not built)");
      const auto& ends = a.bwd_.front().nodes;
      const auto& starts = b.fwd_.front().nodes;
      if (ends.size() != starts.size()) fail(name + " has " + std::to_string(ends.size()) + " exits, the next piece " +
                                             std::to_string(starts.size()) + " entries");
      for (std::size_t i = 0; i < ends.size(); ++i)
        if (!(ends[i] == starts[i])) fail(name + "'s exit " + std::to_string(i) + " is not the next piece's entry");
      if (a.oracle_->path().speed != b.oracle_->path().speed) fail(name + " and the next are processed at other speeds");
      constexpr double kJoin = 1e-7;  // m: the pieces of one contour meet at one point (Contour::piece)
      if ((a.oracle_->path().point(a.oracle_->path().size() - 1) - b.oracle_->path().point(0)).norm() > kJoin)
        fail(name + " does not end where the next begins");
      const LoopPoint& pt = points[k];
      const std::size_t before = (k + n - 1) % n;
      if (pt.first_entry + pt.entries > a.matrix_.entries() || pt.first_exit + pt.exits > pieces[before].matrix_.exits())
        fail("point " + std::to_string(k) + "'s sets lie outside its pieces");
    }
    auto shared = std::make_shared<LoopData>();
    shared->pieces = std::move(pieces);
    const auto& ps = shared->pieces;
    // Each piece's matrix as bit rows.
    std::vector<std::vector<std::uint64_t>> rows(n);
    std::vector<std::size_t> words(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Reachability& r = ps[k].matrix_;
      words[k] = detail::words_for(r.exits());
      rows[k].assign(r.entries() * words[k], 0);
      for (std::size_t u = 0; u < r.entries(); ++u)
        for (std::size_t w = 0; w < r.exits(); ++w)
          if (r.reachable(u, w)) detail::set(&rows[k][u * words[k]], w);
    }
    std::vector<ContourConnectivity> out(n);
    for (std::size_t s = 0; s < n; ++s) {
      ContourConnectivity& r = out[s];
      const LoopPoint& pt = points[s];
      r.loop_ = shared;
      r.loop_first_entry_ = pt.first_entry;
      r.loop_first_exit_ = pt.first_exit;
      std::vector<std::shared_ptr<const detail::EdgeOracle<System>>> oracles;
      for (std::size_t j = 0; j < n; ++j) {
        r.loop_order_.push_back((s + j) % n);
        oracles.push_back(ps[(s + j) % n].oracle_);
      }
      r.oracle_ = std::make_shared<const detail::LoopOracle<System>>(std::move(oracles));
      r.matrix_ = Reachability(pt.entries, pt.exits);
      std::vector<std::uint64_t> cur, next;
      for (std::size_t e = 0; e < pt.entries; ++e) {
        cur.assign(detail::words_for(ps[s].matrix_.entries()), 0);
        detail::set(cur.data(), pt.first_entry + e);
        for (const std::size_t k : r.loop_order_) {
          next.assign(words[k], 0);
          for (std::size_t u = 0; u < ps[k].matrix_.entries(); ++u) {
            if (!detail::test(cur.data(), u)) continue;
            const std::uint64_t* row = rows[k].data() + u * words[k];
            for (std::size_t w = 0; w < words[k]; ++w) next[w] |= row[w];
          }
          cur.swap(next);
        }
        for (std::size_t x = 0; x < pt.exits; ++x)
          if (detail::test(cur.data(), pt.first_exit + x)) r.matrix_.set(e, x);
      }
      ContourReport& rep = r.report_;
      rep.layers = 1;
      rep.check_points = r.oracle_->path().size();
      rep.bytes = r.oracle_->path().bytes();
      rep.finite_pairs = r.matrix_.finite_pairs();
      std::size_t layer_offset = 0;
      for (const std::size_t k : r.loop_order_) {
        const ContourReport& pr = ps[k].report_;
        rep.nodes += pr.nodes;
        rep.edges_tested += pr.edges_tested;
        rep.edges_valid += pr.edges_valid;
        rep.sampled += pr.sampled;
        rep.continued += pr.continued;
        rep.bytes += pr.bytes;
        rep.seconds += pr.seconds;
        if (rep.finite_pairs == 0 && rep.reason.empty() && pr.finite_pairs == 0) {
          rep.reason = "the piece from entry point " + std::to_string(k) + " to the next: " + pr.reason;
          if (pr.cut_layer != ContourReport::npos) rep.cut_layer = layer_offset + pr.cut_layer;
        }
        layer_offset += pr.layers - 1;
        rep.layers += pr.layers - 1;
      }
      if (rep.finite_pairs == 0 && rep.reason.empty())
        rep.reason = "every piece between the " + std::to_string(n) +
                     " entry points has reachable pairs, but no chain of them leads round the contour from an entry "
                     "to an exit";
      const ContourConnectivity& first = ps[s];
      const ContourConnectivity& last = ps[(s + n - 1) % n];
      for (std::size_t e = 0; e < pt.entries; ++e)
        if (!detail::test(&first.fwd_.front().bits[(pt.first_entry + e) * first.words_f_], pt.first_entry + e))
          ++rep.invalid_entries;
      for (std::size_t x = 0; x < pt.exits; ++x)
        if (!detail::test(&last.bwd_.front().bits[(pt.first_exit + x) * last.words_b_], pt.first_exit + x))
          ++rep.invalid_exits;
    }
    return out;
  }

  /// True for a result of `loops`.
  [[nodiscard]] bool is_loop() const noexcept { return loop_ != nullptr; }

  /// The trajectory from entry e to exit x, nullopt when the pair is unreachable. Throws laserseq::Error for
  /// an index out of range. Costs a few edge checks per layer.
  [[nodiscard]] std::optional<Trajectory<Config>> trajectory(std::size_t e, std::size_t x) const {
    if (!matrix_.reachable(e, x)) return std::nullopt;
    if (loop_) return loop_trajectory(e, x, nullptr);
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
        traj.check.push_back(s.ks[i]);
        traj.q.push_back(s.qs[i]);
      }
    };
    for (std::size_t i = front.size(); i-- > 0;) append(front[i]);
    for (const auto& s : back) append(s);
    traj.t.push_back(path.time(path.size() - 1));
    traj.sigma.push_back(1.0);
    traj.check.push_back(path.size() - 1);
    traj.q.push_back(bwd_.front().nodes[x]);
    return traj;
  }

  /// The trajectory from entry e to exit x through the ladder's nodes that change the robot joints least:
  /// a shortest path over the layers' nodes that carry e (entry side) and x (exit side), a step costing
  /// Σ_j (Δq_j / weight_j)² over the robot joints (e.g. weight = the acceleration limits: a path of even,
  /// small steps turns least at the layers), then every edge of it checked as `trajectory` checks them; an
  /// edge that fails is left out and the path searched again, at most 16 times. nullopt when the pair is
  /// unreachable or no such path passes (then `trajectory(e, x)` still gives one). Throws laserseq::Error
  /// for an index out of range.
  [[nodiscard]] std::optional<Trajectory<Config>> calm_trajectory(std::size_t e, std::size_t x,
                                                                  const Eigen::VectorXd& weight) const {
    constexpr int kRobot = System::kRobotDof;
    if (!matrix_.reachable(e, x) || !oracle_) return std::nullopt;
    if (loop_) return loop_trajectory(e, x, &weight);
    // The stages: the entry side's layers, the meeting layer, the exit side's layers back to the exits.
    struct Stage {
      const std::vector<Config>* nodes;
      std::size_t check;
      std::vector<std::uint32_t> ok;  // the nodes a path may use
    };
    std::vector<Stage> stages;
    for (const auto& l : fwd_) {
      Stage s{&l.nodes, l.check, {}};
      for (std::size_t i = 0; i < l.nodes.size(); ++i)
        if (detail::test(&l.bits[i * words_f_], e)) s.ok.push_back(static_cast<std::uint32_t>(i));
      stages.push_back(std::move(s));
    }
    const std::size_t meet = stages.size();
    {
      Stage s{&meet_f_.nodes, meet_f_.check, {}};
      for (std::size_t i = 0; i < meet_f_.nodes.size(); ++i)
        if (detail::test(&meet_f_.bits[i * words_f_], e) && detail::test(&meet_b_.bits[i * words_b_], x))
          s.ok.push_back(static_cast<std::uint32_t>(i));
      stages.push_back(std::move(s));
    }
    for (std::size_t li = bwd_.size(); li-- > 0;) {
      const auto& l = bwd_[li];
      Stage s{&l.nodes, l.check, {}};
      for (std::size_t i = 0; i < l.nodes.size(); ++i)
        if (detail::test(&l.bits[i * words_b_], x)) s.ok.push_back(static_cast<std::uint32_t>(i));
      stages.push_back(std::move(s));
    }
    if (stages.front().ok.empty() || stages.back().ok.empty()) return std::nullopt;
    // Only the entry e and the exit x at the ends.
    stages.front().ok = {static_cast<std::uint32_t>(e)};
    stages.back().ok = {static_cast<std::uint32_t>(x)};
    auto step = [&](const Config& a, const Config& b) {
      double c = 0;
      for (int j = 0; j < kRobot; ++j) {
        const double d = (b[j] - a[j]) / weight[j];
        c += d * d;
      }
      return c;
    };
    // Bridges skip the meeting layer: from the entry side's last stage to the exit side's first.
    const std::size_t last_f = meet - 1, first_b = meet + 1;
    const bool has_b = first_b < stages.size();
    std::vector<std::pair<std::size_t, std::uint64_t>> banned;  // (stage, from << 32 | to) of failed edges
    auto is_banned = [&](std::size_t st, std::uint32_t a, std::uint32_t b) {
      const std::uint64_t code = static_cast<std::uint64_t>(a) << 32 | b;
      return std::find(banned.begin(), banned.end(), std::pair{st, code}) != banned.end();
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (int attempt = 0; attempt < 16; ++attempt) {
      // cost[s][i], parent[s][i]: the cheapest path from e to node ok[i] of stage s (parent: index into the
      // previous stage's ok, or for the first exit-side stage a bridge: parent into the entry side's last
      // stage with `via_bridge`).
      std::vector<std::vector<double>> cost(stages.size());
      std::vector<std::vector<std::uint32_t>> parent(stages.size());
      std::vector<std::vector<char>> via_bridge(stages.size());
      cost[0] = {0.0};
      parent[0] = {detail::kNone};
      via_bridge[0] = {0};
      for (std::size_t st = 1; st < stages.size(); ++st) {
        const Stage& cur = stages[st];
        const Stage& prev = stages[st - 1];
        cost[st].assign(cur.ok.size(), kInf);
        parent[st].assign(cur.ok.size(), detail::kNone);
        via_bridge[st].assign(cur.ok.size(), 0);
        for (std::size_t i = 0; i < cur.ok.size(); ++i) {
          const Config& q = (*cur.nodes)[cur.ok[i]];
          for (std::size_t p = 0; p < prev.ok.size(); ++p) {
            if (!(cost[st - 1][p] < kInf) || is_banned(st, prev.ok[p], cur.ok[i])) continue;
            const double c = cost[st - 1][p] + step((*prev.nodes)[prev.ok[p]], q);
            if (c < cost[st][i]) {
              cost[st][i] = c;
              parent[st][i] = static_cast<std::uint32_t>(p);
            }
          }
        }
        if (has_b && st == first_b) {
          const Stage& from = stages[last_f];
          for (const auto& [a, b] : bridges_) {
            const auto pi = std::find(from.ok.begin(), from.ok.end(), a);
            const auto ci = std::find(cur.ok.begin(), cur.ok.end(), b);
            if (pi == from.ok.end() || ci == cur.ok.end()) continue;
            const auto p = static_cast<std::size_t>(pi - from.ok.begin());
            const auto i = static_cast<std::size_t>(ci - cur.ok.begin());
            if (!(cost[last_f][p] < kInf) || is_banned(st, a | 0x80000000u, b)) continue;
            const double c = cost[last_f][p] + step((*from.nodes)[a], (*cur.nodes)[b]);
            if (c < cost[st][i]) {
              cost[st][i] = c;
              parent[st][i] = static_cast<std::uint32_t>(p);
              via_bridge[st][i] = 1;
            }
          }
        }
      }
      if (!(cost.back()[0] < kInf)) return std::nullopt;
      // The path back from the exit: (stage, index into ok).
      std::vector<std::pair<std::size_t, std::uint32_t>> path;
      std::size_t st = stages.size() - 1;
      std::uint32_t i = 0;
      while (true) {
        path.emplace_back(st, i);
        if (st == 0) break;
        const bool bridge = via_bridge[st][i] != 0;
        i = parent[st][i];
        st = bridge ? last_f : st - 1;
      }
      std::reverse(path.begin(), path.end());
      // Check every edge; collect the check points and configurations.
      Trajectory<Config> traj;
      std::vector<std::size_t> ks;
      std::vector<Config> qs;
      bool valid = true;
      for (std::size_t k = 0; k + 1 < path.size() && valid; ++k) {
        const Stage& a = stages[path[k].first];
        const Stage& b = stages[path[k + 1].first];
        const std::uint32_t na = a.ok[path[k].second], nb = b.ok[path[k + 1].second];
        if (a.check == b.check) continue;  // cannot happen: layers are at distinct check points
        if (!oracle_->trace((*a.nodes)[na], a.check, (*b.nodes)[nb], b.check, ks, qs)) {
          const bool bridge = path[k + 1].first != path[k].first + 1;
          banned.emplace_back(path[k + 1].first,
                              static_cast<std::uint64_t>(bridge ? (na | 0x80000000u) : na) << 32 | nb);
          valid = false;
        }
      }
      if (!valid) continue;
      const auto& pathsamples = oracle_->path();
      for (std::size_t k = 0; k < ks.size(); ++k) {
        traj.t.push_back(pathsamples.time(ks[k]));
        traj.sigma.push_back(pathsamples.sigma(ks[k]));
        traj.check.push_back(ks[k]);
        traj.q.push_back(qs[k]);
      }
      traj.t.push_back(pathsamples.time(pathsamples.size() - 1));
      traj.sigma.push_back(1.0);
      traj.check.push_back(pathsamples.size() - 1);
      traj.q.push_back(bwd_.front().nodes[x]);
      return traj;
    }
    return std::nullopt;
  }

  /// Removes the reachable pairs (e, x) for which `drop(e, x)` holds; returns how many. The report's
  /// finite_pairs follows.
  template <class Drop>
  std::size_t drop_pairs(Drop&& drop) {
    std::size_t n = 0;
    for (std::size_t e = 0; e < matrix_.entries(); ++e)
      for (std::size_t x = 0; x < matrix_.exits(); ++x)
        if (matrix_.reachable(e, x) && drop(e, x)) {
          matrix_.clear(e, x);
          ++n;
        }
    report_.finite_pairs = matrix_.finite_pairs();
    return n;
  }

  /// Smooths the robot joints of `traj` (a trajectory of this connectivity, with its check points) so that
  /// every robot joint's acceleration (sequencing's measure: the change of the mean velocities of the steps
  /// either side over half their length, at rest at the first and the last sample) stays within `margin` ×
  /// `max_acceleration` (one per robot joint), and places the scanner joints again for every sample's check
  /// point. Per joint, x minimises Σ (x_i − z_i)² + λ Σ a_i(x)² with the ends kept (a_i the accelerations),
  /// λ the smallest (by bisection on its logarithm) that meets the limit; z is the ladder's path at first.
  /// Where a smoothed configuration is not valid (the scanner out of range, the beam outside the incidence
  /// or Z_R limits, a joint limit, a filter), it is moved back within the limits by the least change in
  /// Σ_j (Δr_j / a_max,j)² — the fast joints do most of it — (Gauss–Newton on the oracle's margins; where
  /// that fails or a filter rejects the result, the ladder's configuration there, which is valid), and the
  /// next round smooths the smoothed path with those corrections, kOvershoot times, as its targets. At most
  /// kSmoothingRounds rounds. Returns empty when done (traj replaced), else why not (traj unchanged): a
  /// joint that cannot be slowed enough even on the smoothest path between the ends, or a smoothed path
  /// still not valid. Deterministic; costs a few dozen banded solves per joint and round.
  /// `where`, when given, is set to the σ where the smoothed path was not valid (NaN for another failure).
  [[nodiscard]] std::string smooth(Trajectory<Config>& traj, const Eigen::VectorXd& max_acceleration, double margin,
                                   double* where = nullptr) const {
    if (where) *where = std::numeric_limits<double>::quiet_NaN();
    constexpr int kRobot = System::kRobotDof;
    const std::size_t n = traj.size();
    if (!oracle_ || n < 3 || traj.check.size() != n) return {};
    std::vector<double> h(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      h[i] = traj.t[i + 1] - traj.t[i];
      if (!(h[i] > 0)) return "two samples of the trajectory are at the same time";
    }
    // The acceleration operator D (n × n): a = D x, at rest at the first and the last sample (the change of
    // velocity over half a step there: a constant acceleration from rest covers x₁ − x₀ in h₀ at 2 (x₁ − x₀) / h₀²).
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> td;
    for (std::size_t i = 0; i < n; ++i) {
      const double hin = i == 0 ? 0.0 : h[i - 1], hout = i + 1 == n ? 0.0 : h[i];
      const double span = 0.5 * (hin + hout);
      const auto r = static_cast<int>(i);
      if (i + 1 < n) {  // + v_out = (x_{i+1} − x_i) / hout
        td.emplace_back(r, r + 1, 1.0 / (hout * span));
        td.emplace_back(r, r, -1.0 / (hout * span));
      }
      if (i > 0) {  // − v_in = −(x_i − x_{i−1}) / hin
        td.emplace_back(r, r, -1.0 / (hin * span));
        td.emplace_back(r, r - 1, 1.0 / (hin * span));
      }
    }
    Eigen::SparseMatrix<double> D(static_cast<int>(n), static_cast<int>(n));
    D.setFromTriplets(td.begin(), td.end());
    const int m = static_cast<int>(n) - 2;  // interior unknowns 1 … n−2
    const Eigen::SparseMatrix<double> DI = D.middleCols(1, m);
    const Eigen::SparseMatrix<double> DtD = DI.transpose() * DI;
    // λ in units of the mean step⁴ (the acceleration terms then weigh about as much as the fidelity terms at
    // λ = scale; a contour vertex just after a check point makes some steps far shorter).
    const double scale = std::pow((traj.t.back() - traj.t.front()) / static_cast<double>(n - 1), 4);
    std::vector<Eigen::VectorXd> y(kRobot, Eigen::VectorXd(static_cast<int>(n))), c(kRobot);
    for (int j = 0; j < kRobot; ++j) {
      for (std::size_t i = 0; i < n; ++i) y[static_cast<std::size_t>(j)][static_cast<int>(i)] = traj.q[i][j];
      Eigen::VectorXd ends = Eigen::VectorXd::Zero(static_cast<int>(n));
      ends[0] = y[static_cast<std::size_t>(j)][0];
      ends[static_cast<int>(n) - 1] = y[static_cast<std::size_t>(j)][static_cast<int>(n) - 1];
      c[static_cast<std::size_t>(j)] = D * ends;  // the fixed ends' part of a
    }
    // The clamped cubic spline through the samples (at rest at both ends), the program's interpolant of a
    // task's robot joints: its second derivatives M at the samples (where a cubic's acceleration has its
    // extremes) from the tridiagonal system h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1} =
    // 6 (Δ_i / h_i − Δ_{i−1} / h_{i−1}), 2 h₀ M₀ + h₀ M₁ = 6 Δ₀ / h₀², h M_{n−2} + 2 h M_{n−1} = −6 Δ / h²
    // (Thomas' algorithm; its factors depend on the steps only). A path whose samples accelerate within the
    // limit can still have a spline that does not: a correction's wiggle from sample to sample, which the
    // spline's C² continuity amplifies up to threefold. Both must stay within the limit.
    std::vector<double> tc(n), tb(n);
    tb[0] = 2 * h[0];
    tc[0] = h[0] / tb[0];
    for (std::size_t i = 1; i + 1 < n; ++i) {
      tb[i] = 2 * (h[i - 1] + h[i]) - h[i - 1] * tc[i - 1];
      tc[i] = h[i] / tb[i];
    }
    tb[n - 1] = 2 * h[n - 2] - h[n - 2] * tc[n - 2];
    std::vector<double> td2(n), tm(n);
    auto spline_peak = [&](const Eigen::VectorXd& v) {
      auto rate = [&](std::size_t i) { return (v[static_cast<int>(i) + 1] - v[static_cast<int>(i)]) / h[i]; };
      td2[0] = 6 * rate(0) / tb[0];
      for (std::size_t i = 1; i + 1 < n; ++i) td2[i] = (6 * (rate(i) - rate(i - 1)) - h[i - 1] * td2[i - 1]) / tb[i];
      td2[n - 1] = (-6 * rate(n - 2) - h[n - 2] * td2[n - 2]) / tb[n - 1];
      double top = std::abs(tm[n - 1] = td2[n - 1]);
      for (std::size_t i = n - 1; i-- > 0;) top = std::max(top, std::abs(tm[i] = td2[i] - tc[i] * tm[i + 1]));
      return top;
    };
    auto peak = [&](const Eigen::VectorXd& v) { return std::max((D * v).cwiseAbs().maxCoeff(), spline_peak(v)); };
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    {  // I + λ DᵀD has the pattern of I + DᵀD whatever λ: analysed once
      Eigen::SparseMatrix<double> I(m, m);
      I.setIdentity();
      ldlt.analyzePattern(I + DtD);
    }
    Eigen::SparseMatrix<double> I(m, m);
    I.setIdentity();
    // Moves the robot joints r at check point k back within the limits (each margin at least kInside), by
    // the least change in Σ_j (Δr_j / a_j)²: Gauss–Newton steps on the margins below kInside, their
    // gradients by forward differences. False when the margins cannot be told or it does not get there.
    constexpr double kInside = 0.02;
    auto project = [&](Config& r, std::size_t k) {
      detail::Margins g, gh;
      for (int it = 0; it < 12; ++it) {
        if (!oracle_->margins(r, k, g)) return false;
        std::vector<int> low;
        for (int l = 0; l < g.count; ++l)
          if (g.v[static_cast<std::size_t>(l)] < kInside) low.push_back(l);
        if (low.empty()) return true;
        const auto nl = static_cast<int>(low.size());
        Eigen::MatrixXd J(nl, kRobot);
        constexpr double kStep = 1e-6;
        for (int j = 0; j < kRobot; ++j) {
          Config rh = r;
          rh[j] += kStep;
          if (!oracle_->margins(rh, k, gh)) return false;
          for (int l = 0; l < nl; ++l) {
            const auto gl = static_cast<std::size_t>(low[static_cast<std::size_t>(l)]);
            J(l, j) = (gh.v[gl] - g.v[gl]) / kStep;
          }
        }
        Eigen::VectorXd need(nl);
        for (int l = 0; l < nl; ++l) need[l] = kInside - g.v[static_cast<std::size_t>(low[static_cast<std::size_t>(l)])];
        const Eigen::VectorXd a2 = max_acceleration.head(kRobot).cwiseAbs2();
        const Eigen::MatrixXd JA = J * a2.asDiagonal();
        Eigen::MatrixXd M = JA * J.transpose();
        M.diagonal().array() += 1e-12 * (1.0 + M.diagonal().array().abs());
        Eigen::VectorXd d = JA.transpose() * M.ldlt().solve(need);
        if (!d.allFinite()) return false;
        const double big = d.cwiseAbs().maxCoeff();
        if (big > 0.2) d *= 0.2 / big;  // at most 0.2 rad (or m) a step
        for (int j = 0; j < kRobot; ++j) r[j] += d[j];
      }
      return oracle_->margins(r, k, g) &&
             std::all_of(g.v.begin(), g.v.begin() + g.count, [](double v) { return v >= 0; });
    };
    // Rounds of: smooth the targets z (the ladder's path at first), check every sample; the next targets are
    // the smoothed path, moved where a sample was not valid by kOvershoot times the change that brings it
    // back within the limits (or the way back to the ladder's configuration, which is valid), so that the
    // smoothing's spreading of a correction is made up.
    std::vector<Eigen::VectorXd> z(y), x(kRobot);
    std::vector<Config> q(traj.q);
    std::size_t bad = 0;
    detail::Verdict why = detail::Verdict::pass();
    for (int round = 0; round < kSmoothingRounds; ++round) {
      bool smoothed = true;
      for (int j = 0; j < kRobot && smoothed; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        const double limit = margin * max_acceleration[j];
        const Eigen::VectorXd& cj = c[sj];
        auto solve = [&](double lambda) {
          ldlt.factorize(I + lambda * DtD);
          Eigen::VectorXd full = z[sj];
          full.segment(1, m) =
              ldlt.solve(Eigen::VectorXd(z[sj].segment(1, m) - lambda * (DI.transpose() * cj)));
          return full;
        };
        if (peak(z[sj]) <= limit) {
          x[sj] = z[sj];
          continue;
        }
        double lo = -6, hi = 16;  // log10(λ / scale)
        Eigen::VectorXd best = solve(scale * std::pow(10.0, hi));
        const double least = peak(best);
        if (!(least <= limit) && round > 0) {  // cannot happen with the ends kept: the smoothest path is z's
          smoothed = false;
          break;
        }
        if (!(least <= limit)) {
          std::ostringstream s;
          s << "joint " << detail::joint_name(sj, kRobot) << " would accelerate at " << least << " rad/s² ("
            << (least / max_acceleration[j]) << " × its limit) even on the smoothest robot path between this "
            << "entry and exit";
          return s.str();
        }
        while (hi - lo > 0.05) {
          const double mid = 0.5 * (lo + hi);
          Eigen::VectorXd v = solve(scale * std::pow(10.0, mid));
          if (peak(v) <= limit) {
            hi = mid;
            best = std::move(v);
          } else {
            lo = mid;
          }
        }
        x[sj] = std::move(best);
      }
      if (!smoothed) break;
      std::vector<std::size_t> failed;
      for (std::size_t i = 1; i + 1 < n; ++i) {
        Config r = traj.q[i];
        for (int j = 0; j < kRobot; ++j) r[j] = x[static_cast<std::size_t>(j)][static_cast<int>(i)];
        const detail::Verdict v = oracle_->place_robot(r, traj.check[i], q[i]);
        if (!v.ok) {
          if (failed.empty()) why = v;
          failed.push_back(i);
        }
      }
      if (failed.empty()) {
        traj.q = std::move(q);
        return {};
      }
      bad = failed.front();
      Config scratch;
      z = x;
      for (const std::size_t i : failed) {
        Config r = traj.q[i];
        for (int j = 0; j < kRobot; ++j) r[j] = x[static_cast<std::size_t>(j)][static_cast<int>(i)];
        const bool moved = project(r, traj.check[i]) && oracle_->place_robot(r, traj.check[i], scratch).ok;
        for (int j = 0; j < kRobot; ++j) {
          const auto sj = static_cast<std::size_t>(j);
          const auto ii = static_cast<int>(i);
          z[sj][ii] += kOvershoot * ((moved ? r[j] : y[sj][ii]) - x[sj][ii]);
        }
      }
    }
    std::ostringstream s;
    s << "on a robot path smooth enough for the acceleration limits, ";
    switch (why.kind) {
      case detail::FailureKind::kScanner:
        s << "the spot leaves the scanner's range";
        break;
      case detail::FailureKind::kIncidence:
        s << "the beam leaves the incidence limits";
        break;
      case detail::FailureKind::kRotation:
        s << "the rotation about the beam leaves its range";
        break;
      case detail::FailureKind::kFilter:
        s << "a validity filter rejects the configuration";
        break;
      case detail::FailureKind::kLimits:
        s << "joint " << detail::joint_name(why.index, kRobot) << " leaves its limits";
        break;
      default:
        s << "the configuration is not valid";
        break;
    }
    if (where) *where = traj.sigma[bad];
    s << " at σ = " << traj.sigma[bad] << " (after " << kSmoothingRounds
      << " rounds of smoothing and moving the samples back within the limits)";
    return s.str();
  }

 private:
  template <class S, class F, class P>
  friend class detail::LadderRun;

  // The pieces a result of `loops` is made of, shared by the contour's n results.
  struct LoopData {
    std::vector<ContourConnectivity> pieces;
  };

  // A result of `loops`: the chain from entry e round the pieces to exit x (at each point the lowest-numbered
  // configuration reached from e that leads on to x), its pieces' trajectories (the calmest of each with
  // `weight`, see calm_trajectory) one after another on this result's check points.
  std::optional<Trajectory<Config>> loop_trajectory(std::size_t e, std::size_t x, const Eigen::VectorXd* weight) const {
    const auto& ps = loop_->pieces;
    const std::size_t n = loop_order_.size();
    std::vector<std::vector<char>> reached(n);  // per point along the loop: the configurations reached from e
    reached[0].assign(ps[loop_order_[0]].matrix_.entries(), 0);
    reached[0][loop_first_entry_ + e] = 1;
    for (std::size_t j = 1; j < n; ++j) {
      const Reachability& r = ps[loop_order_[j - 1]].matrix_;
      reached[j].assign(r.exits(), 0);
      for (std::size_t u = 0; u < r.entries(); ++u)
        if (reached[j - 1][u])
          for (std::size_t w = 0; w < r.exits(); ++w)
            if (r.reachable(u, w)) reached[j][w] = 1;
    }
    std::vector<std::size_t> via(n + 1);
    via[n] = loop_first_exit_ + x;
    for (std::size_t j = n; j-- > 0;) {
      const Reachability& r = ps[loop_order_[j]].matrix_;
      std::size_t u = 0;
      while (u < r.entries() && !(reached[j][u] && r.reachable(u, via[j + 1]))) ++u;
      if (u == r.entries()) return std::nullopt;  // cannot happen: the matrix came from these pairs
      via[j] = u;
    }
    const auto& path = oracle_->path();
    Trajectory<Config> traj;
    std::size_t offset = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const ContourConnectivity& piece = ps[loop_order_[j]];
      std::optional<Trajectory<Config>> t = weight ? piece.calm_trajectory(via[j], via[j + 1], *weight) : std::nullopt;
      if (!t) t = piece.trajectory(via[j], via[j + 1]);
      if (!t) return std::nullopt;  // cannot happen: the pair is reachable
      const std::size_t count = j + 1 == n ? t->size() : t->size() - 1;  // the last is the next piece's first
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t k = offset + t->check[i];
        traj.t.push_back(path.time(k));
        traj.sigma.push_back(path.sigma(k));
        traj.check.push_back(k);
        traj.q.push_back(std::move(t->q[i]));
      }
      offset += piece.oracle_->path().size() - 1;
    }
    return traj;
  }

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
  std::shared_ptr<const LoopData> loop_;  // a result of `loops`: its pieces (the members above unused)
  std::vector<std::size_t> loop_order_;   // the pieces in processing order
  std::size_t loop_first_entry_ = 0, loop_first_exit_ = 0;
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
