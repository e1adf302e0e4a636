// The ladder's edge checks: MotionModel::edge_ok (the build's check: quick scanner test, filters last, no
// reason) gives the verdict of MotionModel::edge (the reference order: every check at every check point, the
// first failure's reason) on every edge, whatever the filters, the incidence limits and the Z_R range; a
// filter that declares kIgnoresScannerJoints changes no result of a build; the model's continuous margins
// are >= 0 exactly where a configuration is valid.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <laserseq/connectivity.hpp>
#include <laserseq/core/random.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "connectivity/ladder_oracle.hpp"

namespace {

using namespace ladder_oracle;
template <class F>
using Model = lc::detail::MotionModel<Sys, F>;

// A pose-aware check that rejects the configurations whose head is inside a ball (an obstacle near the
// robot's path), from the known flange pose; it counts how often it was asked.
struct Ball {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  bool operator()(const Config& /*q*/) const noexcept { return true; }  // not asked without poses here
  bool operator()(const Config& /*q*/, const ls::KnownPoses& known) const noexcept {
    return (known.flange.translation() - centre).norm() > radius;
  }
  [[nodiscard]] std::string_view name() const noexcept { return "ball"; }
};
// The same, declaring that its verdict does not depend on the scanner joints.
struct DeclaredBall : Ball {
  static constexpr bool kIgnoresScannerJoints = true;
};
// A check that reads the scanner joints: their exact values matter to it.
struct MirrorBand {
  bool operator()(const Config& q) const noexcept { return !(q[6] > 0.021 && q[6] < 0.023); }
  [[nodiscard]] std::string_view name() const noexcept { return "mirror band"; }
};

static_assert(!lc::detail::all_ignore_scanner_joints<ls::FilterChain<Ball>>());
static_assert(lc::detail::all_ignore_scanner_joints<ls::FilterChain<DeclaredBall>>());
static_assert(!lc::detail::all_ignore_scanner_joints<ls::FilterChain<DeclaredBall, MirrorBand>>());

struct Tally {
  std::size_t edges = 0, valid = 0, quick_points = 0;
  std::size_t kinds[8] = {};
};

// Random edges between configurations valid at the layers of `c` (sampled), their robot joints moved a
// little or held, in both directions; edge_ok must agree with edge on each.
template <class F>
Tally compare_edges(const lg::Contour& c, const F& filters, std::size_t per_layer, std::uint64_t seed) {
  const auto& sys = reference().sys;
  const auto limits = ls::RedundancyLimits::from(c.process(), sys.scanner().limits());
  const Model<F> model(sys, lc::detail::make_path(c, 0.04, 0.001), limits, filters, 1e-9);
  const auto& path = model.path();
  const ls::ConfigurationSampler cs(sys, limits);
  ls::SamplingWorkspace<Sys> ws;
  std::vector<std::vector<Config>> at(path.layers());
  for (std::size_t g = 0; g < path.layers(); ++g) {
    ls::UniformSampler policy(laserseq::Rng::split(seed, g));
    cs.collect(path.kerf[path.layer[g]], per_layer, 100000, policy, ws, at[g]);
  }
  laserseq::Rng rng(seed);
  typename Model<F>::EdgeScratch scratch;
  Tally t;
  for (std::size_t g = 0; g + 1 < path.layers(); ++g) {
    const std::size_t h = (g % 3 == 2 && g + 2 < path.layers()) ? g + 2 : g + 1;  // some edges span two layers
    if (at[g].empty() || at[h].empty()) continue;
    for (std::size_t i = 0; i < 8 * per_layer; ++i) {
      const Config& a = at[g][rng.below(at[g].size())];
      Config b = at[h][rng.below(at[h].size())];
      const std::size_t kind = i % 6;
      if (kind != 0) {  // a continuation: robot held (1) or moved (2: 1 mrad, 3: 20 mrad, 4: 50, 5: 100)
        Config r = a;
        constexpr double kStep[6] = {0, 0, 1e-3, 2e-2, 5e-2, 1e-1};
        const double step = kStep[kind];
        for (int j = 0; j < 6; ++j) r[j] += step * rng.uniform(-1.0, 1.0);
        if (!model.place(r.head<6>(), path.layer[h], b).ok) continue;
      }
      for (const bool forward : {true, false}) {
        const Config& p = forward ? a : b;
        const Config& q = forward ? b : a;
        const std::size_t kp = forward ? path.layer[g] : path.layer[h], kq = forward ? path.layer[h] : path.layer[g];
        const auto v = model.edge(p, kp, q, kq);
        const bool ok = model.edge_ok(p, kp, q, kq, scratch);
        EXPECT_EQ(ok, v.ok) << c.id() << ": layers " << g << " → " << h << ", edge " << i;
        ++t.edges;
        if (v.ok)
          ++t.valid;
        else
          ++t.kinds[static_cast<int>(v.kind)];
      }
    }
  }
  return t;
}

void report(const char* what, const Tally& t) {
  std::printf("  %s: %zu edges, %zu valid; failures: speed %zu, scanner %zu, incidence %zu, Z_R %zu, filter %zu\n",
              what, t.edges, t.valid, t.kinds[0], t.kinds[1], t.kinds[2], t.kinds[3], t.kinds[4]);
}

Ball ball_on(const lg::Contour& c) {
  // Over the contour's middle, at the height of the flange poses seen there (about 1 m above the spot,
  // 0.2 m across): some edges pass through it.
  Ball b;
  const auto& sys = reference().sys;
  const auto en = sample_at(sys, c, c.frame_at(0.5), 1, 3);
  b.centre = en.empty() ? c.point_at(0.5) : Vec3(sys.flange(en.front()).translation());
  b.radius = 0.05;
  return b;
}

TEST(Motion, EdgeOkAgreesWithEdgeWithoutFilters) {
  for (const char* id : {"o07", "c04", "c13"}) {
    const Tally t = compare_edges(reference().contour(id), ls::FilterChain<>(), 40, 5);
    report(id, t);
    EXPECT_GT(t.valid, 50u);
    EXPECT_GT(t.kinds[1] + t.kinds[2], 30u);  // scanner and incidence failures were exercised
  }
}

TEST(Motion, EdgeOkAgreesWithEdgeWithFilters) {
  const lg::Contour& c = reference().contour("o07");
  const Ball ball = ball_on(c);
  const Tally t = compare_edges(c, ls::FilterChain(ball), 40, 6);
  report("ball", t);
  EXPECT_GT(t.kinds[4], 10u);  // the filter rejected some
  EXPECT_GT(t.valid, 50u);
  const Tally d = compare_edges(c, ls::FilterChain(DeclaredBall{ball}), 40, 6);
  EXPECT_EQ(d.edges, t.edges);
  EXPECT_EQ(d.valid, t.valid);
  const Tally m = compare_edges(c, ls::FilterChain(DeclaredBall{ball}, MirrorBand{}), 40, 6);
  report("ball + mirror band", m);
  EXPECT_GT(m.kinds[4], t.kinds[4]);  // the band rejected some too, from exactly solved scanner joints
}

TEST(Motion, EdgeOkAgreesWithEdgeWithConeLimits) {
  lg::ProcessData p = reference().contour("c13").process();
  p.incidence = lg::IncidenceLimits::cone_of(lg::deg_to_rad(5));
  const lg::Contour c = reference().contour("c13").with_process(p);
  const Tally t = compare_edges(c, ls::FilterChain<>(), 60, 7);
  report("cone", t);
  EXPECT_GT(t.valid, 20u);
  EXPECT_GT(t.kinds[2], 10u);
}

TEST(Motion, EdgeOkAgreesWithEdgeWithARestrictedRotation) {
  lg::ProcessData p = reference().contour("o07").process();
  p.rotation_min = -0.5;
  p.rotation_max = 1.5;
  const lg::Contour c = reference().contour("o07").with_process(p);
  const Tally t = compare_edges(c, ls::FilterChain<>(), 40, 8);
  report("Z_R in [-0.5, 1.5]", t);
  EXPECT_GT(t.valid, 20u);
}

// Tight incidence limits: many check points near a limit, where the quick test defers to the solved joints.
TEST(Motion, EdgeOkAgreesWithEdgeWithTightLimits) {
  lg::ProcessData p = reference().contour("c04").process();
  p.incidence = lg::IncidenceLimits::symmetric(lg::deg_to_rad(1.5), lg::deg_to_rad(1.0));
  const lg::Contour c = reference().contour("c04").with_process(p);
  const Tally t = compare_edges(c, ls::FilterChain<>(), 60, 9);
  report("|α| <= 1.5°, |β| <= 1°", t);
  EXPECT_GT(t.kinds[2], 10u);
}

// MotionModel::margins (what ContourConnectivity::smooth moves a configuration back within the limits by) has
// every margin >= 0 exactly where place_robot finds the configuration valid (no filters), for box and cone
// incidence limits and a restricted Z_R: random robot joints around valid configurations, near and far.
void margins_agree(const lg::Contour& c, std::uint64_t seed, const char* what) {
  const auto& sys = reference().sys;
  const auto limits = ls::RedundancyLimits::from(c.process(), sys.scanner().limits());
  const Model<ls::FilterChain<>> model(sys, lc::detail::make_path(c, 0.04, 0.001), limits, ls::FilterChain<>(), 1e-9);
  const auto& path = model.path();
  const ls::ConfigurationSampler cs(sys, limits);
  ls::SamplingWorkspace<Sys> ws;
  laserseq::Rng rng(seed);
  std::size_t valid = 0, invalid = 0;
  for (std::size_t g = 0; g < path.layers(); ++g) {
    std::vector<Config> at;
    ls::UniformSampler policy(laserseq::Rng::split(seed, g));
    cs.collect(path.kerf[path.layer[g]], 10, 100000, policy, ws, at);
    for (const Config& a : at)
      for (const double step : {0.0, 1e-3, 1e-2, 3e-2, 1e-1}) {
        Config r = a;
        for (int j = 0; j < 6; ++j) r[j] += step * rng.uniform(-1.0, 1.0);
        const std::size_t k = path.layer[g];
        Config q;
        const bool ok = model.place_robot(r, k, q).ok;
        lc::detail::Margins m;
        ASSERT_TRUE(model.margins(r, k, m)) << what;
        const double least = *std::min_element(m.v.begin(), m.v.begin() + m.count);
        if (std::abs(least) < 1e-9) continue;  // on a limit: either answer
        EXPECT_EQ(ok, least > 0) << what << ": layer " << g << ", step " << step << ", least margin " << least;
        ++(ok ? valid : invalid);
      }
  }
  std::printf("  %s: %zu valid, %zu not\n", what, valid, invalid);
  EXPECT_GT(valid, 20u) << what;
  EXPECT_GT(invalid, 20u) << what;
}

TEST(Motion, MarginsAreNonNegativeExactlyWhereAConfigurationIsValid) {
  margins_agree(reference().contour("o07"), 11, "box limits");
  lg::ProcessData p = reference().contour("c13").process();
  p.incidence = lg::IncidenceLimits::cone_of(lg::deg_to_rad(5));
  margins_agree(reference().contour("c13").with_process(p), 12, "cone");
  p = reference().contour("o07").process();
  p.rotation_min = -0.5;
  p.rotation_max = 1.5;
  margins_agree(reference().contour("o07").with_process(p), 13, "Z_R in [-0.5, 1.5]");
}

bool same_bits(const Config& a, const Config& b) { return std::memcmp(a.data(), b.data(), sizeof(Config)) == 0; }

// A build with a filter that declares kIgnoresScannerJoints (and does ignore them) gives the same matrix, the
// same report and the same trajectories, to the bit, as with the same filter undeclared.
TEST(Motion, ADeclaredFilterChangesNoResult) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o07");
  const Ball ball = ball_on(c);
  const auto en = entries_of(sys, c, 30, 21), ex = exits_of(sys, c, 30, 22);
  const lc::LadderBuilder plain(sys, lc::LadderOptions{}, ls::FilterChain(ball));
  const lc::LadderBuilder declared(sys, lc::LadderOptions{}, ls::FilterChain(DeclaredBall{ball}));
  const auto r1 = plain.build(c, en, ex, 23);
  const auto r2 = declared.build(c, en, ex, 23);
  ASSERT_GT(r1.matrix().finite_pairs(), 0u);
  EXPECT_EQ(r1.matrix().costs(), r2.matrix().costs());
  EXPECT_EQ(r1.report().nodes, r2.report().nodes);
  EXPECT_EQ(r1.report().edges_tested, r2.report().edges_tested);
  EXPECT_EQ(r1.report().edges_valid, r2.report().edges_valid);
  std::size_t compared = 0;
  for (std::size_t e = 0; e < en.size(); ++e)
    for (std::size_t x = 0; x < ex.size(); x += 3) {
      if (!r1.matrix().reachable(e, x)) continue;
      const auto t1 = r1.trajectory(e, x), t2 = r2.trajectory(e, x);
      ASSERT_TRUE(t1 && t2);
      ASSERT_EQ(t1->size(), t2->size());
      for (std::size_t i = 0; i < t1->size(); ++i) {
        EXPECT_EQ(t1->t[i], t2->t[i]);
        EXPECT_TRUE(same_bits(t1->q[i], t2->q[i])) << "pair " << e << ", " << x << ", sample " << i;
      }
      ++compared;
    }
  EXPECT_GT(compared, 10u);
}

// A check that rejects the spot within 3 mm of a point of the contour: between two layers, it cuts every
// edge between them but no layer node.
struct SpotBand {
  Vec3 centre = Vec3::Zero();
  bool operator()(const Config& q) const noexcept {
    return (reference().sys.forward(q).translation() - centre).norm() > 0.003;
  }
  bool operator()(const Config& /*q*/, const ls::KnownPoses& known) const noexcept {
    return (known.spot - centre).norm() > 0.003;
  }
  [[nodiscard]] std::string_view name() const noexcept { return "spot band"; }
};

// When no edge reaches a layer, its reason counts every failed edge by its first reason, as the reference
// check finds them (the build itself only asks whether edges are valid, in a cheaper order).
TEST(Motion, TheReasonOfACutCountsTheReferenceVerdicts) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o07");
  const auto en = entries_of(sys, c, 20, 31), ex = exits_of(sys, c, 20, 32);
  const auto sigmas = lc::LadderBuilder(sys, lc::LadderOptions{}).build(c, en, ex, 33).layer_sigmas();
  ASSERT_GT(sigmas.size(), 4u);
  const SpotBand band{c.point_at(0.5 * (sigmas[2] + sigmas[3]))};
  const auto r = lc::LadderBuilder(sys, lc::LadderOptions{}, ls::FilterChain(band)).build(c, en, ex, 33);
  ASSERT_EQ(r.matrix().finite_pairs(), 0u);
  EXPECT_EQ(r.report().cut_layer, 3u);
  const std::string& why = r.report().reason;
  EXPECT_NE(why.find("no valid edge between layer 2 and layer 3"), std::string::npos) << why;
  EXPECT_NE(why.find("rejected by 'spot band' ×"), std::string::npos) << why;
  EXPECT_NE(why.find("speed ×"), std::string::npos) << why;
  std::printf("  %s\n", why.c_str());
}

}  // namespace
