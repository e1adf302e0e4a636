// The robot side of the collision world: the link geometry (meshes, capsules).
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "laserseq/collision/robot.hpp"
#include "laserseq/core/error.hpp"

namespace laserseq::collision {

RobotGeometry robot_meshes(const std::filesystem::path& folder, const std::vector<std::string>& link_names,
                           double metres_per_unit, std::vector<std::string>* warnings) {
  RobotGeometry g;
  g.links.resize(link_names.size());
  for (std::size_t i = 0; i < link_names.size(); ++i) {
    const std::string& name = link_names[i];
    const std::filesystem::path file = folder / (name + ".stl");
    if (!std::filesystem::exists(file)) {
      std::string expected;
      for (const auto& n : link_names) expected += (expected.empty() ? "" : ", ") + n + ".stl";
      throw Error(file.string() + ": missing link mesh (the robot mesh folder holds " + expected + ")");
    }
    auto mesh = std::make_shared<const TriangleMesh>(read_stl(file, metres_per_unit, warnings));
    if (mesh->empty()) throw Error(file.string() + ": the link mesh has no triangle");
    g.links[i].push_back(make_shape(name, Mesh{std::move(mesh)}));
  }
  return g;
}

RobotGeometry robot_meshes(const std::filesystem::path& folder, double metres_per_unit) {
  return robot_meshes(folder, std::vector<std::string>(kKr120LinkNames.begin(), kKr120LinkNames.end()),
                      metres_per_unit);
}

RobotGeometry robot_capsules(const RobotLinks& robot, std::span<const double> radii) {
  const auto links = static_cast<std::size_t>(robot.links());
  const auto& names = robot.link_names();
  if (radii.size() != links) {
    std::ostringstream s;
    s << "robot_capsules: " << radii.size() << " radii for a robot of " << links << " links (";
    for (std::size_t i = 0; i < links; ++i) s << (i ? ", " : "") << names[i];
    s << ")";
    throw Error(s.str());
  }
  RobotGeometry g;
  g.links.resize(links);
  for (std::size_t i = 0; i < links; ++i) {
    const double r = radii[i];
    if (!(r > 0) || !std::isfinite(r)) {
      std::ostringstream s;
      s << "robot_capsules: the radius of " << names[i] << " must be positive (value " << r << ")";
      throw Error(s.str());
    }
    // The segment from the link frame's origin to the next link's origin at q = 0 (or the flange), in the
    // link frame.
    const Vec3 end = robot.rest_offsets()[i];
    const double len = end.norm();
    Pose pose = Pose::Identity();
    pose.translation() = 0.5 * end;
    if (len < 1e-3) {
      g.links[i].push_back(make_shape(names[i], Sphere{r}, pose));
      continue;
    }
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), end / len).toRotationMatrix();
    g.links[i].push_back(make_shape(names[i], Capsule{r, len}, pose));
  }
  return g;
}

Shape HeadHousing::shape() const {
  for (int k = 0; k < 3; ++k) {
    if (!(size[k] > 0) || !std::isfinite(size[k])) {
      std::ostringstream s;
      s << "HeadHousing: side " << k << " must be positive (value " << size[k] << ")";
      throw Error(s.str());
    }
  }
  if (!offset.allFinite()) throw Error("HeadHousing: the offset is not finite");
  Pose pose = Pose::Identity();
  pose.translation() = offset + Vec3(0, 0, -0.5 * size.z());
  return make_shape("head", Box{size}, pose);
}

}  // namespace laserseq::collision
