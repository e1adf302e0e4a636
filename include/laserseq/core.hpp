#pragma once
/// @file
/// Umbrella header of the core module: units and basic types, errors, the random-number policy.

#include "laserseq/core/error.hpp"
#include "laserseq/core/random.hpp"
#include "laserseq/core/types.hpp"
