// Random small configuration E-GTSPs for the tests of step 4's search and bound: a weighted per-joint
// maximum metric (declared monotone and symmetric), a metric that declares nothing, and a generator that
// lays the graph out as build_config_graph does.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <laserseq/core/random.hpp>
#include <laserseq/sequencing/transform.hpp>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

namespace laserseq::testing {

using Config = Eigen::Vector3d;

// A weighted per-joint maximum (like the per-joint time), declared monotone and symmetric.
struct MaxMetric {
  static constexpr bool kSymmetric = true;
  static constexpr bool kMonotone = true;
  [[nodiscard]] static constexpr std::string_view name() noexcept { return "max"; }
  double operator()(const Config& a, const Config& b) const { return (b - a).cwiseAbs().cwiseProduct(w).maxCoeff(); }
  Config w{1.0, 0.5, 2.0};
};

// A metric that declares nothing (asymmetric: a climb costs more than a descent), so every pair is exact.
struct UphillMetric {
  double operator()(const Config& a, const Config& b) const {
    const double d = (b - a).norm();
    return b[2] > a[2] ? 1.5 * d : d;
  }
};

template <class Metric>
using Graph = laserseq::sequencing::ConfigGraph<Config, Metric>;

// A random configuration E-GTSP with `contours` contours (about a third open), 1–3 configurations per end,
// each pair reachable with probability `density` (at least one per contour and direction), laid out as
// build_config_graph lays it out: entry cluster 2k, exit cluster 2k + 1, the free node last.
template <class Metric>
std::shared_ptr<const Graph<Metric>> random_graph(Rng& rng, int contours, double density) {
  using laserseq::sequencing::End;
  using laserseq::sequencing::NodeRole;
  using laserseq::sequencing::ReachBits;
  auto g = std::make_shared<Graph<Metric>>(Metric{});
  g->open.assign(static_cast<std::size_t>(contours), false);
  g->from_a.resize(static_cast<std::size_t>(contours));
  g->from_b.resize(static_cast<std::size_t>(contours));
  auto bits = [&](std::size_t entries, std::size_t exits) {
    ReachBits b;
    b.entries = entries;
    b.exits = exits;
    b.bits.assign(entries * exits, 0);
    for (auto& bit : b.bits) bit = rng.uniform01() < density ? 1 : 0;
    b.bits[rng.below(b.bits.size())] = 1;
    return b;
  };
  for (int c = 0; c < contours; ++c) {
    const auto sc = static_cast<std::size_t>(c);
    const bool open = rng.uniform01() < 0.35;
    g->open[sc] = open;
    auto random = [&](double half) {
      Config q;
      for (double& v : q) v = rng.uniform(-half, half);  // in order: the same instance with any compiler
      return q;
    };
    const Config centre = random(2.0);
    auto cloud = [&](int count) {
      std::vector<Config> v;
      for (int k = 0; k < count; ++k) v.push_back(centre + random(0.4));
      return v;
    };
    const std::vector<Config> a = cloud(rng.uniform_int(1, 3)), b = cloud(rng.uniform_int(1, 3));
    ReachBits ra = bits(a.size(), b.size());
    ReachBits rb = open ? bits(b.size(), a.size()) : ReachBits{};
    g->add_contour(c, open, std::move(ra), std::move(rb), a, b);
  }
  g->add_free_node();
  double worst = 0;
  for (std::size_t x = 0; x < g->q.size(); ++x)
    for (std::size_t e = 0; e < g->q.size(); ++e)
      if (g->role[x] == NodeRole::kExit && g->role[e] == NodeRole::kEntry && g->contour[x] != g->contour[e])
        worst = std::max(worst, g->metric(g->q[x], g->q[e]));
  g->max_metric = worst;
  g->penalty = static_cast<double>(contours + 1) * worst + 1.0;
  return g;
}

}  // namespace laserseq::testing
