// The ValidityCheckers: they agree with the world's queries, are safe on one shared instance from several
// threads, and allocate nothing once a thread's workspace has grown.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <laserseq/collision/checkers.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/sampling/filters.hpp>
#include <new>
#include <thread>
#include <vector>

#include "collision/collision_test_util.hpp"

// Counts the allocations of this test program (FCL's included: it is a shared library and takes these).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements allocate with malloc and free with free, which GCC's -Wmismatched-new-delete cannot see.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace laserseq::collision {
namespace {

using testing::Config;
using testing::kr120_capsules;
using testing::kr120_meshes;
using testing::kr120_world;

std::vector<Config> random_configurations(std::uint64_t seed, std::size_t n) {
  const auto limits = kinematics::kr120r2500pro_limits();
  Rng rng(seed);
  std::vector<Config> v;
  for (std::size_t i = 0; i < n; ++i) {
    Config q;
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(limits.lower[j], limits.upper[j]);
    q[6] = rng.uniform(-0.17, 0.17);
    q[7] = rng.uniform(-0.17, 0.17);
    q[8] = rng.uniform(-0.05, 0.05);
    v.push_back(q);
  }
  return v;
}

// A table under the workpiece area and a plate above it: both robot and beam meet them.
std::vector<Shape> cell_environment() {
  return {make_shape("table", Box{Vec3(0.9, 1.5, 0.3)}, testing::pose(1.4, 0, 0.15)),
          make_shape("plate", Box{Vec3(0.6, 0.6, 0.02)}, testing::pose(1.6, 0.3, 0.9, 0.2, 0.1, 0))};
}

TEST(Checkers, AgreeWithTheWorld) {
  const World w = kr120_world(kr120_meshes(), cell_environment());
  const CollisionChecker collision(w);
  const BeamChecker beam(w);
  EXPECT_EQ(collision.name(), "collision");
  EXPECT_EQ(beam.name(), "beam line of sight");
  Workspace ws;
  int colliding = 0, blocked = 0;
  for (const Config& q : random_configurations(1, 300)) {
    const bool free = w.contacts(q).empty();
    EXPECT_EQ(collision(q), free);
    EXPECT_EQ(collision(q, ws), free);
    EXPECT_EQ(beam(q), w.beam_clear(q));
    colliding += !free;
    blocked += !beam(q);
  }
  EXPECT_GT(colliding, 10);  // the draws hit both answers
  EXPECT_LT(colliding, 270);
  EXPECT_GT(blocked, 3);
  // In a filter chain, each blamed separately.
  const sampling::FilterChain chain(sampling::JointLimitFilter<9>{kinematics::concatenate(
                                        kinematics::kr120r2500pro_limits(), kinematics::TwoMirrorScanner{}.limits())},
                                    collision, beam);
  EXPECT_EQ(chain.names()[1], "collision");
  EXPECT_EQ(chain.first_rejecting(testing::config_deg({0, -5, 155, 0, 125, 0})), 1u);  // folded
  EXPECT_EQ(chain.first_rejecting(testing::home()), 3u);
}

TEST(Checkers, OneSharedCheckerIsThreadSafe) {
  const CollisionChecker collision(kr120_world(kr120_meshes(), cell_environment()));
  const BeamChecker beam(collision.world());
  const auto qs = random_configurations(2, 400);
  std::vector<char> expect(qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i) expect[i] = static_cast<char>(collision(qs[i]) + 2 * beam(qs[i]));
  std::vector<std::vector<char>> got(3, std::vector<char>(qs.size()));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < got.size(); ++t)
    threads.emplace_back([&, t] {
      for (int pass = 0; pass < 3; ++pass)
        for (std::size_t k = 0; k < qs.size(); ++k) {
          const std::size_t i = (k * (t + 1) + pass) % qs.size();  // each thread in its own order
          got[t][i] = static_cast<char>(collision(qs[i]) + 2 * beam(qs[i]));
        }
    });
  for (auto& th : threads) th.join();
  for (const auto& g : got) EXPECT_EQ(g, expect);
}

TEST(Checkers, NoAllocationAfterWarmUp) {
  // Meshes against boxes and meshes, capsules against boxes: the paths that promise no allocation.
  const auto mesh = std::make_shared<const TriangleMesh>(box_mesh(Vec3(0.5, 0.5, 0.5)));
  std::vector<Shape> env = cell_environment();
  env.push_back(make_shape("fixture", Mesh{mesh}, testing::pose(1.0, -1.0, 1.0)));
  for (const World& w : {kr120_world(kr120_meshes(), env), kr120_world(kr120_capsules(), cell_environment())}) {
    const CollisionChecker collision(w);
    const BeamChecker beam(w);
    const auto qs = random_configurations(3, 300);
    int sum = 0;
    for (const Config& q : qs) sum += collision(q) + beam(q);  // warm-up: the thread's workspace grows
    const long before = g_allocations.load();
    for (const Config& q : qs) sum -= collision(q) + beam(q);
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_EQ(sum, 0);
  }
}

// The checkers on a 10-joint cell (a KR 120 on a linear track): they take its joint vectors, agree with its
// world, reject a vector of another size, and allocate nothing, also when given an expression.
TEST(Checkers, WorkForTenJoints) {
  const RobotLinks robot(testing::kr120_on_track(), testing::track_link_names());
  const World w(robot, Pose::Identity(), kinematics::TwoMirrorScanner{}, robot_capsules(robot, testing::track_radii()),
                {HeadHousing{}.shape()}, cell_environment());
  const CollisionChecker collision(w);
  const BeamChecker beam(w);
  using Q10 = testing::Config10;
  static_assert(sampling::ValidityChecker<CollisionChecker, Q10>);
  static_assert(sampling::PoseAwareChecker<BeamChecker, Q10>);
  const auto lim = testing::kr120_on_track().limits();
  Rng rng(4);
  std::vector<Q10> qs(1000);
  for (auto& q : qs) {
    for (int j = 0; j < 7; ++j) q[j] = rng.uniform(lim.lower[j], lim.upper[j]);
    for (int j = 7; j < 9; ++j) q[j] = rng.uniform(-0.17, 0.17);
    q[9] = rng.uniform(-0.05, 0.05);
  }
  int colliding = 0, blocked = 0;
  Workspace ws;
  for (const Q10& q : qs) {
    const bool free = w.contacts(q).empty();
    EXPECT_EQ(collision(q), free);
    EXPECT_EQ(collision(q, ws), free);
    EXPECT_EQ(collision(Eigen::VectorXd(q)), free);
    EXPECT_EQ(collision(q + 0.0 * q), free);  // an expression: evaluated on the stack
    EXPECT_EQ(beam(q), w.beam_clear(q));
    EXPECT_EQ(beam(q, sampling::KnownPoses{w.flange(q), w.focus(q).translation()}), w.beam_clear(q));
    colliding += !free;
    blocked += !beam(q);
  }
  EXPECT_GT(colliding, 10);
  EXPECT_LT(colliding, 990);
  EXPECT_GT(blocked, 3);
  // Another size is never accepted: the 6-axis cell's 9 joints, or 11.
  const Q10 home = testing::track_config(-0.8, {0, -90, 90, 0, 0, 0});  // clear of the table
  ASSERT_TRUE(collision(home));
  ASSERT_TRUE(beam(home));
  EXPECT_FALSE(collision(home.tail<9>()));
  EXPECT_FALSE(beam(home.tail<9>()));
  EXPECT_FALSE(collision(Eigen::VectorXd::Zero(11)));
  EXPECT_FALSE(collision(Eigen::VectorXd::Zero(100) + Eigen::VectorXd::Zero(100)));  // too long for the stack copy
  // No allocation once the thread's workspace has grown, whatever the vector.
  int sum = 0;
  for (const Q10& q : qs) sum += collision(q) + beam(q);
  const long before = g_allocations.load();
  for (const Q10& q : qs) sum -= collision(q) + beam(q) + collision(2.0 * q - q) - collision(q.reverse().reverse());
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(sum, 0);
}

}  // namespace
}  // namespace laserseq::collision
