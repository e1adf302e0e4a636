#pragma once
/// @file
/// Umbrella header of the connectivity module: per contour, which exit configurations can be reached from
/// which entry configurations while the contour is processed (the reachability matrix R of docs/design.md,
/// step 3), and the joint-space trajectory of any reachable pair.
///
/// Design, in brief:
/// - `LadderBuilder<System, Filters, Policy>` builds a layered (ladder) graph along a contour: layers about
///   `LadderOptions::layer_spacing` apart, nodes from the configuration sampler and from continuation of the
///   neighbouring layer, edges checked at every check point between layers (`resolution`); reachability of
///   all entries is propagated at once as bit sets, from both ends to the middle layer.
/// - The system, the filters (collision, user rules) and the sampling policy are template parameters
///   (concepts in connectivity/concepts.hpp): the edge check makes no virtual call and allocates nothing.
/// - Memory: only the nodes of each layer with their bit sets and two parent hints are kept, never the
///   edges; a trajectory is extracted by walking back through the layers.
/// - `build_all` runs many contours on std::threads; results depend on the seeds only, not on the threads.

#include "laserseq/connectivity/build_all.hpp"
#include "laserseq/connectivity/concepts.hpp"
#include "laserseq/connectivity/ladder.hpp"
#include "laserseq/connectivity/reachability.hpp"
