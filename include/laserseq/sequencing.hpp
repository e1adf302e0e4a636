#pragma once
/// @file
/// Umbrella header of the sequencing module: the planning pipeline (entry points, configurations,
/// connectivity, the configuration E-GTSP, decoding and metrics), planning a cell description, the plan's
/// picture, and the independent plan checker.

#include "laserseq/sequencing/cell_planning.hpp"
#include "laserseq/sequencing/check.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/plan_svg.hpp"
#include "laserseq/sequencing/planner.hpp"
#include "laserseq/sequencing/transform.hpp"
