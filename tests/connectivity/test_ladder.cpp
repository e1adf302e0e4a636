// The ladder builder on the reference workpiece (examples/plateaus38), against oracles written in the
// test: every reachable pair's trajectory passes an independent checker; the builder finds what a
// brute-force reference finds on a short contour and nothing that is provably impossible; held motions are
// found; contours that cannot be processed give an all-unreachable matrix with a reason; results are
// deterministic; invalid input throws; memory stays bounded.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdint>
#include <laserseq/connectivity.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "connectivity/ladder_oracle.hpp"

namespace {

using namespace ladder_oracle;  // NOLINT: the test's own oracle namespace

lc::LadderBuilder<Sys>::Result build(const lg::Contour& c, const std::vector<Config>& en,
                                     const std::vector<Config>& ex, std::uint64_t seed,
                                     const lc::LadderOptions& opt = {}, unsigned threads = 1) {
  const lc::LadderBuilder builder(reference().sys, opt);
  return builder.build(c, en, ex, seed, threads);
}

// Every reachable pair (or every `stride`-th one) has a trajectory that passes the independent checker.
void check_trajectories(const lg::Contour& c, std::size_t n, std::size_t stride) {
  const auto& sys = reference().sys;
  const auto en = entries_of(sys, c, n, 1), ex = exits_of(sys, c, n, 2);
  const auto r = build(c, en, ex, 3);
  ASSERT_GT(r.matrix().finite_pairs(), 0u) << c.id() << ": " << r.report().reason;
  EXPECT_TRUE(r.report().reason.empty());
  EXPECT_EQ(r.report().cut_layer, lc::ContourReport::npos);
  std::size_t seen = 0;
  for (std::size_t e = 0; e < en.size(); ++e) {
    for (std::size_t x = 0; x < ex.size(); ++x) {
      const auto traj = r.trajectory(e, x);
      ASSERT_EQ(traj.has_value(), r.matrix().reachable(e, x));
      if (!traj || seen++ % stride != 0) continue;
      EXPECT_EQ(r.matrix().cost(e, x), 0.0);
      expect_valid_trajectory(sys, c, *traj, en[e], ex[x]);
      if (::testing::Test::HasFatalFailure()) return;
      ASSERT_EQ(traj->sigma.size(), traj->size());
      EXPECT_EQ(traj->sigma.front(), 0.0);
      EXPECT_EQ(traj->sigma.back(), 1.0);
    }
  }
}

TEST(Ladder, TrajectoriesOfAShortOpenContourPassTheChecker) { check_trajectories(reference().contour("o09"), 30, 1); }
TEST(Ladder, TrajectoriesOfASmallClosedContourPassTheChecker) { check_trajectories(reference().contour("c04"), 30, 1); }
TEST(Ladder, TrajectoriesOfALongOpenContourPassTheChecker) { check_trajectories(reference().contour("o07"), 30, 7); }
TEST(Ladder, TrajectoriesOfALongClosedContourPassTheChecker) { check_trajectories(reference().contour("c01"), 30, 11); }
// As given in the file: points up to 300 mm apart, so most check points lie between contour points.
TEST(Ladder, TrajectoriesOfContoursAsGivenPassTheChecker) {
  check_trajectories(reference().raw_contour("c05"), 20, 13);
  check_trajectories(reference().raw_contour("o07"), 20, 13);
}

// Brute force on short contours (processed slowly, so that many pairs are possible): straight motions e → x
// and e → n → x through 1,500 middle samples. The builder must find >= 95 % of the reference's pairs with a
// denser sampling, >= 90 % with the defaults, and never a pair that is provably impossible.
void compare_with_brute_force(const std::string& id, double speed) {
  const auto& sys = reference().sys;
  lg::ProcessData slow = reference().contour(id).process();
  slow.speed = speed;
  const lg::Contour c = reference().contour(id).with_process(slow);
  const auto en = entries_of(sys, c, 40, 5), ex = exits_of(sys, c, 40, 6);
  const auto middles = sample_at(sys, c, c.frame_at(0.5), 1500, 7);
  const auto ref = brute_force(sys, c, en, ex, middles, 0.5 * c.length());
  auto compare = [&](const lc::LadderOptions& opt, double need) {
    const auto r = build(c, en, ex, 8, opt);
    std::size_t ref_pairs = 0, found = 0, impossible = 0, found_impossible = 0;
    for (std::size_t e = 0; e < en.size(); ++e) {
      for (std::size_t x = 0; x < ex.size(); ++x) {
        const bool reach = r.matrix().reachable(e, x);
        ref_pairs += ref[e * ex.size() + x];
        found += ref[e * ex.size() + x] && reach ? 1 : 0;
        if (proven_impossible(sys, c, en[e], ex[x])) {
          ++impossible;
          found_impossible += reach ? 1 : 0;
        }
      }
    }
    ASSERT_GT(ref_pairs, 100u);
    ASSERT_GT(impossible, 100u) << "the instance should have provably impossible pairs";
    EXPECT_EQ(found_impossible, 0u);
    const double share = static_cast<double>(found) / static_cast<double>(ref_pairs);
    std::printf("  %s at %.2f m/s, samples %zu, nodes %zu: %zu of the reference's %zu pairs (%.1f %%), %zu in all; "
                "%zu of %zu pairs provably impossible\n",
                id.c_str(), speed, opt.samples_per_layer, opt.max_nodes_per_layer, found, ref_pairs, 100 * share,
                r.matrix().finite_pairs(), impossible, en.size() * ex.size());
    EXPECT_GE(share, need);
  };
  lc::LadderOptions dense;
  dense.samples_per_layer = 400;
  dense.max_nodes_per_layer = 600;
  compare(dense, 0.95);
  compare(lc::LadderOptions{}, 0.90);
}

TEST(Ladder, FindsWhatABruteForceReferenceFindsOnAShortOpenContour) { compare_with_brute_force("o04", 0.05); }
TEST(Ladder, FindsWhatABruteForceReferenceFindsOnASmallClosedContour) { compare_with_brute_force("c04", 0.05); }

// With exits equal to entries on a small closed contour, every entry whose robot can stand still while the
// scanner alone follows the contour (checked by brute force) reaches itself.
TEST(Ladder, FindsEveryHeldMotion) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("c04");
  const auto en = entries_of(sys, c, 40, 9);
  const auto r = build(c, en, en, 10);
  std::size_t held = 0;
  for (std::size_t e = 0; e < en.size(); ++e) {
    if (!straight_motion_ok(sys, c, en[e], 0.0, en[e], c.length())) continue;
    ++held;
    EXPECT_TRUE(r.matrix().reachable(e, e)) << "entry " << e;
  }
  EXPECT_GT(held, 5u);
}

// A speed the joints cannot follow: the spot must run along 30 cm at 50 m/s, beyond the scanner's reach.
TEST(Ladder, TooFastGivesAnAllUnreachableMatrixWithAReason) {
  const auto& sys = reference().sys;
  lg::ProcessData fast = reference().contour("o07").process();
  fast.speed = 50.0;
  const lg::Contour c = reference().contour("o07").with_process(fast);
  const auto en = entries_of(sys, c, 20, 11), ex = exits_of(sys, c, 20, 12);
  const auto r = build(c, en, ex, 13);
  EXPECT_EQ(r.matrix().finite_pairs(), 0u);
  EXPECT_EQ(r.report().finite_pairs, 0u);
  EXPECT_NE(r.report().cut_layer, lc::ContourReport::npos);
  EXPECT_LT(r.report().cut_layer, r.report().layers);
  EXPECT_NE(r.report().reason.find("layer"), std::string::npos) << r.report().reason;
  EXPECT_FALSE(r.trajectory(0, 0).has_value());
  std::printf("  %s\n", r.report().reason.c_str());
}

// An obstacle over the middle of the contour (a user predicate that rejects configurations whose focus is in
// a region) cuts every path; the reason names the filter.
TEST(Ladder, AnObstacleOverTheContourGivesAnAllUnreachableMatrixWithAReason) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o07");
  const Vec3 centre = c.point_at(0.4);
  auto filters = ls::FilterChain(ls::predicate(
      [&sys, centre](const Config& q) { return (sys.forward(q).translation() - centre).norm() > 0.03; }, "obstacle"));
  const auto en = entries_of(sys, c, 20, 14), ex = exits_of(sys, c, 20, 15);
  const lc::LadderBuilder builder(sys, lc::LadderOptions{}, filters);
  const auto r = builder.build(c, en, ex, 16);
  EXPECT_EQ(r.matrix().finite_pairs(), 0u);
  EXPECT_NE(r.report().reason.find("rejected by 'obstacle'"), std::string::npos) << r.report().reason;
  ASSERT_NE(r.report().cut_layer, lc::ContourReport::npos);
  // The cut is at the obstacle: its layer, or a neighbour when no layer lies inside it.
  const auto sigmas = r.layer_sigmas();
  EXPECT_NEAR(sigmas.at(r.report().cut_layer), 0.4, 0.15);
  std::printf("  %s\n", r.report().reason.c_str());
  // Without the obstacle the same contour is processable.
  EXPECT_GT(build(c, en, ex, 16).matrix().finite_pairs(), 0u);
}

TEST(Ladder, SameSeedSameResultWhateverTheThreads) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o05");
  const auto en = entries_of(sys, c, 40, 17), ex = exits_of(sys, c, 40, 18);
  const auto a = build(c, en, ex, 19, {}, 1);
  const auto b = build(c, en, ex, 19, {}, 1);
  const auto t = build(c, en, ex, 19, {}, 2);
  EXPECT_GT(a.matrix().finite_pairs(), 0u);
  EXPECT_EQ(a.matrix().costs(), b.matrix().costs());
  EXPECT_EQ(a.matrix().costs(), t.matrix().costs());
  EXPECT_EQ(a.report().nodes, t.report().nodes);
  EXPECT_EQ(a.report().edges_tested, t.report().edges_tested);
  for (std::size_t e = 0; e < en.size(); e += 5) {
    for (std::size_t x = 0; x < ex.size(); x += 3) {
      const auto ta = a.trajectory(e, x), tt = t.trajectory(e, x);
      ASSERT_EQ(ta.has_value(), tt.has_value());
      if (ta) {
        EXPECT_TRUE(ta->q == tt->q);
      }
    }
  }
}

TEST(Ladder, LayersAndReport) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("c05");
  const auto en = entries_of(sys, c, 20, 20), ex = exits_of(sys, c, 20, 21);
  lc::LadderOptions opt;
  opt.layer_spacing = 0.03;
  const auto r = build(c, en, ex, 22, opt);
  const auto s = r.layer_sigmas();
  ASSERT_EQ(s.size(), r.report().layers);
  EXPECT_EQ(s.front(), 0.0);
  EXPECT_EQ(s.back(), 1.0);
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_GT(s[i], s[i - 1]);
    EXPECT_LE((s[i] - s[i - 1]) * c.length(), opt.layer_spacing + opt.resolution);
  }
  const auto& rep = r.report();
  EXPECT_EQ(rep.finite_pairs, r.matrix().finite_pairs());
  EXPECT_GE(rep.nodes, en.size() + ex.size());
  EXPECT_GE(rep.edges_tested, rep.edges_valid);
  EXPECT_GT(rep.edges_valid, 0u);
  EXPECT_GE(rep.check_points, static_cast<std::size_t>(c.length() / opt.resolution));
  EXPECT_GT(rep.meet_layer, 0u);
  EXPECT_LT(rep.meet_layer, rep.layers - 1);
  EXPECT_GT(rep.bytes, 0u);
  EXPECT_GE(rep.seconds, 0.0);
  EXPECT_EQ(rep.invalid_entries, 0u);
  EXPECT_EQ(rep.invalid_exits, 0u);
}

TEST(Ladder, EntriesOrExitsThatViolateALimitAreUnreachable) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o09");
  auto en = entries_of(sys, c, 40, 23);
  const auto ex = exits_of(sys, c, 40, 24);
  // An entry with the beam at 15° travel angle: its focus is on the point, but outside the ±6° limits.
  lg::ProcessData wide = c.process();
  wide.incidence = lg::IncidenceLimits::symmetric(15 * std::numbers::pi / 180, 0.0);
  auto l = ls::RedundancyLimits::from(wide, sys.scanner().limits());
  l.incidence.travel_min = 14 * std::numbers::pi / 180;
  const ls::ConfigurationSampler cs(sys, l);
  ls::SamplingWorkspace<Sys> ws;
  ls::UniformSampler policy(25);
  std::vector<Config> tilted;
  cs.collect(c.frame(0), 1, 100000, policy, ws, tilted);
  ASSERT_EQ(tilted.size(), 1u);
  en.push_back(tilted[0]);
  const auto r = build(c, en, ex, 26);
  EXPECT_EQ(r.report().invalid_entries, 1u);
  for (std::size_t x = 0; x < ex.size(); ++x) EXPECT_FALSE(r.matrix().reachable(en.size() - 1, x));
  EXPECT_GT(r.matrix().finite_pairs(), 0u);
  // Only invalid entries: nothing reachable, and the reason says why.
  const auto none = build(c, std::vector<Config>{tilted[0]}, ex, 26);
  EXPECT_EQ(none.matrix().finite_pairs(), 0u);
  EXPECT_EQ(none.report().cut_layer, 0u);
  EXPECT_NE(none.report().reason.find("incidence"), std::string::npos) << none.report().reason;
}

TEST(Ladder, NoEntriesOrNoExits) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o09");
  const auto ex = exits_of(sys, c, 10, 27);
  const auto r = build(c, {}, ex, 28);
  EXPECT_EQ(r.matrix().entries(), 0u);
  EXPECT_EQ(r.matrix().exits(), ex.size());
  EXPECT_EQ(r.matrix().finite_pairs(), 0u);
  EXPECT_FALSE(r.report().reason.empty());
  const auto r2 = build(c, entries_of(sys, c, 10, 29), {}, 28);
  EXPECT_EQ(r2.matrix().exits(), 0u);
  EXPECT_FALSE(r2.report().reason.empty());
}

TEST(Ladder, InvalidInputThrows) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("o09");
  auto en = entries_of(sys, c, 4, 29);
  const auto ex = exits_of(sys, c, 4, 30);
  const lc::LadderBuilder builder(sys, lc::LadderOptions{});
  // Exits given as entries: their focus is at the other end of the contour.
  try {
    (void)builder.build(c, ex, ex, 1);
    ADD_FAILURE() << "no throw";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("entry 0: the focus is"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("o09"), std::string::npos) << e.what();
  }
  // Indices out of range.
  const auto r = builder.build(c, en, ex, 1);
  EXPECT_THROW((void)r.matrix().reachable(en.size(), 0), laserseq::Error);
  EXPECT_THROW((void)r.trajectory(0, ex.size()), laserseq::Error);
  // A configuration that is not finite.
  en[2][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)builder.build(c, en, ex, 1), laserseq::Error);
}

TEST(Ladder, OptionsAreValidated) {
  const auto& sys = reference().sys;
  auto bad = [&](auto change) {
    lc::LadderOptions o;
    change(o);
    EXPECT_THROW(lc::LadderBuilder(sys, o), laserseq::Error);
  };
  bad([](lc::LadderOptions& o) { o.layer_spacing = 0; });
  bad([](lc::LadderOptions& o) { o.layer_spacing = std::numeric_limits<double>::infinity(); });
  bad([](lc::LadderOptions& o) { o.resolution = -1; });
  bad([](lc::LadderOptions& o) { o.resolution = 2 * o.layer_spacing; });
  bad([](lc::LadderOptions& o) { o.max_nodes_per_layer = 0; });
  bad([](lc::LadderOptions& o) { o.speed_tolerance = 1.5; });
  bad([](lc::LadderOptions& o) { o.merge_fraction = -0.1; });
  bad([](lc::LadderOptions& o) { o.focus_tolerance = 0; });
  bad([](lc::LadderOptions& o) { o.hub_rotations = 100000; });
  try {
    lc::LadderOptions o;
    o.resolution = 0.5;
    lc::LadderBuilder b(sys, o);
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
}

// A closed contour entered at three points, from the three pieces between them (ContourConnectivity::loops):
// each result's matrix is the brute-force chain through the pieces' matrices, its trajectories pass the
// independent checker on the contour processed from its point, it never has a provably impossible pair, and
// pieces that do not join are refused.
TEST(Ladder, LoopsOfAClosedContourFromItsPieces) {
  const auto& sys = reference().sys;
  const lg::Contour& c = reference().contour("c01");
  const std::vector<double> at{0.1, 0.45, 0.8};
  const std::size_t n = at.size(), half = 15;
  std::vector<std::vector<Config>> w(n);
  for (std::size_t k = 0; k < n; ++k) {
    w[k] = sample_at(sys, c, c.frame_at(at[k]), 2 * half, 20 + k);
    ASSERT_EQ(w[k].size(), 2 * half);
  }
  std::vector<lc::LadderBuilder<Sys>::Result> pieces;
  for (std::size_t k = 0; k < n; ++k) pieces.push_back(build(c.piece(at[k], at[(k + 1) % n]), w[k], w[(k + 1) % n], 30 + k));
  // At each point the entry set is its first half, the exit set its second half.
  const std::vector<lc::LoopPoint> points(n, lc::LoopPoint{0, half, half, half});
  const auto loops = lc::ContourConnectivity<Sys>::loops(pieces, points);
  ASSERT_EQ(loops.size(), n);
  for (std::size_t s = 0; s < n; ++s) {
    const auto& r = loops[s];
    EXPECT_TRUE(r.is_loop());
    ASSERT_EQ(r.matrix().entries(), half);
    ASSERT_EQ(r.matrix().exits(), half);
    const lg::Contour from = c.rotated_start(at[s]);
    std::size_t found = 0, checked = 0;
    for (std::size_t e = 0; e < half; ++e) {
      for (std::size_t x = 0; x < half; ++x) {
        // Brute force: the configurations reached from e at each point after s, then whether x is.
        std::vector<char> reach(2 * half, 0);
        reach[e] = 1;
        for (std::size_t j = 0; j < n; ++j) {
          const auto& m = pieces[(s + j) % n].matrix();
          std::vector<char> next(2 * half, 0);
          for (std::size_t u = 0; u < 2 * half; ++u)
            for (std::size_t v = 0; v < 2 * half; ++v) next[v] = next[v] || (reach[u] && m.reachable(u, v));
          reach = next;
        }
        ASSERT_EQ(r.matrix().reachable(e, x), reach[half + x] != 0) << "loop " << s << " pair " << e << ", " << x;
        const auto traj = r.trajectory(e, x);
        ASSERT_EQ(traj.has_value(), r.matrix().reachable(e, x));
        if (!traj) continue;
        EXPECT_FALSE(proven_impossible(sys, from, w[s][e], w[s][half + x]));
        if (found++ % 5 != 0) continue;
        ++checked;
        expect_valid_trajectory(sys, from, *traj, w[s][e], w[s][half + x]);
        if (::testing::Test::HasFatalFailure()) return;
        EXPECT_EQ(traj->sigma.back(), 1.0);
        for (std::size_t i = 0; i < traj->size(); ++i)
          ASSERT_EQ(traj->check[i] + 1 == r.report().check_points, i + 1 == traj->size());
        const auto calm = r.calm_trajectory(e, x, Eigen::VectorXd::Ones(Sys::kRobotDof));
        ASSERT_TRUE(calm.has_value());
        expect_valid_trajectory(sys, from, *calm, w[s][e], w[s][half + x]);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
    const auto dedicated = build(from, std::vector<Config>(w[s].begin(), w[s].begin() + half),
                                 std::vector<Config>(w[s].begin() + half, w[s].end()), 40 + s);
    std::printf("  loop from σ %.2f: %zu of %zu pairs (%zu checked), a ladder of its own from there %zu; %zu layers\n",
                at[s], found, half * half, checked, dedicated.matrix().finite_pairs(), r.report().layers);
    EXPECT_GT(found, 0u) << r.report().reason;
    // Smoothed for acceleration limits across the pieces' junctions (the loop's check points placing the
    // scanner): where it succeeds, the same times and ends, the spot on the contour at every sample, the beam
    // within the limits (the speeds are the verification's, as for any smoothed path).
    std::size_t smoothed = 0;
    for (std::size_t e = 0; e < half && smoothed < 3; ++e)
      for (std::size_t x = 0; x < half && smoothed < 3; ++x) {
        auto traj = r.calm_trajectory(e, x, Eigen::VectorXd::Ones(Sys::kRobotDof));
        if (!traj) continue;
        const auto before = *traj;
        const Eigen::VectorXd amax = Eigen::VectorXd::Constant(Sys::kRobotDof, 20.0);
        if (!r.smooth(*traj, amax, 0.9).empty()) continue;
        ++smoothed;
        ASSERT_EQ(traj->t, before.t);
        EXPECT_TRUE(traj->q.front() == w[s][e] && traj->q.back() == w[s][half + x]);
        const auto limits = ls::RedundancyLimits::from(from.process(), sys.scanner().limits());
        for (std::size_t k = 0; k < traj->size(); ++k) {
          const double sigma = std::min(1.0, traj->t[k] * from.process().speed / from.length());
          ASSERT_LE((sys.forward(traj->q[k]).translation() - from.point_at(sigma)).norm(), 1e-5) << "sample " << k;
          const auto a = sys.incidence(traj->q[k], from.frame_at(sigma));
          ASSERT_TRUE(limits.admits_incidence(a.travel, a.work, 1e-9)) << "sample " << k;
        }
      }
    EXPECT_GT(smoothed, 0u) << "loop " << s;
    EXPECT_EQ(r.report().meet_layer, lc::ContourReport::npos);
    EXPECT_EQ(r.layer_sigmas().size(), r.report().layers);
  }
  // One piece interrupted: every loop is.
  const auto cut = lc::ContourConnectivity<Sys>::loops(
      {pieces[0], lc::ContourConnectivity<Sys>::interrupted_result(laserseq::Interruption::kCancelled), pieces[2]}, points);
  for (const auto& r : cut) EXPECT_EQ(r.report().interrupted, laserseq::Interruption::kCancelled);
  // Pieces that do not join, or points that do not fit them.
  std::vector<lc::LadderBuilder<Sys>::Result> swapped{pieces[1], pieces[0], pieces[2]};
  EXPECT_THROW((void)lc::ContourConnectivity<Sys>::loops(swapped, points), laserseq::Error);
  EXPECT_THROW((void)lc::ContourConnectivity<Sys>::loops(pieces, std::vector<lc::LoopPoint>(2)), laserseq::Error);
  EXPECT_THROW((void)lc::ContourConnectivity<Sys>::loops(pieces, std::vector<lc::LoopPoint>(n, {20, half, 0, half})),
               laserseq::Error);
  EXPECT_THROW((void)lc::ContourConnectivity<Sys>::loops({pieces[0], lc::ContourConnectivity<Sys>(), pieces[2]}, points),
               laserseq::Error);
}

// Memory: 1,000 layers (one per waypoint), 100 samples per layer, 100 × 100 entries and exits.
TEST(Ladder, MemoryStaysBoundedOnAThousandLayers) {
  const auto& sys = reference().sys;
  const lg::Contour base = reference().contour("c01");
  const double step = base.length() / 1000.0;
  const lg::Contour c = base.resampled(step);
  ASSERT_GE(c.size(), 1000u);
  const auto en = entries_of(sys, c, 100, 32);
  const auto& ex = en;  // a closed contour: its entries are exits too, and their chains fill the layers
  lc::LadderOptions opt;
  opt.layer_spacing = step;
  opt.resolution = step;
  opt.samples_per_layer = 100;
  const auto r = build(c, en, ex, 34, opt);
  EXPECT_GE(r.report().layers, 1000u);
  EXPECT_GT(r.report().nodes, 50000u);
  EXPECT_GT(r.matrix().finite_pairs(), 0u);
  EXPECT_LT(r.report().bytes, 40u << 20) << r.report().bytes;
  std::printf("  %zu layers, %zu nodes, %.1f MB, %zu pairs\n", r.report().layers, r.report().nodes,
              static_cast<double>(r.report().bytes) / (1 << 20), r.matrix().finite_pairs());
}

}  // namespace
