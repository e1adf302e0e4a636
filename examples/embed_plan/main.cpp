// Embedding laserseq the way CAM software does: the contours and the cell are built in memory through the
// public API (no files), the plan is made, and read back from the returned object.
#include <cmath>
#include <cstdio>
#include <laserseq/geometry.hpp>
#include <laserseq/io/example_cell.hpp>
#include <laserseq/planning.hpp>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using laserseq::Vec3;
using laserseq::geometry::Closure;
using laserseq::geometry::Contour;

// A circle of radius r around c on a flat plate (normal +z), as CAM software would tessellate it.
Contour hole(const char* id, double cx, double cy, double r, const laserseq::geometry::ProcessData& process) {
  std::vector<Vec3> points;
  const int n = 48;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    points.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a), 0.0);
  }
  return Contour(id, points, {Vec3::UnitZ()}, Closure::kClosed, process);
}

}  // namespace

int main() {
  // The process: remote fusion cutting at 0.1 m/s within ±6° of the normal.
  laserseq::geometry::ProcessData process;
  process.speed = 0.1;
  process.incidence = laserseq::geometry::IncidenceLimits::symmetric(6.0 * std::numbers::pi / 180, 6.0 * std::numbers::pi / 180);

  // The contours, in the workpiece frame (m): four holes and a straight slit.
  std::vector<Contour> contours{hole("hole-a", 0.05, 0.05, 0.02, process), hole("hole-b", 0.25, 0.05, 0.03, process),
                                hole("hole-c", 0.25, 0.25, 0.02, process), hole("hole-d", 0.05, 0.25, 0.025, process),
                                Contour("slit", {Vec3(0.10, 0.15, 0.0), Vec3(0.20, 0.15, 0.0)}, {Vec3::UnitZ()},
                                        Closure::kOpen, process)};

  // The cell: the reference robot and head; the plate 1.4 m in front of the robot on a 0.3 m table.
  laserseq::io::CellDescription cell = laserseq::io::default_cell();
  cell.workpiece.pose.translation() = Vec3(1.4, -0.15, 0.3);

  // Plan with small sizes (this is an example that must run in seconds). Every budget that decides the
  // plan is counted in work, so the plan is the same on any machine; the deadline is a safety net.
  laserseq::sequencing::PlanOptions options;
  options.samples_per_point = 20;
  options.entry_candidates = 24;
  options.ladder.samples_per_layer = 10;
  options.seed = 7;
  const laserseq::planning::CellPlanning planning(cell, contours, options);
  laserseq::sequencing::PlanControl control;
  control.stop = laserseq::StopCondition().with_timeout(30.0);
  const laserseq::sequencing::PlanResult result = planning.plan(control);
  if (!result.ok()) {
    std::fprintf(stderr, "planning failed (%s): %s\n", laserseq::sequencing::to_string(result.status),
                 result.message.c_str());
    return 1;
  }

  // Read the plan back from the returned object.
  const laserseq::io::PlanDescription& plan = result.plan;
  std::printf("order:\n");
  for (std::size_t k = 0; k < plan.sequence.size(); ++k) {
    const auto& t = plan.sequence[k];
    std::printf("  %zu. %-7s %-7s from sigma %.3f, %zu trajectory samples, %.3f s\n", k + 1, t.contour.c_str(),
                t.direction == laserseq::geometry::Direction::kForward ? "forward" : "reverse", t.entry_sigma,
                t.trajectory.size(), t.trajectory.empty() ? 0.0 : t.trajectory.back().t);
    if (k < plan.intertask.size()) std::printf("     then move %.3f s to %s\n", plan.intertask[k].time, plan.intertask[k].to.c_str());
  }
  std::printf("process %.3f s + intertask %.3f s = cycle %.3f s; intertask share of reconfiguration time %.1f %%\n",
              plan.metrics.process_time, plan.metrics.intertask_time, plan.metrics.cycle_time,
              100.0 * plan.metrics.intertask_share);
  // And check it independently, as a cell controller would before running it.
  const auto check = laserseq::sequencing::check_plan(plan, contours, cell);
  std::printf("%s\n", check.ok() ? "plan ok" : check.summary().c_str());
  return check.ok() ? 0 : 1;
}
