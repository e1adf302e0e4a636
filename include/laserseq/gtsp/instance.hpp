#pragma once
/// @file
/// The E-GTSP instance model: n nodes partitioned into m clusters, and a cost between nodes.

#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/gtsp/concepts.hpp"

namespace laserseq::gtsp {

/// A partition of the nodes 0..n-1 into clusters 0..m-1: every node in exactly one cluster, no cluster
/// empty. Immutable after construction; safe to share between threads.
class Clustering {
 public:
  Clustering() = default;

  /// Builds the partition from the member lists of each cluster. Throws `Error` naming the node and the
  /// clusters when a node is in two clusters, in none, out of range, or a cluster is empty.
  Clustering(int node_count, const std::vector<std::vector<int>>& clusters) {
    if (node_count <= 0) throw Error("E-GTSP instance: node count must be positive, got " + std::to_string(node_count));
    if (clusters.empty()) throw Error("E-GTSP instance: no clusters");
    cluster_of_.assign(static_cast<std::size_t>(node_count), -1);
    offsets_.reserve(clusters.size() + 1);
    offsets_.push_back(0);
    members_.reserve(static_cast<std::size_t>(node_count));
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      if (clusters[c].empty()) throw Error("E-GTSP instance: cluster " + std::to_string(c + 1) + " is empty");
      for (const int v : clusters[c]) {
        if (v < 0 || v >= node_count) {
          throw Error("E-GTSP instance: cluster " + std::to_string(c + 1) + " names node " + std::to_string(v + 1) +
                      ", outside 1.." + std::to_string(node_count));
        }
        int& owner = cluster_of_[static_cast<std::size_t>(v)];
        if (owner >= 0) {
          throw Error("E-GTSP instance: node " + std::to_string(v + 1) + " is in cluster " + std::to_string(owner + 1) +
                      " and in cluster " + std::to_string(c + 1));
        }
        owner = static_cast<int>(c);
        members_.push_back(v);
      }
      offsets_.push_back(static_cast<int>(members_.size()));
    }
    for (int v = 0; v < node_count; ++v) {
      if (cluster_of_[static_cast<std::size_t>(v)] < 0) {
        throw Error("E-GTSP instance: node " + std::to_string(v + 1) + " is in no cluster");
      }
    }
  }

  /// Number of nodes n.
  [[nodiscard]] int node_count() const noexcept { return static_cast<int>(cluster_of_.size()); }
  /// Number of clusters m.
  [[nodiscard]] int cluster_count() const noexcept { return static_cast<int>(offsets_.size()) - 1; }
  /// The cluster node v belongs to.
  [[nodiscard]] int cluster_of(int v) const noexcept { return cluster_of_[static_cast<std::size_t>(v)]; }
  /// The nodes of cluster c, in the order they were given.
  [[nodiscard]] std::span<const int> members(int c) const noexcept {
    return {
        members_.data() + offsets_[static_cast<std::size_t>(c)],
        static_cast<std::size_t>(offsets_[static_cast<std::size_t>(c) + 1] - offsets_[static_cast<std::size_t>(c)])};
  }
  /// Number of nodes in cluster c.
  [[nodiscard]] int size(int c) const noexcept {
    return offsets_[static_cast<std::size_t>(c) + 1] - offsets_[static_cast<std::size_t>(c)];
  }
  /// The member lists, as given to the constructor.
  [[nodiscard]] std::vector<std::vector<int>> to_lists() const {
    std::vector<std::vector<int>> out;
    for (int c = 0; c < cluster_count(); ++c) out.emplace_back(members(c).begin(), members(c).end());
    return out;
  }

 private:
  std::vector<int> cluster_of_;
  std::vector<int> offsets_;
  std::vector<int> members_;
};

/// A dense n×n cost matrix, row-major: `(*this)(i, j)` is the cost from i to j.
class DenseCost {
 public:
  DenseCost() = default;
  /// An n×n matrix filled with `value`.
  explicit DenseCost(int n, double value = 0.0)
      : n_(n), w_(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), value) {}
  /// Tabulates any cost function over n nodes (the diagonal is set to 0).
  template <CostFunction C>
  static DenseCost tabulate(int n, const C& cost) {
    DenseCost d(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d.at(i, j) = i == j ? 0.0 : static_cast<double>(cost(i, j));
    return d;
  }

  /// Cost from i to j.
  double operator()(int i, int j) const noexcept { return w_[index(i, j)]; }
  /// Mutable access to the cost from i to j.
  double& at(int i, int j) noexcept { return w_[index(i, j)]; }
  /// Matrix order n.
  [[nodiscard]] int size() const noexcept { return n_; }
  /// True when cost(i, j) == cost(j, i) for every pair.
  [[nodiscard]] bool is_symmetric() const noexcept {
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j)
        if ((*this)(i, j) != (*this)(j, i)) return false;
    return true;
  }

 private:
  [[nodiscard]] std::size_t index(int i, int j) const noexcept {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(j);
  }
  int n_ = 0;
  std::vector<double> w_;
};

/// Whether an instance's costs are symmetric (the solver then uses reversal moves freely).
enum class Symmetry { Symmetric, Asymmetric };

/// An E-GTSP instance: a clustering and a cost function. Find a cycle that visits exactly one node of
/// every cluster at least total cost. Immutable; safe to share between threads when `Cost` is.
template <CostFunction Cost>
class Instance {
 public:
  /// An instance over `clustering` with `cost`. `symmetry` tells the solver whether reversing a path
  /// keeps its cost (it then uses cheaper moves); say `Asymmetric` when unsure.
  Instance(Clustering clustering, Cost cost, Symmetry symmetry, std::string name = {})
      : clustering_(std::move(clustering)), cost_(std::move(cost)), symmetry_(symmetry), name_(std::move(name)) {}

  /// The partition of the nodes.
  [[nodiscard]] const Clustering& clustering() const noexcept { return clustering_; }
  /// The cost function.
  [[nodiscard]] const Cost& cost() const noexcept { return cost_; }
  /// Cost from node i to node j.
  [[nodiscard]] double cost(int i, int j) const { return static_cast<double>(cost_(i, j)); }
  /// Number of nodes n.
  [[nodiscard]] int node_count() const noexcept { return clustering_.node_count(); }
  /// Number of clusters m.
  [[nodiscard]] int cluster_count() const noexcept { return clustering_.cluster_count(); }
  /// Whether costs are symmetric.
  [[nodiscard]] bool symmetric() const noexcept { return symmetry_ == Symmetry::Symmetric; }
  /// The instance's name (from its file, or given by the caller).
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  Clustering clustering_;
  Cost cost_;
  Symmetry symmetry_;
  std::string name_;
};

/// An instance with a dense cost matrix, as read from a GTSPLIB file.
using DenseInstance = Instance<DenseCost>;

/// Why a tour is not a valid E-GTSP tour of an instance; empty when it is.
template <CostFunction Cost>
std::string tour_error(const Instance<Cost>& inst, std::span<const int> tour) {
  const int m = inst.cluster_count();
  if (static_cast<int>(tour.size()) != m) {
    return "tour has " + std::to_string(tour.size()) + " nodes, the instance has " + std::to_string(m) + " clusters";
  }
  std::vector<char> seen(static_cast<std::size_t>(m), 0);
  for (std::size_t k = 0; k < tour.size(); ++k) {
    const int v = tour[k];
    if (v < 0 || v >= inst.node_count())
      return "tour position " + std::to_string(k + 1) + ": no node " + std::to_string(v + 1);
    const int c = inst.clustering().cluster_of(v);
    if (seen[static_cast<std::size_t>(c)]) {
      return "tour position " + std::to_string(k + 1) + ": node " + std::to_string(v + 1) + " visits cluster " +
             std::to_string(c + 1) + " a second time";
    }
    seen[static_cast<std::size_t>(c)] = 1;
  }
  return {};
}

/// The cost of the closed tour (including the edge from the last node back to the first); 0 for one node.
template <CostFunction Cost>
double tour_cost(const Instance<Cost>& inst, std::span<const int> tour) {
  if (tour.size() < 2) return 0.0;  // a single node: no edge (cost(i, i) is never asked for)
  double sum = 0.0;
  for (std::size_t k = 0; k < tour.size(); ++k) sum += inst.cost(tour[k], tour[(k + 1) % tour.size()]);
  return sum;
}

}  // namespace laserseq::gtsp
