#pragma once
/// @file
/// Workpieces: a set of contours on faces, the solids they occupy, and deterministic generators for the
/// reference workpiece (contours on angled plateaus, after the published evaluation), a flat sheet for
/// tutorials, and two hard parts: a box with walls at several inclinations and a clamp over its top (some
/// contours unreachable by design), and a pipe with non-planar contours (per-point normals).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/types.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/geometry/process.hpp"

namespace laserseq::geometry {

/// A planar rectangular face of a workpiece: centred on `frame`'s origin, normal along its z axis, sides
/// `size_x` × `size_y` along its x and y axes (m).
struct Plateau {
  std::string name;               ///< e.g. "P3"
  Pose frame = Pose::Identity();  ///< workpiece_T_plateau
  double size_x = 0;              ///< side along the frame's x axis, m
  double size_y = 0;              ///< side along the frame's y axis, m
  double tilt = 0;                ///< angle of the normal from the workpiece z axis, rad
};

/// A solid of a workpiece or of the fixtures that hold it, in the workpiece frame: what the example cell
/// gives the collision world.
struct Solid {
  /// The geometry.
  enum class Shape {
    kBox,       ///< `size` (full side lengths), centred on `frame`
    kCylinder,  ///< `radius`, `length` along the frame's z axis, centred on `frame`
  };
  std::string name;               ///< e.g. "P3", "clamp"
  Shape shape = Shape::kBox;      ///< which geometry
  Pose frame = Pose::Identity();  ///< workpiece_T_solid
  Vec3 size = Vec3::Zero();       ///< box sides, m
  double radius = 0;              ///< cylinder radius, m
  double length = 0;              ///< cylinder length, m
  bool fixture = false;           ///< a fixture (clamp, support), not the part itself

  /// A box of full side lengths `size` centred on `frame`.
  static Solid box(std::string name, const Pose& frame, const Vec3& size, bool fixture = false) {
    Solid s;
    s.name = std::move(name);
    s.frame = frame;
    s.size = size;
    s.fixture = fixture;
    return s;
  }
  /// A cylinder of `radius` and `length` along the frame's z axis, centred on `frame`.
  static Solid cylinder(std::string name, const Pose& frame, double radius, double length, bool fixture = false) {
    Solid s;
    s.name = std::move(name);
    s.shape = Shape::kCylinder;
    s.frame = frame;
    s.radius = radius;
    s.length = length;
    s.fixture = fixture;
    return s;
  }
};

/// Contours in the workpiece frame, the faces they lie on and the solids of the part and its fixtures.
struct Workpiece {
  std::string name;               ///< e.g. "plateaus38"
  std::vector<Contour> contours;  ///< in the workpiece frame
  std::vector<Plateau> plateaus;  ///< the planar faces (one for a flat sheet; none for a curved part)
  /// The solids (workpiece frame): plates under the faces, the part's body, fixtures. Their surfaces are
  /// flush with the faces, so that a contour lies on (not in) a solid.
  std::vector<Solid> solids;
  double footprint_x = 0;         ///< footprint seen from above, [0, footprint_x] × [0, footprint_y], m
  double footprint_y = 0;         ///< see footprint_x
};

/// Options of make_plateaus_workpiece. The defaults give the reference workpiece `examples/plateaus38`.
struct PlateausOptions {
  std::uint64_t seed = 38;               ///< fixes the shapes, sizes and positions of the contours
  int closed_count = 24;                 ///< closed contours (circles, rounded rectangles, slots, polygons)
  int open_count = 14;                   ///< open contours (lines, arcs, polylines)
  double footprint_x = 1.4;              ///< m
  double footprint_y = 0.8;              ///< m
  double max_tilt = 0.5235987755982988;  ///< steepest plateau, rad (30°)
  double min_size = 0.020;               ///< smallest contour extent, m
  double max_size = 0.300;               ///< largest contour extent, m
  ProcessData process;                   ///< given to every contour (default: 0.1 m/s, ±6°)
};

/// The reference workpiece: six rectangular plateaus in a 3 × 2 grid over the footprint, tilted by 0 to
/// `max_tilt` about different axes and at different heights, with closed and open contours of sizes between
/// `min_size` and `max_size` that do not overlap, each at least 15 mm inside its plateau. Deterministic:
/// the same options give the same workpiece on every platform (laserseq::Rng). Points are rounded to 1 µm,
/// arcs are polygons with at most 5° of turn and 3 mm between points. Throws laserseq::Error for invalid
/// options (a count below 0, sizes that do not fit, a tilt outside [0°, 60°]).
Workpiece make_plateaus_workpiece(const PlateausOptions& options = {});

/// Options of make_sheet_workpiece; the defaults give `examples/sheet`.
struct SheetOptions {
  double size_x = 0.6;  ///< sheet side along x, m
  double size_y = 0.4;  ///< sheet side along y, m
  ProcessData process;  ///< given to every contour
};

/// A flat sheet in the workpiece xy plane (footprint [0, size_x] × [0, size_y], z = 0) with five cut-outs
/// (two circles, a rounded rectangle, a slot, a hexagon), two open cuts (a straight slit and an arc) and the
/// outer contour, for tutorials. Throws laserseq::Error for a sheet smaller than 0.3 m × 0.2 m.
Workpiece make_sheet_workpiece(const SheetOptions& options = {});

/// Options of make_box_workpiece; the defaults give `examples/walls`.
struct BoxOptions {
  double size_x = 0.9;   ///< footprint along x, m
  double size_y = 0.6;   ///< footprint along y, m
  double height = 0.15;  ///< height of the top face, m
  /// Inclination of each wall from the horizontal, rad, in the order −y, +x, +y, −x (in the example cell
  /// the +y wall faces the robot and the −y wall faces away from it).
  std::array<double, 4> wall_tilt{1.0471975511965976, 1.3089969389957472, 0.5235987755982988, 0.7853981633974483};
  bool clamp = true;     ///< a clamp bar across the top face, 50 mm above it, with a small hole under it
  ProcessData process;   ///< given to every contour
};

/// A box-shaped part: a flat top face and four walls sloping down to the footprint at the inclinations of
/// `options.wall_tilt` (default 60°, 75°, 30°, 45°), each face with contours (ids "T…" on the top, "W<side>…"
/// on the walls: "S" −y, "E" +x, "N" +y, "W" −x), 20 mm plates under the faces and a core block as
/// solids, and a clamp bar (a fixture on two posts) over the top face with the contour "T9" under it, where
/// no beam within the incidence limits passes. Throws laserseq::Error for invalid options (a tilt outside
/// [15°, 80°], walls that leave no top face, a height outside [0.05, 0.5] m).
Workpiece make_box_workpiece(const BoxOptions& options = {});

/// Options of make_pipe_workpiece; the defaults give `examples/pipe`.
struct PipeOptions {
  double radius = 0.12;  ///< outer radius, m
  double length = 0.8;   ///< along x, m
  ProcessData process;   ///< given to every contour
};

/// A pipe lying along the workpiece x axis on two supports, with non-planar contours on its surface (a
/// normal per point, radial): round holes wrapped on the surface at several angles from the top ("H…"), a
/// slot around the circumference ("S1"), a line along the top ("L1") and an arc around it ("A1"). Throws
/// laserseq::Error for a radius outside [0.04, 0.4] m or a length outside [0.3, 2] m.
Workpiece make_pipe_workpiece(const PipeOptions& options = {});

/// The example workpieces by name, with their default options: "plateaus38" (make_plateaus_workpiece, named
/// "plateaus38" as `laserseq plan` names its built-in workpiece), "sheet", "walls" (make_box_workpiece) and
/// "pipe" — the folders of examples/. The tool, the C API and the Python module make theirs with it. Throws
/// laserseq::Error for another name, listing these.
Workpiece make_example_workpiece(std::string_view name);

}  // namespace laserseq::geometry
