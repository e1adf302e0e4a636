#pragma once
// The memetic E-GTSP solver behind laserseq::gtsp::solve. Private: include laserseq/gtsp/solver.hpp.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/gtsp/instance.hpp"

namespace laserseq::gtsp::detail {

/// One run of the memetic algorithm. Holds the scratch buffers, so that local search allocates
/// nothing per move. Not thread-safe; one object per run.
template <CostFunction Cost>
class Memetic {
 public:
  Memetic(const Instance<Cost>& inst, const SolverOptions& opt)
      : inst_(inst),
        opt_(opt),
        cl_(inst.clustering()),
        m_(inst.cluster_count()),
        n_(inst.node_count()),
        rng_(opt.seed),
        start_(Clock::now()) {
    dist_.resize(static_cast<std::size_t>(n_));
    pred_.resize(static_cast<std::size_t>(n_));
    fwd_.resize(static_cast<std::size_t>(m_) + 1);
    bwd_.resize(static_cast<std::size_t>(m_) + 1);
    pos_.resize(static_cast<std::size_t>(m_));
    scratch_.reserve(static_cast<std::size_t>(m_));
    mark_.resize(static_cast<std::size_t>(m_));
    pop_size_ = opt.population_size > 0 ? opt.population_size : 10 + std::min(m_, 200) / 20;
    restart_after_ = opt.restart_after > 0 ? opt.restart_after : 10 + std::min(m_, 200) / 10;
  }

  Solution run() {
    Solution sol;
    if (m_ == 1) return single_cluster();
    if (!opt_.warm_start.empty()) {
      Tour w{opt_.warm_start, 0.0};
      w.cost = tour_cost(inst_, w.t);
      consider_best(w);
      local_search(w);
      add_unique(population_, w);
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
  using Clock = std::chrono::steady_clock;
  struct Tour {
    std::vector<int> t;
    double cost = std::numeric_limits<double>::infinity();
  };
  static constexpr double kEps = 1e-9;

  double c(int i, int j) const { return static_cast<double>(inst_.cost()(i, j)); }
  int cluster(int v) const { return cl_.cluster_of(v); }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  int next(int k) const { return k + 1 == m_ ? 0 : k + 1; }
  int prev(int k) const { return k == 0 ? m_ - 1 : k - 1; }

  void stop(StopReason r) {
    if (!stopped_) {
      stopped_ = true;
      stats_.stop_reason = r;
    }
  }
  // Time and target are checked after every local search, so that a run never overshoots its time
  // limit by more than one local search.
  bool should_stop() {
    if (stopped_) return true;
    if (best_.cost <= opt_.target + kEps) stop(StopReason::Target);
    else if (elapsed() >= opt_.time_limit) stop(StopReason::TimeLimit);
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
    std::vector<int> order(static_cast<std::size_t>(m_));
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
  // cluster not yet visited.
  Tour nearest_neighbour_tour() {
    Tour r;
    std::fill(mark_.begin(), mark_.end(), 0);
    int v = static_cast<int>(rng_.below(static_cast<std::uint64_t>(n_)));
    r.t.push_back(v);
    mark_[static_cast<std::size_t>(cluster(v))] = 1;
    for (int k = 1; k < m_; ++k) {
      double best = std::numeric_limits<double>::infinity();
      int arg = -1;
      for (int cidx = 0; cidx < m_; ++cidx) {
        if (mark_[static_cast<std::size_t>(cidx)]) continue;
        for (const int u : cl_.members(cidx)) {
          const double d = c(v, u);
          if (d < best) {
            best = d;
            arg = u;
          }
        }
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

  void local_search(Tour& T) {
    ++stats_.local_searches;
    cluster_optimize(T);
    bool improved = true;
    while (improved) {
      improved = false;
      if (two_opt(T)) improved = true;
      if (or_opt(T)) improved = true;
      if (insertion(T)) improved = true;
      if (!improved) improved = cluster_optimize(T);
    }
    T.cost = tour_cost(inst_, T.t);  // drop rounding drift of the incremental updates
  }

  // Best node of every cluster for the fixed cluster order: shortest paths through the layered graph
  // of the cluster sequence, once per node of the smallest cluster (the cycle is cut there).
  bool cluster_optimize(Tour& T) {
    int s = 0;
    for (int k = 1; k < m_; ++k)
      if (cl_.size(cluster(T.t[static_cast<std::size_t>(k)])) < cl_.size(cluster(T.t[static_cast<std::size_t>(s)]))) s = k;
    auto seq = [&](int k) { return cluster(T.t[static_cast<std::size_t>((s + k) % m_)]); };
    double best = T.cost - kEps;
    bool improved = false;
    for (const int u : cl_.members(seq(0))) {
      for (const int v : cl_.members(seq(1))) {
        dist_[static_cast<std::size_t>(v)] = c(u, v);
        pred_[static_cast<std::size_t>(v)] = u;
      }
      for (int k = 2; k < m_; ++k) {
        const auto prev_layer = cl_.members(seq(k - 1));
        for (const int v : cl_.members(seq(k))) {
          double dv = std::numeric_limits<double>::infinity();
          int pv = -1;
          for (const int w : prev_layer) {
            const double d = dist_[static_cast<std::size_t>(w)] + c(w, v);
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

  void prefix_sums(const std::vector<int>& t) {
    fwd_[0] = bwd_[0] = 0.0;
    for (int k = 0; k + 1 < m_; ++k) {
      const auto a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>(k) + 1];
      fwd_[static_cast<std::size_t>(k) + 1] = fwd_[static_cast<std::size_t>(k)] + c(a, b);
      bwd_[static_cast<std::size_t>(k) + 1] = bwd_[static_cast<std::size_t>(k)] + c(b, a);
    }
  }

  // 2-opt: replace edges (t_i, t_i+1) and (t_j, t_j+1) with (t_i, t_j) and (t_i+1, t_j+1), reversing the
  // segment between. For asymmetric costs the reversed segment's cost comes from the prefix sums.
  bool two_opt(Tour& T) {
    if (m_ < 4) return false;
    const bool asym = !inst_.symmetric();
    auto& t = T.t;
    bool any = false;
    bool improved = true;
    while (improved) {
      improved = false;
      if (asym) prefix_sums(t);
      for (int i = 0; i < m_ - 2; ++i) {
        const int a = t[static_cast<std::size_t>(i)];
        int b = t[static_cast<std::size_t>(i) + 1];
        double cab = c(a, b);
        const int jmax = i == 0 ? m_ - 2 : m_ - 1;
        for (int j = i + 2; j <= jmax; ++j) {
          const int cj = t[static_cast<std::size_t>(j)];
          const int d = t[static_cast<std::size_t>(next(j))];
          double delta = c(a, cj) + c(b, d) - cab - c(cj, d);
          if (asym) {
            delta += (bwd_[static_cast<std::size_t>(j)] - bwd_[static_cast<std::size_t>(i) + 1]) -
                     (fwd_[static_cast<std::size_t>(j)] - fwd_[static_cast<std::size_t>(i) + 1]);
          }
          if (delta < -kEps) {
            std::reverse(t.begin() + i + 1, t.begin() + j + 1);
            T.cost += delta;
            improved = any = true;
            if (asym) prefix_sums(t);
            b = t[static_cast<std::size_t>(i) + 1];
            cab = c(a, b);
          }
        }
      }
    }
    return any;
  }

  // Cluster insertion: take a cluster out and put it back where it is cheapest, with its cheapest
  // node there (putting it back in the same place with another node is node re-selection).
  bool insertion(Tour& T) {
    if (m_ < 3) return false;
    auto& t = T.t;
    bool any = false;
    scratch_order_.resize(static_cast<std::size_t>(m_));
    std::iota(scratch_order_.begin(), scratch_order_.end(), 0);
    shuffle(scratch_order_);
    for (const int cidx : scratch_order_) {
      int i = 0;
      while (cluster(t[static_cast<std::size_t>(i)]) != cidx) ++i;
      const int v = t[static_cast<std::size_t>(i)];
      const int p = t[static_cast<std::size_t>(prev(i))];
      const int q = t[static_cast<std::size_t>(next(i))];
      const double gain = c(p, v) + c(v, q) - c(p, q);
      double best = gain - kEps;
      int best_k = -1;  // insert after position best_k (a position in the tour without v)
      int best_u = -1;
      const auto mem = cl_.members(cidx);
      for (int k = 0; k < m_; ++k) {
        if (k == i) continue;  // edge (v, q) does not exist once v is out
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
      }
      if (best_k >= 0) {
        const int x = t[static_cast<std::size_t>(best_k)];
        t.erase(t.begin() + i);
        const auto xpos = std::find(t.begin(), t.end(), x) - t.begin();
        t.insert(t.begin() + xpos + 1, best_u);
        T.cost += best - gain;
        any = true;
      }
    }
    return any;
  }

  // Or-opt: move a segment of 2 or 3 consecutive clusters between two other neighbours, in either
  // orientation, keeping its nodes.
  bool or_opt(Tour& T) {
    bool any = false;
    auto& t = T.t;
    for (int len = 2; len <= 3; ++len) {
      if (m_ < len + 3) break;
      for (int i = 0; i < m_; ++i) {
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
        // Edges (x, y) outside the segment: from position i+len to i-2 (cyclically).
        for (int step = 0; step < m_ - len - 1; ++step) {
          const int k = (i + len + step) % m_;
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
        }
        if (best_k >= 0) {
          move_segment(t, i, len, best_k, best_rev);
          T.cost += best - gain;
          any = true;
        }
      }
    }
    return any;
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

  static bool has_cost(const std::vector<Tour>& pop, double cost) {
    return std::any_of(pop.begin(), pop.end(), [cost](const Tour& p) { return std::abs(p.cost - cost) <= kEps; });
  }
  // Tours of equal cost are taken for copies of one another: keeping one keeps the population diverse.
  static bool add_unique(std::vector<Tour>& pop, const Tour& t) {
    if (has_cost(pop, t.cost)) return false;
    pop.push_back(t);
    return true;
  }

  Tour polished(Tour t) {
    local_search(t);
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
    if (population_.empty()) population_.push_back(best_);
    sort_population();
  }

  void sort_population() {
    std::stable_sort(population_.begin(), population_.end(), [](const Tour& a, const Tour& b) { return a.cost < b.cost; });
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
      child = polished(std::move(child));
      if (!has_cost(population_, child.cost)) add_unique(offspring, child);
    }
    for (auto& o : offspring) population_.push_back(std::move(o));
    sort_population();
    if (static_cast<int>(population_.size()) > pop_size_) population_.resize(static_cast<std::size_t>(pop_size_));
  }

  // Keep the best tour; refill the population with perturbed copies of it and with fresh tours.
  void restart() {
    ++stats_.restarts;
    population_.clear();
    population_.push_back(best_);
    for (int k = 1; k < pop_size_ && !should_stop(); ++k) {
      Tour t = best_;
      if (k % 2 == 1) {
        mutate(t);
        mutate(t);
      } else {
        t = k % 4 == 0 ? random_tour() : nearest_neighbour_tour();
      }
      add_unique(population_, polished(std::move(t)));
    }
    sort_population();
  }

  const Instance<Cost>& inst_;
  const SolverOptions& opt_;
  const Clustering& cl_;
  int m_;
  int n_;
  Rng rng_;
  Clock::time_point start_;
  int pop_size_ = 10;
  int restart_after_ = 20;
  bool stopped_ = false;
  SolverStats stats_;
  Tour best_;
  std::vector<Tour> population_;
  // Scratch, reused across local searches.
  std::vector<double> dist_;
  std::vector<int> pred_;
  std::vector<double> fwd_, bwd_;
  std::vector<int> pos_;
  std::vector<int> scratch_;
  std::vector<int> scratch_order_;
  std::vector<int> best_co_;
  std::vector<char> mark_;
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
  detail::Memetic<Cost> engine(inst, options);
  return engine.run();
}

}  // namespace laserseq::gtsp
