// The connectivity module's extension points: the reference system models LadderSystem, the built-in
// sampling policies model SeededSampler, and types that lack a requirement are rejected.

#include <gtest/gtest.h>

#include <cstdint>

#include <laserseq/connectivity/concepts.hpp>
#include <laserseq/io.hpp>
#include <laserseq/kinematics.hpp>
#include <laserseq/sampling.hpp>

#include "connectivity/ladder_oracle.hpp"

namespace {

namespace lc = laserseq::connectivity;
namespace lk = laserseq::kinematics;
namespace ls = laserseq::sampling;

static_assert(lc::LadderSystem<lk::RemoteLaserSystem<lk::OpwModel, lk::TwoMirrorScanner>>);
static_assert(lc::LadderSystem<laserseq::io::CellSystem>);
static_assert(!lc::LadderSystem<lk::OpwModel>);  // a robot alone: no scanner, no 9-joint configuration
static_assert(!lc::LadderSystem<int>);

static_assert(lc::SeededSampler<ls::UniformSampler>);
static_assert(lc::SeededSampler<ls::HaltonSampler>);
static_assert(lc::SeededSampler<ls::StratifiedGrid<10>>);
// The grid size is not a seed: a one-integer StratifiedSampler would take the pipeline's seed for its grid.
static_assert(!lc::SeededSampler<ls::StratifiedSampler>);

struct NoSeed {  // a redundancy sampler that cannot be made from a seed
  NoSeed() = delete;
  explicit NoSeed(const char*) {}
  ls::RedundancySample next(const ls::RedundancyLimits&) noexcept { return {}; }
};
static_assert(ls::RedundancySampler<NoSeed>);
static_assert(!lc::SeededSampler<NoSeed>);
struct Seeded {  // a user policy: every sample at the centre, whatever the seed
  explicit Seeded(std::uint64_t) {}
  ls::RedundancySample next(const ls::RedundancyLimits& l) noexcept {
    return l.map_unit({0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  }
};
static_assert(lc::SeededSampler<Seeded>);

// A user policy plugs in: with it (and no hubs) every sampled node of a layer has the same redundancy, so the
// result does not depend on the seed, while with the uniform sampler it does.
TEST(Concepts, AUserSamplingPolicyDrivesTheLayerSamples) {
  const auto& ref = ladder_oracle::reference();
  const auto& c = ref.contour("o05");
  const auto en = ladder_oracle::entries_of(ref.sys, c, 20, 1), ex = ladder_oracle::exits_of(ref.sys, c, 20, 2);
  lc::LadderOptions opt;
  opt.hub_rotations = 0;
  opt.layer_spacing = 0.02;
  const lc::LadderBuilder<ladder_oracle::Sys, ls::FilterChain<>, Seeded> fixed(ref.sys, opt);
  const auto a = fixed.build(c, en, ex, 1), b = fixed.build(c, en, ex, 2);
  EXPECT_GT(a.report().sampled, 0u);
  EXPECT_EQ(a.matrix().costs(), b.matrix().costs());
  EXPECT_EQ(a.report().nodes, b.report().nodes);
  const lc::LadderBuilder<ladder_oracle::Sys> uniform(ref.sys, opt);
  EXPECT_NE(uniform.build(c, en, ex, 1).report().nodes, uniform.build(c, en, ex, 2).report().nodes);
}

}  // namespace
