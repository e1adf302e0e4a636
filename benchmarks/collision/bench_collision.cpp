// Collision-filtered sampling on the reference workpiece (examples/plateaus38), one thread: valid
// configurations per second at a typical contour point with the KR 120 meshes (goal: >= 20,000 per second
// in Release) and with the simplified capsules, the rejection breakdown, the cost of one query, and the
// fraction of draws that give a valid configuration over 10 points of every contour; the beam from known
// poses and segment queries; a collision query of the same robot on a linear track (10 joints).

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <laserseq/core/random.hpp>
#include <laserseq/collision.hpp>
#include <laserseq/io.hpp>
#include <laserseq/kinematics/opw_chain.hpp>
#include <laserseq/sampling.hpp>
#include <string>
#include <utility>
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

// One beam line-of-sight query from the flange pose and spot (what the connectivity step asks at every
// millimetre of a contour: no forward kinematics), at the typical point's configurations with the spot
// moved up to 0.15 m away, so that the beam often grazes or meets a plateau.
void BM_BeamQueryKnownPoses(benchmark::State& state) {
  const auto& ref = reference();
  const auto qs = typical_configurations();
  laserseq::Rng rng(9);
  std::vector<std::pair<laserseq::Pose, laserseq::Vec3>> known;
  for (const Config& q : qs)
    known.emplace_back(ref.sys.flange(q), ref.sys.forward(q).translation() + laserseq::Vec3(rng.uniform(-0.15, 0.15),
                                                                                          rng.uniform(-0.15, 0.15),
                                                                                          rng.uniform(-0.15, 0.15)));
  std::size_t i = 0, blocked = 0;
  for (auto _ : state) {
    blocked += ref.meshes.beam_obstruction(known[i].first, known[i].second).has_value();
    i = (i + 1) % known.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["blocked_frac"] = static_cast<double>(blocked) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BeamQueryKnownPoses);

// One segment query through the reference cell's environment (random segments over the workpiece).
void BM_SegmentQuery(benchmark::State& state) {
  const auto& ref = reference();
  laserseq::Rng rng(10);
  std::vector<std::pair<laserseq::Vec3, laserseq::Vec3>> segs(4096);
  for (auto& [a, b] : segs) {
    a = laserseq::Vec3(rng.uniform(1.0, 2.8), rng.uniform(-1.0, 0.2), rng.uniform(0.2, 1.5));
    b = a + rng.uniform(0.05, 0.8) *
                laserseq::Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
  }
  std::size_t i = 0, blocked = 0;
  for (auto _ : state) {
    blocked += ref.meshes.segment_obstruction(segs[i].first, segs[i].second).has_value();
    i = (i + 1) % segs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["blocked_frac"] = static_cast<double>(blocked) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SegmentQuery);

// Every contour of the reference workpiece, 10 points each, a fixed budget of draws per point: the
// fraction of draws that give a valid configuration and the rejection breakdown.
void BM_ReferenceWorkpiece(benchmark::State& state, bool meshes) {
  const auto& ref = reference();
  laserseq::benchmarks::sample_reference_workpiece(state, ref, [&] { return filters(ref, meshes); }, 10);
}
BENCHMARK_CAPTURE(BM_ReferenceWorkpiece, kr120_meshes, true)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReferenceWorkpiece, capsules, false)->Arg(200)->Unit(benchmark::kMillisecond);

// The KR 120 of the reference cell on a linear track along x (7 robot joints + 3 scanner joints), as capsules,
// in the reference environment: one collision query at configurations drawn uniformly within the limits
// (compare BM_CollisionQueryRandom/capsules, the 6-axis robot).
lc::World track_world() {
  const auto& ref = reference();
  const auto arm = laserseq::kinematics::opw_chain(lio::opw_parameters(ref.cell), lio::robot_limits(ref.cell));
  std::array<laserseq::kinematics::ChainJoint, 7> joints;
  joints[0].axis = laserseq::Vec3::UnitX();
  joints[0].type = laserseq::kinematics::JointType::kPrismatic;
  for (std::size_t i = 0; i < 6; ++i) joints[i + 1] = arm.joints()[i];
  laserseq::kinematics::JointLimits<7> lim;
  lim.lower << -1.0, arm.limits().lower;
  lim.upper << 1.0, arm.limits().upper;
  lim.max_velocity << 1.0, arm.limits().max_velocity;
  const laserseq::kinematics::SerialChain<7> robot(joints, arm.tip(), lim);
  const std::vector<double> radii{0.15, 0.40, 0.30, 0.22, 0.17, 0.13, 0.12, 0.08};
  return lc::World(robot, ref.cell.robot.base, ref.sys.scanner(), lc::robot_capsules(robot, radii),
                   {lc::HeadHousing{}.shape()}, lc::environment_shapes(ref.cell, kCellFolder));
}

void BM_TrackCollisionQueryRandom(benchmark::State& state) {
  const lc::World world = track_world();
  const auto& lim = reference().sys.limits();
  laserseq::Rng rng(5);
  std::vector<Eigen::Matrix<double, 10, 1>> qs(2000);
  for (auto& q : qs) {
    q[0] = rng.uniform(-1.0, 1.0);
    for (int j = 0; j < 9; ++j) q[j + 1] = rng.uniform(lim.lower[j], lim.upper[j]);
  }
  lc::Workspace ws;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += world.in_collision(qs[i], ws);
    i = (i + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["colliding_frac"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TrackCollisionQueryRandom);

// Building the world (meshes read, BVHs built, allowed pairs sampled).
void BM_BuildWorld(benchmark::State& state, bool meshes) {
  const auto& cell = reference().cell;
  for (auto _ : state) benchmark::DoNotOptimize(make(cell, meshes));
}
BENCHMARK_CAPTURE(BM_BuildWorld, kr120_meshes, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildWorld, capsules, false)->Unit(benchmark::kMillisecond);

}  // namespace
