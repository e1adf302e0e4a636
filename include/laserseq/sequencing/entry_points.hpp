#pragma once
/// @file
/// Step 1 of the pipeline: one entry point per closed contour. N evenly spaced candidates per closed
/// contour and the two ends of an open one are projected along the surface normal by the stand-off; an
/// E-GTSP over those projected points, on Cartesian distance, picks one candidate per contour. Then the
/// contours as they will be processed (`process_contours`): a closed one started at its entry point, an
/// open one in both directions, resampled at the trajectory step.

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
#include "laserseq/sequencing/result.hpp"

namespace laserseq::sequencing {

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

/// The contours as processed: per contour, the path from end A (a closed contour started at its entry
/// point; an open one as given) and, for an open contour, the reverse, each resampled at `resolution` with
/// every vertex kept (corner angle 0) — so that the processed path is the given polyline itself, its kerf
/// frames the contour's own, and a plan can be checked against the contour as given.
struct ProcessedContours {
  std::vector<geometry::Contour> forward;   ///< per contour, processed from end A
  std::vector<geometry::Contour> backward;  ///< per contour: the reverse (open), the forward path again (closed)
};

/// `contours` (world frame) as processed from the entry points of step 1 (see ProcessedContours).
/// Throws laserseq::Error when `entry.sigma` does not hold one value per contour.
inline ProcessedContours process_contours(std::span<const geometry::Contour> contours, const EntryPoints& entry,
                                          double resolution) {
  if (entry.sigma.size() != contours.size())
    throw Error("process_contours: " + std::to_string(entry.sigma.size()) + " entry points for " +
                std::to_string(contours.size()) + " contours");
  ProcessedContours p;
  p.forward.reserve(contours.size());
  p.backward.reserve(contours.size());
  for (std::size_t c = 0; c < contours.size(); ++c) {
    const geometry::Contour& k = contours[c];
    if (k.closed()) {
      p.forward.push_back(k.rotated_start(entry.sigma[c]).resampled(resolution, 0.0));
      p.backward.push_back(p.forward.back());
    } else {
      p.forward.push_back(k.resampled(resolution, 0.0));
      p.backward.push_back(p.forward.back().reversed());
    }
  }
  return p;
}

}  // namespace laserseq::sequencing
