#pragma once
// The sheet example workpiece and its example cell, built once per test binary (the tests that plan it).
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>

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

}  // namespace laserseq::testing
