#pragma once
/// @file
/// A baseline to measure the pipeline against: what a CAM tool does today — the contours in Cartesian
/// nearest-neighbour order, each processed with one fixed configuration at its entry and its exit, the one
/// nearest to the nominal pose (the beam along the surface normal, the head's rotation about it fixed in the
/// world, the scanner's mirrors centred), with no
/// search over the redundancy for the moves between contours. It is a tour of the configuration E-GTSP, so
/// `Planner::decode` (or planning::CellPlanning::decode) turns it into a plan verified as a solved one is,
/// and the E-GTSP's lower bound (sequencing/bound.hpp) measures it too.
///
/// What it keeps of the pipeline: step 1's entry points, step 2's sampled configurations (the nominal one
/// is the sampled configuration nearest to it: the baseline gets the same filters and IK branch), and step
/// 3's trajectories between the chosen entry and exit (processing itself may use the redundancy, as the
/// ladder found it).
///
/// Example:
/// @code
/// const auto p = planner.prepare(contours);
/// const auto tour = laserseq::sequencing::nearest_neighbour_tour(system, *p.graph, p.processed, p.entry_points.order);
/// const laserseq::sequencing::PlanResult cam = planner.decode(p, tour);
/// @endcode

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/transform.hpp"

namespace laserseq::sequencing {

/// How far configuration `q` is from the nominal pose at the kerf frame `kerf`: the beam's travel and work
/// angles, its rotation about the beam against a fixed world direction (the world x axis projected onto
/// the surface; y where x is normal to it) — the head keeps its orientation from point to point, as a CAM
/// path does — and the two mirrors' optical deflections (twice their mechanical angles), squared and
/// summed, rad².
template <class System>
[[nodiscard]] double nominal_distance(const System& system, const typename System::Config& q, const Pose& kerf) {
  const Vec3 z = kerf.linear().col(2);
  Vec3 x = Vec3::UnitX() - Vec3::UnitX().dot(z) * z;
  if (x.norm() < 1e-6) x = Vec3::UnitY() - Vec3::UnitY().dot(z) * z;
  x.normalize();
  Pose fixed = kerf;
  fixed.linear().col(0) = x;
  fixed.linear().col(1) = z.cross(x);
  const kinematics::Incidence a = system.incidence(q, fixed);
  const double phi1 = 2.0 * static_cast<double>(q[System::kRobotDof]);
  const double phi2 = 2.0 * static_cast<double>(q[System::kRobotDof + 1]);
  return a.travel * a.travel + a.work * a.work + a.rotation * a.rotation + phi1 * phi1 + phi2 * phi2;
}

/// The CAM baseline's tour of `g` (see the file comment): from the free node, the first planned contour of
/// step 1's order (`order`), then always the nearest contour not yet processed — from the point where the
/// last one ended to where the next one starts (an open contour from its nearer end: that fixes its
/// direction) —, each with its reachable entry/exit pair nearest to the nominal pose (the smallest sum of
/// the two `nominal_distance`s). `processed` as step 1 gave them (ProcessedContours). Throws
/// laserseq::Error when a contour of `g` has no reachable pair.
template <class System, class Metric>
std::vector<int> nearest_neighbour_tour(const System& system, const ConfigGraph<typename System::Config, Metric>& g,
                                        const ProcessedContours& processed, std::span<const std::size_t> order) {
  const std::size_t n = (g.clusters.size() - 1) / 2;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Per planned contour (its cluster pair) and direction: the pair nearest to the nominal pose, and where
  // processing starts and ends.
  struct Choice {
    int entry = -1, exit = -1;
    double score = std::numeric_limits<double>::infinity();
    Vec3 start = Vec3::Zero(), end = Vec3::Zero();
  };
  std::vector<std::array<Choice, 2>> choice(n);  // [k][0: from end A, 1: from end B]
  std::vector<std::size_t> contour_of(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& entries = g.clusters[2 * k];
    const auto& exits = g.clusters[2 * k + 1];
    const auto c = static_cast<std::size_t>(g.contour[static_cast<std::size_t>(entries.front())]);
    contour_of[k] = c;
    const geometry::Contour& fwd = processed.forward.at(c);
    const geometry::Contour& bwd = processed.backward.at(c);
    const bool open = g.open[c];
    // The kerf frame of each node's point: an entry at the start of its direction, an exit at the end.
    auto frame = [&](int v) {
      const auto sv = static_cast<std::size_t>(v);
      const bool from_a = g.end[sv] == End::kA;
      if (!open) return fwd.frame(0);
      if (g.role[sv] == NodeRole::kEntry) return from_a ? fwd.frame(0) : bwd.frame(0);
      return from_a ? bwd.frame(bwd.size() - 1) : fwd.frame(fwd.size() - 1);  // an A-exit ends a B→A run
    };
    std::vector<double> entry_score(entries.size()), exit_score(exits.size());
    for (std::size_t i = 0; i < entries.size(); ++i)
      entry_score[i] = nominal_distance(system, g.q[static_cast<std::size_t>(entries[i])], frame(entries[i]));
    for (std::size_t i = 0; i < exits.size(); ++i)
      exit_score[i] = nominal_distance(system, g.q[static_cast<std::size_t>(exits[i])], frame(exits[i]));
    for (std::size_t a = 0; a < entries.size(); ++a)
      for (std::size_t b = 0; b < exits.size(); ++b) {
        if (!(g.cost(entries[a], exits[b]) < g.penalty)) continue;
        const int side = g.end[static_cast<std::size_t>(entries[a])] == End::kA ? 0 : 1;
        Choice& best = choice[k][static_cast<std::size_t>(side)];
        const double s = entry_score[a] + exit_score[b];
        if (s < best.score) {
          best.entry = entries[a];
          best.exit = exits[b];
          best.score = s;
        }
      }
    choice[k][0].start = fwd.frame(0).translation();
    choice[k][0].end = fwd.frame(fwd.size() - 1).translation();
    choice[k][1].start = bwd.frame(0).translation();
    choice[k][1].end = bwd.frame(bwd.size() - 1).translation();
    if (choice[k][0].entry < 0 && choice[k][1].entry < 0)
      throw Error("nearest_neighbour_tour: contour \"" + fwd.id() + "\" has no reachable entry/exit pair");
  }
  std::vector<int> slot(processed.forward.size(), -1);  // contour → its cluster pair
  for (std::size_t k = 0; k < n; ++k) slot[contour_of[k]] = static_cast<int>(k);
  std::size_t first = 0;
  for (const std::size_t c : order)
    if (c < slot.size() && slot[c] >= 0) {
      first = static_cast<std::size_t>(slot[c]);
      break;
    }
  std::vector<int> tour{g.clusters.back().front()};
  std::vector<char> done(n, 0);
  Vec3 here = Vec3::Zero();
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t next = first, side = 0;
    double nearest = kInf;
    for (std::size_t k = 0; k < n; ++k) {
      if (done[k]) continue;
      for (std::size_t s = 0; s < 2; ++s) {
        if (choice[k][s].entry < 0) continue;
        const double d = step == 0 ? (k == first ? 0.0 : kInf) : (choice[k][s].start - here).norm();
        if (d < nearest) {  // ties: the lower cluster, end A
          nearest = d;
          next = k;
          side = s;
        }
      }
    }
    done[next] = 1;
    tour.push_back(choice[next][side].entry);
    tour.push_back(choice[next][side].exit);
    here = choice[next][side].end;
  }
  return tour;
}

}  // namespace laserseq::sequencing
