#pragma once
/// @file
/// The collision module (CMake target `laserseq::collision`, which links FCL): STL meshes, the collision
/// world of a cell (robot links, scanner head, workpiece, fixtures), beam line of sight, and the
/// `ValidityChecker`s for the configuration sampler.

#include "laserseq/collision/cell_world.hpp"
#include "laserseq/collision/checkers.hpp"
#include "laserseq/collision/mesh.hpp"
#include "laserseq/collision/robot.hpp"
#include "laserseq/collision/shapes.hpp"
#include "laserseq/collision/world.hpp"
