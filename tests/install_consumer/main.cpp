// A consumer of the installed package: solves a tiny E-GTSP through the public headers.
#include <cstdio>
#include <laserseq/gtsp.hpp>

int main() {
  using namespace laserseq::gtsp;
  // Four clusters of two nodes on a line; the cheap nodes are the even ones.
  const int n = 8;
  DenseCost cost(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cost.at(i, j) = (i == j) ? 0.0 : 1.0 + (i % 2) + (j % 2);
  DenseInstance inst(Clustering(n, {{0, 1}, {2, 3}, {4, 5}, {6, 7}}), cost, Symmetry::Symmetric, "consumer");
  SolverOptions opt;
  opt.iteration_limit = 20;
  const Solution s = solve(inst, opt);
  std::printf("consumer: cost %.1f\n", s.cost);
  return (s.cost == 4.0 && tour_error(inst, s.tour).empty()) ? 0 : 1;
}
