// Must not compile: a sampling policy that cannot be seeded (no constructor from a 64-bit seed), used as the
// planner's sampler. The error must name the PlanSampler requirement in its first lines.
#include <laserseq/cost/metrics.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/sequencing/planner.hpp>

struct Unseeded {
  Unseeded() = default;
  laserseq::sampling::RedundancySample next(const laserseq::sampling::RedundancyLimits& l) noexcept {
    return l.map_unit({0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  }
};

int main() {
  const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
  laserseq::sequencing::Planner<laserseq::io::CellSystem, laserseq::cost::PerJointTime<9>, Unseeded> planner(
      sys, {}, laserseq::cost::PerJointTime<9>(sys.limits()));
  return planner.options().seed == 1 ? 0 : 1;
}
