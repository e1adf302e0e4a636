#pragma once
/// @file
/// Workpieces: a set of contours on planar faces, and deterministic generators for the reference workpiece
/// (contours on angled plateaus, after the published evaluation) and a flat sheet for tutorials.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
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

/// Contours in the workpiece frame and the faces they lie on.
struct Workpiece {
  std::string name;               ///< e.g. "plateaus38"
  std::vector<Contour> contours;  ///< in the workpiece frame
  std::vector<Plateau> plateaus;  ///< the faces (one for a flat sheet)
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

}  // namespace laserseq::geometry
