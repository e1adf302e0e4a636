#pragma once
// Private: the check points of a contour (layers, contour points and the motion-check points between them).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "laserseq/core/types.hpp"
#include "laserseq/geometry/contour.hpp"

namespace laserseq::connectivity::detail {

/// The points at which the motion between layers is checked, in processing order: every layer, every
/// contour point, and enough points between them that consecutive ones are at most `resolution` apart along
/// the path. A closed contour ends at its start point again (arc = length).
struct PathSamples {
  std::vector<double> arc;         ///< arc length from the start, m, strictly increasing (back() = length)
  std::vector<Pose> kerf;          ///< kerf frame at each check point, world frame
  std::vector<std::size_t> layer;  ///< check-point index of each layer (front() = 0, back() = last)
  double length = 0;               ///< path length, m
  double speed = 0;                ///< process speed, m/s

  /// The number of check points.
  [[nodiscard]] std::size_t size() const noexcept { return arc.size(); }
  /// The number of layers.
  [[nodiscard]] std::size_t layers() const noexcept { return layer.size(); }
  /// The focus position at check point k.
  [[nodiscard]] Vec3 point(std::size_t k) const { return kerf[k].translation(); }
  /// σ at check point k.
  [[nodiscard]] double sigma(std::size_t k) const { return arc[k] / length; }
  /// Processing time at check point k, s.
  [[nodiscard]] double time(std::size_t k) const { return arc[k] / speed; }
  /// σ of layer i.
  [[nodiscard]] double layer_sigma(std::size_t i) const { return sigma(layer[i]); }
  /// Bytes held.
  [[nodiscard]] std::size_t bytes() const noexcept {
    return arc.capacity() * sizeof(double) + kerf.capacity() * sizeof(Pose) + layer.capacity() * sizeof(std::size_t);
  }
};

/// The check points of `c` for layers about `layer_spacing` apart (at least 2 intervals, evenly spaced, moved
/// onto a contour point when one is close) and motion checks at most `resolution` apart.
inline PathSamples make_path(const geometry::Contour& c, double layer_spacing, double resolution) {
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  constexpr double kSame = 1e-9;  // m: breakpoints closer than this are one
  PathSamples path;
  path.length = c.length();
  path.speed = c.process().speed;
  const double len = path.length;

  // Contour points by arc length; a closed contour's start again at the end.
  std::vector<double> varc;
  std::vector<std::size_t> vidx;
  for (std::size_t i = 0; i < c.size(); ++i) {
    varc.push_back(c.arc_length(i));
    vidx.push_back(i);
  }
  if (c.closed()) {
    varc.push_back(len);
    vidx.push_back(0);
  } else {
    varc.back() = len;
  }

  // Layers: evenly spaced, each moved onto a contour point within min(res/2, gap/4).
  const auto intervals =
      static_cast<std::size_t>(std::max(2.0, std::ceil(len / layer_spacing - 1e-9)));
  const double gap = len / static_cast<double>(intervals);
  std::vector<double> larc(intervals + 1);
  for (std::size_t k = 0; k <= intervals; ++k) larc[k] = len * static_cast<double>(k) / static_cast<double>(intervals);
  larc.back() = len;
  const double snap = std::min(0.5 * resolution, 0.25 * gap);
  for (std::size_t k = 1; k < intervals; ++k) {
    auto it = std::lower_bound(varc.begin(), varc.end(), larc[k]);
    double best = larc[k], d = snap;
    if (it != varc.end() && std::abs(*it - larc[k]) <= d) {
      best = *it;
      d = std::abs(*it - larc[k]);
    }
    if (it != varc.begin() && std::abs(*(it - 1) - larc[k]) <= d) best = *(it - 1);
    larc[k] = best;
  }

  // Breakpoints: contour points and layers, merged.
  struct Break {
    double arc;
    std::size_t vertex;  // contour point index or npos
    bool layer;
  };
  std::vector<Break> br;
  br.reserve(varc.size() + larc.size());
  for (std::size_t i = 0; i < varc.size(); ++i) br.push_back({varc[i], vidx[i], false});
  for (double a : larc) br.push_back({a, npos, true});
  std::stable_sort(br.begin(), br.end(), [](const Break& a, const Break& b) { return a.arc < b.arc; });
  std::vector<Break> merged;
  for (const Break& b : br) {
    if (!merged.empty() && b.arc - merged.back().arc <= kSame) {
      Break& m = merged.back();
      if (b.vertex != npos && m.vertex == npos) {
        m.vertex = b.vertex;
        m.arc = b.arc;  // a contour point's own arc length wins
      }
      m.layer = m.layer || b.layer;
      continue;
    }
    merged.push_back(b);
  }
  merged.front().arc = 0.0;
  merged.back().arc = len;

  // A contour point's own frame; between points Contour::frame_at (a rotation: its cutting direction is
  // made perpendicular to the interpolated normal).
  auto frame_at_arc = [&](double a, std::size_t vertex) -> Pose {
    return vertex != npos ? c.frame(vertex) : c.frame_at(a / len);
  };
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const Break& b = merged[i];
    if (b.layer) path.layer.push_back(path.arc.size());
    path.arc.push_back(b.arc);
    path.kerf.push_back(frame_at_arc(b.arc, b.vertex));
    if (i + 1 == merged.size()) break;
    const double a0 = b.arc, a1 = merged[i + 1].arc;
    const auto pieces = static_cast<std::size_t>(std::max(1.0, std::ceil((a1 - a0) / resolution - 1e-9)));
    for (std::size_t q = 1; q < pieces; ++q) {
      const double a = a0 + (a1 - a0) * static_cast<double>(q) / static_cast<double>(pieces);
      path.arc.push_back(a);
      path.kerf.push_back(frame_at_arc(a, npos));
    }
  }
  return path;
}

}  // namespace laserseq::connectivity::detail
