#pragma once
/// @file
/// Umbrella header of the gtsp module: the E-GTSP instance model, GTSPLIB/TSPLIB files, the solver.

#include "laserseq/gtsp/concepts.hpp"
#include "laserseq/gtsp/instance.hpp"
#include "laserseq/gtsp/solver.hpp"
#include "laserseq/gtsp/tsplib.hpp"
