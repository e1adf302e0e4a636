// Collision-filtered sampling on the reference workpiece (examples/plateaus38), one thread: valid
// configurations per second at a typical contour point with the KR 120 meshes (goal: >= 20,000 per second
// in Release) and with the simplified capsules, the rejection breakdown, the cost of one query, and the
// fraction of draws that give a valid configuration over 10 points of every contour.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <laserseq/core/random.hpp>
#include <laserseq/collision.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <string>
#include <vector>

#include "sampling_kernels.hpp"

namespace {

namespace ls = laserseq::sampling;
namespace lio = laserseq::io;
namespace lc = laserseq::collision;
using Sys = lio::CellSystem;
using Config = Sys::Config;

constexpr const char* kCellFolder = LASERSEQ_SOURCE_DIR "/examples/plateaus38";

lc::World make(const lio::CellDescription& cell, bool meshes) {
  lc::CellWorldOptions o;
  o.robot = meshes ? lc::RobotShapes::kMeshes : lc::RobotShapes::kCapsules;
  o.mesh_folder = LASERSEQ_SHARED_DATA_DIR "/robots/kuka_kr120r2500pro/collision";
  return lc::make_world(cell, kCellFolder, o);
}

struct Reference : laserseq::benchmarks::ReferenceCell {
  lc::World meshes = make(cell, true);
  lc::World capsules = make(cell, false);
  [[nodiscard]] const lc::World& world(bool m) const { return m ? meshes : capsules; }
};

const Reference& reference() {
  static const Reference r;
  return r;
}

auto filters(const Reference& ref, bool meshes) {
  return ls::FilterChain(ls::JointLimitFilter<9>{ref.sys.limits()}, lc::CollisionChecker(ref.world(meshes)),
                         lc::BeamChecker(ref.world(meshes)));
}

// Valid configurations per second at the typical point: joint limits, collision, beam line of sight.
void BM_ValidConfigurations(benchmark::State& state, bool meshes) {
  const auto& ref = reference();
  const auto kerf = ref.typical_kerf();
  const auto& contour = ref.contours[ref.contours.size() / 2];
  const ls::ConfigurationSampler cs(ref.sys, ls::RedundancyLimits::from(contour.process(), ref.sys.scanner().limits()),
                                    filters(ref, meshes));
  ls::UniformSampler policy(1);
  laserseq::benchmarks::sample_at_point(state, cs, kerf, policy);
}
BENCHMARK_CAPTURE(BM_ValidConfigurations, kr120_meshes, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ValidConfigurations, capsules, false)->Unit(benchmark::kMillisecond);

// The IK configurations of the typical point (joint limits only), to time the checks alone.
std::vector<Config> typical_configurations() {
  const auto& ref = reference();
  const auto& contour = ref.contours[ref.contours.size() / 2];
  const ls::ConfigurationSampler cs(ref.sys, ls::RedundancyLimits::from(contour.process(), ref.sys.scanner().limits()));
  ls::UniformSampler policy(3);
  ls::SamplingWorkspace<Sys> ws;
  std::vector<Config> out;
  (void)cs.collect(ref.typical_kerf(), 2000, 100000, policy, ws, out);
  return out;
}

// One collision query per configuration of `qs`, cycling through them.
void time_collision_queries(benchmark::State& state, const lc::World& world, const std::vector<Config>& qs) {
  lc::Workspace ws;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += world.in_collision(qs[i], ws);
    i = (i + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["colliding_frac"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

// One collision query (robot against itself and the environment) at the typical point's configurations.
void BM_CollisionQuery(benchmark::State& state, bool meshes) {
  time_collision_queries(state, reference().world(meshes), typical_configurations());
}
BENCHMARK_CAPTURE(BM_CollisionQuery, kr120_meshes, true);
BENCHMARK_CAPTURE(BM_CollisionQuery, capsules, false);

// One collision query at configurations drawn uniformly within the joint limits (many collide: the
// narrow phase runs far more often than at a contour point).
void BM_CollisionQueryRandom(benchmark::State& state, bool meshes) {
  const auto& lim = reference().sys.limits();
  laserseq::Rng rng(5);
  std::vector<Config> qs(2000);
  for (auto& q : qs)
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(lim.lower[j], lim.upper[j]);
  time_collision_queries(state, reference().world(meshes), qs);
}
BENCHMARK_CAPTURE(BM_CollisionQueryRandom, kr120_meshes, true);
BENCHMARK_CAPTURE(BM_CollisionQueryRandom, capsules, false);

// One beam line-of-sight query.
void BM_BeamQuery(benchmark::State& state) {
  const auto& ref = reference();
  const auto qs = typical_configurations();
  std::size_t i = 0, blocked = 0;
  for (auto _ : state) {
    blocked += !ref.meshes.beam_clear(qs[i]);
    i = (i + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["blocked_frac"] = static_cast<double>(blocked) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BeamQuery);

// Every contour of the reference workpiece, 10 points each, a fixed budget of draws per point: the
// fraction of draws that give a valid configuration and the rejection breakdown.
void BM_ReferenceWorkpiece(benchmark::State& state, bool meshes) {
  const auto& ref = reference();
  laserseq::benchmarks::sample_reference_workpiece(state, ref, [&] { return filters(ref, meshes); }, 10);
}
BENCHMARK_CAPTURE(BM_ReferenceWorkpiece, kr120_meshes, true)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReferenceWorkpiece, capsules, false)->Arg(200)->Unit(benchmark::kMillisecond);

// Building the world (meshes read, BVHs built, allowed pairs sampled).
void BM_BuildWorld(benchmark::State& state, bool meshes) {
  const auto& cell = reference().cell;
  for (auto _ : state) benchmark::DoNotOptimize(make(cell, meshes));
}
BENCHMARK_CAPTURE(BM_BuildWorld, kr120_meshes, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildWorld, capsules, false)->Unit(benchmark::kMillisecond);

}  // namespace
