// The C API against the C++ call it wraps: plateaus38 with `laserseq plan`'s default options (seed 1) planned
// through liblaserseq_c.so (ls_planner_create_builtin + ls_planner_plan) and through planning::CellPlanning
// (constructor + plan), alternately, a few repetitions; one row per run (building the planner, planning, the
// cycle time), then the medians and the C API's overhead. Both must give the same plan. Run in Release:
//   bench_c_api [--reps N] [--threads N] [--samples K]
#include <laserseq/c_api.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Run {
  double build = 0;  // s, making the planner (the cell's system and collision world)
  double plan = 0;   // s, the pipeline
  double cycle_time = 0;
};

struct Args {
  int reps = 3;
  long threads = 2;
  long samples = 100;
};

[[noreturn]] void die(const char* what, ls_error* error) {
  std::fprintf(stderr, "bench_c_api: %s: %s\n", what, ls_error_message(error));
  std::exit(1);
}

Run run_c_api(const Args& a) {
  ls_error* error = nullptr;
  ls_options* options = nullptr;
  if (ls_options_create(&options, &error) != LS_OK || ls_options_set_seed(options, 1, &error) != LS_OK ||
      ls_options_set_threads(options, a.threads, &error) != LS_OK ||
      ls_options_set_samples_per_point(options, a.samples, &error) != LS_OK)
    die("options", error);
  Run r;
  auto t0 = Clock::now();
  ls_planner* planner = nullptr;
  if (ls_planner_create_builtin("plateaus38", options, &planner, &error) != LS_OK) die("planner", error);
  r.build = seconds_since(t0);
  t0 = Clock::now();
  ls_plan* plan = nullptr;
  if (ls_planner_plan(planner, &plan, &error) != LS_OK) die("plan", error);
  r.plan = seconds_since(t0);
  ls_metrics m;
  if (ls_plan_metrics(plan, &m, &error) != LS_OK) die("metrics", error);
  r.cycle_time = m.cycle_time;
  ls_plan_free(plan);
  ls_planner_free(planner);
  ls_options_free(options);
  return r;
}

Run run_cpp(const Args& a) {
  laserseq::sequencing::PlanOptions options;
  options.seed = 1;
  options.threads = static_cast<unsigned>(a.threads);
  options.samples_per_point = static_cast<std::size_t>(a.samples);
  Run r;
  auto t0 = Clock::now();
  // As `laserseq plan` (and ls_planner_create_builtin) make the reference workpiece and its cell.
  laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  w.name = "plateaus38";
  const laserseq::planning::CellPlanning planning(laserseq::io::example_cell(w), w.contours, options);
  r.build = seconds_since(t0);
  t0 = Clock::now();
  const laserseq::sequencing::PlanResult result = planning.plan();
  r.plan = seconds_since(t0);
  if (!result.ok()) {
    std::fprintf(stderr, "bench_c_api: CellPlanning: %s\n", result.message.c_str());
    std::exit(1);
  }
  r.cycle_time = result.plan.metrics.cycle_time;
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--reps") == 0 && has_value) {
      a.reps = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--threads") == 0 && has_value) {
      a.threads = std::atol(argv[++i]);
    } else if (std::strcmp(argv[i], "--samples") == 0 && has_value) {
      a.samples = std::atol(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_c_api [--reps N] [--threads N] [--samples K]\n");
      return 2;
    }
  }
  if (a.reps < 1 || a.threads < 0 || a.samples < 1) {
    std::fprintf(stderr, "bench_c_api: --reps and --samples must be at least 1, --threads at least 0\n");
    return 2;
  }
  std::printf("plateaus38, seed 1, %ld samples per point, %ld threads, %d repetitions (liblaserseq_c %s)\n", a.samples,
              a.threads, a.reps, ls_version_string());
  std::printf("%4s  %-9s %10s %10s %12s\n", "rep", "interface", "build s", "plan s", "cycle time s");
  std::vector<double> c_build, c_plan, cpp_build, cpp_plan;
  bool same = true;
  double reference_cycle = 0;
  for (int rep = 0; rep < a.reps; ++rep) {
    // Alternate which goes first, so that neither always runs on a warmer machine.
    for (int k = 0; k < 2; ++k) {
      const bool c_first = rep % 2 == 0;
      const bool c = (k == 0) == c_first;
      const Run r = c ? run_c_api(a) : run_cpp(a);
      std::printf("%4d  %-9s %10.3f %10.3f %12.6f\n", rep + 1, c ? "C API" : "C++", r.build, r.plan, r.cycle_time);
      (c ? c_build : cpp_build).push_back(r.build);
      (c ? c_plan : cpp_plan).push_back(r.plan);
      if (rep == 0 && k == 0) reference_cycle = r.cycle_time;
      if (r.cycle_time != reference_cycle) same = false;
    }
  }
  const double cb = median(c_build), cp = median(c_plan), xb = median(cpp_build), xp = median(cpp_plan);
  std::printf("\nmedian     %10s %10s\n", "build s", "plan s");
  std::printf("C API      %10.3f %10.3f\n", cb, cp);
  std::printf("C++        %10.3f %10.3f\n", xb, xp);
  std::printf("C API - C++ %9.3f %10.3f   (plan %+.1f %%)\n", cb - xb, cp - xp, xp > 0 ? 100.0 * (cp - xp) / xp : 0.0);
  std::printf("same plan (cycle time) in every run: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}
