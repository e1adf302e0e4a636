// The configuration sampler on the reference workpiece (examples/plateaus38): every configuration it
// returns puts the focus on the point with the beam inside the limits and the joints inside theirs; the
// rejection counts add up; the same seed gives the same configurations.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <numbers>
#include <vector>

namespace {

namespace ls = laserseq::sampling;
namespace lg = laserseq::geometry;
namespace lio = laserseq::io;
using laserseq::Pose;
using Sys = lio::CellSystem;
using Config = Sys::Config;
constexpr double kDeg = std::numbers::pi / 180;

struct Reference {
  lio::CellDescription cell = lio::read_cell(LASERSEQ_SOURCE_DIR "/examples/plateaus38/cell.json");
  Sys sys = lio::make_system(cell);
  std::vector<lg::Contour> contours =
      lio::contours_in_world(cell, lio::read_contours(LASERSEQ_SOURCE_DIR "/examples/plateaus38/contours.json"));
};

const Reference& reference() {
  static const Reference r;
  return r;
}

// Checks the configurations against the oracle: FK, incidence limits, Z_R range, joint limits.
void expect_valid(const Sys& sys, const ls::RedundancyLimits& l, const Pose& kerf, const std::vector<Config>& qs) {
  for (const Config& q : qs) {
    const Pose spot = sys.forward(q);
    ASSERT_LT((spot.translation() - kerf.translation()).norm(), 1e-9);
    const auto a = sys.incidence(q, kerf);
    ASSERT_TRUE(l.admits_incidence(a.travel, a.work, 1e-9)) << a.travel / kDeg << " " << a.work / kDeg;
    ASSERT_TRUE(l.admits_rotation(a.rotation, 1e-9)) << a.rotation;
    ASSERT_TRUE(sys.limits().contains(q, 1e-12));
  }
}

template <class Sampler>
void check_policy_on_reference(Sampler policy, const ls::RedundancyLimits& limits_override, bool use_override) {
  const auto& ref = reference();
  ls::SamplingWorkspace<Sys> ws;
  std::size_t points = 0;
  for (std::size_t c = 0; c < ref.contours.size(); c += 7) {
    const auto& contour = ref.contours[c];
    const auto l = use_override ? limits_override
                                : ls::RedundancyLimits::from(contour.process(), ref.sys.scanner().limits());
    const ls::ConfigurationSampler cs(ref.sys, l);
    for (std::size_t i = 0; i < contour.size(); i += contour.size() / 2 + 1) {
      const Pose kerf = contour.frame(i);
      std::vector<Config> out;
      const auto st = cs.collect(kerf, 25, 20000, policy, ws, out);
      ASSERT_TRUE(st.consistent());
      ASSERT_TRUE(st.complete) << contour.id() << " point " << i << ": " << st.draws << " draws";
      ASSERT_EQ(out.size(), 25u);
      EXPECT_EQ(st.valid, 25u);
      EXPECT_EQ(st.outside_limits, 0u);
      expect_valid(ref.sys, l, kerf, out);
      ++points;
    }
  }
  EXPECT_GE(points, 6u);
}

TEST(ConfigurationSampler, EveryConfigurationIsValidOnTheReferenceWorkpiece) {
  check_policy_on_reference(ls::UniformSampler(1), {}, false);
  check_policy_on_reference(ls::HaltonSampler(2), {}, false);
  check_policy_on_reference(ls::StratifiedSampler(6, 3), {}, false);
}

TEST(ConfigurationSampler, ConeLimitsAndAPartialRotationRange) {
  ls::RedundancyLimits l = ls::RedundancyLimits::from(lg::ProcessData{}, reference().sys.scanner().limits());
  l.incidence = lg::IncidenceLimits::cone_of(12 * kDeg);
  l.rotation_min = -0.4;
  l.rotation_max = 1.1;
  check_policy_on_reference(ls::UniformSampler(4), l, true);
  check_policy_on_reference(ls::HaltonSampler(5), l, true);
}

TEST(ConfigurationSampler, TheSameSeedGivesTheSameConfigurations) {
  const auto& ref = reference();
  const auto l = ls::RedundancyLimits::from(ref.contours[0].process(), ref.sys.scanner().limits());
  const ls::ConfigurationSampler cs(ref.sys, l);
  const Pose kerf = ref.contours[0].frame(0);
  ls::SamplingWorkspace<Sys> ws;
  std::vector<Config> a, b, c;
  ls::UniformSampler s1(9), s2(9), s3(10);
  const auto sa = cs.collect(kerf, 40, 10000, s1, ws, a);
  const auto sb = cs.collect(kerf, 40, 10000, s2, ws, b);
  cs.collect(kerf, 40, 10000, s3, ws, c);
  ASSERT_EQ(a.size(), 40u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_EQ(sa.draws, sb.draws);
  EXPECT_NE(a[0], c[0]);
}

TEST(ConfigurationSampler, RejectionsAreCountedPerFilter) {
  const auto& ref = reference();
  const Sys& sys = ref.sys;
  auto tight = sys.limits();
  tight.lower[5] = -1.0;  // a6 restricted to [−1, 1] rad
  tight.upper[5] = 1.0;
  const ls::FilterChain chain(ls::JointLimitFilter<9>{tight},
                              ls::predicate([](const Config& q) { return q[3] >= 0.0; }, "a4 not negative"));
  const auto l = ls::RedundancyLimits::from(ref.contours[0].process(), sys.scanner().limits());
  const ls::ConfigurationSampler cs(sys, l, chain);
  ls::HaltonSampler policy(8);
  ls::SamplingWorkspace<Sys> ws;
  const Pose kerf = ref.contours[0].frame(0);
  std::vector<Config> out;
  const auto st = cs.collect(kerf, 200, 100000, policy, ws, out);
  ASSERT_TRUE(st.complete);
  ASSERT_TRUE(st.consistent());
  EXPECT_EQ(st.filter_count, 2u);
  EXPECT_EQ(st.filter_names[0], "joint limits");
  EXPECT_EQ(st.filter_names[1], "a4 not negative");
  EXPECT_GT(st.rejected[0], 0u);
  EXPECT_GT(st.rejected[1], 0u);
  EXPECT_EQ(st.solutions, st.valid + st.rejected[0] + st.rejected[1] + st.surplus);
  EXPECT_EQ(out.size(), 200u);
  for (const Config& q : out) {
    EXPECT_TRUE(tight.contains(q));
    EXPECT_GE(q[3], 0.0);
  }
  expect_valid(sys, l, kerf, out);

  // The same draws without filters: the filtered run's valid + rejected equals the unfiltered run's count.
  const ls::ConfigurationSampler plain(sys, l);
  ls::HaltonSampler again(8);
  const auto sp = plain.sample(kerf, static_cast<std::size_t>(-1), st.draws, again, ws,
                               [](const Config&, const ls::RedundancySample&) {});
  EXPECT_EQ(sp.draws, st.draws);
  EXPECT_EQ(sp.solutions, st.solutions);
  EXPECT_EQ(sp.valid, st.valid + st.rejected_total() + st.surplus);
  EXPECT_FALSE(sp.complete);
}

TEST(ConfigurationSampler, AnUnreachablePointGivesNoIkAndAnIncompleteResult) {
  const auto& ref = reference();
  const auto l = ls::RedundancyLimits::from(lg::ProcessData{}, ref.sys.scanner().limits());
  const ls::ConfigurationSampler cs(ref.sys, l);
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(20.0, 0.0, 0.0);
  ls::UniformSampler policy(1);
  ls::SamplingWorkspace<Sys> ws;
  std::vector<Config> out;
  const auto st = cs.collect(far, 5, 300, policy, ws, out);
  EXPECT_FALSE(st.complete);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(st.draws, 300u);
  EXPECT_EQ(st.no_ik, 300u);
  EXPECT_TRUE(st.consistent());
  EXPECT_EQ(st.valid_draw_fraction(), 0.0);
}

TEST(ConfigurationSampler, SamplesOutsideTheLimitsAreCountedAndSkipped) {
  // A sampler that puts every other sample at a 30° travel angle, outside the ±6° box.
  struct HalfBad {
    ls::UniformSampler inner{2};
    bool bad = false;
    ls::RedundancySample next(const ls::RedundancyLimits& l) noexcept {
      auto s = inner.next(l);
      bad = !bad;
      if (bad) s.travel = 30 * kDeg;
      return s;
    }
  };
  const auto& ref = reference();
  const auto l = ls::RedundancyLimits::from(ref.contours[0].process(), ref.sys.scanner().limits());
  const ls::ConfigurationSampler cs(ref.sys, l);
  HalfBad policy;
  ls::SamplingWorkspace<Sys> ws;
  std::vector<Config> out;
  const Pose kerf = ref.contours[0].frame(0);
  const auto st = cs.collect(kerf, 10000, 1000, policy, ws, out);
  EXPECT_EQ(st.draws, 1000u);
  EXPECT_EQ(st.outside_limits, 500u);
  EXPECT_TRUE(st.consistent());
  expect_valid(ref.sys, l, kerf, out);
}

TEST(ConfigurationSampler, AskingForZeroDrawsNothing) {
  const auto& ref = reference();
  const ls::ConfigurationSampler cs(ref.sys, ls::RedundancyLimits::from(lg::ProcessData{}, ref.sys.scanner().limits()));
  ls::UniformSampler policy(1);
  ls::SamplingWorkspace<Sys> ws;
  std::vector<Config> out;
  const auto st = cs.collect(ref.contours[0].frame(0), 0, 100, policy, ws, out);
  EXPECT_TRUE(st.complete);
  EXPECT_EQ(st.draws, 0u);
}

TEST(ConfigurationSampler, ValidConfigurationsFillTheIncidenceBox) {
  // Over the configurations returned (not just the samples drawn), (α, β) read back by FK covers every cell
  // of a 6 × 6 grid of the box, and no cell is starved (each holds at least a third of its share).
  const auto& ref = reference();
  const auto l = ls::RedundancyLimits::from(ref.contours[0].process(), ref.sys.scanner().limits());
  const ls::ConfigurationSampler cs(ref.sys, l);
  ls::UniformSampler policy(31);
  ls::SamplingWorkspace<Sys> ws;
  const Pose kerf = ref.contours[0].frame(0);
  std::vector<int> counts(36, 0);
  const auto& inc = l.incidence;
  const auto st = cs.sample(kerf, 7200, 1000000, policy, ws, [&](const Config& q, const ls::RedundancySample&) {
    const auto a = ref.sys.incidence(q, kerf);
    const int i = std::clamp(static_cast<int>((a.travel - inc.travel_min) / (inc.travel_max - inc.travel_min) * 6), 0, 5);
    const int j = std::clamp(static_cast<int>((a.work - inc.work_min) / (inc.work_max - inc.work_min) * 6), 0, 5);
    ++counts[static_cast<std::size_t>(i * 6 + j)];
  });
  ASSERT_TRUE(st.complete);
  for (int c : counts) EXPECT_GT(c, 7200 / 36 / 3);
}

}  // namespace

namespace {

TEST(SamplingStats, ConsistencyAndSums) {
  ls::SamplingStats a;
  a.filter_count = 2;
  a.draws = 10;
  a.outside_limits = 1;
  a.no_ik = 3;
  a.draws_with_solutions = 6;
  a.draws_with_valid = 5;
  a.solutions = 20;
  a.valid = 12;
  a.rejected = {5, 2};
  a.surplus = 1;
  a.complete = true;
  EXPECT_TRUE(a.consistent());
  EXPECT_EQ(a.rejected_total(), 7u);
  EXPECT_DOUBLE_EQ(a.valid_draw_fraction(), 0.5);
  EXPECT_DOUBLE_EQ(a.valid_per_draw(), 1.2);
  ls::SamplingStats b = a;
  b.complete = false;
  a += b;
  EXPECT_TRUE(a.consistent());
  EXPECT_EQ(a.draws, 20u);
  EXPECT_EQ(a.rejected[0], 10u);
  EXPECT_FALSE(a.complete);
  a.no_ik += 1;  // a draw counted twice
  EXPECT_FALSE(a.consistent());
  b.valid += 1;  // a configuration counted twice
  EXPECT_FALSE(b.consistent());
}

}  // namespace
