// Extension point: a user-defined E-GTSP cost (the `CostFunction` concept), solved without building a
// matrix. A gantry visits one of several candidate spots per hole; its move time between two spots is
// the slower of its two axes (Chebyshev time), the way a robot's reconfiguration time is the slowest
// joint's. Prints the order and the cycle time.

#include <cmath>
#include <cstdio>
#include <laserseq/gtsp.hpp>
#include <vector>

namespace {

struct Spot {
  double x, y;  // metres
};

/// Move time between spots i and j for axes of speeds vx, vy (m/s): a cheap, pure, const functor.
struct AxisTime {
  const std::vector<Spot>* spots;
  double vx, vy;
  double operator()(int i, int j) const {
    const Spot& a = (*spots)[static_cast<std::size_t>(i)];
    const Spot& b = (*spots)[static_cast<std::size_t>(j)];
    return std::max(std::abs(a.x - b.x) / vx, std::abs(a.y - b.y) / vy);
  }
};
static_assert(laserseq::gtsp::CostFunction<AxisTime>, "AxisTime must satisfy CostFunction");

}  // namespace

int main() {
  // 12 holes on a 4 × 3 grid; each can be reached from 3 spots around it.
  std::vector<Spot> spots;
  std::vector<std::vector<int>> clusters;
  for (int hx = 0; hx < 4; ++hx)
    for (int hy = 0; hy < 3; ++hy) {
      std::vector<int> members;
      for (int k = 0; k < 3; ++k) {
        const double angle = 2.0 * M_PI * k / 3.0 + 0.3 * hx;
        members.push_back(static_cast<int>(spots.size()));
        spots.push_back({0.4 * hx + 0.05 * std::cos(angle), 0.3 * hy + 0.05 * std::sin(angle)});
      }
      clusters.push_back(members);
    }
  const laserseq::gtsp::Instance<AxisTime> inst(laserseq::gtsp::Clustering(static_cast<int>(spots.size()), clusters),
                                                AxisTime{&spots, 1.0, 0.5}, laserseq::gtsp::Symmetry::Symmetric,
                                                "gantry");

  laserseq::gtsp::SolverOptions opt;
  opt.time_limit = 1.0;
  opt.stall_limit = 50;  // stop after 50 generations without improvement
  opt.seed = 7;
  const auto sol = laserseq::gtsp::solve(inst, opt);

  std::printf("cycle time %.3f s over %zu holes:", sol.cost, sol.tour.size());
  for (const int v : sol.tour) std::printf(" %d", inst.clustering().cluster_of(v) + 1);
  std::printf("\n(%lld generations, %s)\n", static_cast<long long>(sol.stats.iterations),
              laserseq::gtsp::to_string(sol.stats.stop_reason));
  return laserseq::gtsp::tour_error(inst, sol.tour).empty() ? 0 : 1;
}
