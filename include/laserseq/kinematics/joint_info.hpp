#pragma once
/// @file
/// Names and kinds of a model's joints, for files, reports and messages (a plan file names its joints and
/// writes revolute ones in degrees, prismatic ones in the file's length unit).
///
/// A robot or scanner model may give its own with `std::vector<JointInfo> joint_info() const`; otherwise
/// a `SerialChain` has "a1" … "aN" of its joints' types, any other robot "a1" … "aN" revolute, and a
/// three-joint scanner "phi1", "phi2" (revolute) and "delta" (prismatic). A system of a robot and a scanner
/// (`robot()` and `scanner()`) has the robot's joints, then the scanner's.
///
/// Example:
/// @code
/// for (const auto& j : laserseq::kinematics::joint_info(system)) std::printf("%s ", j.name.c_str());
/// @endcode

#include <string>
#include <vector>

#include "laserseq/kinematics/serial_chain.hpp"

namespace laserseq::kinematics {

/// One joint: its name and how it moves (revolute: rad, prismatic: m).
struct JointInfo {
  std::string name;                       ///< e.g. "a1", "track", "phi1"
  JointType type = JointType::kRevolute;  ///< revolute or prismatic
  /// Same name and type.
  bool operator==(const JointInfo&) const = default;
};

/// "a1" … "a<n>", revolute.
[[nodiscard]] inline std::vector<JointInfo> numbered_joints(int n, const std::string& prefix = "a") {
  std::vector<JointInfo> j;
  for (int i = 1; i <= n; ++i) j.push_back({prefix + std::to_string(i), JointType::kRevolute});
  return j;
}

/// The joints of a model (see the file comment).
template <class M>
[[nodiscard]] std::vector<JointInfo> joint_info(const M& model) {
  if constexpr (requires { model.joint_info(); }) {
    return model.joint_info();
  } else if constexpr (requires {
                         model.robot();
                         model.scanner();
                       }) {
    std::vector<JointInfo> j = joint_info(model.robot());
    for (auto& s : joint_info(model.scanner())) j.push_back(std::move(s));
    return j;
  } else if constexpr (requires { model.revolute(0); }) {
    std::vector<JointInfo> j = numbered_joints(M::kDof);
    for (int i = 0; i < M::kDof; ++i)
      j[static_cast<std::size_t>(i)].type = model.revolute(i) ? JointType::kRevolute : JointType::kPrismatic;
    return j;
  } else if constexpr (requires { model.mount(); } && M::kDof == 3) {
    return {{"phi1", JointType::kRevolute}, {"phi2", JointType::kRevolute}, {"delta", JointType::kPrismatic}};
  } else {
    return numbered_joints(M::kDof);
  }
}

/// The reference cell's nine joints: a1 … a6, phi1, phi2 (revolute) and delta (prismatic).
[[nodiscard]] inline std::vector<JointInfo> reference_joints() {
  std::vector<JointInfo> j = numbered_joints(6);
  j.push_back({"phi1", JointType::kRevolute});
  j.push_back({"phi2", JointType::kRevolute});
  j.push_back({"delta", JointType::kPrismatic});
  return j;
}

}  // namespace laserseq::kinematics
