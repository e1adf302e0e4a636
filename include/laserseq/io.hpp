#pragma once
/// @file
/// Umbrella header of the io module: contour, cell and plan files (JSON), SVG pictures, and the bridge from a
/// cell description to the kinematic models. The JSON library
/// is an implementation detail of the compiled part; these headers do not include it.

#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/cell_system.hpp"
#include "laserseq/io/common.hpp"
#include "laserseq/io/contours_file.hpp"
#include "laserseq/io/example_cell.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/io/program.hpp"
#include "laserseq/io/svg.hpp"
#include "laserseq/io/urdf.hpp"
