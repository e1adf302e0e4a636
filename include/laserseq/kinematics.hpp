#pragma once
/// @file
/// Umbrella header of the kinematics module: robot models (OPW closed form, generic serial chain with
/// numeric IK), parameter sets, the two-mirror scanner head, the 9-DOF remote laser system and the
/// incidence angles.
///
/// Design, in brief:
/// - Extension points are the concepts `RobotModel` and `ScannerModel` (concepts.hpp); the system
///   `RemoteLaserSystem<Robot, Scanner>` takes them as template parameters, so there is no virtual call.
/// - Inverse kinematics appends into a caller-owned `SolutionSet<N, Capacity>` (solution_set.hpp), a
///   fixed-capacity inline vector: no allocation, and a full set says so (`overflowed()`).
/// - Models are immutable after construction (validated then, throwing laserseq::Error) and shared
///   between threads; what needs scratch (the numeric IK) takes a per-thread `Workspace`.
/// - SI units: rad, m, s. A 9-joint configuration is a1…a6 (rad), φ1, φ2 (mechanical, rad), δ (m).

#include "laserseq/kinematics/concepts.hpp"
#include "laserseq/kinematics/incidence.hpp"
#include "laserseq/kinematics/joint_info.hpp"
#include "laserseq/kinematics/joint_limits.hpp"
#include "laserseq/kinematics/linear_track.hpp"
#include "laserseq/kinematics/numeric_ik.hpp"
#include "laserseq/kinematics/opw.hpp"
#include "laserseq/kinematics/opw_chain.hpp"
#include "laserseq/kinematics/opw_fit.hpp"
#include "laserseq/kinematics/robots.hpp"
#include "laserseq/kinematics/scanner.hpp"
#include "laserseq/kinematics/serial_chain.hpp"
#include "laserseq/kinematics/solution_set.hpp"
#include "laserseq/kinematics/system.hpp"
