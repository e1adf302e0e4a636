#pragma once
// The memetic E-GTSP solver behind laserseq::gtsp::solve. Private: include laserseq/gtsp/solver.hpp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/gtsp/instance.hpp"
#include "laserseq/gtsp/solver_options.hpp"

namespace laserseq::gtsp::detail {

/// One run of the memetic algorithm. Holds the scratch buffers, so that local search allocates
/// nothing per move. Not thread-safe; one object per run. With `kCheckMoves` (for tests), every move the
/// local search applies is checked — the tour still visits every cluster once, its incrementally updated
/// cost equals the recomputed one — and counted; a failed check throws `Error`.
template <CostFunction Cost, bool kCheckMoves = false>
class Memetic {
 public:
  Memetic(const Instance<Cost>& inst, const SolverOptions& opt)
      : inst_(inst),
        opt_(opt),
        cl_(inst.clustering()),
        m_(inst.cluster_count()),
        n_(inst.node_count()),
        rng_(opt.seed),
        start_(now()),
        gain_(opt.gain_criterion && inst.symmetric()) {
    dist_.resize(static_cast<std::size_t>(n_));
    pred_.resize(static_cast<std::size_t>(n_));
    fwd_.resize(static_cast<std::size_t>(m_) + 1);
    bwd_.resize(static_cast<std::size_t>(m_) + 1);
    pos_.resize(static_cast<std::size_t>(m_));
    scratch_.reserve(static_cast<std::size_t>(m_));
    mark_.resize(static_cast<std::size_t>(m_));
    queue_.resize(static_cast<std::size_t>(m_) + 1);
    queued_.assign(static_cast<std::size_t>(m_), 0);
    succ_.assign(4 * static_cast<std::size_t>(n_), -1);
    // From kLargeClusters on, a larger population and later restarts (docs/design.md, "The E-GTSP solver":
    // at n/100 s the generated instances of 235-608 clusters 0.51 % -> 0.32 % above their references, the
    // library's of 200-217 clusters 0.047 % -> 0.027 %; restarts after m/4 generations were no better over
    // nine seeds; under the gain criterion, whose generations are faster, restarts after 150: the generated
    // instances over nine seeds 0.40 % -> 0.26 %); below, the sizes every smaller instance was tuned with.
    pop_size_ = opt.population_size > 0 ? opt.population_size
                : m_ >= kLargeClusters  ? kLargePopulation
                                        : 10 + m_ / 20;
    restart_after_ = opt.restart_after > 0 ? opt.restart_after
                     : m_ >= kLargeClusters ? (gain_ ? kLargeRestartAfterGain : kLargeRestartAfter)
                                            : 10 + m_ / 10;
    if (m_ > 1) build_neighbours();
    // Segments of up to 3 clusters, and on small instances up to half the tour, where that is cheap
    // and closes the gap to a full segment-insertion (3-opt) neighbourhood.
    max_segment_ = m_ <= 16 ? std::max(3, m_ / 2) : 3;
  }

  /// Local-search moves applied so far (counted only with kCheckMoves).
  [[nodiscard]] std::int64_t checked_moves() const noexcept { return checked_moves_; }

  Solution run() {
    Solution sol;
    if (m_ == 1) return single_cluster();
    if (!opt_.warm_start.empty()) {
      Tour w{opt_.warm_start, 0.0, 0};
      w.cost = tour_cost(inst_, w.t);
      consider_best(w);  // the warm start itself, in case the time runs out before it is improved
      add_unique(population_, polished(std::move(w)));
    }
    fill_population();
    std::int64_t gen = 0;
    std::int64_t since_best = 0;
    std::int64_t since_restart_best = 0;
    while (!stopped_) {
      const double before = best_.cost;
      generation();
      ++gen;
      stats_.iterations = gen;
      if (stopped_) break;
      if (best_.cost < before) {
        since_best = 0;
        since_restart_best = 0;
      } else {
        ++since_best;
        ++since_restart_best;
      }
      if (!report()) break;
      if (opt_.iteration_limit > 0 && gen >= opt_.iteration_limit) {
        stop(StopReason::IterationLimit);
        break;
      }
      if (opt_.stall_limit > 0 && since_best >= opt_.stall_limit) {
        stop(StopReason::StallLimit);
        break;
      }
      if (since_restart_best >= restart_after_) {
        restart();
        since_restart_best = 0;
      }
    }
    sol.tour = best_.t;
    sol.cost = tour_cost(inst_, sol.tour);
    stats_.time_total = elapsed();
    sol.stats = stats_;
    return sol;
  }

 private:
  struct Tour {
    std::vector<int> t;
    double cost = std::numeric_limits<double>::infinity();
    std::uint64_t hash = 0;  // of the edge set, independent of the start (and, if symmetric, direction)
  };
  static constexpr double kEps = 1e-9;
  static constexpr int kNeighbours = 16;
  static constexpr int kLargeClusters = 200;     // from this many clusters on:
  static constexpr int kLargePopulation = 40;    //   tours in the population
  static constexpr int kLargeRestartAfter = 70;  //   generations without a better tour before a restart
  static constexpr int kLargeRestartAfterGain = 150;  //   the same under the gain criterion (faster generations)
  static constexpr std::uint64_t kStepsPerCheck = 256;  // local-search steps between looks at the limits
  static constexpr double kNeighbourBudget = 2.5e7;  // cost evaluations for the neighbour lists

  double c(int i, int j) const { return static_cast<double>(inst_.cost()(i, j)); }
  int cluster(int v) const { return cl_.cluster_of(v); }
  double elapsed() const { return now() - start_; }
  double now() const { return clock_seconds(opt_.clock); }
  int next(int k) const { return k + 1 == m_ ? 0 : k + 1; }
  int prev(int k) const { return k == 0 ? m_ - 1 : k - 1; }

  void stop(StopReason r) {
    if (!stopped_) {
      stopped_ = true;
      stats_.stop_reason = r;
    }
  }
  // Time and target are checked after every local search and every kStepsPerCheck steps within one, so
  // that a run never overshoots its time limit by more than a few hundred improvement steps.
  bool should_stop() {
    if (stopped_) return true;
    if (best_.cost <= opt_.target + kEps)
      stop(StopReason::Target);
    else if (elapsed() >= opt_.time_limit)
      stop(StopReason::TimeLimit);
    else if (const Interruption why = opt_.stop.check(); why != Interruption::kNone)
      stop(why == Interruption::kCancelled ? StopReason::Cancelled : StopReason::Deadline);
    return stopped_;
  }
  bool report() {
    if (opt_.progress && !opt_.progress(Progress{stats_.iterations, elapsed(), best_.cost})) {
      stop(StopReason::Callback);
      return false;
    }
    return true;
  }
  void consider_best(const Tour& t) {
    if (t.cost < best_.cost - kEps || best_.t.empty()) {
      best_ = t;
      stats_.time_to_best = elapsed();
      if (stats_.iterations > 0 || !population_.empty()) report();
    }
  }

  Solution single_cluster() {
    Solution s;
    s.tour = {opt_.warm_start.empty() ? cl_.members(0)[0] : opt_.warm_start[0]};
    s.cost = 0.0;
    stats_.stop_reason = StopReason::Target;
    stats_.time_total = elapsed();
    s.stats = stats_;
    return s;
  }

  // ---- construction ----------------------------------------------------------------------------

  Tour random_tour() {
    Tour r;
    r.t.resize(static_cast<std::size_t>(m_));
    auto& order = scratch_;
    order.resize(static_cast<std::size_t>(m_));
    std::iota(order.begin(), order.end(), 0);
    shuffle(order);
    for (int k = 0; k < m_; ++k) {
      const auto mem = cl_.members(order[static_cast<std::size_t>(k)]);
      r.t[static_cast<std::size_t>(k)] = mem[rng_.below(mem.size())];
    }
    r.cost = tour_cost(inst_, r.t);
    return r;
  }

  // Nearest neighbour over clusters from a random node: each step goes to the cheapest node of a
  // cluster not yet visited. Above the neighbour budget (n·m costs), only the unvisited clusters among
  // the current cluster's neighbours are scanned, and when all of those are visited, the unvisited
  // cluster whose first representative is cheapest: O(m·(k·|C| + m)) costs rather than O(m·n).
  Tour nearest_neighbour_tour() {
    const bool full = static_cast<double>(n_) * static_cast<double>(m_) <= kNeighbourBudget;
    Tour r;
    std::fill(mark_.begin(), mark_.end(), 0);
    int v = static_cast<int>(rng_.below(static_cast<std::uint64_t>(n_)));
    r.t.push_back(v);
    mark_[static_cast<std::size_t>(cluster(v))] = 1;
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 1; k < m_; ++k) {
      double best = inf;
      int arg = -1;
      auto scan = [&](int cidx) {
        for (const int u : cl_.members(cidx)) {
          const double d = c(v, u);
          if (d < best || arg < 0) {
            best = d;
            arg = u;
          }
        }
      };
      if (full) {
        for (int cidx = 0; cidx < m_; ++cidx)
          if (!mark_[static_cast<std::size_t>(cidx)]) scan(cidx);
      } else {
        for (const int D : neighbours(cluster(v)))
          if (!mark_[static_cast<std::size_t>(D)]) scan(D);
      }
      if (arg < 0) {
        int near = -1;
        double dn = inf;
        for (int cidx = 0; cidx < m_; ++cidx) {
          if (mark_[static_cast<std::size_t>(cidx)]) continue;
          const double d = c(v, representatives(cidx)[0]);
          if (d < dn || near < 0) {
            dn = d;
            near = cidx;
          }
        }
        scan(near);
      }
      v = arg;
      r.t.push_back(v);
      mark_[static_cast<std::size_t>(cluster(v))] = 1;
    }
    r.cost = tour_cost(inst_, r.t);
    return r;
  }

  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng_.below(i)]);
  }

  // ---- local search ----------------------------------------------------------------------------

  // Local search to a local optimum of all moves. A queue of "active" clusters (don't-look bits):
  // a cluster leaves the queue when no move around it improves, and comes back when a move changes an
  // edge next to it, so that after the first sweep only the neighbourhood of changes is searched again.
  // `parents`, when given, are tours whose edges T mostly inherits: only the clusters at edges of T
  // that neither parent has are searched at first (their other edges are local optima already).
  // Empties the queue of clusters to improve (a stopped local search leaves them).
  void drop_queue() {
    while (head_ != tail_) {
      queued_[static_cast<std::size_t>(queue_[head_])] = 0;
      head_ = head_ + 1 == queue_.size() ? 0 : head_ + 1;
    }
  }

  void local_search(Tour& T, const Tour* p1 = nullptr, const Tour* p2 = nullptr) {
    ++stats_.local_searches;
    if (p1) {
      scratch_nodes_ = T.t;  // clusters whose node cluster optimisation changes are woken as well
    }
    cluster_optimize(T);
    index_positions(T.t);
    prefix_dirty_ = true;
    const int offset = static_cast<int>(rng_.below(static_cast<std::uint64_t>(m_)));
    if (p1) {
      mark_parent_edges(*p1, *p2);
      for (int s = 0; s < m_; ++s) {
        const int k = (s + offset) % m_;
        const int u = T.t[static_cast<std::size_t>(k)], v = T.t[static_cast<std::size_t>(next(k))];
        if (!parent_edge(u, v) || u != scratch_nodes_[static_cast<std::size_t>(k)] ||
            v != scratch_nodes_[static_cast<std::size_t>(next(k))]) {
          activate(cluster(u));
          activate(cluster(v));
        }
      }
    } else {
      for (int k = 0; k < m_; ++k) activate(cluster(T.t[static_cast<std::size_t>((k + offset) % m_)]));
    }
    std::uint64_t steps = 0;
    for (;;) {
      while (head_ != tail_) {
        // On a large instance one local search can take seconds: the limits are looked at inside it too.
        if (++steps % kStepsPerCheck == 0 && should_stop()) {
          drop_queue();
          break;
        }
        const int C = queue_[head_];
        head_ = head_ + 1 == queue_.size() ? 0 : head_ + 1;
        queued_[static_cast<std::size_t>(C)] = 0;
        if (improve_at(T, C)) activate(C);
      }
      if (stopped_) break;
      scratch_nodes_ = T.t;
      if (!cluster_optimize(T)) break;
      index_positions(T.t);
      prefix_dirty_ = true;
      for (int k = 0; k < m_; ++k) {  // wake the clusters whose node, or whose neighbour's node, changed
        if (T.t[static_cast<std::size_t>(k)] != scratch_nodes_[static_cast<std::size_t>(k)]) {
          for (const int kk : {prev(k), k, next(k)}) activate(cluster(T.t[static_cast<std::size_t>(kk)]));
        }
      }
    }
    T.cost = tour_cost(inst_, T.t);  // drop rounding drift of the incremental updates
  }

  // Successors (and, if symmetric, predecessors) of every node in the two parents.
  void mark_parent_edges(const Tour& p1, const Tour& p2) {
    std::fill(succ_.begin(), succ_.end(), -1);
    for (const Tour* p : {&p1, &p2}) {
      const std::size_t slot = p == &p1 ? 0 : 2;
      for (int k = 0; k < m_; ++k) {
        const auto u = static_cast<std::size_t>(p->t[static_cast<std::size_t>(k)]);
        const auto v = static_cast<std::size_t>(p->t[static_cast<std::size_t>(next(k))]);
        succ_[4 * u + slot] = static_cast<int>(v);      // u -> v
        succ_[4 * v + slot + 1] = static_cast<int>(u);  // v <- u
      }
    }
  }
  bool parent_edge(int u, int v) const {
    const auto a = static_cast<std::size_t>(u);
    if (succ_[4 * a] == v || succ_[4 * a + 2] == v) return true;
    return inst_.symmetric() && (succ_[4 * a + 1] == v || succ_[4 * a + 3] == v);
  }

  void activate(int C) {
    if (queued_[static_cast<std::size_t>(C)]) return;
    queued_[static_cast<std::size_t>(C)] = 1;
    queue_[tail_] = C;
    tail_ = tail_ + 1 == queue_.size() ? 0 : tail_ + 1;
  }
  void activate_at(const std::vector<int>& t, int k) { activate(cluster(t[static_cast<std::size_t>(k % m_)])); }

  // Tries every move around cluster C; applies the first improving one and wakes the clusters whose
  // edges it changed.
  bool improve_at(Tour& T, int C) {
    if (two_opt_at(T, C) || insertion_at(T, C)) return applied(T);
    for (int len = 2; len <= max_segment_; ++len)
      if (or_opt_at(T, C, len)) return applied(T);
    return false;
  }
  bool applied(const Tour& T) {
    if constexpr (kCheckMoves) {
      ++checked_moves_;
      const std::string bad = tour_error(inst_, T.t);
      if (!bad.empty()) throw Error("gtsp local search: a move broke the tour: " + bad);
      const double cost = tour_cost(inst_, T.t);
      if (std::abs(cost - T.cost) > 1e-6 * (1.0 + std::abs(cost)))
        throw Error("gtsp local search: a move left the cost at " + std::to_string(T.cost) + ", the tour costs " +
                    std::to_string(cost));
    }
    return true;
  }

  // Best node of every cluster for the fixed cluster order: shortest paths through the layered graph
  // of the cluster sequence, once per node of the smallest cluster (the cycle is cut there).
  bool cluster_optimize(Tour& T) {
    int s = 0;
    for (int k = 1; k < m_; ++k)
      if (cl_.size(cluster(T.t[static_cast<std::size_t>(k)])) < cl_.size(cluster(T.t[static_cast<std::size_t>(s)])))
        s = k;
    auto seq = [&](int k) { return cluster(T.t[static_cast<std::size_t>((s + k) % m_)]); };
    double best = T.cost - kEps;
    bool improved = false;
    for (const int u : cl_.members(seq(0))) {
      for (const int v : cl_.members(seq(1))) {
        dist_[static_cast<std::size_t>(v)] = c(u, v);
        pred_[static_cast<std::size_t>(v)] = u;
      }
      for (int k = 2; k < m_; ++k) {
        // Costs are non-negative, so scanning the previous layer by increasing distance can stop as soon
        // as a distance alone reaches the best found: exact, and most of the layer is skipped when the
        // distances spread more than the costs (the same minimum and, on ties, the same predecessor).
        const auto prev_layer = cl_.members(seq(k - 1));
        layer_.clear();
        for (const int w : prev_layer) layer_.emplace_back(dist_[static_cast<std::size_t>(w)], w);
        std::sort(layer_.begin(), layer_.end());
        for (const int v : cl_.members(seq(k))) {
          double dv = std::numeric_limits<double>::infinity();
          int pv = -1;
          for (const auto& [dw, w] : layer_) {
            if (dw >= dv) break;
            const double d = dw + c(w, v);
            if (d < dv) {
              dv = d;
              pv = w;
            }
          }
          dist_[static_cast<std::size_t>(v)] = dv;
          pred_[static_cast<std::size_t>(v)] = pv;
        }
      }
      for (const int v : cl_.members(seq(m_ - 1))) {
        const double total = dist_[static_cast<std::size_t>(v)] + c(v, u);
        if (total < best) {
          best = total;
          improved = true;
          // Reconstruct now: the predecessors are overwritten by the next start node.
          scratch_.assign(static_cast<std::size_t>(m_), -1);
          int w = v;
          for (int k = m_ - 1; k >= 1; --k) {
            scratch_[static_cast<std::size_t>(k)] = w;
            w = pred_[static_cast<std::size_t>(w)];
          }
          scratch_[0] = u;
          best_co_ = scratch_;
        }
      }
    }
    if (improved) {
      T.t = best_co_;
      T.cost = best;
    }
    return improved;
  }

  // Neighbour lists: for each cluster the clusters nearest to it (least cost between any of their
  // nodes, in either direction). Moves are only tried where they make an edge between neighbours.
  // Exact (all n² costs) up to kNeighbourBudget evaluations; on larger instances the least cost between
  // two clusters is taken over evenly spread representatives of each (the same number per cluster, so
  // that the evaluations stay within the budget): the lists are a heuristic's candidates, and an
  // O(n²) pass would cost more than the search itself (10^10 evaluations at 100,000 nodes).
  void build_neighbours() {
    k_ = std::min(m_ - 1, kNeighbours);
    const double inf = std::numeric_limits<double>::infinity();
    const auto mm = static_cast<std::size_t>(m_);
    std::vector<double> cd(mm * mm, inf);
    auto at = [&](int a, int b) -> double& {
      return cd[static_cast<std::size_t>(a) * mm + static_cast<std::size_t>(b)];
    };
    // Representatives per cluster: all members when the exact pass fits the budget.
    std::size_t per = std::numeric_limits<std::size_t>::max();
    if (static_cast<double>(n_) * static_cast<double>(n_) > kNeighbourBudget)
      per = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(kNeighbourBudget) / static_cast<double>(m_)));
    rep_offsets_.assign(mm + 1, 0);
    reps_.clear();
    for (int a = 0; a < m_; ++a) {
      const auto mem = cl_.members(a);
      const std::size_t r = std::min(per, mem.size());
      for (std::size_t k = 0; k < r; ++k) reps_.push_back(mem[k * mem.size() / r]);
      rep_offsets_[static_cast<std::size_t>(a) + 1] = reps_.size();
    }
    for (int a = 0; a < m_; ++a) {
      if (should_stop()) break;  // the lists stay partial: the run ends before it uses them much
      for (const int u : representatives(a)) {
        for (int b = 0; b < m_; ++b) {
          if (b == a) continue;
          double& ab = at(a, b);
          for (const int w : representatives(b)) {
            const double d = c(u, w);
            if (d < ab) ab = d;
          }
        }
      }
    }
    // Per cluster: the caller's hints, then the nearest others, k_ in all (or more when the hints are more).
    nbr_.clear();
    nbr_d_.clear();
    nbr_offsets_.assign(mm + 1, 0);
    nbr_sorted_.assign(mm, 0);
    std::vector<int> order;
    std::fill(mark_.begin(), mark_.end(), 0);
    auto sym = [&](int a, int b) { return std::min(at(a, b), at(b, a)); };
    for (int a = 0; a < m_; ++a) {
      const std::size_t first = nbr_.size();
      if (!opt_.neighbour_hints.empty()) {
        for (const int h : opt_.neighbour_hints[static_cast<std::size_t>(a)]) {
          if (h == a || mark_[static_cast<std::size_t>(h)]) continue;
          mark_[static_cast<std::size_t>(h)] = 1;
          nbr_.push_back(h);
          nbr_d_.push_back(sym(a, h));
        }
      }
      nbr_sorted_[static_cast<std::size_t>(a)] = nbr_.size();
      const auto want = static_cast<std::ptrdiff_t>(k_) - static_cast<std::ptrdiff_t>(nbr_.size() - first);
      order.clear();
      for (int b = 0; b < m_; ++b)
        if (b != a && !mark_[static_cast<std::size_t>(b)]) order.push_back(b);
      if (want > 0) {
        const auto take = std::min<std::ptrdiff_t>(want, static_cast<std::ptrdiff_t>(order.size()));
        std::partial_sort(order.begin(), order.begin() + take, order.end(),
                          [&](int x, int y) { return sym(a, x) < sym(a, y) || (sym(a, x) == sym(a, y) && x < y); });
        nbr_.insert(nbr_.end(), order.begin(), order.begin() + take);
        for (auto it = order.begin(); it != order.begin() + take; ++it) nbr_d_.push_back(sym(a, *it));
      }
      for (std::size_t k = first; k < nbr_.size(); ++k) mark_[static_cast<std::size_t>(nbr_[k])] = 0;
      nbr_offsets_[static_cast<std::size_t>(a) + 1] = nbr_.size();
    }
  }
  std::span<const int> representatives(int cidx) const {
    const std::size_t b = rep_offsets_[static_cast<std::size_t>(cidx)], e = rep_offsets_[static_cast<std::size_t>(cidx) + 1];
    return {reps_.data() + b, e - b};
  }
  // Calls f(D, d) for the neighbours D of cluster C, d the least cost between their nodes, until f returns
  // true (then true). With the gain criterion (SolverOptions::gain_criterion) only those with d < bound,
  // what the move can gain: 2-opt and or-opt, whose new edge from C would cost more, are not tried. The
  // caller's hints come first, at any distance; the solver's own are sorted by d, so the scan stops at the
  // first too far.
  template <class F>
  bool near(int C, double bound, F&& f) const {
    const std::size_t b = nbr_offsets_[static_cast<std::size_t>(C)], e = nbr_offsets_[static_cast<std::size_t>(C) + 1];
    const std::size_t sorted = nbr_sorted_[static_cast<std::size_t>(C)];
    for (std::size_t k = b; k < e; ++k) {
      if (gain_ && !(nbr_d_[k] < bound)) {
        if (k >= sorted) break;
        continue;
      }
      if (f(nbr_[k], nbr_d_[k])) return true;
    }
    return false;
  }
  std::span<const int> neighbours(int cidx) const {
    const std::size_t b = nbr_offsets_[static_cast<std::size_t>(cidx)], e = nbr_offsets_[static_cast<std::size_t>(cidx) + 1];
    return {nbr_.data() + b, e - b};
  }
  void index_positions(const std::vector<int>& t) {
    for (int k = 0; k < m_; ++k) pos_[static_cast<std::size_t>(cluster(t[static_cast<std::size_t>(k)]))] = k;
  }

  void prefix_sums(const std::vector<int>& t) {
    prefix_dirty_ = false;
    fwd_[0] = bwd_[0] = 0.0;
    for (int k = 0; k + 1 < m_; ++k) {
      const auto a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>(k) + 1];
      fwd_[static_cast<std::size_t>(k) + 1] = fwd_[static_cast<std::size_t>(k)] + c(a, b);
      bwd_[static_cast<std::size_t>(k) + 1] = bwd_[static_cast<std::size_t>(k)] + c(b, a);
    }
  }

  // 2-opt move on positions lo < hi: edges (t_lo, t_lo+1) and (t_hi, t_hi+1) become (t_lo, t_hi) and
  // (t_lo+1, t_hi+1), the segment between reversed. For asymmetric costs the reversed segment's cost
  // comes from prefix sums of the forward and backward edge costs. Applies the move if it improves.
  bool try_two_opt(Tour& T, int x, int y) {
    const int lo = std::min(x, y), hi = std::max(x, y);
    if (hi - lo < 2 || (lo == 0 && hi == m_ - 1)) return false;
    auto& t = T.t;
    const int a = t[static_cast<std::size_t>(lo)], b = t[static_cast<std::size_t>(lo) + 1];
    const int cj = t[static_cast<std::size_t>(hi)], d = t[static_cast<std::size_t>(next(hi))];
    double delta = c(a, cj) + c(b, d) - c(a, b) - c(cj, d);
    if (delta >= -kEps && inst_.symmetric()) return false;
    if (!inst_.symmetric()) {
      if (prefix_dirty_) prefix_sums(t);
      delta += (bwd_[static_cast<std::size_t>(hi)] - bwd_[static_cast<std::size_t>(lo) + 1]) -
               (fwd_[static_cast<std::size_t>(hi)] - fwd_[static_cast<std::size_t>(lo) + 1]);
      if (delta >= -kEps) return false;
    }
    std::reverse(t.begin() + lo + 1, t.begin() + hi + 1);
    T.cost += delta;
    changed(t);
    for (const int k : {lo, lo + 1, hi, hi + 1}) activate_at(t, k);
    return true;
  }

  // 2-opt moves that make an edge from cluster C to a neighbouring cluster (after both of their
  // successors, or before both of their predecessors). With the gain criterion, only where the new edge
  // C–D costs less than the edge it replaces at C (the successor's for the first move, the predecessor's
  // for the second): on symmetric costs one of the two new edges of an improving 2-opt move does, and
  // each end is searched from its own cluster, so no improving move between neighbours is lost.
  bool two_opt_at(Tour& T, int C) {
    if (m_ < 4) return false;
    const auto& t = T.t;
    const int i = pos_[static_cast<std::size_t>(C)];
    double succ = 0, pred = 0;  // the edges at C: looked up only for the criterion
    if (gain_) {
      succ = c(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(next(i))]);
      pred = c(t[static_cast<std::size_t>(prev(i))], t[static_cast<std::size_t>(i)]);
    }
    return near(C, std::max(succ, pred), [&](int D, double d) {
      const int j = pos_[static_cast<std::size_t>(D)];
      return ((!gain_ || d < succ) && try_two_opt(T, i, j)) ||
             ((!gain_ || d < pred) && try_two_opt(T, prev(i), prev(j)));
    });
  }

  // Cluster insertion: take cluster C out and put it back where it is cheapest, with its cheapest node
  // there (back in the same place with another node is node re-selection). Places tried: the old one
  // and those next to a neighbouring cluster.
  bool insertion_at(Tour& T, int C) {
    if (m_ < 3) return false;
    auto& t = T.t;
    const int i = pos_[static_cast<std::size_t>(C)];
    const int v = t[static_cast<std::size_t>(i)];
    const int p = t[static_cast<std::size_t>(prev(i))];
    const int q = t[static_cast<std::size_t>(next(i))];
    const double gain = c(p, v) + c(v, q) - c(p, q);
    double best = gain - kEps;
    int best_k = -1;  // insert after position best_k (a position of the tour without v)
    int best_u = -1;
    const auto mem = cl_.members(C);
    auto try_edge = [&](int k) {
      if (k == i) return;  // the edge (v, q) does not exist once v is out
      const int x = t[static_cast<std::size_t>(k)];
      const int y = next(k) == i ? q : t[static_cast<std::size_t>(next(k))];
      const double cxy = c(x, y);
      for (const int u : mem) {
        const double ins = c(x, u) + c(u, y) - cxy;
        if (ins < best) {
          best = ins;
          best_k = k;
          best_u = u;
        }
      }
    };
    try_edge(prev(i));
    for (const int D : neighbours(C)) {  // every neighbour: under the gain criterion tours got worse
      const int j = pos_[static_cast<std::size_t>(D)];
      try_edge(j);
      try_edge(prev(j));
    }
    if (best_k < 0) return false;
    const int x = t[static_cast<std::size_t>(best_k)];
    t.erase(t.begin() + i);
    const int xpos = best_k < i ? best_k : best_k - 1;
    t.insert(t.begin() + xpos + 1, best_u);
    T.cost += best - gain;
    changed(t);
    for (const int w : {p, q, x}) activate(cluster(w));
    activate_at(t, pos_[static_cast<std::size_t>(C)] + 1);
    return true;
  }

  // Or-opt: move a segment of `len` consecutive clusters that starts or ends at cluster C between two
  // other neighbours, in either orientation, keeping its nodes; places tried are next to clusters
  // neighbouring the segment's ends (with the gain criterion, those nearer to the end than what taking the
  // segment out saves: the new edge at that end would cost more).
  bool or_opt_at(Tour& T, int C, int len) {
    if (m_ < len + 3) return false;
    auto& t = T.t;
    for (const int first :
         {pos_[static_cast<std::size_t>(C)], (pos_[static_cast<std::size_t>(C)] - len + 1 + m_) % m_}) {
      const int i = first;
      const int s0 = t[static_cast<std::size_t>(i)];
      const int sl = t[static_cast<std::size_t>((i + len - 1) % m_)];
      const int p = t[static_cast<std::size_t>(prev(i))];
      const int q = t[static_cast<std::size_t>((i + len) % m_)];
      double fin = 0.0, rin = 0.0;  // the segment's inner edges, forward and reversed
      for (int k = 0; k + 1 < len; ++k) {
        const int a = t[static_cast<std::size_t>((i + k) % m_)], b = t[static_cast<std::size_t>((i + k + 1) % m_)];
        fin += c(a, b);
        rin += c(b, a);
      }
      const double gain = c(p, s0) + c(sl, q) - c(p, q);
      double best = gain - kEps;
      int best_k = -1;
      bool best_rev = false;
      auto try_edge = [&](int k) {
        if ((k - prev(i) + m_) % m_ <= len) return;  // an edge touching the segment
        const int x = t[static_cast<std::size_t>(k)], y = t[static_cast<std::size_t>(next(k))];
        const double cxy = c(x, y);
        const double f = c(x, s0) + c(sl, y) - cxy;
        if (f < best) {
          best = f;
          best_k = k;
          best_rev = false;
        }
        const double r = c(x, sl) + c(s0, y) - cxy + (rin - fin);
        if (r < best) {
          best = r;
          best_k = k;
          best_rev = true;
        }
      };
      for (const int end : {s0, sl}) {
        near(cluster(end), gain, [&](int D, double) {
          const int j = pos_[static_cast<std::size_t>(D)];
          try_edge(j);
          try_edge(prev(j));
          return false;
        });
      }
      if (best_k >= 0) {
        const int x = t[static_cast<std::size_t>(best_k)], y = t[static_cast<std::size_t>(next(best_k))];
        move_segment(t, i, len, best_k, best_rev);
        T.cost += best - gain;
        changed(t);
        for (const int w : {p, q, x, y, s0, sl}) activate(cluster(w));
        return true;
      }
    }
    return false;
  }

  // After any change of the tour: positions are re-indexed now, prefix sums when next needed.
  void changed(const std::vector<int>& t) {
    index_positions(t);
    prefix_dirty_ = true;
  }

  // Moves the segment t[i..i+len-1] (cyclic) to just after position k (outside the segment).
  void move_segment(std::vector<int>& t, int i, int len, int k, bool reversed) {
    scratch_.clear();
    // The rest of the tour, starting right after the segment, ending at its predecessor.
    for (int step = 0; step < m_ - len; ++step) {
      const int pos = (i + len + step) % m_;
      scratch_.push_back(t[static_cast<std::size_t>(pos)]);
      if (pos == k) {
        for (int s = 0; s < len; ++s) {
          const int off = reversed ? len - 1 - s : s;
          scratch_.push_back(t[static_cast<std::size_t>((i + off) % m_)]);
        }
      }
    }
    t.swap(scratch_);
  }

  // ---- evolution -------------------------------------------------------------------------------

  // A sum of mixed edge codes: the same for every rotation of a tour (and its reversal when costs
  // are symmetric), so that copies are recognised however they are written.
  std::uint64_t edge_hash(const std::vector<int>& t) const {
    std::uint64_t h = 0;
    for (int k = 0; k < m_; ++k) {
      auto a = static_cast<std::uint64_t>(t[static_cast<std::size_t>(k)]);
      auto b = static_cast<std::uint64_t>(t[static_cast<std::size_t>(next(k))]);
      if (inst_.symmetric() && b < a) std::swap(a, b);
      std::uint64_t x = (a << 32) ^ b ^ 0x9E3779B97F4A7C15ULL;
      x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
      x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
      h += x ^ (x >> 31);
    }
    return h;
  }
  static bool contains(const std::vector<Tour>& pop, const Tour& t) {
    return std::any_of(pop.begin(), pop.end(),
                       [&t](const Tour& p) { return p.hash == t.hash && std::abs(p.cost - t.cost) <= kEps; });
  }
  // Copies are kept out of the population: they would crowd out diversity.
  static bool add_unique(std::vector<Tour>& pop, const Tour& t) {
    if (contains(pop, t)) return false;
    pop.push_back(t);
    return true;
  }

  Tour polished(Tour t) {
    local_search(t);
    t.hash = edge_hash(t.t);
    consider_best(t);
    return t;
  }

  void fill_population() {
    int attempts = 0;
    while (static_cast<int>(population_.size()) < pop_size_ && attempts < 4 * pop_size_ && !should_stop()) {
      ++attempts;
      Tour t = polished(attempts % 2 == 1 ? nearest_neighbour_tour() : random_tour());
      add_unique(population_, t);
    }
    if (best_.t.empty()) {
      // The limit stopped the solver before a single tour was polished (e.g. the neighbour lists took the
      // whole time limit): it still returns a tour, unimproved.
      Tour t = random_tour();
      t.hash = edge_hash(t.t);
      consider_best(t);
    }
    if (population_.empty()) population_.push_back(best_);
    sort_population();
  }

  void sort_population() {
    std::stable_sort(population_.begin(), population_.end(),
                     [](const Tour& a, const Tour& b) { return a.cost < b.cost; });
  }

  const Tour& tournament() {
    const auto a = rng_.below(population_.size()), b = rng_.below(population_.size());
    return population_[std::min(a, b)];  // the population is sorted: the lower index is the fitter
  }

  // Ordered crossover on the cyclic cluster sequence: a random segment of p1 (with p1's nodes), then
  // the other clusters in the order p2 visits them after the segment's last cluster (with p2's nodes).
  Tour crossover(const Tour& p1, const Tour& p2) {
    Tour child;
    const auto start = static_cast<int>(rng_.below(static_cast<std::uint64_t>(m_)));
    const int len = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(m_ - 1)));
    std::fill(mark_.begin(), mark_.end(), 0);
    for (int k = 0; k < len; ++k) {
      const int v = p1.t[static_cast<std::size_t>((start + k) % m_)];
      child.t.push_back(v);
      mark_[static_cast<std::size_t>(cluster(v))] = 1;
    }
    const int last = cluster(child.t.back());
    int j = 0;
    while (cluster(p2.t[static_cast<std::size_t>(j)]) != last) ++j;
    for (int step = 1; step <= m_; ++step) {
      const int v = p2.t[static_cast<std::size_t>((j + step) % m_)];
      if (!mark_[static_cast<std::size_t>(cluster(v))]) {
        child.t.push_back(v);
        mark_[static_cast<std::size_t>(cluster(v))] = 1;
      }
    }
    child.cost = tour_cost(inst_, child.t);
    return child;
  }

  // Double bridge (A B C D -> A C B D) on the cluster order, with fresh random nodes at the joints.
  void mutate(Tour& t) {
    if (m_ < 8) {
      const auto a = rng_.below(static_cast<std::uint64_t>(m_)), b = rng_.below(static_cast<std::uint64_t>(m_));
      std::swap(t.t[a], t.t[b]);
    } else {
      int cut[3];
      for (;;) {
        for (int& x : cut) x = 1 + static_cast<int>(rng_.below(static_cast<std::uint64_t>(m_ - 1)));
        std::sort(cut, cut + 3);
        if (cut[0] < cut[1] && cut[1] < cut[2]) break;
      }
      scratch_.assign(t.t.begin(), t.t.begin() + cut[0]);
      scratch_.insert(scratch_.end(), t.t.begin() + cut[1], t.t.begin() + cut[2]);
      scratch_.insert(scratch_.end(), t.t.begin() + cut[0], t.t.begin() + cut[1]);
      scratch_.insert(scratch_.end(), t.t.begin() + cut[2], t.t.end());
      t.t.swap(scratch_);
    }
    t.cost = tour_cost(inst_, t.t);
  }

  void generation() {
    std::vector<Tour> offspring;
    offspring.reserve(static_cast<std::size_t>(pop_size_));
    for (int k = 0; k < pop_size_ && !should_stop(); ++k) {
      const Tour& p1 = tournament();
      const Tour& p2 = tournament();
      Tour child = crossover(p1, p2);
      if (rng_.uniform01() < 0.1) mutate(child);
      local_search(child, &p1, &p2);
      child.hash = edge_hash(child.t);
      consider_best(child);
      if (!contains(population_, child)) add_unique(offspring, child);
    }
    for (auto& o : offspring) population_.push_back(std::move(o));
    sort_population();
    if (static_cast<int>(population_.size()) > pop_size_) population_.resize(static_cast<std::size_t>(pop_size_));
  }

  // Restarts alternate between a fresh population (the best tour is kept aside, not in it: a
  // population that converged on a poor region escapes it) and one around the best tour (perturbed
  // copies of it beside fresh tours, to intensify around it).
  void restart() {
    ++stats_.restarts;
    population_.clear();
    const bool around_best = stats_.restarts % 2 == 0;
    if (around_best) population_.push_back(best_);
    for (int k = static_cast<int>(population_.size()); k < pop_size_ && !should_stop(); ++k) {
      Tour t = best_;
      if (around_best && k % 3 == 1) {
        mutate(t);
        mutate(t);
      } else {
        t = k % 2 == 0 ? random_tour() : nearest_neighbour_tour();
      }
      add_unique(population_, polished(std::move(t)));
    }
    if (best_.t.empty()) {
      // The limit stopped the solver before a single tour was polished (e.g. the neighbour lists took the
      // whole time limit): it still returns a tour, unimproved.
      Tour t = random_tour();
      t.hash = edge_hash(t.t);
      consider_best(t);
    }
    if (population_.empty()) population_.push_back(best_);
    sort_population();
  }

  const Instance<Cost>& inst_;
  const SolverOptions& opt_;
  const Clustering& cl_;
  int m_;
  int n_;
  Rng rng_;
  double start_;  // seconds on the chosen clock
  int pop_size_ = 10;
  int k_ = 0;            // neighbours per cluster
  int max_segment_ = 3;  // longest segment or-opt moves
  std::vector<int> nbr_;                  // neighbour lists, cluster after cluster
  std::vector<std::size_t> nbr_offsets_;  // cluster c's neighbours: nbr_[nbr_offsets_[c] .. [c + 1])
  std::vector<double> nbr_d_;             // per neighbour entry: the least cost between the two clusters
  std::vector<std::size_t> nbr_sorted_;   // cluster c's own (sorted) neighbours start at nbr_sorted_[c]
  bool gain_ = true;                      // SolverOptions::gain_criterion, on symmetric costs
  std::vector<int> reps_;                 // representatives of every cluster, cluster after cluster
  std::vector<std::size_t> rep_offsets_;  // cluster c's representatives: reps_[rep_offsets_[c] .. [c + 1])
  int restart_after_ = 20;
  bool stopped_ = false;
  SolverStats stats_;
  Tour best_;
  std::vector<Tour> population_;
  // Scratch, reused across local searches.
  std::vector<double> dist_;
  std::vector<int> pred_;
  std::vector<std::pair<double, int>> layer_;  // cluster optimisation: a layer's (distance, node), sorted
  std::vector<double> fwd_, bwd_;
  std::vector<int> pos_;
  std::vector<int> scratch_;
  std::vector<int> scratch_nodes_;
  std::vector<int> queue_;           // ring buffer of active clusters
  std::size_t head_ = 0, tail_ = 0;  // queue_ holds m + 1 slots, so head_ == tail_ means empty
  std::vector<char> queued_;
  std::vector<int> succ_;  // per node: successor, predecessor in parent 1, then in parent 2
  bool prefix_dirty_ = true;
  std::vector<int> best_co_;
  std::vector<char> mark_;
  std::int64_t checked_moves_ = 0;  // kCheckMoves only
};

}  // namespace laserseq::gtsp::detail

namespace laserseq::gtsp {

template <CostFunction Cost>
Solution solve(const Instance<Cost>& inst, const SolverOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw Error("gtsp::solve: invalid options: " + why);
  if (!options.warm_start.empty()) {
    const std::string bad = tour_error(inst, options.warm_start);
    if (!bad.empty()) throw Error("gtsp::solve: the warm start is not a tour of the instance: " + bad);
  }
  if (!options.neighbour_hints.empty()) {
    const int m = inst.cluster_count();
    if (static_cast<int>(options.neighbour_hints.size()) != m)
      throw Error("gtsp::solve: neighbour_hints has " + std::to_string(options.neighbour_hints.size()) +
                  " lists, the instance has " + std::to_string(m) + " clusters");
    for (std::size_t c = 0; c < options.neighbour_hints.size(); ++c)
      for (const int d : options.neighbour_hints[c])
        if (d < 0 || d >= m)
          throw Error("gtsp::solve: neighbour_hints of cluster " + std::to_string(c + 1) + " names cluster " +
                      std::to_string(d + 1) + ", the instance has " + std::to_string(m));
  }
  detail::Memetic<Cost> engine(inst, options);
  return engine.run();
}

}  // namespace laserseq::gtsp
