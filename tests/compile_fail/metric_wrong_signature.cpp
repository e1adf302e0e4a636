// Must not compile: a metric whose call operator is not const (it could not be shared by the solver's
// threads), used as the planner's metric. The error must name the PlanMetric requirement in its first lines.
#include <Eigen/Core>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/sequencing/planner.hpp>

struct NotConst {
  double operator()(const Eigen::Matrix<double, 9, 1>& a, const Eigen::Matrix<double, 9, 1>& b) {
    return (b - a).norm();
  }
};

int main() {
  const auto sys = laserseq::io::make_system(laserseq::io::default_cell());
  laserseq::sequencing::Planner<laserseq::io::CellSystem, NotConst> planner(sys, {}, NotConst{});
  return planner.options().seed == 1 ? 0 : 1;
}
