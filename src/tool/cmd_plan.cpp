// `laserseq plan`: contours and a cell in, a checked plan out (the tool's main job). With no arguments it
// plans the built-in reference workpiece (examples/plateaus38, made in memory by its generator).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <laserseq/geometry.hpp>
#include <laserseq/gtsp.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sequencing.hpp>
#include <memory>
#include <string>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

struct PlanArgs {
  std::string contours;
  std::string cell;
  std::string out = "plan.json";
  std::string svg = "plan.svg";
  std::string export_gtsp;
  std::string import_tour;
  std::string write_tour;
  std::string unit = "mm";
  sequencing::PlanOptions options;
  bool quiet = false;
  bool no_check = false;
};

// Progress on stderr: a line per step, redrawn in place on a terminal, one line per finished step otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  void operator()(const sequencing::PlanProgress& p) {
    if (quiet_) return;
    const auto step = static_cast<int>(p.step);
    if (step != step_) {
      finish();
      step_ = step;
      start_ = Clock::now();
    }
    last_ = p;
    detail_ = std::string(p.detail);
    const auto now = Clock::now();
    if (tty_ && now - drawn_ > std::chrono::milliseconds(100)) {
      drawn_ = now;
      draw('\r');
    }
  }
  void finish() {
    if (quiet_ || step_ < 0) return;
    draw(tty_ ? '\r' : '\0');
    std::fputc('\n', stderr);
    step_ = -1;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void draw(char lead) {
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    const double frac = last_.total ? static_cast<double>(last_.done) / static_cast<double>(last_.total) : 0.0;
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(std::lround(frac * kWidth));
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    if (lead) std::fputc(lead, stderr);
    const char* clear = tty_ ? "\033[K" : "";
    if (last_.step == sequencing::Step::kSolve) {
      std::fprintf(stderr, "[%d/5] %-15s [%s] %5.1f s  %s%s", step_ + 1, sequencing::to_string(last_.step),
                   bar.c_str(), t, detail_.c_str(), clear);
    } else {
      std::fprintf(stderr, "[%d/5] %-15s [%s] %zu/%zu  %5.2f s%s", step_ + 1, sequencing::to_string(last_.step),
                   bar.c_str(), last_.done, last_.total, t, clear);
    }
  }
  bool quiet_, tty_;
  int step_ = -1;
  sequencing::PlanProgress last_;
  std::string detail_;
  Clock::time_point start_ = Clock::now(), drawn_{};
};

void print_summary(const sequencing::PlanResult& r, double wall) {
  std::printf("\nsteps (wall time, s)\n");
  for (int s = 0; s < 5; ++s)
    std::printf("  %-16s %8.3f\n", sequencing::to_string(static_cast<sequencing::Step>(s)), r.times.seconds[static_cast<std::size_t>(s)]);
  std::printf("  %-16s %8.3f   (process wall time %.3f s)\n", "total", r.times.total(), wall);
  std::size_t configs = 0, pairs = 0, finite = 0, min_finite = static_cast<std::size_t>(-1), max_finite = 0;
  for (const auto& c : r.contours) {
    configs += c.configs_a + c.configs_b;
    pairs += c.pairs;
    finite += c.finite_pairs;
    if (!c.skipped) {
      min_finite = std::min(min_finite, c.finite_pairs);
      max_finite = std::max(max_finite, c.finite_pairs);
    }
  }
  std::printf("\ninstance\n");
  std::printf("  contours          %zu (%zu planned, %zu skipped)\n", r.contours.size(), r.plan.sequence.size(),
              r.plan.skipped.size());
  std::printf("  configurations    %zu  (%.1f %% of draws valid)\n", configs, 100.0 * r.sampling.valid_draw_fraction());
  std::printf("  reachable pairs   %zu of %zu (per contour %zu … %zu)\n", finite, pairs,
              min_finite == static_cast<std::size_t>(-1) ? 0 : min_finite, max_finite);
  std::printf("  E-GTSP            %zu nodes, %zu clusters, tour cost %.4f s, penalty %.1f\n", r.nodes, r.clusters,
              r.tour_cost, r.penalty);
  std::printf("  solver            %lld generations, best after %.3f s of %.3f s (%s)\n",
              static_cast<long long>(r.solver.iterations), r.solver.time_to_best, r.solver.time_total,
              gtsp::to_string(r.solver.stop_reason));
  const auto& m = r.plan.metrics;
  std::printf("\nplan metrics (reference paper, Table 2)\n");
  std::printf("  %-28s %10s %10s %8s\n", "", "total", "intertask", "share");
  std::printf("  %-28s %10.3f %10.3f %7.1f%%\n", "flange travel, m", m.flange_travel, m.intertask_flange_travel,
              m.flange_travel > 0 ? 100.0 * m.intertask_flange_travel / m.flange_travel : 0.0);
  std::printf("  %-28s %10.3f %10.3f %7.1f%%\n", "reconfiguration time, s", m.reconfiguration_time, m.intertask_time,
              100.0 * m.intertask_share);
  std::printf("  process time %.3f s, intertask time %.3f s, cycle time %.3f s\n", m.process_time, m.intertask_time,
              m.cycle_time);
}

int run_plan(PlanArgs& a) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (a.contours.empty() != a.cell.empty())
    throw Error("plan: give both --contours and --cell, or neither (the built-in reference workpiece)");
  io::CellDescription cell;
  std::vector<geometry::Contour> contours;
  std::string source;
  if (a.contours.empty()) {
    geometry::Workpiece w = geometry::make_plateaus_workpiece();
    w.name = "plateaus38";
    cell = io::example_cell(w);
    contours = w.contours;
    source = "the built-in reference workpiece plateaus38";
  } else {
    io::Warnings warnings;
    contours = io::read_contours(a.contours, &warnings);
    cell = io::read_cell(a.cell, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "laserseq: warning: %s\n", w.c_str());
    source = a.contours;
  }
  if (!a.quiet) std::fprintf(stderr, "planning %zu contours of %s\n", contours.size(), source.c_str());
  sequencing::CellPlanning planning(cell, contours, a.options);
  ProgressPrinter printer(a.quiet);
  auto progress = [&printer](const sequencing::PlanProgress& p) { printer(p); };
  const auto prepared = planning.prepare(progress);
  if (prepared.status != sequencing::PlanStatus::kOk) {
    printer.finish();
    std::fprintf(stderr, "laserseq: plan: %s: %s\n", sequencing::to_string(prepared.status), prepared.message.c_str());
    std::fprintf(stderr, "laserseq: plan: use --skip-unreachable to plan the other contours\n");
    return 2;
  }
  if (!a.export_gtsp.empty()) {
    const auto inst = prepared.instance();
    gtsp::GtsplibWriteOptions wo;
    wo.scale = gtsp::gtsplib_scale_to_fit(inst);
    wo.comment = "laserseq configuration E-GTSP of " + source + "; costs in s times " + std::to_string(wo.scale);
    gtsp::write_gtsplib(a.export_gtsp, inst, wo);
    if (!a.quiet) std::fprintf(stderr, "wrote %s (%d nodes, %d sets, scale %g)\n", a.export_gtsp.c_str(),
                               inst.node_count(), inst.cluster_count(), wo.scale);
  }
  sequencing::PlanResult r;
  if (!a.import_tour.empty()) {
    printer.finish();
    const std::vector<int> tour = gtsp::read_tour(a.import_tour);
    r = planning.decode(prepared, tour);
  } else {
    r = planning.solve(prepared, progress);
  }
  printer.finish();
  if (!a.write_tour.empty() && !r.tour.empty()) gtsp::write_tour(a.write_tour, r.tour, "laserseq", r.tour_cost);
  if (!r.ok()) {
    std::fprintf(stderr, "laserseq: plan: %s: %s\n", sequencing::to_string(r.status), r.message.c_str());
    return 2;
  }
  io::WriteOptions wo;
  wo.unit = a.unit == "m" ? io::LengthUnit::kMetre : io::LengthUnit::kMillimetre;
  if (!a.out.empty()) io::write_plan(a.out, r.plan, wo);
  if (!a.svg.empty()) {
    sequencing::PlanSvgOptions so;
    so.canvas.title = "laserseq plan of " + source + ": " + std::to_string(r.plan.sequence.size()) +
                      " contours, cycle " + std::to_string(r.plan.metrics.cycle_time).substr(0, 6) + " s";
    sequencing::write_plan_svg(a.svg, planning.system(), r.plan, planning.world_contours(), so);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  print_summary(r, wall);
  int rc = 0;
  if (!a.no_check) {
    const sequencing::CheckReport check = sequencing::check_plan(r.plan, contours, cell);
    std::printf("\ncheck: %s\n", check.summary().c_str());
    if (!check.ok()) rc = 1;
  }
  if (!r.plan.skipped.empty()) {
    std::printf("\nskipped contours:\n");
    for (const auto& s : r.plan.skipped) std::printf("  %s: %s\n", s.contour.c_str(), s.reason.c_str());
  }
  if (!a.out.empty()) std::printf("\nwrote %s", a.out.c_str());
  if (!a.svg.empty()) std::printf("%s%s", a.out.empty() ? "\nwrote " : " and ", a.svg.c_str());
  if (!a.out.empty() || !a.svg.empty()) std::printf("\n");
  return rc;
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  PlanArgs& a = *args;
  CLI::App* sub = app.add_subcommand(
      "plan", "Plan the processing order of a workpiece's contours (default: the built-in reference workpiece)");
  sub->add_option("--contours", a.contours, "Contour file (laserseq/contours); with --cell")->check(CLI::ExistingFile);
  sub->add_option("--cell", a.cell, "Cell file (laserseq/cell); with --contours")->check(CLI::ExistingFile);
  sub->add_option("--out", a.out, "Plan file to write (empty: none)")->capture_default_str();
  sub->add_option("--svg", a.svg, "SVG picture of the plan to write (empty: none)")->capture_default_str();
  sub->add_option("--unit", a.unit, "Length unit of the plan file")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  sub->add_option("--seed", a.options.seed, "Seed of every randomised step")->capture_default_str();
  sub->add_option("--threads", a.options.threads, "Worker threads (0: all cores)")->capture_default_str();
  sub->add_option("--time-limit", a.options.time_limit, "E-GTSP solver time limit, s")->capture_default_str();
  sub->add_option("--iterations", a.options.iteration_limit,
                  "E-GTSP solver generation limit (0: none); with --time-limit inf the plan is reproducible on any machine")
      ->capture_default_str();
  sub->add_option("--stall", a.options.stall_limit, "Stop the solver after this many generations without improvement (0: never)")
      ->capture_default_str();
  sub->add_option("--entry-candidates", a.options.entry_candidates, "Candidate entry points per closed contour")
      ->capture_default_str();
  sub->add_option("--standoff", a.options.standoff, "Projection of the entry candidates along the normal, m")
      ->capture_default_str();
  sub->add_option("--samples", a.options.samples_per_point, "Configurations per entry and exit point")->capture_default_str();
  sub->add_option("--resolution", a.options.ladder.resolution, "Trajectory and motion-check step along a contour, m")
      ->capture_default_str();
  sub->add_option("--layer-spacing", a.options.ladder.layer_spacing, "Distance between connectivity layers, m")
      ->capture_default_str();
  sub->add_option("--samples-per-layer", a.options.ladder.samples_per_layer, "Sampled configurations per layer")
      ->capture_default_str();
  sub->add_flag("--skip-unreachable", a.options.skip_unreachable,
                "Leave out contours that cannot be processed (listed in the plan) instead of failing");
  sub->add_option("--export-gtsp", a.export_gtsp, "Write the configuration E-GTSP as a GTSPLIB file (for GLKH)");
  sub->add_option("--import-tour", a.import_tour, "Decode this TOUR file (of the exported E-GTSP) instead of solving")
      ->check(CLI::ExistingFile);
  sub->add_option("--write-tour", a.write_tour, "Write the E-GTSP tour as a TOUR file");
  sub->add_flag("--no-check", a.no_check, "Do not re-check the plan");
  sub->add_flag("-q,--quiet", a.quiet, "No progress on stderr");
  return {sub, [args] { return run_plan(*args); }};
}

}  // namespace laserseq::tool
