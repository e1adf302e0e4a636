// Kernels of the ladder builder on the reference workpiece, one thread, no collision checking: one
// contour's whole build (100 × 100 entries and exits) with edges tested per second, for a short closed
// contour, a 300 mm open one and a 285 mm closed one; and trajectory extraction.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <laserseq/connectivity.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <string>
#include <vector>

#include "reference_cell.hpp"

namespace {

namespace lc = laserseq::connectivity;
namespace ls = laserseq::sampling;
namespace lio = laserseq::io;
using Sys = lio::CellSystem;
using Config = Sys::Config;

struct Reference : laserseq::benchmarks::ReferenceCell {
  [[nodiscard]] laserseq::geometry::Contour contour(const std::string& id) const {
    for (const auto& c : contours)
      if (c.id() == id) return c.resampled(0.001);
    return contours.front();
  }
  [[nodiscard]] std::vector<Config> sample(const laserseq::geometry::Contour& c, const laserseq::Pose& kerf,
                                           std::uint64_t seed) const {
    const ls::ConfigurationSampler cs(sys, ls::RedundancyLimits::from(c.process(), sys.scanner().limits()));
    ls::SamplingWorkspace<Sys> ws;
    ls::UniformSampler p(seed);
    std::vector<Config> out;
    cs.collect(kerf, 100, 1000000, p, ws, out);
    return out;
  }
};

const Reference& reference() {
  static const Reference r;
  return r;
}

void BM_BuildContour(benchmark::State& state, const std::string& id) {
  const auto& ref = reference();
  const auto c = ref.contour(id);
  const auto en = ref.sample(c, c.frame(0), 1);
  const auto ex = ref.sample(c, c.closed() ? c.frame(0) : c.frame(c.size() - 1), 2);
  const lc::LadderBuilder builder(ref.sys, lc::LadderOptions{});
  std::size_t edges = 0, pairs = 0;
  for (auto _ : state) {
    const auto r = builder.build(c, en, ex, 3);
    edges += r.report().edges_tested;
    pairs = r.matrix().finite_pairs();
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(edges), benchmark::Counter::kIsRate);
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["length_mm"] = c.length() * 1e3;
}
BENCHMARK_CAPTURE(BM_BuildContour, c04_60mm, std::string("c04"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildContour, o07_300mm, std::string("o07"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildContour, c13_287mm, std::string("c13"))->Unit(benchmark::kMillisecond);

void BM_Trajectory(benchmark::State& state) {
  const auto& ref = reference();
  const auto c = ref.contour("o07");
  const auto en = ref.sample(c, c.frame(0), 1);
  const auto ex = ref.sample(c, c.frame(c.size() - 1), 2);
  const lc::LadderBuilder builder(ref.sys, lc::LadderOptions{});
  const auto r = builder.build(c, en, ex, 3);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t e = 0; e < en.size(); ++e)
    for (std::size_t x = 0; x < ex.size(); ++x)
      if (r.matrix().reachable(e, x)) pairs.emplace_back(e, x);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto [e, x] = pairs[i++ % pairs.size()];
    auto t = r.trajectory(e, x);
    benchmark::DoNotOptimize(t);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Trajectory)->Unit(benchmark::kMicrosecond);

}  // namespace
