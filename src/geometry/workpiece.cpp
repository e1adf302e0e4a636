// The workpiece generators. Everything random comes from one laserseq::Rng in a fixed order of draws, and
// coordinates are rounded to 1 µm, so that the shipped examples can be regenerated bit for bit.
#include "laserseq/geometry/workpiece.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"

namespace laserseq::geometry {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kMaxTurn = 5.0 * kPi / 180.0;  // per polygon vertex on an arc: well below the corner angle
constexpr double kMaxChord = 0.003;             // m
constexpr double kMargin = 0.015;               // contour to plateau edge, m
constexpr double kGap = 0.012;                  // between contours' bounding boxes, m

enum class Kind { kCircle, kRoundedRect, kSlot, kPolygon, kLine, kArc, kPolyline };

struct Shape2 {
  std::vector<Vec2> points;  // closed: each point once, counter-clockwise
  bool closed = true;
};

// Appends an arc of centre c and radius r from angle a0 sweeping `sweep` (signed); `first` includes a0.
void arc(std::vector<Vec2>& out, const Vec2& c, double r, double a0, double sweep, bool first) {
  const double steps = std::max(std::abs(sweep) / kMaxTurn, std::abs(sweep) * r / kMaxChord);
  const int n = std::max(1, static_cast<int>(std::ceil(steps - 1e-9)));
  for (int k = first ? 0 : 1; k <= n; ++k) {
    const double a = a0 + sweep * k / n;
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
}

Shape2 circle(double d) {
  Shape2 s;
  arc(s.points, Vec2::Zero(), d / 2, 0, 2 * kPi, true);
  s.points.pop_back();  // the closing point repeats the first
  return s;
}

Shape2 rounded_rect(double w, double h, double r) {
  Shape2 s;
  const double x = w / 2 - r, y = h / 2 - r;
  arc(s.points, Vec2(x, -y), r, -kPi / 2, kPi / 2, true);
  arc(s.points, Vec2(x, y), r, 0, kPi / 2, true);
  arc(s.points, Vec2(-x, y), r, kPi / 2, kPi / 2, true);
  arc(s.points, Vec2(-x, -y), r, kPi, kPi / 2, true);
  return s;
}

Shape2 slot(double length, double width) {
  Shape2 s;
  const double r = width / 2, x = length / 2 - r;
  arc(s.points, Vec2(x, 0), r, -kPi / 2, kPi, true);
  arc(s.points, Vec2(-x, 0), r, kPi / 2, kPi, true);
  return s;
}

Shape2 regular_polygon(int n, double circumradius, double phase) {
  Shape2 s;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2 * kPi * k / n;
    s.points.emplace_back(circumradius * std::cos(a), circumradius * std::sin(a));
  }
  return s;
}

// An L-shaped hexagon of outer size a × b and leg width t, counter-clockwise.
Shape2 l_shape(double a, double b, double t) {
  Shape2 s;
  s.points = {Vec2(-a / 2, -b / 2),         Vec2(a / 2, -b / 2),     Vec2(a / 2, -b / 2 + t),
              Vec2(-a / 2 + t, -b / 2 + t), Vec2(-a / 2 + t, b / 2), Vec2(-a / 2, b / 2)};
  return s;
}

Shape2 open_arc(double r, double sweep) {
  Shape2 s;
  s.closed = false;
  arc(s.points, Vec2::Zero(), r, -sweep / 2, sweep, true);
  return s;
}

Shape2 make_shape(Kind kind, double size, Rng& rng) {
  switch (kind) {
    case Kind::kCircle:
      return circle(std::min(size, 0.2));
    case Kind::kRoundedRect: {
      const double h = size * rng.uniform(0.3, 0.7);
      return rounded_rect(size, h, std::min(h / 4, rng.uniform(0.003, 0.015)));
    }
    case Kind::kSlot:
      return slot(size, std::clamp(size * rng.uniform(0.1, 0.25), 0.008, 0.04));
    case Kind::kPolygon: {
      const int choice = rng.uniform_int(0, 5);
      if (choice == 5) return l_shape(size, size * rng.uniform(0.6, 1.0), size * rng.uniform(0.2, 0.35));
      constexpr std::array<int, 5> sides{3, 4, 5, 6, 8};
      return regular_polygon(sides[static_cast<std::size_t>(choice)], std::min(size, 0.2) / 2, rng.uniform(0, 2 * kPi));
    }
    case Kind::kLine: {
      Shape2 s;
      s.closed = false;
      s.points = {Vec2(-size / 2, 0), Vec2(size / 2, 0)};
      return s;
    }
    case Kind::kArc: {
      const double sweep = rng.uniform(kPi / 3, 4 * kPi / 3);
      const double r = sweep <= kPi ? size / (2 * std::sin(sweep / 2)) : size / 2;
      return open_arc(r, sweep);
    }
    case Kind::kPolyline: {
      Shape2 s;
      s.closed = false;
      const int vertices = rng.uniform_int(3, 5);
      const double seg = size / (vertices - 1);
      Vec2 p = Vec2::Zero();
      double heading = 0, turn_sign = 1;
      s.points.push_back(p);
      for (int k = 1; k < vertices; ++k) {
        p += seg * rng.uniform(0.8, 1.2) * Vec2(std::cos(heading), std::sin(heading));
        s.points.push_back(p);
        heading += turn_sign * rng.uniform(kPi / 6, kPi / 1.8);
        turn_sign = -turn_sign;
      }
      const Vec2 mid = 0.5 * (s.points.front() + s.points.back());
      for (auto& q : s.points) q -= mid;
      return s;
    }
  }
  return {};
}

struct Box2 {
  Vec2 lo, hi;
  [[nodiscard]] bool overlaps(const Box2& o, double gap) const {
    return lo.x() < o.hi.x() + gap && o.lo.x() < hi.x() + gap && lo.y() < o.hi.y() + gap && o.lo.y() < hi.y() + gap;
  }
};

Box2 bounds(const std::vector<Vec2>& p) {
  Box2 b{p.front(), p.front()};
  for (const auto& q : p) {
    b.lo = b.lo.cwiseMin(q);
    b.hi = b.hi.cwiseMax(q);
  }
  return b;
}

double round_um(double v) { return std::round(v * 1e6) / 1e6; }

Vec3 rounded(const Vec3& v) { return Vec3(round_um(v.x()), round_um(v.y()), round_um(v.z())); }

template <class T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

Contour to_contour(const std::string& id, const Shape2& s, const Pose& frame, const ProcessData& process) {
  std::vector<Vec3> p;
  p.reserve(s.points.size());
  for (const auto& q : s.points) p.push_back(rounded(frame * Vec3(q.x(), q.y(), 0)));
  return Contour(id, std::move(p), {frame.linear().col(2)}, s.closed ? Closure::kClosed : Closure::kOpen, process);
}

std::string numbered(char prefix, int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%c%02d", prefix, k);
  return buf;
}

// Both generators lay shapes on a rectangle of at least 0.3 m × 0.2 m.
void check_footprint(const char* who, const char* what, double x, double y) {
  if (!(x >= 0.3 && y >= 0.2 && std::isfinite(x) && std::isfinite(y)))
    throw Error(std::string(who) + ": " + what + " must be at least 0.3 m × 0.2 m");
}

}  // namespace

Workpiece make_plateaus_workpiece(const PlateausOptions& o) {
  if (o.closed_count < 0 || o.open_count < 0 || o.closed_count + o.open_count == 0)
    throw Error("make_plateaus_workpiece: contour counts must be >= 0 and not both 0");
  check_footprint("make_plateaus_workpiece", "the footprint", o.footprint_x, o.footprint_y);
  if (!(o.max_tilt >= 0 && o.max_tilt <= kPi / 3))
    throw Error("make_plateaus_workpiece: max_tilt must lie in [0°, 60°]");
  if (!(o.min_size > 0 && o.min_size <= o.max_size && o.max_size <= std::min(o.footprint_x / 3, o.footprint_y / 2)))
    throw Error("make_plateaus_workpiece: need 0 < min_size <= max_size <= the plateau size");
  o.process.validate("make_plateaus_workpiece: process");

  Workpiece w;
  w.name = "plateaus";
  w.footprint_x = o.footprint_x;
  w.footprint_y = o.footprint_y;
  // A fixed table, so that the layout is the same for every seed: tilt (fraction of max_tilt), direction of
  // the tilt axis in the xy plane, and a height step.
  struct Layout {
    double tilt_fraction, axis_deg, step;
  };
  constexpr std::array<Layout, 6> kLayout{
      {{0.0, 0, 0.0}, {1.0 / 3, 0, 0.03}, {2.0 / 3, 90, 0.06}, {1.0, 180, 0.02}, {5.0 / 6, 270, 0.05}, {0.5, 45, 0.0}}};
  constexpr double kBase = 0.05, kPlateauGap = 0.03;
  const double cell_x = o.footprint_x / 3, cell_y = o.footprint_y / 2;
  for (std::size_t k = 0; k < kLayout.size(); ++k) {
    const Layout& l = kLayout[k];
    Plateau p;
    p.name = "P" + std::to_string(k + 1);
    p.tilt = l.tilt_fraction * o.max_tilt;
    const double az = l.axis_deg * kPi / 180;
    const Vec3 axis(std::cos(az), std::sin(az), 0);
    p.size_x = cell_x - kPlateauGap;
    p.size_y = cell_y - kPlateauGap;
    // Stretch the side that the tilt foreshortens, so that the plateau fills its cell seen from above.
    if (l.axis_deg == 0 || l.axis_deg == 180) p.size_y /= std::cos(p.tilt);
    if (l.axis_deg == 90 || l.axis_deg == 270) p.size_x /= std::cos(p.tilt);
    p.frame = Pose::Identity();
    p.frame.linear() = Eigen::AngleAxisd(p.tilt, axis).toRotationMatrix();
    double lowest = 0;
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        lowest = std::min(lowest, (p.frame.linear() * Vec3(sx * p.size_x, sy * p.size_y, 0)).z());
    const double col = static_cast<double>(k % 3), row = static_cast<double>(k / 3);
    p.frame.translation() = Vec3((col + 0.5) * cell_x, (row + 0.5) * cell_y, kBase + l.step - lowest);
    w.plateaus.push_back(p);
  }

  Rng rng(o.seed);
  // Kinds in equal shares, shuffled, then dealt to the plateaus in turn.
  std::vector<Kind> closed_kinds, open_kinds;
  constexpr std::array<Kind, 4> kClosed{Kind::kCircle, Kind::kRoundedRect, Kind::kSlot, Kind::kPolygon};
  constexpr std::array<Kind, 3> kOpen{Kind::kLine, Kind::kArc, Kind::kPolyline};
  for (int i = 0; i < o.closed_count; ++i) closed_kinds.push_back(kClosed[static_cast<std::size_t>(i) % 4]);
  for (int i = 0; i < o.open_count; ++i) open_kinds.push_back(kOpen[static_cast<std::size_t>(i) % 3]);
  shuffle(closed_kinds, rng);
  shuffle(open_kinds, rng);
  struct Item {
    Kind kind;
    double size;
  };
  std::vector<std::vector<Item>> per_plateau(w.plateaus.size());
  const double ratio = o.max_size / o.min_size;
  for (std::size_t i = 0; i < closed_kinds.size(); ++i) {
    // The first closed contour is the smallest possible, so that the whole size range is present.
    const double size = i == 0 ? o.min_size : o.min_size * std::pow(ratio, rng.uniform01());
    per_plateau[i % per_plateau.size()].push_back({closed_kinds[i], size});
  }
  for (std::size_t i = 0; i < open_kinds.size(); ++i) {
    const double size = i == 0 ? o.max_size : o.min_size * std::pow(ratio, rng.uniform01());
    per_plateau[(i + 3) % per_plateau.size()].push_back({open_kinds[i], std::max(size, 0.04)});
  }

  int closed_id = 0, open_id = 0;
  for (std::size_t k = 0; k < w.plateaus.size(); ++k) {
    const Plateau& p = w.plateaus[k];
    const Box2 region{Vec2(-p.size_x / 2 + kMargin, -p.size_y / 2 + kMargin),
                      Vec2(p.size_x / 2 - kMargin, p.size_y / 2 - kMargin)};
    auto& items = per_plateau[k];
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.size > b.size; });
    std::vector<Box2> placed;
    for (const Item& item : items) {
      double scale = 1.0;
      bool done = false;
      while (!done) {
        if (scale < 0.05) throw Error("make_plateaus_workpiece: the contours do not fit on plateau " + p.name);
        Shape2 s = make_shape(item.kind, item.size * scale, rng);
        for (int attempt = 0; attempt < 200 && !done; ++attempt) {
          const double angle = rng.uniform(0, 2 * kPi);
          const Eigen::Rotation2Dd rot(angle);
          std::vector<Vec2> q(s.points.size());
          for (std::size_t i = 0; i < q.size(); ++i) q[i] = rot * s.points[i];
          const Box2 b = bounds(q);
          const double fx = (region.hi.x() - region.lo.x()) - (b.hi.x() - b.lo.x());
          const double fy = (region.hi.y() - region.lo.y()) - (b.hi.y() - b.lo.y());
          if (fx < 0 || fy < 0) continue;
          const Vec2 shift(region.lo.x() - b.lo.x() + rng.uniform(0, fx),
                           region.lo.y() - b.lo.y() + rng.uniform(0, fy));
          const Box2 moved{b.lo + shift, b.hi + shift};
          if (std::any_of(placed.begin(), placed.end(), [&](const Box2& o2) { return o2.overlaps(moved, kGap); }))
            continue;
          placed.push_back(moved);
          for (auto& v : q) v += shift;
          s.points = std::move(q);
          const bool closed = s.closed;
          const int number = closed ? ++closed_id : ++open_id;
          w.contours.push_back(to_contour(numbered(closed ? 'c' : 'o', number), s, p.frame, o.process));
          done = true;
        }
        scale *= 0.85;
      }
    }
  }
  return w;
}

Workpiece make_sheet_workpiece(const SheetOptions& o) {
  check_footprint("make_sheet_workpiece", "the sheet", o.size_x, o.size_y);
  o.process.validate("make_sheet_workpiece: process");
  Workpiece w;
  w.name = "sheet";
  w.footprint_x = o.size_x;
  w.footprint_y = o.size_y;
  Plateau p;
  p.name = "sheet";
  p.size_x = o.size_x;
  p.size_y = o.size_y;
  p.frame = Pose::Identity();
  p.frame.translation() = Vec3(o.size_x / 2, o.size_y / 2, 0);
  w.plateaus.push_back(p);
  auto at = [&](double fx, double fy) {
    Pose f = Pose::Identity();
    f.translation() = Vec3(fx * o.size_x, fy * o.size_y, 0);
    return f;
  };
  auto add = [&](const std::string& id, const Shape2& s, const Pose& f) {
    w.contours.push_back(to_contour(id, s, f, o.process));
  };
  const double u = std::min(o.size_x / 0.6, o.size_y / 0.4);  // shapes scale with the sheet
  add("c01", circle(0.06 * u), at(0.17, 0.27));
  add("c02", circle(0.03 * u), at(0.17, 0.72));
  add("c03", rounded_rect(0.15 * u, 0.08 * u, 0.01 * u), at(0.5, 0.3));
  add("c04", slot(0.12 * u, 0.02 * u), at(0.5, 0.72));
  add("c05", regular_polygon(6, 0.045 * u, 0), at(0.83, 0.3));
  Shape2 slit;
  slit.closed = false;
  slit.points = {Vec2(-0.04 * u, 0), Vec2(0.04 * u, 0)};
  add("o01", slit, at(0.83, 0.75));
  Shape2 bend = open_arc(0.05 * u, kPi);
  add("o02", bend, at(0.83, 0.57));
  // The outer contour last: it frees the part, so it is cut after the holes.
  add("c06", rounded_rect(o.size_x - 0.02, o.size_y - 0.02, 0.01), at(0.5, 0.5));
  return w;
}

}  // namespace laserseq::geometry
