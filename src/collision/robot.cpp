// The robot side of the collision world: the OPW robot's equivalent chain and the link geometry.
#include <cmath>
#include <sstream>
#include <string>

#include "laserseq/collision/robot.hpp"
#include "laserseq/core/error.hpp"

namespace laserseq::collision {

kinematics::SerialChain<6> opw_chain(const kinematics::OpwParameters& p, const kinematics::JointLimits<6>& limits) {
  p.validate();
  // The OPW zero pose (θ = 0): joint axes z, y, y, z, y, z; joint 2 at (a1, b, c1), joint 3 c2 above it,
  // the wrist centre at (a2, 0, c3) from joint 3, the flange c4 beyond it. With θ_i = s_i·q_i − o_i, the
  // frame of link i at q = 0 is turned by R0_i = Π_{k≤i} Rot(a_k, −o_k) from the OPW frame; taking every link
  // frame parallel to the base at q = 0 moves that rotation into the joint origins (R0_{i−1}·p_i) and
  // axes (R0_{i−1}·s_i·a_i), and leaves R0_6 in the tip. Joint 1 is moved up to c1 along its own axis.
  const std::array<Vec3, 6> axes{Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitY(),
                                 Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ()};
  const std::array<Vec3, 6> origins{Vec3(0, 0, p.c1), Vec3(p.a1, p.b, 0), Vec3(0, 0, p.c2),
                                    Vec3(p.a2, 0, p.c3), Vec3::Zero(),     Vec3::Zero()};
  std::array<kinematics::ChainJoint, 6> joints;
  Eigen::Matrix3d r0 = Eigen::Matrix3d::Identity();  // R0_{i−1}
  for (std::size_t i = 0; i < 6; ++i) {
    joints[i].origin = Pose::Identity();
    joints[i].origin.translation() = r0 * origins[i];
    joints[i].axis = r0 * (p.signs[i] * axes[i]);
    joints[i].type = kinematics::JointType::kRevolute;
    r0 = r0 * Eigen::AngleAxisd(-p.offsets[i], axes[i]).toRotationMatrix();
  }
  Pose tip = Pose::Identity();
  tip.linear() = r0;
  tip.translation() = r0 * Vec3(0, 0, p.c4);
  return kinematics::SerialChain<6>(joints, tip, limits);
}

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
