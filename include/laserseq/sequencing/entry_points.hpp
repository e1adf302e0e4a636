#pragma once
/// @file
/// Step 1 of the pipeline: one entry point per closed contour. N evenly spaced candidates per closed
/// contour and the two ends of an open one are projected along the surface normal by the stand-off; an
/// E-GTSP over those projected points, on Cartesian distance, picks one candidate per contour.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/gtsp/instance.hpp"
#include "laserseq/gtsp/solver.hpp"

namespace laserseq::sequencing {

/// The chosen entry points.
struct EntryPoints {
  std::vector<double> sigma;        ///< per contour: σ of the entry (closed), 0 (open: decided in step 4)
  std::vector<std::size_t> order;   ///< the contours in the order of the Cartesian tour
  double length = 0;                ///< length of that tour (stand-off points, no return), m
  gtsp::SolverStats stats;          ///< the solver's run
  std::size_t nodes = 0;            ///< nodes of the E-GTSP
};

namespace detail {

// Nodes of the entry-point E-GTSP: per closed contour its candidates, per open contour its two
// directions (enter at one end, leave at the other), and a free start node (index n − 1) whose edges
// cost 0, so that the cycle through it is the best open path.
struct EntryNodes {
  std::vector<Vec3> in, out;  // where the spot path enters and leaves, projected
  std::vector<double> sigma;  // the candidate's σ (closed) or 0 / 1 (open: entry end)
  std::vector<int> contour;   // owning contour, −1 for the start node
};

struct EntryCost {
  std::shared_ptr<const EntryNodes> nodes;
  double operator()(int i, int j) const noexcept {
    const auto& n = *nodes;
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    if (n.contour[a] < 0 || n.contour[b] < 0) return 0.0;
    return (n.out[a] - n.in[b]).norm();
  }
};

}  // namespace detail

/// Picks an entry point per closed contour (see the file comment). `contours` are in the world frame;
/// `candidates` per closed contour (N), `standoff` in m. Deterministic for the seed of `solver` when the
/// solver stops on an iteration or stall limit; with a time limit, a slower machine may find another tour.
/// Throws laserseq::Error for no contours or N = 0.
inline EntryPoints choose_entry_points(std::span<const geometry::Contour> contours, std::size_t candidates,
                                       double standoff, const gtsp::SolverOptions& solver) {
  if (contours.empty()) throw Error("choose_entry_points: no contours");
  if (candidates == 0) throw Error("choose_entry_points: at least one candidate per closed contour is needed");
  auto nodes = std::make_shared<detail::EntryNodes>();
  std::vector<std::vector<int>> clusters;
  bool any_open = false;
  auto add = [&](const Vec3& in, const Vec3& out, double sigma, int c) {
    clusters.back().push_back(static_cast<int>(nodes->in.size()));
    nodes->in.push_back(in);
    nodes->out.push_back(out);
    nodes->sigma.push_back(sigma);
    nodes->contour.push_back(c);
  };
  for (std::size_t c = 0; c < contours.size(); ++c) {
    const geometry::Contour& k = contours[c];
    clusters.emplace_back();
    auto lifted = [&](double s) {
      const Pose f = k.frame_at(s);
      return Vec3(f.translation() + standoff * f.linear().col(2));
    };
    if (k.closed()) {
      for (const double s : k.sample_sigmas(candidates)) {
        const Vec3 p = lifted(s);
        add(p, p, s, static_cast<int>(c));
      }
    } else {
      any_open = true;
      const Vec3 a = lifted(0.0), b = lifted(1.0);
      add(a, b, 0.0, static_cast<int>(c));
      add(b, a, 1.0, static_cast<int>(c));
    }
  }
  clusters.emplace_back();
  add(Vec3::Zero(), Vec3::Zero(), 0.0, -1);
  const int n = static_cast<int>(nodes->in.size());
  gtsp::Instance<detail::EntryCost> inst(gtsp::Clustering(n, clusters), detail::EntryCost{nodes},
                                         any_open ? gtsp::Symmetry::Asymmetric : gtsp::Symmetry::Symmetric,
                                         "entry points");
  EntryPoints r;
  r.nodes = static_cast<std::size_t>(n);
  r.sigma.assign(contours.size(), 0.0);
  if (contours.size() == 1) {
    // One contour: nothing to order; the first candidate.
    r.order = {0};
    r.sigma[0] = 0.0;
    return r;
  }
  const gtsp::Solution sol = gtsp::solve(inst, solver);
  r.stats = sol.stats;
  r.length = sol.cost;
  // Start the order after the free node.
  std::size_t start = 0;
  for (std::size_t k = 0; k < sol.tour.size(); ++k)
    if (nodes->contour[static_cast<std::size_t>(sol.tour[k])] < 0) start = k;
  for (std::size_t k = 1; k < sol.tour.size(); ++k) {
    const auto v = static_cast<std::size_t>(sol.tour[(start + k) % sol.tour.size()]);
    const auto c = static_cast<std::size_t>(nodes->contour[v]);
    r.order.push_back(c);
    if (contours[c].closed()) r.sigma[c] = nodes->sigma[v];
  }
  return r;
}

}  // namespace laserseq::sequencing
