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

// A plate of thickness t under face p, flush with it.
Solid face_plate(const Plateau& p, double t) {
  return Solid::box(p.name, p.frame * translation(0, 0, -t / 2), Vec3(p.size_x, p.size_y, t));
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
  // A 20 mm plate under each face, on a 50 mm base.
  for (const Plateau& p : w.plateaus) w.solids.push_back(face_plate(p, 0.02));
  w.solids.push_back(Solid::box("base", translation(o.footprint_x / 2, o.footprint_y / 2, kBase / 2),
                                Vec3(o.footprint_x, o.footprint_y, kBase)));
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
  w.solids.push_back(face_plate(p, 0.002));  // a 2 mm sheet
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

Workpiece make_example_workpiece(std::string_view name) {
  Workpiece w;
  if (name == "plateaus38") {
    w = make_plateaus_workpiece();
    w.name = "plateaus38";
  } else if (name == "sheet") {
    w = make_sheet_workpiece();
  } else if (name == "walls") {
    w = make_box_workpiece();
  } else if (name == "pipe") {
    w = make_pipe_workpiece();
  } else {
    throw Error("unknown example workpiece \"" + std::string(name) + "\" (known: plateaus38, sheet, walls, pipe)");
  }
  return w;
}

}  // namespace laserseq::geometry

namespace laserseq::geometry {
namespace {

// The frame of a planar face: origin `centre`, z the normal, x the horizontal edge direction `edge`.
Pose face_frame(const Vec3& centre, const Vec3& normal, const Vec3& edge) {
  Pose f = Pose::Identity();
  f.linear().col(0) = edge.normalized();
  f.linear().col(2) = normal.normalized();
  f.linear().col(1) = f.linear().col(2).cross(f.linear().col(0));
  f.translation() = centre;
  return f;
}

// A frame on a face at (u, v) of its own, turned by `turn` about its normal.
Pose at_face(const Pose& face, double u, double v, double turn = 0) {
  Pose f = face * translation(u, v, 0);
  f.linear() = f.linear() * Eigen::AngleAxisd(turn, Vec3::UnitZ()).toRotationMatrix();
  return f;
}

Shape2 line(double length) {
  Shape2 s;
  s.closed = false;
  s.points = {Vec2(-length / 2, 0), Vec2(length / 2, 0)};
  return s;
}

}  // namespace

Workpiece make_box_workpiece(const BoxOptions& o) {
  const char* who = "make_box_workpiece";
  check_footprint(who, "the footprint", o.size_x, o.size_y);
  if (!(o.height >= 0.05 && o.height <= 0.5)) throw Error(std::string(who) + ": height must lie in [0.05, 0.5] m");
  for (const double t : o.wall_tilt)
    if (!(t >= kPi / 12 && t <= 4 * kPi / 9)) throw Error(std::string(who) + ": a wall tilt must lie in [15°, 80°]");
  o.process.validate(std::string(who) + ": process");
  // Horizontal run of each wall: −y, +x, +y, −x.
  std::array<double, 4> run{};
  for (std::size_t i = 0; i < 4; ++i) run[i] = o.height / std::tan(o.wall_tilt[i]);
  const double x0 = run[3], x1 = o.size_x - run[1], y0 = run[0], y1 = o.size_y - run[2];
  if (!(x1 - x0 >= 0.2 && y1 - y0 >= 0.15))
    throw Error(std::string(who) + ": the walls leave no top face of at least 0.2 m × 0.15 m");
  constexpr double kPlate = 0.02;
  Workpiece w;
  w.name = "walls";
  w.footprint_x = o.size_x;
  w.footprint_y = o.size_y;
  const double h = o.height;

  Plateau top;
  top.name = "top";
  top.size_x = x1 - x0;
  top.size_y = y1 - y0;
  top.frame = translation((x0 + x1) / 2, (y0 + y1) / 2, h);
  w.plateaus.push_back(top);
  // The walls: outward horizontal direction, top edge (a → b), side letter.
  struct Wall {
    Vec3 out;
    Vec3 a, b;
    char side;
  };
  const std::array<Wall, 4> walls{{{Vec3(0, -1, 0), Vec3(x0, y0, h), Vec3(x1, y0, h), 'S'},
                                    {Vec3(1, 0, 0), Vec3(x1, y0, h), Vec3(x1, y1, h), 'E'},
                                    {Vec3(0, 1, 0), Vec3(x1, y1, h), Vec3(x0, y1, h), 'N'},
                                    {Vec3(-1, 0, 0), Vec3(x0, y1, h), Vec3(x0, y0, h), 'W'}}};
  for (std::size_t i = 0; i < 4; ++i) {
    const Wall& wl = walls[i];
    const double tilt = o.wall_tilt[i];
    const Vec3 normal = std::sin(tilt) * wl.out + std::cos(tilt) * Vec3::UnitZ();
    const Vec3 mid_top = 0.5 * (wl.a + wl.b);
    const Vec3 mid_bottom = mid_top + run[i] * wl.out - Vec3(0, 0, h);
    Plateau p;
    p.name = std::string("wall ") + wl.side;
    p.tilt = tilt;
    p.size_x = (wl.b - wl.a).norm();  // the top edge: the plate stays inside the walls beside it
    p.size_y = h / std::sin(tilt);
    p.frame = face_frame(0.5 * (mid_top + mid_bottom), normal, wl.b - wl.a);
    w.plateaus.push_back(p);
  }
  for (const Plateau& p : w.plateaus) w.solids.push_back(face_plate(p, kPlate));
  w.solids.push_back(Solid::box("core", translation((x0 + x1) / 2, (y0 + y1) / 2, (h - kPlate) / 2),
                                Vec3(x1 - x0, y1 - y0, h - kPlate)));

  auto add = [&](const std::string& id, const Shape2& s, const Pose& f) {
    w.contours.push_back(to_contour(id, s, f, o.process));
  };
  const Pose tf = w.plateaus[0].frame;
  const double tx = top.size_x, ty = top.size_y;
  add("T1", circle(0.05), at_face(tf, -0.35 * tx, -0.2 * ty));
  add("T2", rounded_rect(0.12, 0.06, 0.01), at_face(tf, -0.1 * tx, 0.15 * ty));
  add("T3", slot(0.1, 0.02), at_face(tf, 0.1 * tx, -0.2 * ty, kPi / 2));
  add("T4", line(0.12), at_face(tf, -0.38 * tx, 0.3 * ty, kPi / 6));
  // On every wall: a circle, a slot and a line along the wall, in its middle band.
  for (std::size_t i = 0; i < 4; ++i) {
    const Plateau& p = w.plateaus[i + 1];
    const double sx = p.size_x, sy = p.size_y;
    const std::string side(1, walls[i].side);
    const double d = std::min(0.04, sy - 2 * kMargin);
    add("W" + side + "1", circle(d), at_face(p.frame, -0.3 * sx, 0));
    add("W" + side + "2", slot(std::min(0.08, sx / 4), std::min(0.02, d / 2)), at_face(p.frame, 0.02 * sx, 0));
    add("W" + side + "3", line(std::min(0.1, sx / 4)), at_face(p.frame, 0.3 * sx, 0));
  }
  if (o.clamp) {
    // A bar across the top face at 3/4 of its length, 50 mm above it, on posts outside the footprint; the
    // small hole T9 under its middle cannot be cut: the bar is in the way of every beam near its normal.
    constexpr double kGapAbove = 0.05, kBar = 0.06, kBarThick = 0.02, kPost = 0.03;
    const double cx = x0 + 0.75 * tx;
    const double zb = h + kGapAbove + kBarThick / 2;
    const double span = o.size_y + 2 * kPost + 0.04;
    w.solids.push_back(Solid::box("clamp", translation(cx, o.size_y / 2, zb), Vec3(kBar, span, kBarThick), true));
    for (const double y : {-kPost / 2 - 0.01, o.size_y + kPost / 2 + 0.01})
      w.solids.push_back(Solid::box(y < 0 ? "clamp post S" : "clamp post N", translation(cx, y, (zb + kBarThick / 2) / 2),
                                    Vec3(kPost, kPost, zb + kBarThick / 2), true));
    add("T9", circle(0.012), translation(cx, o.size_y / 2, h));
  }
  return w;
}

Workpiece make_pipe_workpiece(const PipeOptions& o) {
  const char* who = "make_pipe_workpiece";
  if (!(o.radius >= 0.04 && o.radius <= 0.4)) throw Error(std::string(who) + ": radius must lie in [0.04, 0.4] m");
  if (!(o.length >= 0.3 && o.length <= 2.0)) throw Error(std::string(who) + ": length must lie in [0.3, 2] m");
  o.process.validate(std::string(who) + ": process");
  Workpiece w;
  w.name = "pipe";
  const double r = o.radius, len = o.length;
  constexpr double kSupport = 0.04;  // height of the supports, the pipe's lowest line
  w.footprint_x = len;
  w.footprint_y = std::max(2 * r, 0.2);
  const double yc = w.footprint_y / 2, zc = kSupport + r;
  // The surface point at axial position x (from the middle of the pipe) and angle φ from the top (towards
  // +y), and its normal.
  auto normal = [](double phi) { return Vec3(0, std::sin(phi), std::cos(phi)); };
  auto point = [&](double x, double phi) { return Vec3(x + len / 2, yc + r * std::sin(phi), zc + r * std::cos(phi)); };
  auto add = [&](const std::string& id, const std::vector<std::pair<double, double>>& xphi, bool closed) {
    std::vector<Vec3> p, n;
    for (const auto& [x, phi] : xphi) {
      p.push_back(rounded(point(x, phi)));
      n.push_back(normal(phi));
    }
    w.contours.emplace_back(id, std::move(p), std::move(n), closed ? Closure::kClosed : Closure::kOpen, o.process);
  };
  // A shape of the tangent plane (u along the axis, v around it) wrapped onto the surface at (x0, φ0), its
  // segments split at most kMaxChord apart first (a long segment around the pipe would cut through it).
  auto wrapped = [&](const Shape2& s, double x0, double phi0) {
    std::vector<std::pair<double, double>> xphi;
    const std::size_t n = s.points.size(), segments = s.closed ? n : n - 1;
    for (std::size_t i = 0; i < segments; ++i) {
      const Vec2& a = s.points[i];
      const Vec2& b = s.points[(i + 1) % n];
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kMaxChord - 1e-9)));
      for (int k = 0; k < steps; ++k) {
        const Vec2 q = a + (b - a) * (static_cast<double>(k) / steps);
        xphi.emplace_back(x0 + q.x(), phi0 + q.y() / r);
      }
    }
    if (!s.closed) xphi.emplace_back(x0 + s.points.back().x(), phi0 + s.points.back().y() / r);
    return xphi;
  };
  const double deg = kPi / 180;
  add("H1", wrapped(circle(0.04), -0.3 * len, 0), true);
  add("H2", wrapped(circle(0.03), -0.15 * len, 35 * deg), true);
  add("H3", wrapped(circle(0.03), 0.0, 70 * deg), true);
  add("H4", wrapped(circle(0.03), 0.15 * len, -35 * deg), true);
  add("H5", wrapped(circle(0.025), 0.3 * len, 100 * deg), true);
  Shape2 around = slot(0.12, 0.02);  // its long side around the pipe
  for (auto& q : around.points) q = Vec2(q.y(), q.x());
  std::reverse(around.points.begin(), around.points.end());  // counter-clockwise again
  add("S1", wrapped(around, 0.4 * len, 20 * deg), true);
  add("L1", wrapped(line(0.15), -0.4 * len, 0), false);
  std::vector<std::pair<double, double>> arc_pts;
  for (int k = 0; k <= 40; ++k) arc_pts.emplace_back(0.07 * len, (-40 + 2.0 * k) * deg);  // 80° around the pipe
  add("A1", arc_pts, false);
  Pose axis = translation(len / 2, yc, zc);
  axis.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();  // the cylinder's z along x
  w.solids.push_back(Solid::cylinder("pipe", axis, r, len));
  for (const double x : {0.1 * len, 0.9 * len}) {  // a support block under each end, touching the pipe
    w.solids.push_back(Solid::box(x < len / 2 ? "support 1" : "support 2", translation(x, yc, kSupport / 2),
                                  Vec3(0.05, 1.2 * r, kSupport), true));
  }
  return w;
}

}  // namespace laserseq::geometry
