#pragma once
// The reference workpiece and its cell (examples/plateaus38), read from the shipped files, for the
// benchmarks that measure kernels at its contour points.

#include <laserseq/io.hpp>
#include <vector>

namespace laserseq::benchmarks {

/// The plateaus38 cell, its 9-DOF system and its contours in the world frame.
struct ReferenceCell {
  io::CellDescription cell = io::read_cell(LASERSEQ_SOURCE_DIR "/examples/plateaus38/cell.json");  ///< the cell
  io::CellSystem sys = io::make_system(cell);                                                    ///< its system
  /// The contours, world frame.
  std::vector<geometry::Contour> contours =
      io::contours_in_world(cell, io::read_contours(LASERSEQ_SOURCE_DIR "/examples/plateaus38/contours.json"));
  /// A typical point: the middle point of the middle contour.
  [[nodiscard]] Pose typical_kerf() const {
    const auto& c = contours[contours.size() / 2];
    return c.frame(c.size() / 2);
  }
};

}  // namespace laserseq::benchmarks
