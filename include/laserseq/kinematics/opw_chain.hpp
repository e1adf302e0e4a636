#pragma once
/// @file
/// The serial chain equivalent to an OPW robot: the same forward kinematics as OpwModel, with the link frames
/// a collision model needs (SerialChain::link_frames). OpwModel holds this chain for its own link frames
/// (OpwModel::chain, OpwModel::link_frames); the construction lives there (OpwModel::equivalent_chain).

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
  return OpwModel::equivalent_chain(p, limits);
}

}  // namespace laserseq::kinematics
