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

namespace {

namespace ls = laserseq::sampling;
namespace lio = laserseq::io;
namespace lc = laserseq::collision;
using Sys = lio::CellSystem;
using Config = Sys::Config;

constexpr const char* kCellFolder = LASERSEQ_SOURCE_DIR "/examples/plateaus38";

lc::World make(bool meshes) {
  const auto cell = lio::read_cell(std::string(kCellFolder) + "/cell.json");
  lc::CellWorldOptions o;
  o.robot = meshes ? lc::RobotShapes::kMeshes : lc::RobotShapes::kCapsules;
  o.mesh_folder = LASERSEQ_SHARED_DATA_DIR "/robots/kuka_kr120r2500pro/collision";
  return lc::make_world(cell, kCellFolder, o);
}

struct Reference {
  lio::CellDescription cell = lio::read_cell(std::string(kCellFolder) + "/cell.json");
  Sys sys = lio::make_system(cell);
  std::vector<laserseq::geometry::Contour> contours =
      lio::contours_in_world(cell, lio::read_contours(std::string(kCellFolder) + "/contours.json"));
  lc::World meshes = make(true);
  lc::World capsules = make(false);
  /// A typical point: the middle point of the middle contour (the sampling benchmark's).
  [[nodiscard]] laserseq::Pose typical_kerf() const {
    const auto& c = contours[contours.size() / 2];
    return c.frame(c.size() / 2);
  }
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

void report(benchmark::State& state, const ls::SamplingStats& st) {
  const auto d = static_cast<double>(st.draws);
  state.counters["draws"] = d;
  state.counters["valid_per_draw"] = st.valid_per_draw();
  state.counters["draws_valid_frac"] = st.valid_draw_fraction();
  state.counters["no_ik_frac"] = static_cast<double>(st.no_ik) / d;
  state.counters["solutions"] = static_cast<double>(st.solutions);
  for (std::size_t i = 0; i < st.filter_count; ++i)
    state.counters["rej_" + std::string(st.filter_names[i])] = static_cast<double>(st.rejected[i]);
  state.counters["consistent"] = st.consistent() ? 1.0 : 0.0;
}

// Valid configurations per second at the typical point: joint limits, collision, beam line of sight.
void BM_ValidConfigurations(benchmark::State& state, bool meshes) {
  const auto& ref = reference();
  const auto kerf = ref.typical_kerf();
  const auto& contour = ref.contours[ref.contours.size() / 2];
  const ls::ConfigurationSampler cs(ref.sys, ls::RedundancyLimits::from(contour.process(), ref.sys.scanner().limits()),
                                    filters(ref, meshes));
  ls::UniformSampler policy(1);
  ls::SamplingWorkspace<Sys> ws;
  ls::SamplingStats total = cs.empty_stats();
  double sink = 0;
  for (auto _ : state) {
    total += cs.sample(kerf, 1000, 1000000, policy, ws,
                       [&sink](const Config& q, const ls::RedundancySample&) { sink += q[0]; });
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(total.valid));
  report(state, total);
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

// One collision query (robot against itself and the environment), per configuration.
void BM_CollisionQuery(benchmark::State& state, bool meshes) {
  const auto& ref = reference();
  const auto qs = typical_configurations();
  lc::Workspace ws;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += ref.world(meshes).in_collision(qs[i], ws);
    i = (i + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["colliding_frac"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_CollisionQuery, kr120_meshes, true);
BENCHMARK_CAPTURE(BM_CollisionQuery, capsules, false);

// One collision query at configurations drawn uniformly within the joint limits (many collide: the
// narrow phase runs far more often than at a contour point).
void BM_CollisionQueryRandom(benchmark::State& state, bool meshes) {
  const auto& ref = reference();
  const auto& lim = ref.sys.limits();
  laserseq::Rng rng(5);
  std::vector<Config> qs(2000);
  for (auto& q : qs)
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(lim.lower[j], lim.upper[j]);
  lc::Workspace ws;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += ref.world(meshes).in_collision(qs[i], ws);
    i = (i + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["colliding_frac"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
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
  const auto draws_per_point = static_cast<std::uint64_t>(state.range(0));
  ls::SamplingWorkspace<Sys> ws;
  ls::SamplingStats total;
  std::size_t points = 0, dead_points = 0;
  double sink = 0;
  for (auto _ : state) {
    total = ls::SamplingStats{};
    points = dead_points = 0;
    ls::UniformSampler policy(7);
    for (const auto& c : ref.contours) {
      const ls::ConfigurationSampler cs(ref.sys, ls::RedundancyLimits::from(c.process(), ref.sys.scanner().limits()),
                                        filters(ref, meshes));
      if (total.filter_count == 0) total = cs.empty_stats();
      for (std::size_t k = 0; k < 10; ++k) {
        const std::size_t i = k * c.size() / 10;
        const auto st = cs.sample(c.frame(i), static_cast<std::size_t>(-1), draws_per_point, policy, ws,
                                  [&sink](const Config& q, const ls::RedundancySample&) { sink += q[1]; });
        ++points;
        if (st.valid == 0) ++dead_points;
        total += st;
      }
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(total.valid) * static_cast<std::int64_t>(state.iterations()));
  report(state, total);
  state.counters["points"] = static_cast<double>(points);
  state.counters["points_without_valid"] = static_cast<double>(dead_points);
}
BENCHMARK_CAPTURE(BM_ReferenceWorkpiece, kr120_meshes, true)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReferenceWorkpiece, capsules, false)->Arg(200)->Unit(benchmark::kMillisecond);

// Building the world (meshes read, BVHs built, allowed pairs sampled).
void BM_BuildWorld(benchmark::State& state, bool meshes) {
  for (auto _ : state) benchmark::DoNotOptimize(make(meshes));
}
BENCHMARK_CAPTURE(BM_BuildWorld, kr120_meshes, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildWorld, capsules, false)->Unit(benchmark::kMillisecond);

}  // namespace
