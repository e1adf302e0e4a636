// Kinematics kernels: OPW IK and FK, scanner solve and beam, the 9-DOF inverse, chain FK/Jacobian and the
// numeric IK. Items per second = poses (or points) per second. Run in Release on one thread.

#include <benchmark/benchmark.h>

#include <laserseq/core/random.hpp>
#include <laserseq/kinematics.hpp>
#include <vector>

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using Q = lk::OpwModel::Joints;
constexpr std::size_t kCount = 1024;  // inputs cycled through, so that branch prediction cannot learn one

std::vector<Q> random_configurations(const lk::JointLimits<6>& l, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Q> qs(kCount);
  for (auto& q : qs)
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(l.lower[j], l.upper[j]);
  return qs;
}

std::vector<Pose> random_poses(const lk::OpwModel& robot) {
  std::vector<Pose> poses;
  for (const auto& q : random_configurations(robot.limits(), 1)) poses.push_back(robot.forward(q));
  return poses;
}

void BM_OpwInverse(benchmark::State& state) {
  const auto robot = lk::kuka_kr120r2500pro();
  const auto poses = random_poses(robot);
  lk::OpwModel::Solutions sols;
  std::size_t i = 0;
  for (auto _ : state) {
    sols.clear();
    benchmark::DoNotOptimize(robot.inverse(poses[i++ % kCount], sols));
    benchmark::DoNotOptimize(sols);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpwInverse);

// The 8 raw branches only (no limits, no 2π copies): what the usual open-source OPW solvers compute.
void BM_OpwBranches(benchmark::State& state) {
  const auto robot = lk::kuka_kr120r2500pro();
  const auto poses = random_poses(robot);
  lk::OpwModel::Branches b;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot.branches(poses[i++ % kCount], b));
    benchmark::DoNotOptimize(b);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpwBranches);

void BM_OpwForward(benchmark::State& state) {
  const auto robot = lk::kuka_kr120r2500pro();
  const auto qs = random_configurations(robot.limits(), 2);
  std::size_t i = 0;
  for (auto _ : state) {
    Pose p = robot.forward(qs[i++ % kCount]);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpwForward);

// Two poses per call (OpwModel::forward2, the ladder's motion check); items = poses.
void BM_OpwForwardPair(benchmark::State& state) {
  const auto robot = lk::kuka_kr120r2500pro();
  const auto qs = random_configurations(robot.limits(), 2);
  std::size_t i = 0;
  Pose a, b;
  for (auto _ : state) {
    robot.forward2(qs[i % kCount], qs[(i + 1) % kCount], a, b);
    i += 2;
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  }
  state.SetItemsProcessed(2 * static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_OpwForwardPair);

std::vector<laserseq::Vec3> scanner_points(const lk::TwoMirrorScanner& head, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<laserseq::Vec3> pts(kCount);
  for (auto& p : pts) {
    Eigen::Vector3d u;
    for (int j = 0; j < 3; ++j) u[j] = rng.uniform(head.limits().lower[j], head.limits().upper[j]);
    p = head.head_beam(u).translation();
  }
  return pts;
}

// Whether a point is in range and the beam's direction, without atan2 (the ladder's motion check).
void BM_ScannerQuickSolve(benchmark::State& state) {
  const lk::TwoMirrorScanner head;
  const auto pts = scanner_points(head, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    auto s = head.quick_solve(pts[i++ % kCount]);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ScannerQuickSolve);

void BM_ScannerSolve(benchmark::State& state) {
  const lk::TwoMirrorScanner head;
  Rng rng(3);
  std::vector<laserseq::Vec3> pts(kCount);
  for (auto& p : pts) {
    Eigen::Vector3d u;
    for (int j = 0; j < 3; ++j) u[j] = rng.uniform(head.limits().lower[j], head.limits().upper[j]);
    p = head.head_beam(u).translation();
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto s = head.solve(pts[i++ % kCount]);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ScannerSolve);

void BM_ScannerBeam(benchmark::State& state) {
  const lk::TwoMirrorScanner head;
  Rng rng(4);
  std::vector<Eigen::Vector3d> us(kCount);
  for (auto& u : us)
    for (int j = 0; j < 3; ++j) u[j] = rng.uniform(head.limits().lower[j], head.limits().upper[j]);
  std::size_t i = 0;
  for (auto _ : state) {
    Pose p = head.beam(us[i++ % kCount]);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ScannerBeam);

using System = lk::RemoteLaserSystem<lk::OpwModel, lk::TwoMirrorScanner>;

void BM_SystemInverse(benchmark::State& state) {
  const System sys(lk::kuka_kr120r2500pro(), lk::TwoMirrorScanner{});
  Rng rng(5);
  std::vector<Pose> spots(kCount);
  std::vector<Eigen::Vector3d> us(kCount);
  for (std::size_t k = 0; k < kCount; ++k) {
    System::Config q;
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(sys.limits().lower[j], sys.limits().upper[j]);
    spots[k] = sys.forward(q);
    us[k] = System::scanner_joints(q);
  }
  System::RobotSolutions sols;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kCount;
    sols.clear();
    benchmark::DoNotOptimize(sys.inverse(spots[k], us[k], sols));
    benchmark::DoNotOptimize(sols);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_SystemInverse);

void BM_SystemForward(benchmark::State& state) {
  const System sys(lk::kuka_kr120r2500pro(), lk::TwoMirrorScanner{});
  Rng rng(6);
  std::vector<System::Config> qs(kCount);
  for (auto& q : qs)
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(sys.limits().lower[j], sys.limits().upper[j]);
  std::size_t i = 0;
  for (auto _ : state) {
    Pose p = sys.forward(qs[i++ % kCount]);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_SystemForward);

void BM_ChainForwardJacobian(benchmark::State& state) {
  const auto chain = lk::kr120r2500pro_chain();
  const auto qs = random_configurations(chain.limits(), 7);
  Pose p;
  lk::SerialChain<6>::Jacobian j;
  std::size_t i = 0;
  for (auto _ : state) {
    chain.forward_jacobian(qs[i++ % kCount], p, j);
    benchmark::DoNotOptimize(j);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ChainForwardJacobian);

void BM_NumericIk(benchmark::State& state) {
  const lk::NumericIkRobot<6> robot(lk::kr120r2500pro_chain());  // default 32 starts
  const auto opw = lk::kuka_kr120r2500pro();
  const auto poses = random_poses(opw);
  auto ws = robot.make_workspace();
  lk::NumericIkRobot<6>::Solutions sols;
  std::size_t i = 0;
  for (auto _ : state) {
    sols.clear();
    benchmark::DoNotOptimize(robot.inverse(poses[i++ % kCount], sols, ws));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NumericIk)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
