#pragma once
/// @file
/// Umbrella header of the geometry module: contours with kerf frames, process data, workpieces and their
/// generators.

#include "laserseq/geometry/contour.hpp"
#include "laserseq/geometry/process.hpp"
#include "laserseq/geometry/workpiece.hpp"
