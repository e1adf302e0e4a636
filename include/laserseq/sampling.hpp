#pragma once
/// @file
/// The sampling module: redundancy samples q_PS = [β, α, Z_R, φ1, φ2, δ] within incidence limits, sampler
/// policies (uniform, scrambled Halton, stratified), configuration filters and the configuration sampler.

#include "laserseq/sampling/concepts.hpp"
#include "laserseq/sampling/configuration_sampler.hpp"
#include "laserseq/sampling/filters.hpp"
#include "laserseq/sampling/redundancy.hpp"
#include "laserseq/sampling/samplers.hpp"
