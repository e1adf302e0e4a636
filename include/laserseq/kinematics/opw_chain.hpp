#pragma once
/// @file
/// The serial chain equivalent to an OPW robot: the same forward kinematics as OpwModel, with the link frames
/// a collision model needs (SerialChain::link_frames).

#include <Eigen/Geometry>
#include <array>

#include "laserseq/core/types.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/opw.hpp"
#include "laserseq/kinematics/serial_chain.hpp"

namespace laserseq::kinematics {

/// The serial chain equivalent to an OPW robot: `chain.forward(q) == OpwModel(p, l).forward(q)` for every q.
/// Joint 1 sits at height c1 on the base z axis, joint 2 at (a1, b, 0) from it; every link frame is parallel
/// to the base frame at q = 0, so that for the KR 120 R2500 pro the link frames are its URDF's (those of
/// kr120r2500pro_chain()). Throws laserseq::Error for invalid parameters or limits.
inline SerialChain<6> opw_chain(const OpwParameters& p, const JointLimits<6>& limits) {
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
  std::array<ChainJoint, 6> joints;
  Eigen::Matrix3d r0 = Eigen::Matrix3d::Identity();  // R0_{i−1}
  for (std::size_t i = 0; i < 6; ++i) {
    joints[i].origin = Pose::Identity();
    joints[i].origin.translation() = r0 * origins[i];
    joints[i].axis = r0 * (p.signs[i] * axes[i]);
    joints[i].type = JointType::kRevolute;
    r0 = r0 * Eigen::AngleAxisd(-p.offsets[i], axes[i]).toRotationMatrix();
  }
  Pose tip = Pose::Identity();
  tip.linear() = r0;
  tip.translation() = r0 * Vec3(0, 0, p.c4);
  return SerialChain<6>(joints, tip, limits);
}

}  // namespace laserseq::kinematics
