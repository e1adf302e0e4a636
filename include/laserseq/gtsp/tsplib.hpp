#pragma once
/// @file
/// GTSPLIB / TSPLIB instance files and TSPLIB TOUR files: reading and writing.
///
/// Reading accepts every file of the standard GTSPLIB (see shared/data/gtsplib/README.md): keywords with
/// or without a colon, free-text TYPE lines, EUC_2D, CEIL_2D, GEO, ATT and EXPLICIT weights (FULL_MATRIX,
/// LOWER_DIAG_ROW, UPPER_DIAG_ROW, UPPER_ROW, LOWER_ROW), the ftv files (whose name says n but whose
/// DIMENSION, n+1, is the true node count: node n+1 is in a set), and a GTSP_SET_SECTION of groups
/// `set node node ... -1` that may span lines. Distances follow TSPLIB95 exactly (nint for EUC_2D, ceil
/// for CEIL_2D, truncated degrees for GEO, the round-up rule for ATT). Writing produces what Helsgaun's
/// GLKH reads: integer EXPLICIT FULL_MATRIX weights with a GTSP_SET_SECTION.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/core/input_file.hpp"
#include "laserseq/gtsp/instance.hpp"

namespace laserseq::gtsp {

/// Reads a GTSPLIB file. Throws `Error` ("FILE:LINE: expected ..., found ...") when the file is malformed:
/// a missing section, a non-numeric weight, a truncated matrix, a node in two clusters or in none, an
/// unsupported edge-weight type, a weight outside [0, 1e15] or a coordinate beyond ±1e12, a DIMENSION the
/// file is too short for or whose dense matrix exceeds `limits.dense_matrix`, GTSP_SETS above DIMENSION, a
/// file that is not a regular file or is larger than `limits.gtsplib`. The diagonal is set to 0; symmetry is
/// decided by the matrix, not TYPE; the name is NAME, else the file stem.
DenseInstance read_gtsplib(const std::filesystem::path& path, const ReadLimits& limits = {});

/// Reads GTSPLIB text from a stream; `source` names it in error messages.
DenseInstance read_gtsplib(std::istream& in, const std::string& source, const ReadLimits& limits = {});

/// How real costs become the integers of a GTSPLIB file.
struct GtsplibWriteOptions {
  /// Each cost c is written as llround(c * scale).
  double scale = 1.0;
  /// Largest weight allowed in the file. GLKH and LKH keep costs in `int` and multiply them internally
  /// (PRECISION, default 100), so the default leaves that headroom: 10^7 × 100 < 2^31.
  std::int64_t max_weight = 10'000'000;
  /// Text of the COMMENT line (optional).
  std::string comment;
};

/// The largest scale (a power of ten, at most 10^6) at which every cost of `inst` fits `max_weight`
/// once rounded; throws `Error` when even scale 1 does not fit, or a cost is negative or not finite.
template <CostFunction Cost>
double gtsplib_scale_to_fit(const Instance<Cost>& inst, std::int64_t max_weight = 10'000'000);

/// Writes `inst` as a GLKH-readable GTSPLIB file (TYPE GTSP or AGTSP by the instance's symmetry).
/// Throws `Error` naming the pair (i, j) and its value when a scaled cost is negative, not finite, or
/// exceeds `opt.max_weight`: it never writes a silently overflowed weight (the stream then holds a
/// partial file). cost(i, i) is never called; the diagonal is written as 0.
template <CostFunction Cost>
void write_gtsplib(std::ostream& out, const Instance<Cost>& inst, const GtsplibWriteOptions& opt = {});

/// Writes `inst` to a file; see the stream overload. On error the partial file is removed.
template <CostFunction Cost>
void write_gtsplib(const std::filesystem::path& path, const Instance<Cost>& inst, const GtsplibWriteOptions& opt = {});

/// Reads a TSPLIB TOUR file (as GLKH writes it): the node ids of TOUR_SECTION, 0-based, up to the -1; its
/// NAME into `*name` when given (left alone when the file has none). Throws `Error` naming the file and line
/// for a malformed file or a missing TOUR_SECTION, or naming the file for one that is not a regular file or
/// is larger than `limits.tour`.
std::vector<int> read_tour(const std::filesystem::path& path, const ReadLimits& limits = {}, std::string* name = nullptr);

/// Reads TOUR text from a stream; `source` names it in error messages.
std::vector<int> read_tour(std::istream& in, const std::string& source, const ReadLimits& limits = {},
                           std::string* name = nullptr);

/// Writes a TSPLIB TOUR file for the 0-based node sequence `tour` (written 1-based), with the tour's
/// cost in the COMMENT line when `cost` is finite.
void write_tour(std::ostream& out, std::span<const int> tour, const std::string& name,
                double cost = std::numeric_limits<double>::quiet_NaN());

/// Writes a TOUR file; see the stream overload.
void write_tour(const std::filesystem::path& path, std::span<const int> tour, const std::string& name,
                double cost = std::numeric_limits<double>::quiet_NaN());

}  // namespace laserseq::gtsp

#include "laserseq/gtsp/detail/tsplib_write.hpp"
