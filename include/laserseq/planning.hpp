#pragma once
/// @file
/// Umbrella header of the planning module (target laserseq::planning, which links laserseq::collision):
/// planning a cell with every check a real cell needs. This umbrella is light on purpose — `CellPlanning`,
/// the default pipeline compiled into the library, and its options — so that a unit that plans a cell
/// compiles in seconds. The templates, for another metric, sampler or system, have headers of their own:
/// - laserseq/planning/basic_cell_planning.hpp: `BasicCellPlanning<Metric, Sampler>` for a cell description;
/// - laserseq/planning/checked_planning.hpp: `CheckedPlanning<System, Metric, Sampler>` for any system whose
///   robot gives its link frames (a collision world of its own).

#include "laserseq/planning/cell_planning.hpp"
#include "laserseq/planning/checks.hpp"
#include "laserseq/sequencing/check.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/result.hpp"
