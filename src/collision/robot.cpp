// The robot side of the collision world: the link geometry (meshes, capsules).
#include <cmath>
#include <sstream>
#include <string>

#include "laserseq/collision/robot.hpp"
#include "laserseq/core/error.hpp"

namespace laserseq::collision {

RobotGeometry robot_meshes(const std::filesystem::path& folder, double metres_per_unit) {
  RobotGeometry g;
  for (int i = 0; i < kLinks; ++i) {
    const auto name = std::string(kLinkNames[static_cast<std::size_t>(i)]);
    const std::filesystem::path file = folder / (name + ".stl");
    if (!std::filesystem::exists(file))
      throw Error(file.string() + ": missing link mesh (a robot mesh folder holds base_link.stl, link_1.stl … "
                                  "link_6.stl)");
    auto mesh = std::make_shared<const TriangleMesh>(read_stl(file, metres_per_unit));
    if (mesh->empty()) throw Error(file.string() + ": the link mesh has no triangle");
    g.links[static_cast<std::size_t>(i)].push_back(make_shape(name, Mesh{std::move(mesh)}));
  }
  return g;
}

RobotGeometry robot_capsules(const kinematics::SerialChain<6>& chain, const std::array<double, kLinks>& radii) {
  RobotGeometry g;
  for (int i = 0; i < kLinks; ++i) {
    const double r = radii[static_cast<std::size_t>(i)];
    if (!(r > 0) || !std::isfinite(r)) {
      std::ostringstream s;
      s << "robot_capsules: the radius of " << kLinkNames[static_cast<std::size_t>(i)]
        << " must be positive (value " << r << ")";
      throw Error(s.str());
    }
    // The segment from the link frame's origin to the next joint's origin (or the flange), in the link frame.
    const Vec3 end = i < 6 ? Vec3(chain.joints()[static_cast<std::size_t>(i)].origin.translation())
                           : Vec3(chain.tip().translation());
    const double len = end.norm();
    Pose pose = Pose::Identity();
    pose.translation() = 0.5 * end;
    const auto name = std::string(kLinkNames[static_cast<std::size_t>(i)]);
    if (len < 1e-3) {
      g.links[static_cast<std::size_t>(i)].push_back(make_shape(name, Sphere{r}, pose));
      continue;
    }
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), end / len).toRotationMatrix();
    g.links[static_cast<std::size_t>(i)].push_back(make_shape(name, Capsule{r, len}, pose));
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
