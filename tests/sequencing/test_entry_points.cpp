// Step 1, the entry points: the E-GTSP on the projected candidates against brute force over every order,
// direction and candidate, on small workpieces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/sequencing/entry_points.hpp>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

namespace {

using laserseq::Pose;
using laserseq::Vec3;
using laserseq::geometry::Closure;
using laserseq::geometry::Contour;

Contour circle(const std::string& id, const Vec3& c, double r, const Vec3& normal) {
  std::vector<Vec3> p;
  const Vec3 n = normal.normalized();
  const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
  for (int k = 0; k < 24; ++k) {
    const double a = 2 * std::numbers::pi * k / 24;
    p.push_back(c + r * (std::cos(a) * u + std::sin(a) * v));
  }
  return Contour(id, p, {n}, Closure::kClosed);
}

Contour line(const std::string& id, const Vec3& a, const Vec3& b) { return Contour(id, {a, b}, {Vec3::UnitZ()}, Closure::kOpen); }

// The lifted candidate points of a contour, as the step defines them.
struct Cand {
  Vec3 in, out;
  double sigma;
};
std::vector<Cand> candidates(const Contour& c, std::size_t n, double standoff) {
  auto lift = [&](double s) {
    const Pose f = c.frame_at(s);
    return Vec3(f.translation() + standoff * f.linear().col(2));
  };
  std::vector<Cand> out;
  if (c.closed()) {
    for (double s : c.sample_sigmas(n)) out.push_back({lift(s), lift(s), s});
  } else {
    out.push_back({lift(0), lift(1), 0});
    out.push_back({lift(1), lift(0), 1});
  }
  return out;
}

// The shortest open path through one candidate of every contour, by enumeration.
double brute_force(const std::vector<Contour>& cs, std::size_t n, double standoff) {
  std::vector<std::vector<Cand>> cand;
  for (const auto& c : cs) cand.push_back(candidates(c, n, standoff));
  std::vector<std::size_t> order(cs.size());
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    // Dynamic programme over the fixed order: best length ending at each candidate.
    std::vector<double> d(cand[order[0]].size(), 0.0);
    for (std::size_t k = 1; k < order.size(); ++k) {
      const auto& prev = cand[order[k - 1]];
      const auto& cur = cand[order[k]];
      std::vector<double> nd(cur.size(), std::numeric_limits<double>::infinity());
      for (std::size_t j = 0; j < cur.size(); ++j)
        for (std::size_t i = 0; i < prev.size(); ++i) nd[j] = std::min(nd[j], d[i] + (prev[i].out - cur[j].in).norm());
      d = nd;
    }
    best = std::min(best, *std::min_element(d.begin(), d.end()));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// The length of the chosen entry points' path, recomputed (closed contours only: their σ fixes the point).
double path_length(const std::vector<Contour>& cs, const laserseq::sequencing::EntryPoints& r, std::size_t n,
                   double standoff) {
  double len = 0;
  Vec3 prev_out = Vec3::Zero();
  for (std::size_t k = 0; k < r.order.size(); ++k) {
    const Contour& c = cs[r.order[k]];
    const auto cand = candidates(c, n, standoff);
    const Cand* pick = nullptr;
    for (const auto& x : cand)
      if (std::abs(x.sigma - r.sigma[r.order[k]]) < 1e-12) pick = &x;
    if (pick == nullptr) return std::numeric_limits<double>::quiet_NaN();
    if (k > 0) len += (prev_out - pick->in).norm();
    prev_out = pick->out;
  }
  return len;
}

TEST(EntryPoints, MatchBruteForceOnSmallWorkpieces) {
  laserseq::Rng rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Contour> cs;
    const int closed = 2 + trial % 3, open = trial % 2;
    for (int i = 0; i < closed; ++i) {
      const Vec3 c(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 0.2));
      const Vec3 n(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 1.0);
      cs.push_back(circle("c" + std::to_string(i), c, rng.uniform(0.02, 0.1), n));
    }
    for (int i = 0; i < open; ++i) {
      const Vec3 a(rng.uniform(0, 1), rng.uniform(0, 1), 0), b = a + Vec3(rng.uniform(-0.2, 0.2), 0.15, 0);
      cs.push_back(line("o" + std::to_string(i), a, b));
    }
    const std::size_t n = 6;
    const double standoff = 0.3;
    laserseq::gtsp::SolverOptions so;
    so.time_limit = 5;
    so.stall_limit = 300;
    so.seed = 3;
    const auto r = laserseq::sequencing::choose_entry_points(cs, n, standoff, so);
    ASSERT_EQ(r.order.size(), cs.size());
    std::vector<std::size_t> sorted = r.order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < cs.size(); ++i) EXPECT_EQ(sorted[i], i);
    const double opt = brute_force(cs, n, standoff);
    EXPECT_NEAR(r.length, opt, 1e-9) << "trial " << trial;
    if (open == 0) {
      EXPECT_NEAR(path_length(cs, r, n, standoff), r.length, 1e-9) << "trial " << trial;
    }
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (!cs[i].closed()) {
        EXPECT_EQ(r.sigma[i], 0.0);
      }
      EXPECT_GE(r.sigma[i], 0.0);
      EXPECT_LT(r.sigma[i], 1.0);
    }
  }
}

TEST(EntryPoints, OneContourAndBadInput) {
  const std::vector<Contour> one{circle("c", Vec3(0, 0, 0), 0.05, Vec3::UnitZ())};
  const auto r = laserseq::sequencing::choose_entry_points(one, 10, 0.5, {});
  ASSERT_EQ(r.order.size(), 1u);
  EXPECT_EQ(r.sigma[0], 0.0);
  EXPECT_THROW(laserseq::sequencing::choose_entry_points(std::vector<Contour>{}, 10, 0.5, {}), laserseq::Error);
  EXPECT_THROW(laserseq::sequencing::choose_entry_points(one, 0, 0.5, {}), laserseq::Error);
}

TEST(EntryPoints, SameSeedSameChoice) {
  std::vector<Contour> cs;
  laserseq::Rng rng(11);
  for (int i = 0; i < 8; ++i)
    cs.push_back(circle("c" + std::to_string(i), Vec3(rng.uniform(0, 1), rng.uniform(0, 1), 0), 0.05, Vec3::UnitZ()));
  laserseq::gtsp::SolverOptions so;
  so.time_limit = std::numeric_limits<double>::infinity();
  so.iteration_limit = 50;
  so.seed = 5;
  const auto a = laserseq::sequencing::choose_entry_points(cs, 20, 0.5, so);
  const auto b = laserseq::sequencing::choose_entry_points(cs, 20, 0.5, so);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(a.length, b.length);
}

}  // namespace
