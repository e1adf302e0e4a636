#pragma once
/// @file
/// The collision world of a cell file: the robot (an OPW model, its links placed by its equivalent chain),
/// its link geometry (meshes or capsules), the scanner head's housing, the workpiece's collision objects and
/// the fixtures.
///
/// Example:
/// @code
/// const auto cell = laserseq::io::read_cell("examples/plateaus38/cell.json");
/// laserseq::collision::CellWorldOptions o;
/// o.robot = laserseq::collision::RobotShapes::kMeshes;
/// o.mesh_folder = "shared/data/robots/kuka_kr120r2500pro/collision";
/// const laserseq::collision::World world = laserseq::collision::make_world(cell, "examples/plateaus38", o);
/// @endcode

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "laserseq/collision/robot.hpp"
#include "laserseq/collision/shapes.hpp"
#include "laserseq/collision/world.hpp"
#include "laserseq/io/cell_file.hpp"

namespace laserseq::collision {

/// Which geometry stands for the robot's links.
enum class RobotShapes {
  kFromCell,  ///< what the cell's `robot.collision` says; capsules when it says nothing
  kMeshes,    ///< the meshes of `CellWorldOptions::mesh_folder` (base_link.stl, link_1.stl … link_6.stl)
  kCapsules,  ///< capsules derived from the robot's link frames (robot_capsules)
};

/// How make_world builds a cell's world.
struct CellWorldOptions {
  RobotShapes robot = RobotShapes::kFromCell;  ///< link geometry
  std::filesystem::path mesh_folder;           ///< for kMeshes (absolute, or relative to the working folder)
  double mesh_metres_per_unit = 1.0;           ///< unit of those meshes
  /// Capsule radii (m, base link first, one per link: 7 for an OPW robot); when absent, the cell's, else
  /// kKr120CapsuleRadii scaled by the robot's arm length (c2 + c3) / 2.15 m.
  std::optional<std::vector<double>> capsule_radii;
  /// The head housing; when absent, the cell's `scanner.housing` size, else HeadHousing{}.
  std::optional<HeadHousing> housing;
  WorldOptions world;  ///< allowed pairs, beam margin
  /// Where the meshes' warnings go (facets of zero area dropped, see read_stl); null: nowhere. The library
  /// never prints: a tool prints what it collects here.
  std::vector<std::string>* mesh_warnings = nullptr;
};

/// The environment of a cell in the world frame: the workpiece's collision objects (placed by the
/// workpiece pose) and the obstacles, named as in the file ("workpiece[i]" / "obstacle[i]" when unnamed).
/// Mesh paths are relative to `cell_folder`; each file is read once, however often it is used. Throws
/// laserseq::Error naming the file for an unreadable or invalid mesh; read_stl's warnings go to `warnings`.
std::vector<Shape> environment_shapes(const io::CellDescription& cell, const std::filesystem::path& cell_folder,
                                      std::vector<std::string>* warnings = nullptr);

/// The robot link geometry make_world would use. Link meshes must be of the robot's size: a set whose largest
/// extent is below 5 % of the arm length (c2 + c3) is refused as being in the wrong unit (metres read as mm).
RobotGeometry robot_geometry(const io::CellDescription& cell, const std::filesystem::path& cell_folder,
                             const CellWorldOptions& options = {});

/// The collision world of a cell whose file lives in `cell_folder`: make_world(io::make_system(cell), …),
/// links named as the OPW model names them ("base_link", "link_1" … "link_6"). Throws laserseq::Error for a
/// cell that cannot be built (see io::make_system), a missing or invalid mesh, or invalid options.
World make_world(const io::CellDescription& cell, const std::filesystem::path& cell_folder,
                 const CellWorldOptions& options = {});

}  // namespace laserseq::collision
