// Sampling kernels on the reference workpiece (examples/plateaus38), one thread, no collision checking:
// valid configurations per second at a typical contour point (goal: >= 1 million per second in Release),
// the rejection breakdown, and the fraction of draws that give a valid configuration over all points.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <vector>

#include "sampling_kernels.hpp"

namespace {

namespace ls = laserseq::sampling;
namespace lio = laserseq::io;
using Sys = lio::CellSystem;
using Config = Sys::Config;

struct Reference : laserseq::benchmarks::ReferenceCell {
};

const Reference& reference() {
  static const Reference r;
  return r;
}

// Valid configurations per second at a typical point, with the joint-limit filter in the chain.
template <class Policy>
void BM_ValidConfigurations(benchmark::State& state, Policy policy) {
  const auto& ref = reference();
  const auto kerf = ref.typical_kerf();
  const auto& contour = ref.contours[ref.contours.size() / 2];
  const ls::ConfigurationSampler cs(ref.sys, ls::RedundancyLimits::from(contour.process(), ref.sys.scanner().limits()),
                                    ls::FilterChain(ls::JointLimitFilter<9>{ref.sys.limits()}));
  laserseq::benchmarks::sample_at_point(state, cs, kerf, policy);
}
BENCHMARK_CAPTURE(BM_ValidConfigurations, uniform, ls::UniformSampler(1));
BENCHMARK_CAPTURE(BM_ValidConfigurations, halton, ls::HaltonSampler(1));
BENCHMARK_CAPTURE(BM_ValidConfigurations, stratified, ls::StratifiedSampler(16, 1));

// The draws alone (samples per second, no IK).
template <class Policy>
void BM_Draws(benchmark::State& state, Policy policy) {
  const ls::RedundancyLimits l;
  double sink = 0;
  for (auto _ : state) sink += policy.next(l).travel;
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_Draws, uniform, ls::UniformSampler(1));
BENCHMARK_CAPTURE(BM_Draws, halton, ls::HaltonSampler(1));
BENCHMARK_CAPTURE(BM_Draws, stratified, ls::StratifiedSampler(16, 1));

// Over every point of every contour of the reference workpiece: a fixed budget of draws per point, to
// report the fraction of draws that give a valid configuration and the points with none.
void BM_ReferenceWorkpiece(benchmark::State& state) {
  const auto& ref = reference();
  laserseq::benchmarks::sample_reference_workpiece(
      state, ref, [&ref] { return ls::FilterChain(ls::JointLimitFilter<9>{ref.sys.limits()}); }, 0);
}
BENCHMARK(BM_ReferenceWorkpiece)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
