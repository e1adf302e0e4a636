// bend_plan IN OUT: writes plan IN to OUT with the middle sample of its first intertask move that has one
// (three samples or more) bent down through the cell (a2 by +50°, a3 by +40°) — a move through an obstacle
// for `laserseq check --collision`.
#include <cstdio>
#include <exception>
#include <laserseq/io/plan_file.hpp>
#include <numbers>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bend_plan IN OUT\n");
    return 2;
  }
  try {
    laserseq::io::PlanDescription plan = laserseq::io::read_plan(argv[1]);
    auto move = plan.intertask.begin();
    while (move != plan.intertask.end() && move->trajectory.size() < 3) ++move;
    if (move == plan.intertask.end()) {
      std::fprintf(stderr, "bend_plan: %s has no sampled intertask move\n", argv[1]);
      return 1;
    }
    auto& path = move->trajectory;
    auto& q = path[path.size() / 2].q;
    constexpr double kDeg = std::numbers::pi / 180;
    q[1] += 50 * kDeg;
    q[2] += 40 * kDeg;
    laserseq::io::write_plan(argv[2], plan);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bend_plan: %s\n", e.what());
    return 1;
  }
  return 0;
}
