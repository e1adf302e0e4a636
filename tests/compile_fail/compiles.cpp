// Must compile (the control case of the compile-failure tests: the same includes and flags work).
#include <laserseq/cost/metrics.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/sequencing/planner.hpp>

int main() {
  const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
  laserseq::sequencing::Planner<laserseq::io::CellSystem, laserseq::cost::PerJointTime<9>> planner(
      sys, {}, laserseq::cost::PerJointTime<9>(sys.limits()));
  return planner.options().seed == 1 ? 0 : 1;
}
