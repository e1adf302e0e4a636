#pragma once
/// @file
/// Options of the ladder builder (connectivity/ladder.hpp), apart from the builder so that pipelines and
/// their option structs can name them without the builder's templates.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string_view>

#include "laserseq/core/error.hpp"

namespace laserseq::connectivity {

/// Options of the ladder builder. A plain value type; `LadderBuilder` validates it.
struct LadderOptions {
  /// m along the contour between layers (evenly spaced, at least two intervals; the last layer is the exit
  /// point). Long intervals let the robot make large moves in one straight joint-space edge, which is what
  /// connects most pairs; 4 cm is 0.4 s at 0.1 m/s.
  double layer_spacing = 0.04;
  double resolution = 0.001;                  ///< m, motion check step between layers
  std::size_t samples_per_layer = 50;         ///< valid configurations drawn from the sampler per layer
  std::uint64_t max_draws_per_layer = 20000;  ///< sampler draw budget per layer
  std::size_t max_nodes_per_layer = 200;      ///< cap on sampled + continued nodes per layer (entries, exits aside)
  double speed_tolerance = 1e-9;              ///< relative slack on joint speed limits
  /// Hub rotations per layer: configurations with the beam at the centre of the incidence limits and the
  /// scanner at the centre of its ranges, for this many evenly spread values of Z_R (every IK solution of
  /// each). They connect configurations that random samples rarely do; 0 disables them.
  std::size_t hub_rotations = 12;
  bool hold = true;       ///< continuation with the robot joints held (the scanner alone follows the spot)
  bool translate = true;  ///< continuation with the robot translated along with the spot
  bool bridges = true;    ///< straight edges between the two sides' last layers, across the meeting layer
  /// Candidates of a layer whose robot joints fall in one cell of this fraction of a layer step (the
  /// distance each joint may move between layers) are merged into the first of them; 0 merges none.
  double merge_fraction = 0.25;
  /// m: an entry or exit configuration whose focus is further than this from its point is invalid input.
  double focus_tolerance = 1e-5;

  /// Throws laserseq::Error naming `where`, the option and its value for a spacing or resolution that is
  /// not positive and finite, a resolution above the layer spacing, a node cap outside [1, 65535], more
  /// than 4096 hub rotations, a speed tolerance outside [0, 1), a merge fraction outside [0, 1] or a focus
  /// tolerance that is not positive and finite.
  void validate(std::string_view where) const {
    auto fail = [&](std::string_view what, double value) {
      std::ostringstream s;
      s << where << ": LadderOptions." << what << " (value " << value << ")";
      throw Error(s.str());
    };
    if (!(layer_spacing > 0) || !std::isfinite(layer_spacing))
      fail("layer_spacing must be positive and finite", layer_spacing);
    if (!(resolution > 0) || !std::isfinite(resolution)) fail("resolution must be positive and finite", resolution);
    if (resolution > layer_spacing) fail("resolution must not exceed layer_spacing", resolution);
    if (max_nodes_per_layer == 0 || max_nodes_per_layer > 65535)
      fail("max_nodes_per_layer must lie in [1, 65535]", static_cast<double>(max_nodes_per_layer));
    if (hub_rotations > 4096) fail("hub_rotations must be at most 4096", static_cast<double>(hub_rotations));
    if (!(speed_tolerance >= 0 && speed_tolerance < 1)) fail("speed_tolerance must lie in [0, 1)", speed_tolerance);
    if (!(merge_fraction >= 0 && merge_fraction <= 1)) fail("merge_fraction must lie in [0, 1]", merge_fraction);
    if (!(focus_tolerance > 0) || !std::isfinite(focus_tolerance))
      fail("focus_tolerance must be positive and finite", focus_tolerance);
  }
};

}  // namespace laserseq::connectivity
