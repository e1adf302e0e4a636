#pragma once
/// @file
/// Umbrella header of the sequencing module: the planning pipeline over any system, metric, sampling policy
/// and filters (`Planner`), each of its steps as a function of its own header, the configuration E-GTSP,
/// the plan's picture, and the independent plan checker. No collision (FCL) here: planning a cell with its
/// collision checks is the planning module (laserseq/planning.hpp).

#include "laserseq/sequencing/baseline.hpp"
#include "laserseq/sequencing/bound.hpp"
#include "laserseq/sequencing/check.hpp"
#include "laserseq/sequencing/check_system.hpp"
#include "laserseq/sequencing/concepts.hpp"
#include "laserseq/sequencing/configurations.hpp"
#include "laserseq/sequencing/contour_connectivity.hpp"
#include "laserseq/sequencing/decode.hpp"
#include "laserseq/sequencing/egtsp.hpp"
#include "laserseq/sequencing/entry_choice.hpp"
#include "laserseq/sequencing/entry_points.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/plan_svg.hpp"
#include "laserseq/sequencing/planner.hpp"
#include "laserseq/sequencing/program.hpp"
#include "laserseq/sequencing/program_check.hpp"
#include "laserseq/sequencing/refinement.hpp"
#include "laserseq/sequencing/result.hpp"
#include "laserseq/sequencing/transform.hpp"
#include "laserseq/sequencing/verify.hpp"
