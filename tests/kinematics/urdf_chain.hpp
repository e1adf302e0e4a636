#pragma once
// Test helper: reads the joints of a URDF file (a small attribute scanner, enough for the ROS-Industrial
// robot descriptions) and builds the serial chain from a root link to a tip link. The chain built from
// the file itself is the oracle the library's hand-written models are checked against.

#include <Eigen/Geometry>
#include <array>
#include <fstream>
#include <laserseq/kinematics/serial_chain.hpp>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace laserseq::test {

struct UrdfJoint {
  std::string name, type, parent, child;
  Pose origin = Pose::Identity();
  Vec3 axis = Vec3::UnitX();
};

inline std::string attribute(const std::string& element, const std::string& key) {
  const auto k = element.find(" " + key + "=\"");
  if (k == std::string::npos) return {};
  const auto b = k + key.size() + 3;
  return element.substr(b, element.find('"', b) - b);
}

inline Vec3 triple(const std::string& s, const Vec3& fallback) {
  if (s.empty()) return fallback;
  std::istringstream in(s);
  Vec3 v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}

// The tag `<name ...>` starting at or after `from` inside `text[from, to)`, or empty.
inline std::string tag(const std::string& text, const std::string& name, std::size_t from, std::size_t to) {
  const auto b = text.find("<" + name + " ", from);
  if (b == std::string::npos || b >= to) return {};
  return text.substr(b, text.find('>', b) - b);
}

inline std::vector<UrdfJoint> read_urdf_joints(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  std::vector<UrdfJoint> joints;
  for (std::size_t pos = text.find("<joint "); pos != std::string::npos; pos = text.find("<joint ", pos + 1)) {
    const auto end = text.find("</joint>", pos);
    const std::string head = text.substr(pos, text.find('>', pos) - pos);
    UrdfJoint j;
    j.name = attribute(head, "name");
    j.type = attribute(head, "type");
    j.parent = attribute(tag(text, "parent", pos, end), "link");
    j.child = attribute(tag(text, "child", pos, end), "link");
    const std::string o = tag(text, "origin", pos, end);
    const Vec3 xyz = triple(attribute(o, "xyz"), Vec3::Zero());
    const Vec3 rpy = triple(attribute(o, "rpy"), Vec3::Zero());
    j.origin = Pose::Identity();
    j.origin.translation() = xyz;
    j.origin.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                         Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                            .toRotationMatrix();
    j.axis = triple(attribute(tag(text, "axis", pos, end), "xyz"), Vec3::UnitX());
    joints.push_back(j);
  }
  return joints;
}

// The chain from `root` to `tip`: moving joints become chain joints, fixed ones fold into the transforms.
template <int N>
kinematics::SerialChain<N> urdf_chain(const std::string& path, const std::string& root, const std::string& tip,
                                      const kinematics::JointLimits<N>& limits) {
  const auto joints = read_urdf_joints(path);
  std::map<std::string, const UrdfJoint*> by_child;
  for (const auto& j : joints) by_child[j.child] = &j;
  std::vector<const UrdfJoint*> path_joints;
  for (std::string link = tip; link != root;) {
    const auto it = by_child.find(link);
    if (it == by_child.end()) throw std::runtime_error("no joint leads to link " + link);
    path_joints.insert(path_joints.begin(), it->second);
    link = it->second->parent;
  }
  std::array<kinematics::ChainJoint, N> chain;
  Pose pending = Pose::Identity();
  int n = 0;
  for (const auto* j : path_joints) {
    if (j->type == "fixed") {
      pending = pending * j->origin;
      continue;
    }
    if (n == N) throw std::runtime_error("too many moving joints");
    chain[static_cast<std::size_t>(n)].origin = pending * j->origin;
    chain[static_cast<std::size_t>(n)].axis = j->axis;
    chain[static_cast<std::size_t>(n)].type =
        j->type == "prismatic" ? kinematics::JointType::kPrismatic : kinematics::JointType::kRevolute;
    pending = Pose::Identity();
    ++n;
  }
  if (n != N) throw std::runtime_error("wrong number of moving joints");
  return kinematics::SerialChain<N>(chain, pending, limits);
}

}  // namespace laserseq::test
