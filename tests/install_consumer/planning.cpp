// A consumer of the installed planning module: BasicCellPlanning<> (the default metric and sampler, compiled
// once into laserseq::planning and declared extern in its header) plans the sheet example at small sizes,
// with step 4b, and the independent checker passes the plan.
#include <cstdio>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing/check.hpp>

int main() {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
  w.name = "sheet";
  const laserseq::io::CellDescription cell = laserseq::io::example_cell(w);
  laserseq::sequencing::PlanOptions o;
  o.entry_candidates = 12;
  o.samples_per_point = 20;
  o.max_draws_per_point = 20'000;
  o.ladder.samples_per_layer = 20;
  o.ladder.layer_spacing = 0.02;
  o.entry_choice.rounds = 1;
  o.refinement.rounds = 1;
  o.threads = 2;
  const laserseq::planning::BasicCellPlanning<> planning(cell, w.contours, o);
  const laserseq::sequencing::PlanResult r = planning.plan();
  const bool ok = r.ok() && laserseq::sequencing::check_plan(r.plan, w.contours, cell).ok();
  std::printf("consumer_planning: %s, %zu tasks, intertask %.4f s\n", ok ? "plan OK" : r.message.c_str(),
              r.plan.sequence.size(), r.plan.metrics.intertask_time);
  return ok ? 0 : 1;
}
