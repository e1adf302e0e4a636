#pragma once
/// @file
/// Step 4 on the problem's own structure: a search over the order of the contours (and, through their
/// configurations, the direction of the open ones) rather than over the nodes of the configuration
/// E-GTSP (sequencing/transform.hpp). The E-GTSP's entry and exit clusters exist so that a general solver
/// can read the problem; this search keeps every contour's entry and exit together, so that it never
/// visits a tour that breaks a contour apart (docs/design.md, "Step 4").
///
/// - **The configurations of an order, exactly.** For a given order the best entry and exit configuration
///   of every contour is a shortest path through the contours' layers: from the exits of one contour to the
///   entries of the next (the metric), from an entry to the exits its contour's reachability allows
///   (free). `optimise` computes it by dynamic programming, O(Σ |X_k|·|E_k+1|) metric evaluations at worst,
///   fewer with the pruning below.
/// - **Moves on the order** with the configurations held: a contour moved elsewhere with its best entry/exit
///   pair for its new neighbours (or-opt with re-selection), a segment of two or three contours moved
///   (possibly reversed), a segment of the order reversed (2-opt; asymmetric costs: prefix sums of both
///   directions give every move in O(1)). The dynamic programme then re-selects every configuration for the
///   order the moves left, and the moves start again while it improves.
/// - **Iterated local search** around it: a kick (a double bridge on a stretch of the order: two adjacent
///   segments exchanged), the descent, the new order kept when it is better. Seeded and counted in kicks: the
///   same graph, options and seed give the same tour on any machine, under any load, with any thread count.
///
/// The result is a tour of the configuration E-GTSP (the free node, then per contour its entry and exit
/// node) that `Planner::decode` reads like the memetic solver's.
///
/// Example:
/// @code
/// auto graph = laserseq::sequencing::build_config_graph(metric, contours, planned, configs, connectivity, 2);
/// laserseq::sequencing::ContourSearchOptions o;
/// o.seed = 7;
/// laserseq::gtsp::Solution s = laserseq::sequencing::contour_search(*graph, o);
/// @endcode

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "laserseq/core/detail/parallel.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/gtsp/solver_options.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// Options of `contour_search`. Plain data; check with `is_valid`.
struct ContourSearchOptions {
  /// The budget: kicks, stall, neighbours (PlanOptions::contour_search).
  ContourSearchLimits limits;
  /// Seed of the kicks.
  std::uint64_t seed = 1;
  /// Worker threads for the chains (ContourSearchLimits::chains); 0 = the hardware's concurrency. The tour
  /// does not depend on it.
  unsigned threads = 1;
  /// A tour of the graph to start from (the free node first, then entry and exit per contour), e.g. step 1's
  /// order (ordered_warm_start); only its order of contours is used. Empty: the contours in index order.
  std::vector<int> warm_start;
  /// A wall-clock (or thread-CPU, `clock`) safety net, s; infinity for none.
  double time_limit = std::numeric_limits<double>::infinity();
  /// What `time_limit` and the reported times measure.
  gtsp::SolverOptions::Clock clock = gtsp::SolverOptions::Clock::Wall;
  /// Stop as soon as a tour of at most this cost is found.
  double target = -std::numeric_limits<double>::infinity();
  /// Cancellation and deadline, asked between moves: the search returns its best tour so far.
  StopCondition stop;
  /// Called at every new best tour and once per kick (Progress::iteration = kicks) of the chains that run
  /// on the calling thread (chain 0, and the others when there is one thread), never elsewhere; false
  /// stops every chain.
  std::function<bool(const gtsp::Progress&)> progress;

  /// True when usable; otherwise writes the reason to `*why` (when given).
  [[nodiscard]] bool is_valid(std::string* why = nullptr) const {
    auto fail = [why](const char* msg) {
      if (why) *why = msg;
      return false;
    };
    if (limits.kicks < 0 || limits.stall < 0) return fail("kicks and stall must be >= 0 (0 for none)");
    if (!(time_limit > 0.0)) return fail("time_limit must be positive (infinity for none)");
    if (limits.kicks == 0 && limits.stall == 0 && !std::isfinite(time_limit))
      return fail("give kicks, stall or a time limit, or the search never stops");
    if (target != target) return fail("target is NaN");
    return true;
  }
};

namespace detail {

/// One run of the contour search over a ConfigGraph. Not thread-safe; one object per run.
template <class Config, class Metric>
class ContourSearch {
 public:
  /// A run on `g` with `o`; it also stops (reason Callback) once `halt` (when given) is set, and calls the
  /// progress callback only when `reports`.
  ContourSearch(const ConfigGraph<Config, Metric>& g, const ContourSearchOptions& o,
                const std::atomic<bool>* halt = nullptr, bool reports = true)
      : g_(g), o_(o), halt_(halt), reports_(reports), rng_(o.seed), start_(now()) {
    if (g.clusters.empty() || g.clusters.size() % 2 != 1)
      throw Error("contour_search: the graph has no free node (clusters: entry and exit per contour, then the free node)");
    n_ = static_cast<int>(g.clusters.size() / 2);
    free_ = g.clusters.back().front();
    reach_start_.resize(static_cast<std::size_t>(n_));
    reach_.resize(static_cast<std::size_t>(n_));
    slot_of_node_.assign(static_cast<std::size_t>(g.node_count()), -1);
    index_of_node_.assign(static_cast<std::size_t>(g.node_count()), -1);
    std::size_t widest = 0;
    for (int k = 0; k < n_; ++k) {
      for (const auto* c : {&entries(k), &exits(k)})
        for (std::size_t i = 0; i < c->size(); ++i) {
          slot_of_node_[static_cast<std::size_t>((*c)[i])] = k;
          index_of_node_[static_cast<std::size_t>((*c)[i])] = static_cast<int>(i);
        }
      const auto& en = entries(k);
      const auto& ex = exits(k);
      widest = std::max({widest, en.size(), ex.size()});
      auto& rs = reach_start_[static_cast<std::size_t>(k)];
      auto& rl = reach_[static_cast<std::size_t>(k)];
      rs.assign(en.size() + 1, 0);
      for (std::size_t i = 0; i < en.size(); ++i) {
        for (std::size_t j = 0; j < ex.size(); ++j)
          if (g.cost(en[i], ex[j]) < g.penalty) rl.push_back(static_cast<int>(j));
        rs[i + 1] = static_cast<int>(rl.size());
      }
      if (rl.empty()) infeasible_ = k;
    }
    gval_.resize(widest);
    bval_.resize(widest);
    sorted_.reserve(widest);
    if (n_ > 1) build_neighbours();
  }

  gtsp::Solution run() {
    gtsp::Solution sol;
    if (n_ == 0) {
      sol.tour = {free_};
      sol.cost = 0.0;
      stats_.stop_reason = gtsp::StopReason::Target;
      return finish(sol);
    }
    State cur = first_order();
    if (infeasible_ >= 0) {  // no pair: no feasible tour; the order's tour shows the penalty to the caller
      fixed_any(cur);
      sol.tour = tour_of(cur);
      sol.cost = cost_of(cur);
      stats_.stop_reason = gtsp::StopReason::Target;
      return finish(sol);
    }
    optimise(cur);
    active_.assign(static_cast<std::size_t>(n_), 1);
    descend(cur);
    best_ = cur;
    stats_.time_to_best = elapsed();
    std::int64_t kicks = 0;
    std::int64_t& since_best = since_best_;
    while (!should_stop()) {
      State next = cur;
      remember_pairs(next);
      std::fill(active_.begin(), active_.end(), 0);
      kick(next);
      optimise(next);
      activate_changed(next);
      descend(next);
      ++kicks;
      stats_.iterations = kicks;
      ++stats_.local_searches;
      if (next.cost < cur.cost - kEps) {  // better: the new current and best tour
        cur = std::move(next);
        best_ = cur;
        since_best = 0;
        stats_.time_to_best = elapsed();
      } else {
        ++since_best;
      }
      if (!report()) break;
      if (o_.limits.kicks > 0 && kicks >= o_.limits.kicks) {
        stop(gtsp::StopReason::IterationLimit);
        break;
      }
      if (o_.limits.stall > 0 && since_best >= o_.limits.stall) {
        stop(gtsp::StopReason::StallLimit);
        break;
      }
    }
    sol.tour = tour_of(best_);
    sol.cost = cost_of(best_);
    return finish(sol);
  }

 private:
  static constexpr double kEps = 1e-12;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr int kRepresentatives = 6;  // configurations per cluster for the neighbour lists
  static constexpr std::size_t kShuffleBelow = 8;  // contours up to which a stuck kick is a random order

  /// The dynamic programme at one position of an order: per exit of its contour the least cost of the
  /// order up to it and the entry it came from, per entry the previous contour's exit it came from.
  struct Layer {
    std::vector<double> f;
    std::vector<int> entry_of, exit_before;
  };
  /// An order of the contours with an entry and an exit node per position, and its cost.
  struct State {
    std::vector<int> order;  // contour per position
    std::vector<int> entry;  // entry node per position
    std::vector<int> exit;   // exit node per position
    double cost = kInf;
    std::vector<Layer> layers;  // the dynamic programme per position, valid before `valid`
    std::size_t valid = 0;
    void changed_from(std::size_t p) { valid = std::min(valid, p); }
  };

  const std::vector<int>& entries(int k) const { return g_.clusters[2 * static_cast<std::size_t>(k)]; }
  const std::vector<int>& exits(int k) const { return g_.clusters[2 * static_cast<std::size_t>(k) + 1]; }
  // The move from exit node x to entry node e (the metric, or the penalty for a forbidden move).
  double d(int x, int e) const {
    if (!g_.forbidden_moves.empty()) return g_.cost(x, e);
    return static_cast<double>(g_.metric(g_.q[static_cast<std::size_t>(x)], g_.q[static_cast<std::size_t>(e)]));
  }

  double now() const { return gtsp::clock_seconds(o_.clock); }
  double elapsed() const { return now() - start_; }
  void stop(gtsp::StopReason r) {
    if (!stopped_) {
      stopped_ = true;
      stats_.stop_reason = r;
    }
  }
  bool should_stop() {
    if (stopped_) return true;
    if (best_.cost <= o_.target + kEps)
      stop(gtsp::StopReason::Target);
    else if (elapsed() >= o_.time_limit)
      stop(gtsp::StopReason::TimeLimit);
    else if (const Interruption why = o_.stop.check(); why != Interruption::kNone)
      stop(why == Interruption::kCancelled ? gtsp::StopReason::Cancelled : gtsp::StopReason::Deadline);
    else if (halt_ && halt_->load(std::memory_order_relaxed))
      stop(gtsp::StopReason::Callback);
    return stopped_;
  }
  bool report() {
    if (reports_ && o_.progress && !o_.progress(gtsp::Progress{stats_.iterations, elapsed(), best_.cost})) {
      stop(gtsp::StopReason::Callback);
      return false;
    }
    return true;
  }
  gtsp::Solution& finish(gtsp::Solution& s) {
    stats_.time_total = elapsed();
    s.stats = stats_;
    return s;
  }

  // ---- orders and tours ------------------------------------------------------------------------

  State first_order() const {
    State s;
    std::vector<char> seen(static_cast<std::size_t>(n_), 0);
    for (const int v : o_.warm_start) {
      if (v < 0 || v >= g_.node_count())
        throw Error("contour_search: the warm start names node " + std::to_string(v) + ", not a node of the graph");
      const int k = cluster_contour(v);
      if (k < 0) continue;  // the free node
      if (!seen[static_cast<std::size_t>(k)]) {
        seen[static_cast<std::size_t>(k)] = 1;
        s.order.push_back(k);
      }
    }
    for (int k = 0; k < n_; ++k)
      if (!seen[static_cast<std::size_t>(k)]) s.order.push_back(k);
    s.entry.assign(s.order.size(), -1);
    s.exit.assign(s.order.size(), -1);
    return s;
  }
  // The graph's contour slot k (clusters 2k, 2k + 1) of node v (−1 for the free node).
  int cluster_contour(int v) const { return slot_of_node_[static_cast<std::size_t>(v)]; }
  // Some node per position (for an infeasible graph: a contour without a pair).
  void fixed_any(State& s) const {
    for (std::size_t p = 0; p < s.order.size(); ++p) {
      s.entry[p] = entries(s.order[p]).front();
      s.exit[p] = exits(s.order[p]).front();
    }
  }
  std::vector<int> tour_of(const State& s) const {
    std::vector<int> t{free_};
    for (std::size_t p = 0; p < s.order.size(); ++p) {
      t.push_back(s.entry[p]);
      t.push_back(s.exit[p]);
    }
    return t;
  }
  // The cost of the tour of `s` (with the penalty where an entry cannot reach its exit).
  double cost_of(const State& s) const {
    double c = 0;
    for (std::size_t p = 0; p < s.order.size(); ++p) {
      c += g_.cost(s.entry[p], s.exit[p]);
      if (p + 1 < s.order.size()) c += d(s.exit[p], s.entry[p + 1]);
    }
    return c;
  }

  // ---- the configurations of an order: dynamic programming ------------------------------------

  // The best entry and exit node of every position for the order of `s` (exact), and the cost. The layers
  // of positions before s.valid are kept (they depend on the order before them only).
  void optimise(State& s) {
    const std::size_t m = s.order.size();
    s.layers.resize(m);
    if (s.valid == 0) {  // the first contour: any exit an entry reaches, at no cost
      const int k = s.order[0];
      Layer& l = s.layers[0];
      l.f.assign(exits(k).size(), kInf);
      l.entry_of.assign(exits(k).size(), -1);
      l.exit_before.assign(entries(k).size(), -1);
      const auto& rs = reach_start_[static_cast<std::size_t>(k)];
      const auto& rl = reach_[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i + 1 < rs.size(); ++i)
        for (int r = rs[i]; r < rs[i + 1]; ++r) {
          const auto j = static_cast<std::size_t>(rl[static_cast<std::size_t>(r)]);
          if (l.f[j] == kInf) {
            l.f[j] = 0.0;
            l.entry_of[j] = static_cast<int>(i);
          }
        }
      s.valid = 1;
    }
    for (std::size_t p = s.valid; p < m; ++p) {
      const int kp = s.order[p - 1], k = s.order[p];
      const Layer& lp = s.layers[p - 1];
      Layer& l = s.layers[p];
      const auto& xp = exits(kp);
      const auto& en = entries(k);
      const auto& ex = exits(k);
      // Per entry the best previous exit (least cost, then least index): from the pair's table of moves
      // when it has one, else by the metric, the previous exits by cost — the scan stops at the first
      // whose cost alone is more than the best.
      l.exit_before.assign(en.size(), -1);
      if (const double* table = pair_table(kp, k)) {
        const std::size_t w = xp.size();
        for (std::size_t i = 0; i < en.size(); ++i) {
          const double* row = table + i * w;
          double best = kInf;
          int arg = -1;
          for (std::size_t j = 0; j < w; ++j) {
            const double v = lp.f[j] + row[j];
            if (v < best) {
              best = v;
              arg = static_cast<int>(j);
            }
          }
          gval_[i] = best;
          l.exit_before[i] = arg;
        }
      } else {
        sorted_.clear();
        for (std::size_t j = 0; j < xp.size(); ++j)
          if (lp.f[j] < kInf) sorted_.push_back(static_cast<int>(j));
        std::sort(sorted_.begin(), sorted_.end(), [&](int a, int b) {
          const double fa = lp.f[static_cast<std::size_t>(a)], fb = lp.f[static_cast<std::size_t>(b)];
          return fa < fb || (fa == fb && a < b);
        });
        for (std::size_t i = 0; i < en.size(); ++i) {
          double best = kInf;
          int arg = -1;
          for (const int j : sorted_) {
            const double fj = lp.f[static_cast<std::size_t>(j)];
            if (fj > best) break;
            const double v = fj + d(xp[static_cast<std::size_t>(j)], en[i]);
            if (v < best || (v == best && j < arg)) {
              best = v;
              arg = j;
            }
          }
          gval_[i] = best;
          l.exit_before[i] = arg;
        }
      }
      l.f.assign(ex.size(), kInf);
      l.entry_of.assign(ex.size(), -1);
      const auto& rs = reach_start_[static_cast<std::size_t>(k)];
      const auto& rl = reach_[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i < en.size(); ++i) {
        const double gi = gval_[i];
        if (gi == kInf) continue;
        for (int r = rs[i]; r < rs[i + 1]; ++r) {
          const auto j = static_cast<std::size_t>(rl[static_cast<std::size_t>(r)]);
          if (gi < l.f[j]) {
            l.f[j] = gi;
            l.entry_of[j] = static_cast<int>(i);
          }
        }
      }
    }
    s.valid = m;
    // The best last exit, then back through the arguments.
    const Layer& last = s.layers[m - 1];
    std::size_t jbest = 0;
    for (std::size_t j = 1; j < last.f.size(); ++j)
      if (last.f[j] < last.f[jbest]) jbest = j;
    s.cost = last.f[jbest];
    int j = static_cast<int>(jbest);
    for (std::size_t p = m; p-- > 0;) {
      const int k = s.order[p];
      const int i = s.layers[p].entry_of[static_cast<std::size_t>(j)];
      s.exit[p] = exits(k)[static_cast<std::size_t>(j)];
      s.entry[p] = entries(k)[static_cast<std::size_t>(i)];
      if (p > 0) j = s.layers[p].exit_before[static_cast<std::size_t>(i)];
    }
  }

  // The moves from contour kp's exits to contour k's entries (row per entry): `existing_table` when the
  // dynamic programme has made it, `pair_table` makes it while the tables stay within
  // ContourSearchLimits::table_memory (null beyond it: the caller uses the metric).
  const double* existing_table(int kp, int k) const {
    const auto it = tables_.find(static_cast<std::uint64_t>(kp) * static_cast<std::uint64_t>(n_) + static_cast<std::uint64_t>(k));
    return it == tables_.end() ? nullptr : it->second.data();
  }
  const double* pair_table(int kp, int k) {
    const std::uint64_t key = static_cast<std::uint64_t>(kp) * static_cast<std::uint64_t>(n_) + static_cast<std::uint64_t>(k);
    if (const auto it = tables_.find(key); it != tables_.end()) return it->second.data();
    const auto& xp = exits(kp);
    const auto& en = entries(k);
    const std::size_t bytes = xp.size() * en.size() * sizeof(double);
    if (table_bytes_ + bytes > o_.limits.table_memory) return nullptr;
    std::vector<double> t(xp.size() * en.size());
    for (std::size_t i = 0; i < en.size(); ++i)
      for (std::size_t j = 0; j < xp.size(); ++j) t[i * xp.size() + j] = d(xp[j], en[i]);
    table_bytes_ += bytes;
    return tables_.emplace(key, std::move(t)).first->second.data();
  }

  // ---- neighbour lists ----------------------------------------------------------------------------

  // Per contour, the contours nearest to it (least metric between a few representative exit and entry
  // configurations, either way), nearest first.
  void build_neighbours() {
    const std::size_t want = o_.limits.neighbours == 0 || o_.limits.neighbours >= static_cast<std::size_t>(n_ - 1)
                                 ? static_cast<std::size_t>(n_ - 1)
                                 : o_.limits.neighbours;
    all_places_ = want == static_cast<std::size_t>(n_ - 1);
    if (all_places_) return;
    auto reps = [](const std::vector<int>& c) {
      std::vector<int> r;
      const std::size_t step = std::max<std::size_t>(1, c.size() / kRepresentatives);
      for (std::size_t i = 0; i < c.size() && r.size() < kRepresentatives; i += step) r.push_back(c[i]);
      return r;
    };
    std::vector<std::vector<int>> rx(static_cast<std::size_t>(n_)), re(static_cast<std::size_t>(n_));
    for (int k = 0; k < n_; ++k) {
      rx[static_cast<std::size_t>(k)] = reps(exits(k));
      re[static_cast<std::size_t>(k)] = reps(entries(k));
    }
    std::vector<double> near(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), kInf);
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b < n_; ++b) {
        if (a == b) continue;
        double v = kInf;
        for (const int x : rx[static_cast<std::size_t>(a)])
          for (const int e : re[static_cast<std::size_t>(b)]) v = std::min(v, d(x, e));
        near[static_cast<std::size_t>(a) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(b)] = v;
      }
    neighbours_.resize(static_cast<std::size_t>(n_));
    std::vector<int> others;
    for (int a = 0; a < n_; ++a) {
      others.clear();
      for (int b = 0; b < n_; ++b)
        if (b != a) others.push_back(b);
      auto dist = [&](int b) {
        return std::min(near[static_cast<std::size_t>(a) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(b)],
                        near[static_cast<std::size_t>(b) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(a)]);
      };
      std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(want), others.end(),
                        [&](int x, int y) { return dist(x) < dist(y) || (dist(x) == dist(y) && x < y); });
      neighbours_[static_cast<std::size_t>(a)].assign(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(want));
    }
  }

  // ---- local search with the configurations held -------------------------------------------------

  // Or-opt, 2-opt and segment moves until none improves, then the dynamic programme; again while it
  // improves.
  void descend(State& s) {
    if (s.order.size() < 2) return;
    for (;;) {
      bool any = false;
      for (bool improved = true; improved && !should_stop();) {
        improved = false;
        rebuild_links(s);
        // Every active contour once, in a seeded order, moved to its best place with its best pair there.
        order_scratch_.clear();
        for (const int c : s.order)
          if (active_[static_cast<std::size_t>(c)]) order_scratch_.push_back(c);
        shuffle(order_scratch_);
        for (const int c : order_scratch_)
          if (move_contour(s, c)) improved = true;
        if (two_opt(s)) improved = true;
        for (int len = 2; len <= 3; ++len)
          if (move_segments(s, len)) improved = true;
        any = any || improved;
      }
      if (stopped_ || !any) break;
      const double before = s.cost;
      remember_pairs(s);
      optimise(s);
      activate_changed(s);
      if (!(s.cost < before - kEps)) break;
    }
  }
  // The pair per contour, to tell which ones the next dynamic programme changes.
  void remember_pairs(const State& s) {
    pair_before_.assign(static_cast<std::size_t>(n_), {-1, -1});
    for (std::size_t p = 0; p < s.order.size(); ++p) pair_before_[static_cast<std::size_t>(s.order[p])] = {s.entry[p], s.exit[p]};
  }
  // Active: the contours whose pair differs from the remembered one (and their neighbours in the order).
  void activate_changed(const State& s) {
    for (std::size_t p = 0; p < s.order.size(); ++p)
      if (pair_before_[static_cast<std::size_t>(s.order[p])] != std::pair<int, int>{s.entry[p], s.exit[p]}) activate_around(s, p);
  }
  void activate_around(const State& s, std::size_t p) {
    const std::size_t m = s.order.size();
    for (std::size_t q = p > 0 ? p - 1 : 0; q <= p + 1 && q < m; ++q) active_[static_cast<std::size_t>(s.order[q])] = 1;
  }
  bool active_at(const State& s, std::size_t p) const { return active_[static_cast<std::size_t>(s.order[p])] != 0; }

  void shuffle(std::vector<int>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<std::size_t>(rng_.below(i))]);
  }

  // link_[p]: the move from position p to p + 1; back_[p]: from p + 1 to p (reversed). Prefix sums of both.
  void rebuild_links(const State& s) {
    const std::size_t m = s.order.size();
    pos_.assign(static_cast<std::size_t>(n_), -1);
    for (std::size_t p = 0; p < m; ++p) pos_[static_cast<std::size_t>(s.order[p])] = static_cast<int>(p);
    link_.assign(m, 0.0);
    back_.assign(m, 0.0);
    sum_link_.assign(m + 1, 0.0);
    sum_back_.assign(m + 1, 0.0);
    for (std::size_t p = 0; p + 1 < m; ++p) {
      link_[p] = d(s.exit[p], s.entry[p + 1]);
      back_[p] = d(s.exit[p + 1], s.entry[p]);
    }
    for (std::size_t p = 0; p < m; ++p) {
      sum_link_[p + 1] = sum_link_[p] + link_[p];
      sum_back_[p + 1] = sum_back_[p] + back_[p];
    }
  }
  // Links p..q−1 forward, and the same stretch reversed (q → p): sums of link_ and back_.
  double forward(std::size_t p, std::size_t q) const { return sum_link_[q] - sum_link_[p]; }
  double backward(std::size_t p, std::size_t q) const { return sum_back_[q] - sum_back_[p]; }

  // The best entry/exit pair of contour k between exit node `before` and entry node `after` (−1: none),
  // and its cost (the two moves).
  struct Pair {
    int entry = -1, exit = -1;
    double cost = kInf;
  };
  Pair best_pair(int k, int before, int after) {
    const auto& en = entries(k);
    const auto& ex = exits(k);
    double min_b = 0.0;
    if (after >= 0) {
      min_b = kInf;
      const int ka = slot_of_node_[static_cast<std::size_t>(after)];
      if (const double* t = existing_table(k, ka)) {
        const double* row = t + static_cast<std::size_t>(index_of_node_[static_cast<std::size_t>(after)]) * ex.size();
        for (std::size_t j = 0; j < ex.size(); ++j) {
          bval_[j] = row[j];
          min_b = std::min(min_b, row[j]);
        }
      } else {
        for (std::size_t j = 0; j < ex.size(); ++j) {
          bval_[j] = d(ex[j], after);
          min_b = std::min(min_b, bval_[j]);
        }
      }
    }
    const double* column = nullptr;  // the moves from `before` to k's entries, stride `stride`
    std::size_t stride = 0;
    if (before >= 0) {
      const int kb = slot_of_node_[static_cast<std::size_t>(before)];
      if (const double* t = existing_table(kb, k)) {
        column = t + index_of_node_[static_cast<std::size_t>(before)];
        stride = exits(kb).size();
      }
    }
    const auto& rs = reach_start_[static_cast<std::size_t>(k)];
    const auto& rl = reach_[static_cast<std::size_t>(k)];
    Pair best;
    for (std::size_t i = 0; i < en.size(); ++i) {
      if (rs[i] == rs[i + 1]) continue;
      const double a = before < 0 ? 0.0 : column ? column[i * stride] : d(before, en[i]);
      if (a + min_b >= best.cost) continue;
      for (int r = rs[i]; r < rs[i + 1]; ++r) {
        const auto j = static_cast<std::size_t>(rl[static_cast<std::size_t>(r)]);
        const double v = a + (after >= 0 ? bval_[j] : 0.0);
        if (v < best.cost) {
          best.cost = v;
          best.entry = en[i];
          best.exit = ex[j];
        }
      }
    }
    return best;
  }

  // Contour c moved to its best place (next to one of its neighbours, or anywhere) with its best pair
  // there; its own place counts (the pair re-selected). True when the tour got cheaper.
  bool move_contour(State& s, int c) {
    const std::size_t m = s.order.size();
    const auto i = static_cast<std::size_t>(pos_[static_cast<std::size_t>(c)]);
    const int before_i = i > 0 ? s.exit[i - 1] : -1, after_i = i + 1 < m ? s.entry[i + 1] : -1;
    double removed = (i > 0 ? link_[i - 1] : 0.0) + (i + 1 < m ? link_[i] : 0.0);
    if (i > 0 && i + 1 < m) removed -= d(before_i, after_i);
    // A place is "after position a" in the order without c (a = −1: first); try each once.
    Pair best;
    std::ptrdiff_t best_after = -2;
    auto try_place = [&](std::ptrdiff_t a) {  // a: a position in the full order, not i
      // Neighbours in the order without c.
      const int x = a >= 0 ? s.exit[static_cast<std::size_t>(a)] : -1;
      std::size_t b = static_cast<std::size_t>(a + 1);
      if (b == i) ++b;
      const int e = b < m ? s.entry[b] : -1;
      const Pair p = best_pair(c, x, e);
      const double gained = x >= 0 && e >= 0 ? d(x, e) : 0.0;
      const double delta = p.cost - gained - removed;
      if (delta < best.cost) {
        best = p;
        best.cost = delta;
        best_after = a;
      }
    };
    // Own place first (a = i − 1 leaves the order as it is), then the others.
    try_place(static_cast<std::ptrdiff_t>(i) - 1);
    if (all_places_) {
      for (std::ptrdiff_t a = -1; a < static_cast<std::ptrdiff_t>(m); ++a)
        if (a != static_cast<std::ptrdiff_t>(i) && a != static_cast<std::ptrdiff_t>(i) - 1) try_place(a);
    } else {
      for (const int nb : neighbours_[static_cast<std::size_t>(c)]) {
        const std::ptrdiff_t q = pos_[static_cast<std::size_t>(nb)];
        // After the neighbour, and before it (after its predecessor in the order without c).
        for (std::ptrdiff_t a : {q, q - 1 == static_cast<std::ptrdiff_t>(i) ? q - 2 : q - 1})
          if (a != static_cast<std::ptrdiff_t>(i) && a != static_cast<std::ptrdiff_t>(i) - 1 && a >= -1) try_place(a);
      }
    }
    // The current pair in its place costs `removed` exactly (delta 0); only a better one is a move.
    if (!(best.cost < -1e-9) || best.entry < 0) {
      active_[static_cast<std::size_t>(c)] = 0;
      return false;
    }
    activate_around(s, i);
    // Apply: take c out, insert after best_after (a position of the full order).
    std::ptrdiff_t a = best_after;
    if (a == static_cast<std::ptrdiff_t>(i) - 1) {  // its own place: the order stays, so do its layers
      s.entry[i] = best.entry;
      s.exit[i] = best.exit;
    } else {
      erase_at(s, i);
      if (a > static_cast<std::ptrdiff_t>(i)) --a;
      insert_at(s, static_cast<std::size_t>(a + 1), c, best.entry, best.exit);
      s.changed_from(std::min(i, static_cast<std::size_t>(a + 1)));
    }
    s.cost += best.cost;
    rebuild_links(s);
    activate_around(s, static_cast<std::size_t>(pos_[static_cast<std::size_t>(c)]));
    return true;
  }
  void erase_at(State& s, std::size_t i) {
    s.order.erase(s.order.begin() + static_cast<std::ptrdiff_t>(i));
    s.entry.erase(s.entry.begin() + static_cast<std::ptrdiff_t>(i));
    s.exit.erase(s.exit.begin() + static_cast<std::ptrdiff_t>(i));
  }
  void insert_at(State& s, std::size_t at, int c, int e, int x) {
    s.order.insert(s.order.begin() + static_cast<std::ptrdiff_t>(at), c);
    s.entry.insert(s.entry.begin() + static_cast<std::ptrdiff_t>(at), e);
    s.exit.insert(s.exit.begin() + static_cast<std::ptrdiff_t>(at), x);
  }

  // Reversal of a stretch i..j of the order (2-opt): the first improving one, repeatedly. True when the
  // tour got cheaper.
  bool two_opt(State& s) {
    const std::size_t m = s.order.size();
    bool any = false;
    for (bool improved = true; improved && !should_stop();) {
      improved = false;
      for (std::size_t i = 0; i + 1 < m && !improved; ++i) {
        if (!active_at(s, i) && !(i > 0 && active_at(s, i - 1))) continue;
        for (std::size_t j = i + 1; j < m; ++j) {
          double old_cost = forward(i, j);
          double new_cost = backward(i, j);
          if (i > 0) {
            old_cost += link_[i - 1];
            new_cost += d(s.exit[i - 1], s.entry[j]);
          }
          if (j + 1 < m) {
            old_cost += link_[j];
            new_cost += d(s.exit[i], s.entry[j + 1]);
          }
          if (new_cost < old_cost - 1e-9) {
            reverse(s, i, j);
            s.changed_from(i);
            s.cost += new_cost - old_cost;
            rebuild_links(s);
            activate_around(s, i);
            activate_around(s, j);
            improved = any = true;
            break;
          }
        }
      }
    }
    return any;
  }
  void reverse(State& s, std::size_t i, std::size_t j) {
    std::reverse(s.order.begin() + static_cast<std::ptrdiff_t>(i), s.order.begin() + static_cast<std::ptrdiff_t>(j) + 1);
    std::reverse(s.entry.begin() + static_cast<std::ptrdiff_t>(i), s.entry.begin() + static_cast<std::ptrdiff_t>(j) + 1);
    std::reverse(s.exit.begin() + static_cast<std::ptrdiff_t>(i), s.exit.begin() + static_cast<std::ptrdiff_t>(j) + 1);
  }

  // A segment of `len` contours moved elsewhere, as it is or reversed (configurations held): the first
  // improving move, repeatedly. True when the tour got cheaper.
  bool move_segments(State& s, int len) {
    const std::size_t m = s.order.size();
    const auto l = static_cast<std::size_t>(len);
    if (m < l + 1) return false;
    bool any = false;
    for (bool improved = true; improved && !should_stop();) {
      improved = false;
      for (std::size_t i = 0; i + l <= m && !improved; ++i) {
        const std::size_t j = i + l - 1;  // the segment i..j
        bool touched = false;
        for (std::size_t q = i > 0 ? i - 1 : 0; q <= j + 1 && q < m; ++q) touched = touched || active_at(s, q);
        if (!touched) continue;
        const int before = i > 0 ? s.exit[i - 1] : -1, after = j + 1 < m ? s.entry[j + 1] : -1;
        double removed = forward(i, j) + (i > 0 ? link_[i - 1] : 0.0) + (j + 1 < m ? link_[j] : 0.0);
        if (before >= 0 && after >= 0) removed -= d(before, after);
        // Places: after position a of the order without the segment (a outside i−1..j).
        for (std::ptrdiff_t a = -1; a < static_cast<std::ptrdiff_t>(m) && !improved; ++a) {
          if (a >= static_cast<std::ptrdiff_t>(i) - 1 && a <= static_cast<std::ptrdiff_t>(j)) continue;
          const int x = a >= 0 ? s.exit[static_cast<std::size_t>(a)] : -1;
          const std::size_t b = static_cast<std::size_t>(a + 1);
          const int e = b < m ? s.entry[b] : -1;
          const double gained = x >= 0 && e >= 0 ? d(x, e) : 0.0;
          for (const bool reversed : {false, true}) {
            const int first_entry = reversed ? s.entry[j] : s.entry[i];
            const int last_exit = reversed ? s.exit[i] : s.exit[j];
            const double inside = reversed ? backward(i, j) : forward(i, j);
            const double added = inside + (x >= 0 ? d(x, first_entry) : 0.0) + (e >= 0 ? d(last_exit, e) : 0.0);
            const double delta = added - gained - removed;
            if (delta < -1e-9) {
              move_segment(s, i, l, a, reversed);
              s.cost += delta;
              rebuild_links(s);
              for (std::size_t q = i; q <= j; ++q) activate_around(s, static_cast<std::size_t>(pos_[static_cast<std::size_t>(s.order[q])]));
              activate_around(s, std::min(i, m - 1));
              improved = any = true;
              break;
            }
          }
        }
      }
    }
    return any;
  }
  void move_segment(State& s, std::size_t i, std::size_t l, std::ptrdiff_t a, bool reversed) {
    auto cut = [&](std::vector<int>& v) {
      std::vector<int> seg(v.begin() + static_cast<std::ptrdiff_t>(i), v.begin() + static_cast<std::ptrdiff_t>(i + l));
      if (reversed) std::reverse(seg.begin(), seg.end());
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(i), v.begin() + static_cast<std::ptrdiff_t>(i + l));
      std::ptrdiff_t at = a + 1;
      if (a > static_cast<std::ptrdiff_t>(i)) at -= static_cast<std::ptrdiff_t>(l);
      v.insert(v.begin() + at, seg.begin(), seg.end());
      s.changed_from(std::min(i, static_cast<std::size_t>(at)));
    };
    cut(s.order);
    cut(s.entry);
    cut(s.exit);
  }

  // ---- the kick ---------------------------------------------------------------------------------

  // A double bridge on a stretch of the order: two adjacent segments (each of 1 to max(2, m/8)
  // contours) exchanged.
  void kick(State& s) {
    const std::size_t m = s.order.size();
    if (m < 2) return;
    if (m == 2) {
      std::swap(s.order[0], s.order[1]);
      s.changed_from(0);
      std::fill(active_.begin(), active_.end(), 1);
      return;
    }
    // Small kicks: the descent repairs them, and on plateaus38 they found better tours than larger ones
    // (segments up to m/8: 0.7365 s mean over seeds 1–5 × 3; these: 0.7309 s). w = m/16 within [2, 8].
    const std::size_t w = std::clamp<std::size_t>(m / 16, 2, 8);
    if (rng_.below(2) == 0) {  // a stretch of 2 … w + 1 contours reversed
      const std::size_t l = std::min(m, 2 + static_cast<std::size_t>(rng_.below(w)));
      const std::size_t i = static_cast<std::size_t>(rng_.below(m - l + 1));
      std::reverse(s.order.begin() + static_cast<std::ptrdiff_t>(i), s.order.begin() + static_cast<std::ptrdiff_t>(i + l));
      s.changed_from(i);
      for (std::size_t p = i; p < i + l; ++p) activate_around(s, p);
      return;
    }
    // Two adjacent segments of 1 … w contours exchanged; every fourth exchange, once a tenth of the stall
    // limit has passed without a better tour, of up to m/2 each (out of a basin the small kicks cannot leave;
    // up to kShuffleBelow contours, a random order instead).
    const bool stuck = since_best_ >= std::max<std::int64_t>(1, o_.limits.stall / 10) && rng_.below(4) == 0;
    if (stuck && m <= kShuffleBelow) {  // a few contours: a new start from a random order costs little
      shuffle(s.order);
      s.changed_from(0);
      std::fill(active_.begin(), active_.end(), 1);
      return;
    }
    const std::size_t most = stuck ? std::max<std::size_t>(2, m / 2) : w;
    const std::size_t l1 = 1 + static_cast<std::size_t>(rng_.below(std::min(most, m - 2)));
    const std::size_t l2 = 1 + static_cast<std::size_t>(rng_.below(std::min(most, m - 1 - l1)));
    const std::size_t i = static_cast<std::size_t>(rng_.below(m - l1 - l2 + 1));
    std::rotate(s.order.begin() + static_cast<std::ptrdiff_t>(i), s.order.begin() + static_cast<std::ptrdiff_t>(i + l1),
                s.order.begin() + static_cast<std::ptrdiff_t>(i + l1 + l2));
    s.changed_from(i);
    for (std::size_t p = i; p < i + l1 + l2; ++p) activate_around(s, p);
  }

  const ConfigGraph<Config, Metric>& g_;
  const ContourSearchOptions& o_;
  const std::atomic<bool>* halt_;
  bool reports_;
  Rng rng_;
  double start_;
  int n_ = 0;
  int free_ = 0;
  int infeasible_ = -1;  // a contour without a reachable pair
  bool stopped_ = false;
  std::int64_t since_best_ = 0;  // kicks without a better tour
  bool all_places_ = true;
  gtsp::SolverStats stats_;
  State best_;
  std::vector<std::vector<int>> reach_start_, reach_;  // per contour: CSR of the exits each entry reaches
  std::vector<double> gval_, bval_;
  std::unordered_map<std::uint64_t, std::vector<double>> tables_;  // per contour pair (kp · n + k): its moves
  std::size_t table_bytes_ = 0;
  std::vector<int> sorted_;
  std::vector<std::vector<int>> neighbours_;
  std::vector<int> slot_of_node_, index_of_node_;  // per node: its contour slot, its index in its cluster
  std::vector<int> pos_, order_scratch_;
  std::vector<char> active_;  // per contour: its moves may improve (don't-look bits)
  std::vector<std::pair<int, int>> pair_before_;
  std::vector<double> link_, back_, sum_link_, sum_back_;
};

}  // namespace detail

/// The contour search on `g` (see the file comment): a tour of its configuration E-GTSP (the free node,
/// then entry and exit node per contour) with its cost and statistics (iterations = kicks). A graph in which
/// some contour has no reachable pair gives a tour that costs the penalty (as any solver's would). Throws
/// laserseq::Error for invalid options or a warm start that names no node of `g`.
template <class Config, class Metric>
gtsp::Solution contour_search(const ConfigGraph<Config, Metric>& g, const ContourSearchOptions& options) {
  if (std::string why; !options.is_valid(&why)) throw Error("contour_search: " + why);
  const std::size_t chains = std::max<std::size_t>(1, options.limits.chains);
  if (chains == 1) return detail::ContourSearch<Config, Metric>(g, options).run();
  // Independent chains, chain c seeded with split(seed, c) (chain 0 with the seed itself), each with its
  // share of the table memory; the best tour wins, the lowest chain among equals. The calling thread runs
  // chain 0 (and reports its progress), further workers the others; every chain starts (one that finds the
  // stop condition set returns its first descent), so that there is always a tour. A chain that throws (the
  // metric, the callback) halts the others; the lowest chain's exception is rethrown once all are joined.
  std::vector<gtsp::Solution> out(chains);
  std::vector<std::exception_ptr> errors(chains);
  std::atomic<bool> halt{false};
  auto chain = [&](std::size_t c, bool reports) {
    try {
      ContourSearchOptions oc = options;
      if (c > 0) oc.seed = Rng::split(options.seed, c);
      oc.limits.table_memory /= chains;
      out[c] = detail::ContourSearch<Config, Metric>(g, oc, &halt, reports).run();
      if (out[c].stats.stop_reason == gtsp::StopReason::Callback) halt.store(true);
    } catch (...) {
      errors[c] = std::current_exception();
      halt.store(true);
    }
  };
  std::atomic<std::size_t> next{1};  // chain 0 is the calling thread's
  auto work = [&](bool reports) {
    for (std::size_t c; (c = next.fetch_add(1)) < chains;) chain(c, reports);
  };
  {
    const unsigned workers = laserseq::detail::worker_count(options.threads, chains);
    std::vector<std::jthread> others;
    others.reserve(workers - 1);
    try {
      for (unsigned w = 1; w < workers; ++w) others.emplace_back([&] { work(false); });
    } catch (...) {  // no thread: the calling thread runs what is left
    }
    chain(0, true);
    work(true);
  }  // joined
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  std::size_t best = 0;
  for (std::size_t c = 1; c < chains; ++c)
    if (out[c].cost < out[best].cost) best = c;
  gtsp::Solution sol = out[best];
  sol.stats.iterations = sol.stats.local_searches = 0;
  for (const gtsp::Solution& o : out) {
    sol.stats.iterations += o.stats.iterations;
    sol.stats.local_searches += o.stats.local_searches;
    sol.stats.time_total = std::max(sol.stats.time_total, o.stats.time_total);
    // An interruption of any chain is the run's (the caller reports it).
    if (gtsp::interruption_of(o.stats.stop_reason) != Interruption::kNone || o.stats.stop_reason == gtsp::StopReason::Callback)
      sol.stats.stop_reason = o.stats.stop_reason;
  }
  return sol;
}

}  // namespace laserseq::sequencing
