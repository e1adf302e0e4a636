#pragma once
/// @file
/// What the three file formats share: the length unit of a file, writing options and the warning list.
///
/// Reading: every reader takes an optional `Warnings*`. Unknown fields (a typo, or a field of a newer
/// version) are errors when it is null and are appended to it as messages otherwise; the library never
/// prints. Every error is a laserseq::Error whose message starts with the file name and the JSON path of the
/// offending value, e.g. `cell.json: robot.joint_limits.lower_deg[2]: expected a number, got "x"`.

#include <string>
#include <vector>

namespace laserseq::io {

/// The unit of the lengths in a file (angles are always degrees in files, radians inside).
enum class LengthUnit {
  kMetre,       ///< "m"
  kMillimetre,  ///< "mm"
};

/// Metres per unit.
inline constexpr double metres_per(LengthUnit u) noexcept { return u == LengthUnit::kMetre ? 1.0 : 1e-3; }
/// The unit's name in files: "m" or "mm".
inline constexpr const char* unit_name(LengthUnit u) noexcept { return u == LengthUnit::kMetre ? "m" : "mm"; }

/// Messages about unknown fields, collected when the caller asks for them.
using Warnings = std::vector<std::string>;

/// How a file is written.
struct WriteOptions {
  LengthUnit unit = LengthUnit::kMillimetre;  ///< unit of the lengths written
  /// Round lengths to this many decimals of `unit` (angles to this many + 3 decimals of a degree); a
  /// negative value writes every number exactly (shortest text that reads back to the same double).
  int decimals = -1;
};

}  // namespace laserseq::io
