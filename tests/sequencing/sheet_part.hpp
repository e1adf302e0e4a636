#pragma once
// The sheet example workpiece and its example cell, built once per test binary (the tests that plan it).
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sequencing/options.hpp>

namespace laserseq::testing {

struct SheetPart {
  geometry::Workpiece w = geometry::make_sheet_workpiece();
  io::CellDescription cell;
  SheetPart() {
    w.name = "sheet";
    cell = io::example_cell(w);
  }
};

inline const SheetPart& sheet_part() {
  static const SheetPart s;
  return s;
}

// Small sizes that plan the sheet in a second or two (seed 3, `threads`), with steps 4b and 4c off: a test
// sets the rounds of the step it looks at.
inline sequencing::PlanOptions small_sheet_options(unsigned threads = 1) {
  sequencing::PlanOptions o;
  o.entry_choice.rounds = 0;
  o.refinement.rounds = 0;
  o.entry_candidates = 12;
  o.samples_per_point = 30;
  o.max_draws_per_point = 20'000;
  o.ladder.samples_per_layer = 30;
  o.ladder.layer_spacing = 0.02;
  o.contour_search.stall = 50;
  o.seed = 3;
  o.threads = threads;
  return o;
}

}  // namespace laserseq::testing
