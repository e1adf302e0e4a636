#pragma once
// E-GTSP instances above GTSPLIB's 1,084 nodes for bench_gtsplib, generated deterministically: the
// library stops at 217vm1084, and the larger clustered TSPLIB instances of the literature (235pcb1173 …
// 608pcb3038) are not in the data folder.
//
// Points as the DIMACS TSP challenge's random instances are made: uniform integer coordinates in
// [0, 10^6)², or clustered — n/10 centres uniform in the square, each point at a centre drawn uniformly
// plus an offset of σ = 10^6/√n per axis, normal by the sum of 12 uniforms (arithmetic only, so that the
// points are the same on every platform), rounded. EUC_2D costs (nint of the distance), as TSPLIB's.
// Sets by Fischetti, Salazar and Toth's procedure, as GTSPLIB's were made: m = ceil(n/5) centres chosen
// farthest-first from node 1 (each next centre the node farthest from those chosen, ties to the lower
// index), every node in the set of its nearest centre (ties to the earlier centre).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <laserseq/core/random.hpp>
#include <laserseq/gtsp/instance.hpp>
#include <limits>
#include <string>
#include <vector>

namespace laserseq_bench {

struct GeneratedSpec {
  const char* name;  // GTSPLIB style: sets, kind (rand = uniform, clus = clustered), nodes
  int nodes;
  bool clustered;
  // The best tour value found for it (no best known exists): how it was found is written beside the table.
  double reference;
};

// The sizes of the literature's larger GTSPLIB instances, half uniform, half clustered. Reference values:
// the least cost over the 134 runs made on 2026-12-22 (seeds 1-3 at n/100 s thread CPU time, of the
// solver as committed and of variants of it; docs/design.md, "The E-GTSP solver"), and of the 18 runs of
// the larger populations' (later that day: 287rand1432 and 431rand2152 went lower), and of 2026-12-24's runs
// of a variant with restarts after m/4 generations (not kept: 608clus3038 and 287rand1432 went lower), and of
// 2026-12-24's nine-seed runs of the gain criterion's variants and of the solver before it (287rand1432 seed 4
// before it, 431rand2152 seed 9 and 608clus3038 seed 2 with it, went lower). They are neither optima nor the
// solver's value at 10x the time: a gap to them is a lower bound of the gap to the optimum.
inline constexpr GeneratedSpec kGenerated[] = {
    {"235rand1173", 1173, false, 10171874}, {"261clus1304", 1304, true, 10523656},
    {"287rand1432", 1432, false, 11353572}, {"421clus2103", 2103, true, 13268385},
    {"431rand2152", 2152, false, 13639510}, {"608clus3038", 3038, true, 15841710},
};

inline const GeneratedSpec* find_generated(const std::string& name) {
  for (const auto& g : kGenerated)
    if (name == g.name) return &g;
  return nullptr;
}

inline laserseq::gtsp::DenseInstance generate_instance(const GeneratedSpec& spec) {
  const int n = spec.nodes;
  const auto nn = static_cast<std::size_t>(n);
  laserseq::Rng rng(0x6A7E5ULL + static_cast<std::uint64_t>(n));
  constexpr double side = 1e6;
  std::vector<double> x(nn), y(nn);
  if (!spec.clustered) {
    for (std::size_t i = 0; i < nn; ++i) {
      x[i] = static_cast<double>(rng.below(1000000));
      y[i] = static_cast<double>(rng.below(1000000));
    }
  } else {
    const std::size_t centres = std::max<std::size_t>(1, nn / 10);
    std::vector<double> cx(centres), cy(centres);
    for (std::size_t c = 0; c < centres; ++c) {
      cx[c] = rng.uniform(0, side);
      cy[c] = rng.uniform(0, side);
    }
    const double sigma = side / std::sqrt(static_cast<double>(n));
    auto normal = [&rng]() {
      double s = -6.0;
      for (int k = 0; k < 12; ++k) s += rng.uniform01();
      return s;
    };
    for (std::size_t i = 0; i < nn; ++i) {
      const std::size_t c = rng.below(centres);
      x[i] = std::round(cx[c] + sigma * normal());
      y[i] = std::round(cy[c] + sigma * normal());
    }
  }
  auto dist = [&](std::size_t i, std::size_t j) {
    return std::floor(std::sqrt((x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j])) + 0.5);
  };
  laserseq::gtsp::DenseCost cost(n);
  for (std::size_t i = 0; i < nn; ++i)
    for (std::size_t j = i + 1; j < nn; ++j) {
      const double d = dist(i, j);
      cost.at(static_cast<int>(i), static_cast<int>(j)) = d;
      cost.at(static_cast<int>(j), static_cast<int>(i)) = d;
    }
  // Farthest-first centres, then nearest-centre sets.
  const auto m = static_cast<std::size_t>((n + 4) / 5);
  std::vector<std::size_t> centre{0};
  std::vector<double> to_centre(nn);
  std::vector<std::size_t> owner(nn, 0);
  for (std::size_t i = 0; i < nn; ++i) to_centre[i] = cost(static_cast<int>(i), 0);
  while (centre.size() < m) {
    std::size_t far = 0;
    for (std::size_t i = 1; i < nn; ++i)
      if (to_centre[i] > to_centre[far]) far = i;
    const std::size_t k = centre.size();
    centre.push_back(far);
    for (std::size_t i = 0; i < nn; ++i) {
      const double d = cost(static_cast<int>(i), static_cast<int>(far));
      if (d < to_centre[i]) {
        to_centre[i] = d;
        owner[i] = k;
      }
    }
  }
  // A centre is at distance 0 of itself; a duplicate point of an earlier centre stays with that one, so
  // every set is non-empty (each centre owns at least itself unless it duplicates an earlier one, and
  // farthest-first never picks a point at distance 0 while another point is farther).
  std::vector<std::vector<int>> sets(m);
  for (std::size_t i = 0; i < nn; ++i) sets[owner[i]].push_back(static_cast<int>(i));
  sets.erase(std::remove_if(sets.begin(), sets.end(), [](const std::vector<int>& s) { return s.empty(); }),
             sets.end());
  return {laserseq::gtsp::Clustering(n, sets), std::move(cost), laserseq::gtsp::Symmetry::Symmetric, spec.name};
}

}  // namespace laserseq_bench
