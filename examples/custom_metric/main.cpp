// An integrator's own reconfiguration metric: the per-joint time, but every second that the main axes
// a1…a3 move is charged extra (they carry the arm's mass: more energy, more wear), so that the planner
// prefers reconfigurations done with the wrist and the scanner. It is a plain struct satisfying
// laserseq::cost::CostMetric — no base class, no virtual call — and it goes wherever a built-in metric
// goes. The program checks its contract with laserseq::cost::check_metric_properties (what the GoogleTest
// suites of laserseq/testing/metric_conformance.hpp run), compares a few costs with the built-in metrics,
// then plans the sheet example with it through laserseq::planning::BasicCellPlanning — every check of the
// cell kept — and shows that the plan reports the metric as its objective while its times stay physical.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <laserseq/core/random.hpp>
#include <laserseq/cost.hpp>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sequencing/check.hpp>
#include <string_view>

namespace {

using Config = laserseq::io::CellSystem::Config;

/// max_j |Δq_j| / v_j + λ · Σ_{j ≤ 3} |Δq_j| / v_j: the synchronous time plus λ times the time each main
/// axis spends moving. Symmetric, zero for no move, and (a sum of norms) it keeps the triangle inequality.
/// Immutable: share it between threads.
class MainAxisSurcharge {
 public:
  static constexpr bool kSymmetric = true;  // the sequencing module may build a symmetric E-GTSP
  static constexpr bool kMonotone = true;   // grows with every |Δq_j|: the E-GTSP's penalty bound is O(n)

  MainAxisSurcharge(const laserseq::kinematics::JointLimits<9>& limits, double surcharge)
      : time_(limits), surcharge_(surcharge) {}

  /// Its name in the plan's objective.
  [[nodiscard]] std::string_view name() const noexcept { return "main-axis surcharge"; }

  /// The cost of moving from a to b, s.
  double operator()(const Config& a, const Config& b) const noexcept {
    double main = 0;
    for (int j = 0; j < 3; ++j) main += std::abs(b[j] - a[j]) / time_.max_velocity()[j];
    return time_(a, b) + surcharge_ * main;
  }

 private:
  laserseq::cost::PerJointTime<9> time_;
  double surcharge_;
};
static_assert(laserseq::cost::CostMetric<MainAxisSurcharge, Config>);

}  // namespace

int main() {
  const auto cell = laserseq::io::default_cell();
  const auto sys = laserseq::io::make_system(cell);
  const MainAxisSurcharge metric(sys.limits(), 0.5);

  // Configurations inside the cell's limits, for the contract checks and the table below.
  auto random_config = [&](laserseq::Rng& rng) {
    Config q;
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(sys.limits().lower[j], sys.limits().upper[j]);
    return q;
  };
  laserseq::cost::MetricCheckOptions opt;
  opt.samples = 2000;
  opt.require_symmetric = true;
  opt.check_triangle = true;
  const auto report = laserseq::cost::check_metric_properties<Config>(metric, random_config, opt);
  std::printf("contract checks: %s (%zu evaluations, %s)\n", report.ok() ? "passed" : report.message.c_str(),
              report.evaluations, report.symmetric ? "symmetric" : "asymmetric");

  // A few moves: the custom cost next to the built-in ones and the flange travel.
  const laserseq::cost::PerJointTime<9> per_joint(sys.limits());
  const auto weighted = laserseq::cost::WeightedDistance<9>::time_scaled(sys.limits());
  laserseq::Rng rng(42);
  std::printf("\n%-6s %12s %12s %12s %14s\n", "move", "custom (s)", "per-joint", "weighted L2", "flange (m)");
  for (int i = 0; i < 5; ++i) {
    const Config a = random_config(rng), b = random_config(rng);
    std::printf("%-6d %12.4f %12.4f %12.4f %14.3f\n", i, metric(a, b), per_joint(a, b), weighted(a, b),
                laserseq::cost::flange_travel(sys, a, b, 32));
  }
  // A wrist-only move costs the same as the per-joint time; an a1 move pays the surcharge.
  Config a = Config::Zero(), wrist = a, base = a;
  wrist[4] = 0.5;
  base[0] = 0.5;
  std::printf("\nwrist a5 by 0.5 rad: custom %.4f s, per-joint %.4f s\n", metric(a, wrist), per_joint(a, wrist));
  std::printf("base  a1 by 0.5 rad: custom %.4f s, per-joint %.4f s\n", metric(a, base), per_joint(a, base));
  if (!report.ok()) return 1;

  // The whole pipeline optimising it, with every check of the sheet's cell.
  laserseq::geometry::Workpiece sheet = laserseq::geometry::make_sheet_workpiece();
  const laserseq::io::CellDescription sheet_cell = laserseq::io::example_cell(sheet);
  laserseq::sequencing::PlanOptions options;
  options.samples_per_point = 30;
  options.entry_candidates = 24;
  options.ladder.samples_per_layer = 20;
  const laserseq::planning::BasicCellPlanning<MainAxisSurcharge> planning(
      sheet_cell, sheet.contours, options, MainAxisSurcharge(laserseq::io::make_system(sheet_cell).limits(), 0.5));
  const laserseq::sequencing::PlanResult r = planning.plan();
  if (!r.ok()) {
    std::printf("planning failed (%s): %s\n", laserseq::sequencing::to_string(r.status), r.message.c_str());
    return 1;
  }
  const auto& m = r.plan.metrics;
  const auto check = laserseq::sequencing::check_plan(r.plan, sheet.contours, sheet_cell);
  std::printf("\nplanned %zu contours of the sheet: objective (%s) %.4f; physical intertask time %.4f s, "
              "cycle %.3f s; check: %s\n",
              r.plan.sequence.size(), m.objective_metric.c_str(), m.objective, m.intertask_time, m.cycle_time,
              check.ok() ? "plan OK" : check.summary().c_str());
  return check.ok() ? 0 : 1;
}
