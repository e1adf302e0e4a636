// The collision world of a cell file.
#include "laserseq/collision/cell_world.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/io/cell_system.hpp"
#include "laserseq/io/urdf.hpp"
#include "laserseq/kinematics/opw.hpp"

namespace laserseq::collision {

namespace {

Shape to_shape(const io::CollisionObject& o, const Pose& parent, const std::string& fallback_name,
               const std::filesystem::path& folder,
               std::map<std::pair<std::string, double>, std::shared_ptr<const TriangleMesh>>& meshes,
               std::vector<std::string>* warnings) {
  Shape s;
  s.name = o.name.empty() ? fallback_name : o.name;
  s.pose = parent * o.pose;
  switch (o.shape) {
    case io::CollisionObject::Shape::kBox:
      s.geometry = Box{o.size};
      break;
    case io::CollisionObject::Shape::kSphere:
      s.geometry = Sphere{o.radius};
      break;
    case io::CollisionObject::Shape::kCylinder:
      s.geometry = Cylinder{o.radius, o.length};
      break;
    case io::CollisionObject::Shape::kMesh: {
      const std::filesystem::path file = (folder / o.path).lexically_normal();
      const double scale = io::metres_per(o.mesh_unit);
      auto& m = meshes[{file.string(), scale}];
      if (!m) m = std::make_shared<const TriangleMesh>(read_stl(file, scale, warnings));
      if (m->empty()) throw Error(file.string() + ": the mesh of \"" + s.name + "\" has no triangle");
      s.geometry = Mesh{m};
      break;
    }
  }
  return s;
}

// Link meshes 20× smaller than the arm are in the wrong unit (a KR 120's in metres declared as mm are 1000×).
void check_link_mesh_size(const RobotGeometry& g, const kinematics::OpwParameters& p, const std::filesystem::path& folder) {
  double largest = 0;
  for (const auto& link : g.links)
    for (const auto& shape : link)
      if (const auto* m = std::get_if<Mesh>(&shape.geometry)) largest = std::max(largest, m->mesh->bounds().sizes().maxCoeff());
  const double arm = p.c2 + p.c3;
  if (largest < 0.05 * arm) {
    std::ostringstream s;
    s << folder.string() << ": the robot's link meshes span at most " << largest << " m, for an arm (c2 + c3) of "
      << arm << " m: is their unit right (robot.collision.unit)?";
    throw Error(s.str());
  }
}

// A URDF robot's own collision geometry, read again from its file (resolve_urdf keeps only what the
// kinematics needs), and its link frames: the URDF's chain with the OPW flange as its tip, so that the
// head (placed by the mount on that flange) sits where the system puts it.
struct UrdfWorldRobot {
  io::UrdfRobot urdf;
  RobotGeometry geometry;
};

bool urdf_geometry(const io::CellDescription& cell, const CellWorldOptions& options) {
  const auto& d = cell.robot.collision;
  return options.robot == RobotShapes::kFromCell && d && d->urdf;
}

UrdfWorldRobot urdf_world_robot(const io::CellDescription& cell, const CellWorldOptions& options) {
  const auto& u = cell.robot.urdf;
  if (cell.robot.kind != "urdf" || !u || u->resolved.empty())
    throw Error("cell robot.collision.urdf: the robot is not a resolved URDF robot (read the cell with read_cell)");
  io::UrdfReadOptions o;
  o.base_link = u->base_link;
  o.tip_link = u->tip_link;
  o.collision = true;
  UrdfWorldRobot r;
  try {
    r.urdf = io::read_urdf(u->resolved, o);
  } catch (const Error& e) {
    throw Error(std::string("cell robot.collision.urdf: ") + e.what());
  }
  std::map<std::pair<std::string, double>, std::shared_ptr<const TriangleMesh>> meshes;
  for (const auto& link : r.urdf.links) {
    std::vector<Shape> shapes;
    for (const auto& us : link.shapes) {
      const io::CollisionObject& obj = us.object;
      if (obj.shape != io::CollisionObject::Shape::kMesh) {
        shapes.push_back(to_shape(obj, Pose::Identity(), obj.name, {}, meshes, options.mesh_warnings));
        continue;
      }
      Shape sh;  // a URDF mesh: its path resolved, its scale the URDF's (metres per file unit)
      sh.name = obj.name;
      sh.pose = obj.pose;
      auto& m = meshes[{obj.path, us.mesh_scale}];
      if (!m) m = std::make_shared<const TriangleMesh>(read_stl(obj.path, us.mesh_scale, options.mesh_warnings));
      if (m->empty()) throw Error(obj.path + ": the mesh of " + sh.name + " has no triangle");
      sh.geometry = Mesh{m};
      shapes.push_back(std::move(sh));
    }
    if (shapes.empty() && options.mesh_warnings)
      options.mesh_warnings->push_back("cell robot.collision.urdf: link \"" + link.name + "\" of " + u->resolved +
                                       " has no <collision> element: nothing of it is checked for collision");
    r.geometry.links.push_back(std::move(shapes));
  }
  return r;
}

RobotLinks urdf_links(const io::CellDescription& cell, const io::UrdfRobot& urdf) {
  const kinematics::JointLimits<6> limits = io::robot_limits(cell);
  const Pose tip = urdf.tip * cell.robot.urdf->flange_T_tip.inverse();
  std::vector<std::string> names;
  for (const auto& l : urdf.links) names.push_back(l.name);
  return RobotLinks(kinematics::SerialChain<6>(urdf.joints, tip, limits), names);
}

}  // namespace

std::vector<Shape> environment_shapes(const io::CellDescription& cell, const std::filesystem::path& cell_folder,
                                      std::vector<std::string>* warnings) {
  std::map<std::pair<std::string, double>, std::shared_ptr<const TriangleMesh>> meshes;
  std::vector<Shape> out;
  for (std::size_t i = 0; i < cell.workpiece.collision.size(); ++i)
    out.push_back(to_shape(cell.workpiece.collision[i], cell.workpiece.pose, "workpiece[" + std::to_string(i) + "]",
                           cell_folder, meshes, warnings));
  for (std::size_t i = 0; i < cell.obstacles.size(); ++i)
    out.push_back(to_shape(cell.obstacles[i], Pose::Identity(), "obstacle[" + std::to_string(i) + "]", cell_folder,
                           meshes, warnings));
  return out;
}

RobotGeometry robot_geometry(const io::CellDescription& cell, const std::filesystem::path& cell_folder,
                             const CellWorldOptions& options) {
  const auto& described = cell.robot.collision;
  const bool meshes = options.robot == RobotShapes::kMeshes ||
                      (options.robot == RobotShapes::kFromCell && described && !described->capsules());
  const kinematics::OpwModel robot = io::make_robot(cell);
  if (urdf_geometry(cell, options)) return urdf_world_robot(cell, options).geometry;
  const auto link_names = kinematics::OpwModel::link_names();
  const std::vector<std::string> names(link_names.begin(), link_names.end());
  if (meshes) {
    if (options.robot == RobotShapes::kMeshes) {
      if (options.mesh_folder.empty()) throw Error("collision::CellWorldOptions: kMeshes needs a mesh_folder");
      RobotGeometry g = robot_meshes(options.mesh_folder, names, options.mesh_metres_per_unit, options.mesh_warnings);
      check_link_mesh_size(g, robot.parameters(), options.mesh_folder);
      return g;
    }
    const std::filesystem::path folder = (cell_folder / described->meshes).lexically_normal();
    RobotGeometry g = robot_meshes(folder, names, io::metres_per(described->mesh_unit), options.mesh_warnings);
    check_link_mesh_size(g, robot.parameters(), folder);
    return g;
  }
  std::vector<double> radii;
  if (options.capsule_radii) {
    radii = *options.capsule_radii;
  } else if (described && !described->capsule_radii.empty()) {
    if (described->capsule_radii.size() != names.size())
      throw Error("cell robot.collision.radii: expected " + std::to_string(names.size()) + " radii");
    radii = described->capsule_radii;
  } else {
    const kinematics::OpwParameters& p = robot.parameters();
    const double scale = (p.c2 + p.c3) / 2.15;
    for (const double r : kKr120CapsuleRadii) radii.push_back(r * scale);
  }
  return robot_capsules(robot, radii);
}

World make_world(const io::CellDescription& cell, const std::filesystem::path& cell_folder,
                 const CellWorldOptions& options) {
  const io::CellSystem system = io::make_system(cell);
  HeadHousing housing;
  if (options.housing) {
    housing = *options.housing;
  } else if (cell.scanner.housing) {
    housing.size = *cell.scanner.housing;
  }
  if (urdf_geometry(cell, options)) {
    UrdfWorldRobot r = urdf_world_robot(cell, options);
    return World(urdf_links(cell, r.urdf), system.base(), ScannerFrames(system.scanner()), r.geometry,
                 {housing.shape()}, environment_shapes(cell, cell_folder, options.mesh_warnings), options.world);
  }
  return make_world(system, robot_geometry(cell, cell_folder, options), {housing.shape()},
                    environment_shapes(cell, cell_folder, options.mesh_warnings), options.world);
}

}  // namespace laserseq::collision
