// End-to-end benchmark of `laserseq plan`: the reference workpiece plateaus38 at the paper's sizes (100 entry
// candidates, 100 configurations per point, 1 mm resolution) through the compiled CellPlanning with its
// default options, and a dense variant of 380 contours on the same footprint. Prints the wall time per step,
// peak memory, the E-GTSP size and the Table 2 metrics next to the paper's; with several seeds, one row per
// seed (steps, end to end, intertask time). Run in Release:
//   bench_plan [--threads 2] [--seeds 1,2,3] [--stall N] [--entry-stall N] [--population N] [--time-limit S] [--dense] [--dense-samples K] [--baselines] [--accelerations]
//              [--sequencer contours|memetic] [--sequencers] [--refine N] [--refinements 0,1,2 [--samples 100,200]]
//              [--entry-rounds N] [--entry-alternatives A] [--entry-greedy] [--entry-shared-ladders] [--refine-window W] [--refine-margin M] [--bound-neighbours N] [--runs N] [--pool]
// With --baselines: the table of baseline_table (below) on plateaus38, sheet and walls instead. With
// --accelerations: every cell with the default acceleration limits (io::with_default_accelerations). With
// --sequencers: the table of sequencer_table (below), step 4's two searches side by side. With --refinements:
// the table of refinement_table (step 4c's rounds against more samples, per seed). --entry-rounds and
// --entry-alternatives, --entry-greedy and --entry-shared-ladders (EntryChoiceOptions::share_pieces on) set step 4b (PlanOptions::entry_choice) in every run.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <limits>
#include <string>
#include <vector>

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kB
}

struct Args {
  unsigned threads = 2;
  double time_limit = std::numeric_limits<double>::infinity();
  std::int64_t stall = -1, entry_stall = -1;  // -1: the default options'
  int population = -1;                        // -1: the default options'
  bool dense = false;
  bool reference = true;
  bool baselines = false;
  bool accelerations = false;  // the cells with io::with_default_accelerations
  bool sequencers = false;     // the table of sequencer_table
  laserseq::sequencing::Sequencer sequencer = laserseq::sequencing::Sequencer::kContourSearch;
  std::vector<std::uint64_t> seeds{1};
  std::size_t dense_samples = 100;
  long long refine = -1;             // refinement rounds; -1: the default options'
  long long entry_rounds = -1;       // step 4b's rounds; -1: the default options'
  long long entry_alternatives = -1; // step 4b's alternatives; -1: the default options'
  bool entry_greedy = false;         // EntryChoiceOptions::joint off
  bool entry_shared = false;         // EntryChoiceOptions::share_pieces on
  long long refine_window = -1;      // step 4c's window; -1: the default options'
  long long bound_neighbours = -1;   // BoundOptions::neighbours; -1: the default options'
  long long runs = -1;               // PlanOptions::runs; -1: the default options'
  bool pool = false;                 // PlanOptions::pool_runs
  double refine_margin = -1;         // step 4c's margin; < 0: the default options'
  std::vector<std::size_t> refinements;  // --refinements: the table of refinement_table over these rounds
  std::vector<std::size_t> samples{100};  // --samples: configurations per point of refinement_table's rows
};

// The comma-separated numbers of `list` ("1,2,3").
template <class T>
std::vector<T> numbers(const std::string& list) {
  std::vector<T> out;
  for (std::size_t p = 0; p <= list.size();) {
    const std::size_t q = std::min(list.find(',', p), list.size());
    if (q > p) out.push_back(static_cast<T>(std::strtoull(list.substr(p, q - p).c_str(), nullptr, 10)));
    p = q + 1;
  }
  return out;
}

// The example cell of `w`, with the default acceleration limits under --accelerations.
laserseq::io::CellDescription cell_of(const laserseq::geometry::Workpiece& w, const Args& a) {
  const laserseq::io::CellDescription c = laserseq::io::example_cell(w);
  return a.accelerations ? laserseq::io::with_default_accelerations(c) : c;
}

laserseq::sequencing::PlanOptions options_of(const Args& a, std::uint64_t seed, std::size_t samples) {
  laserseq::sequencing::PlanOptions o;  // the paper's sizes are the defaults
  o.threads = a.threads;
  o.time_limit = a.time_limit;
  o.seed = seed;
  o.skip_unreachable = true;
  o.sequencer = a.sequencer;
  o.samples_per_point = samples;
  if (a.stall >= 0) o.stall_limit = a.stall;
  if (a.entry_stall >= 0) o.entry_stall = a.entry_stall;
  if (a.population >= 0) o.population_size = a.population;
  if (a.refine >= 0) o.refinement.rounds = static_cast<std::size_t>(a.refine);
  if (a.entry_rounds >= 0) o.entry_choice.rounds = static_cast<std::size_t>(a.entry_rounds);
  if (a.entry_alternatives >= 0) o.entry_choice.alternatives = static_cast<std::size_t>(a.entry_alternatives);
  if (a.entry_greedy) o.entry_choice.joint = false;
  if (a.entry_shared) o.entry_choice.share_pieces = true;
  if (a.refine_window >= 0) o.refinement.window = static_cast<std::size_t>(a.refine_window);
  if (a.refine_margin >= 0) o.refinement.margin = a.refine_margin;
  if (a.bound_neighbours >= 0) o.bound.neighbours = static_cast<std::size_t>(a.bound_neighbours);
  if (a.runs >= 0) o.runs = static_cast<std::size_t>(a.runs);
  if (a.pool) o.pool_runs = true;
  return o;
}

// PlanOptions::runs: every run's objective (the pool marked), and which one was kept; nothing for one run.
void print_runs(const laserseq::sequencing::PlanResult& r, const char* lead) {
  if (r.runs.size() < 2) return;
  std::printf("%s", lead);
  for (const auto& run : r.runs) {
    std::printf(" %s%.4f", run.pooled ? "pool " : "", run.cost);
    if (run.tasks != r.plan.sequence.size()) std::printf(" (%zu contours)", run.tasks);
  }
  const std::string kept = r.runs[r.chosen_run].pooled ? "the pool" : "run " + std::to_string(r.chosen_run + 1);
  std::printf(" (%s kept", kept.c_str());
  if (r.runs.back().pooled && r.pool.points > 0)
    std::printf("; the pool put %zu other entry points beside the kept run's, %zu contours planned there",
                r.pool.points, r.pool.moved);
  std::printf(")\n");
}

// The dense variant: 380 contours on plateaus38's footprint.
laserseq::geometry::Workpiece dense_workpiece() {
  laserseq::geometry::PlateausOptions d;
  d.closed_count = 240;
  d.open_count = 140;
  d.min_size = 0.01;
  d.max_size = 0.045;
  return laserseq::geometry::make_plateaus_workpiece(d);
}

// One row per seed: the steps, end to end, and the plan's figures.
void seed_table(laserseq::geometry::Workpiece w, const Args& a) {
  w.name = "plateaus38";
  const laserseq::io::CellDescription cell = cell_of(w, a);
  std::printf("\n== plateaus38, default options, %u threads: one run per seed ==\n", a.threads);
  std::printf("%5s %8s %8s %8s %8s %8s %9s %12s %10s %8s %7s %6s %6s\n", "seed", "entry", "configs", "conn", "solve",
              "decode", "end2end", "intertask s", "objective", "bound", "gap", "gens", "check");
  double sum_wall = 0, sum_inter = 0;
  for (const std::uint64_t seed : a.seeds) {
    const auto t0 = std::chrono::steady_clock::now();
    const laserseq::planning::CellPlanning planning(cell, w.contours, options_of(a, seed, 100));
    const laserseq::sequencing::PlanResult r = planning.plan();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool ok = r.ok() && laserseq::sequencing::check_plan(r.plan, w.contours, cell).ok();
    std::printf("%5llu %8.3f %8.3f %8.3f %8.3f %8.3f %9.3f %12.4f %10.4f %8.4f %6.1f%% %6lld %6s\n",
                static_cast<unsigned long long>(seed), r.times.seconds[0], r.times.seconds[1], r.times.seconds[2],
                r.times.seconds[3], r.times.seconds[4], wall, r.plan.metrics.intertask_time, r.tour_cost,
                r.bound.value, 100.0 * r.bound.gap(r.tour_cost), static_cast<long long>(r.solver.iterations),
                ok ? "ok" : "FAIL");
    print_runs(r, "      runs:");
    std::fflush(stdout);
    sum_wall += wall;
    sum_inter += r.plan.metrics.intertask_time;
  }
  const double n = static_cast<double>(a.seeds.size());
  std::printf("%5s %8s %8s %8s %8s %8s %9.3f %12.4f\n", "mean", "", "", "", "", "", sum_wall / n, sum_inter / n);
}

void run(const char* name, laserseq::geometry::Workpiece w, const Args& a, std::size_t samples = 100) {
  w.name = "plateaus38";
  const laserseq::io::CellDescription cell = cell_of(w, a);
  const std::uint64_t seed = a.seeds.front();
  const auto t0 = std::chrono::steady_clock::now();
  const laserseq::planning::CellPlanning planning(cell, w.contours, options_of(a, seed, samples));
  const laserseq::sequencing::PlanResult r = planning.plan();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n== %s: %zu contours, %zu configurations per point, %u threads, seed %llu ==\n", name,
              w.contours.size(), samples, a.threads, static_cast<unsigned long long>(seed));
  std::printf("%-18s %9s\n", "step", "wall s");
  for (const laserseq::sequencing::Step s : laserseq::sequencing::kSteps)
    std::printf("%-18s %9.3f\n", laserseq::sequencing::to_string(s), r.times[s]);
  std::printf("%-18s %9.3f   (end to end incl. setup %.3f s; paper: 15 h)\n", "total", r.times.total(), wall);
  std::printf("peak memory        %9.1f MB\n", peak_rss_mb());
  if (!r.ok()) {
    std::printf("status: %s: %s\n", laserseq::sequencing::to_string(r.status), r.message.c_str());
    return;
  }
  std::size_t finite = 0, pairs = 0, lo = static_cast<std::size_t>(-1), hi = 0, configs = 0;
  for (const auto& c : r.contours) {
    finite += c.finite_pairs;
    pairs += c.pairs;
    configs += c.configs_a + c.configs_b;
    if (c.skipped) continue;
    for (const auto* d : {&c.forward, &c.backward}) {
      if (d == &c.backward && c.closed) continue;
      lo = std::min(lo, d->finite_pairs);
      hi = std::max(hi, d->finite_pairs);
    }
  }
  std::printf("E-GTSP             %zu nodes (paper: 10,400 for 38 contours), %zu clusters\n", r.graph.nodes,
              r.graph.clusters);
  std::printf("configurations     %zu, %.1f %% of draws valid\n", configs, 100.0 * r.sampling.valid_draw_fraction());
  std::printf("reachable pairs    %zu of %zu; per contour and direction %zu … %zu (paper: 86 … 9,771 of 10,000)\n",
              finite, pairs, lo, hi);
  std::size_t ladders = 0, layers = 0, nodes = 0, edges = 0;
  double ladder_s = 0;
  for (const auto& c : r.contours) {
    if (c.skipped) continue;
    for (const auto* d : {&c.forward, &c.backward}) {
      if (d == &c.backward && c.closed) continue;
      ++ladders;
      layers += d->layers;
      nodes += d->nodes;
      edges += d->edges_tested;
      ladder_s += d->seconds;
    }
  }
  std::printf("ladders            %zu: %zu layers, %zu nodes, %zu edges tested, %.1f ms per ladder (one thread)\n",
              ladders, layers, nodes, edges, ladders ? 1e3 * ladder_s / static_cast<double>(ladders) : 0.0);
  print_runs(r, "runs              ");
  std::printf("skipped            %zu\n", r.plan.skipped.size());
  for (const auto& sk : r.plan.skipped) std::printf("  %s: %s\n", sk.contour.c_str(), sk.reason.c_str());
  std::printf("solver             %s, %lld %s, best after %.3f s of %.3f s (%s)\n", r.plan.solver.name.c_str(),
              static_cast<long long>(r.solver.iterations),
              a.sequencer == laserseq::sequencing::Sequencer::kMemetic ? "generations" : "kicks", r.solver.time_to_best,
              r.solver.time_total,
              laserseq::gtsp::to_string(r.solver.stop_reason));
  std::printf("lower bound        %.4f (%s, %zu iterations, %zu cuts, %.3f s): gap <= %.1f %% of the objective %.4f\n",
              r.bound.value, r.bound.method.c_str(), r.bound.iterations, r.bound.cuts, r.bound.seconds,
              100.0 * r.bound.gap(r.tour_cost), r.tour_cost);
  std::printf("verification       %zu rounds, %zu pairs removed, %zu moves forbidden\n", r.verification.rounds,
              r.verification.pairs_removed, r.verification.moves_forbidden);
  const auto& m = r.plan.metrics;
  std::printf("%-30s %10s %10s %9s %14s\n", "metric", "total", "intertask", "share", "paper share");
  std::printf("%-30s %10.3f %10.3f %8.1f%% %13.1f%%\n", "flange travel, m", m.flange_travel,
              m.intertask_flange_travel, 100.0 * m.intertask_flange_travel / m.flange_travel, 44.6);
  std::printf("%-30s %10.3f %10.3f %8.1f%% %13.1f%%\n", "reconfiguration time, s", m.reconfiguration_time,
              m.intertask_time, 100.0 * m.intertask_share, 9.8);
  std::printf("process %.3f s, intertask %.3f s, cycle %.3f s\n", m.process_time, m.intertask_time, m.cycle_time);
  const auto check = laserseq::sequencing::check_plan(r.plan, w.contours, cell);
  std::printf("check: %s\n", check.ok() ? "ok" : check.summary().c_str());
}

// Step 4's two searches on the same instances (the same seed prepares the same E-GTSP): per workpiece, seed
// and sequencer the solve step's wall time (every round), the search's kicks or generations, the objective
// (the E-GTSP tour's cost), the plan's intertask and cycle time, the bound and the gap, the plan checker.
// plateaus38 per seed of --seeds, the sheet and the walls with the first seed, the dense part with --dense.
void sequencer_table(const Args& a) {
  using laserseq::sequencing::Sequencer;
  std::printf("\n== step 4: contour search and memetic solver on the same E-GTSPs, %u threads ==\n", a.threads);
  std::printf("%-11s %4s %-15s %8s %7s %10s %10s %9s %8s %7s %6s\n", "workpiece", "seed", "sequencer", "solve s",
              "search", "objective", "intertask", "cycle", "bound", "gap", "check");
  auto rows = [&](const char* name, const laserseq::geometry::Workpiece& w, std::uint64_t seed, std::size_t samples) {
    const laserseq::io::CellDescription cell = cell_of(w, a);
    for (const Sequencer s : {Sequencer::kMemetic, Sequencer::kContourSearch}) {
      Args b = a;
      b.sequencer = s;
      const laserseq::planning::CellPlanning planning(cell, w.contours, options_of(b, seed, samples));
      const laserseq::sequencing::PlanResult r = planning.plan();
      const bool checked = r.has_plan() && laserseq::sequencing::check_plan(r.plan, w.contours, cell).ok();
      std::printf("%-11s %4llu %-15s %8.3f %7lld %10.4f %10.4f %9.3f %8.4f %6.1f%% %6s\n", name,
                  static_cast<unsigned long long>(seed), laserseq::sequencing::to_string(s),
                  r.times[laserseq::sequencing::Step::kSolve], static_cast<long long>(r.solver.iterations), r.tour_cost,
                  r.plan.metrics.intertask_time, r.plan.metrics.cycle_time, r.bound.value,
                  100.0 * r.bound.gap(r.tour_cost), checked ? "ok" : "FAIL");
      if (!r.ok()) std::printf("    %s: %s\n", laserseq::sequencing::to_string(r.status), r.message.c_str());
      std::fflush(stdout);
    }
  };
  for (const std::uint64_t seed : a.seeds) rows("plateaus38", laserseq::geometry::make_plateaus_workpiece(), seed, 100);
  rows("sheet", laserseq::geometry::make_example_workpiece("sheet"), a.seeds.front(), 100);
  rows("walls", laserseq::geometry::make_example_workpiece("walls"), a.seeds.front(), 100);
  if (a.dense) rows("dense", dense_workpiece(), a.seeds.front(), a.dense_samples);
}

// Step 4c's refinement against more samples on plateaus38: per configurations per point (--samples) and
// refinement rounds (--refinements), one row per seed — the intertask and cycle time, the bound of the
// instance planned, the rounds kept and configurations added, the solve step and end-to-end wall time, the
// plan checker — then per setting the mean, the spread (max - min) and the worst seed.
void refinement_table(const Args& a) {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  w.name = "plateaus38";
  const laserseq::io::CellDescription cell = cell_of(w, a);
  const laserseq::sequencing::PlanOptions shown = options_of(a, 1, 100);
  std::printf("\n== plateaus38: refinement rounds against samples per point, %u threads, entry choice %zu round(s) "
              "of %zu alternatives, refinement window %zu ==\n",
              a.threads, shown.entry_choice.rounds, shown.entry_choice.alternatives, shown.refinement.window);
  std::printf("%7s %6s %4s %10s %9s %8s %5s %7s %6s %8s %9s %6s\n", "samples", "rounds", "seed", "intertask", "cycle",
              "bound", "kept", "added", "moved", "solve s", "end2end", "check");
  struct Summary {
    std::size_t samples, rounds;
    double sum = 0, lo = 1e300, hi = 0, wall = 0;
  };
  std::vector<Summary> sums;
  for (const std::size_t k : a.samples)
    for (const std::size_t rounds : a.refinements) {
      Summary sm{k, rounds};
      for (const std::uint64_t seed : a.seeds) {
        Args b = a;
        b.refine = static_cast<long long>(rounds);
        laserseq::sequencing::PlanOptions o = options_of(b, seed, k);
        o.max_draws_per_point = std::max<std::uint64_t>(o.max_draws_per_point, 2000 * k);
        const auto t0 = std::chrono::steady_clock::now();
        const laserseq::planning::CellPlanning planning(cell, w.contours, o);
        const laserseq::sequencing::PlanResult r = planning.plan();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const bool checked = r.has_plan() && laserseq::sequencing::check_plan(r.plan, w.contours, cell).ok();
        const double it = r.plan.metrics.intertask_time;
        std::printf("%7zu %6zu %4llu %10.4f %9.3f %8.4f %5zu %7zu %6zu %8.3f %9.3f %6s\n", k, rounds,
                    static_cast<unsigned long long>(seed), it, r.plan.metrics.cycle_time, r.bound.value,
                    r.refinement.kept, r.refinement.configurations, r.entry_choice.moved,
                    r.times[laserseq::sequencing::Step::kSolve], wall, checked ? "ok" : "FAIL");
        if (!r.ok()) std::printf("    %s: %s\n", laserseq::sequencing::to_string(r.status), r.message.c_str());
        std::fflush(stdout);
        sm.sum += it;
        sm.lo = std::min(sm.lo, it);
        sm.hi = std::max(sm.hi, it);
        sm.wall += wall;
      }
      sums.push_back(sm);
    }
  std::printf("\n%7s %6s %10s %10s %10s %12s\n", "samples", "rounds", "mean", "spread", "worst", "mean wall s");
  const double n = static_cast<double>(a.seeds.size());
  for (const Summary& sm : sums)
    std::printf("%7zu %6zu %10.4f %10.4f %10.4f %12.3f\n", sm.samples, sm.rounds, sm.sum / n, sm.hi - sm.lo, sm.hi,
                sm.wall / n);
}

// The baselines on the example workpieces, per seed: (a) what CAM tools do today — Cartesian
// nearest-neighbour order, per contour one entry and one exit configuration, the sampled ones nearest to the
// nominal pose (sequencing/baseline.hpp), decoded and verified without a re-solve; (b) the reference paper's
// method (step 1's entry points, the configuration E-GTSP at its sizes) and (c) laserseq's defaults — today
// the same run: the defaults are the paper's sizes, and what laserseq adds (the checks, re-solving what
// fails them) is what makes the plan valid for the cell. Each with the E-GTSP's lower bound (the same
// instance: the bound holds for every tour of it, the baseline's too). With --dense the dense part too (at
// --dense-samples); with --entry-rounds, (c) chooses the entry points again (step 4b) before step 4c.
void baseline_table(const Args& a) {
  std::printf("\n== baselines, %u threads: intertask and cycle time, s; bound and gap on the E-GTSP's objective ==\n",
              a.threads);
  std::printf("%-11s %4s %-24s %-6s %11s %9s %10s %8s %7s %8s %6s\n", "workpiece", "seed", "method", "status",
              "intertask", "cycle", "objective", "bound", "gap", "bound s", "check");
  std::printf("(b) the paper's method: step 1's entry points, the configuration E-GTSP at the paper's sizes, no "
              "refinement; (c) laserseq's defaults: (b) then step 4c's refinement rounds (the bound of (c) is its "
              "refined E-GTSP's)\n");
  std::vector<std::string> parts{"plateaus38", "sheet", "walls"};
  if (a.dense) parts.emplace_back("dense");
  for (const std::string& part : parts) {
    const char* name = part.c_str();
    const bool dense = part == "dense";
    laserseq::geometry::Workpiece w = dense ? dense_workpiece() : laserseq::geometry::make_example_workpiece(name);
    const std::size_t samples = dense ? a.dense_samples : 100;
    const laserseq::io::CellDescription cell = cell_of(w, a);
    for (const std::uint64_t seed : a.seeds) {
      Args paper = a;
      paper.refine = 0;
      paper.entry_rounds = 0;
      const laserseq::planning::CellPlanning planning(cell, w.contours, options_of(paper, seed, samples));
      const auto prepared = planning.prepare();
      auto row = [&](const char* method, const laserseq::sequencing::PlanResult& r) {
        const bool checked = r.has_plan() && laserseq::sequencing::check_plan(r.plan, w.contours, cell).ok();
        std::printf("%-11s %4llu %-24s %-6s %11.4f %9.3f %10.4f %8.4f %6.1f%% %8.3f %6s\n", name,
                    static_cast<unsigned long long>(seed), method, r.ok() ? "ok" : "FAIL",
                    r.plan.metrics.intertask_time, r.plan.metrics.cycle_time, r.tour_cost, r.bound.value,
                    100.0 * r.bound.gap(r.tour_cost), r.bound.seconds, checked ? "ok" : "FAIL");
        if (!r.ok()) std::printf("    %s: %s\n", laserseq::sequencing::to_string(r.status), r.message.c_str());
        std::fflush(stdout);
      };
      if (prepared.status() != laserseq::sequencing::PlanStatus::kOk) {
        std::printf("%-11s %4llu not prepared: %s\n", name, static_cast<unsigned long long>(seed),
                    prepared.message().c_str());
        continue;
      }
      row("(a) CAM nearest-nbr", planning.decode(prepared, planning.nearest_neighbour_tour(prepared)));
      row("(b) paper's method", planning.solve(prepared));
      // (c): the same steps 1-3, then step 4c's refinement (its bound is the refined instance's).
      Args full = a;
      if (full.refine < 0) full.refine = static_cast<long long>(laserseq::sequencing::RefinementOptions{}.rounds);
      const laserseq::planning::CellPlanning laserseq_planning(cell, w.contours, options_of(full, seed, samples));
      row(full.entry_rounds > 0 ? "(c) laserseq, 4b + 4c" : "(c) laserseq, refined", laserseq_planning.plan());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", s.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (s == "--threads") {
      a.threads = static_cast<unsigned>(std::atoi(value()));
    } else if (s == "--time-limit") {
      a.time_limit = std::atof(value());
    } else if (s == "--stall") {
      a.stall = std::atoll(value());
    } else if (s == "--entry-stall") {
      a.entry_stall = std::atoll(value());
    } else if (s == "--population") {
      a.population = std::atoi(value());
    } else if (s == "--seed" || s == "--seeds") {
      a.seeds = numbers<std::uint64_t>(value());
      if (a.seeds.empty()) a.seeds.push_back(1);
    } else if (s == "--refine") {
      a.refine = std::atoll(value());
    } else if (s == "--entry-rounds") {
      a.entry_rounds = std::atoll(value());
    } else if (s == "--entry-alternatives") {
      a.entry_alternatives = std::atoll(value());
    } else if (s == "--entry-greedy") {
      a.entry_greedy = true;
    } else if (s == "--entry-shared-ladders") {
      a.entry_shared = true;
    } else if (s == "--refine-window") {
      a.refine_window = std::atoll(value());
    } else if (s == "--refine-margin") {
      a.refine_margin = std::atof(value());
    } else if (s == "--bound-neighbours") {
      a.bound_neighbours = std::atoll(value());
    } else if (s == "--runs") {
      a.runs = std::atoll(value());
    } else if (s == "--pool") {
      a.pool = true;
    } else if (s == "--refinements") {
      a.refinements = numbers<std::size_t>(value());
    } else if (s == "--samples") {
      a.samples = numbers<std::size_t>(value());
    } else if (s == "--sequencers") {
      a.sequencers = true;
    } else if (s == "--sequencer") {
      const std::string v = value();
      if (v != "contours" && v != "memetic") {
        std::fprintf(stderr, "--sequencer: contours or memetic, not %s\n", v.c_str());
        return 2;
      }
      a.sequencer = v == "memetic" ? laserseq::sequencing::Sequencer::kMemetic
                                   : laserseq::sequencing::Sequencer::kContourSearch;
    } else if (s == "--baselines") {
      a.baselines = true;
    } else if (s == "--accelerations") {
      a.accelerations = true;
    } else if (s == "--dense") {
      a.dense = true;
    } else if (s == "--dense-samples") {
      a.dense_samples = std::strtoull(value(), nullptr, 10);
    } else if (s == "--dense-only") {
      a.dense = true;
      a.reference = false;
    } else {
      std::fprintf(stderr,
                   "usage: bench_plan [--threads N] [--seeds 1,2,…] [--stall N] [--entry-stall N] [--population N] [--time-limit S] "
                   "[--dense | --dense-only] [--dense-samples K] [--baselines] [--accelerations] [--sequencer contours|memetic] "
                   "[--sequencers] [--refine N] [--refinements 0,1,2 [--samples 100,200]] [--entry-rounds N] "
                   "[--entry-alternatives A] [--entry-greedy] [--entry-shared-ladders] [--refine-window W] [--refine-margin M] [--bound-neighbours N] [--runs N] [--pool]\n");
      return 2;
    }
  }
  if (a.baselines) {
    baseline_table(a);
    return 0;
  }
  if (a.sequencers) {
    sequencer_table(a);
    return 0;
  }
  if (!a.refinements.empty()) {
    refinement_table(a);
    return 0;
  }
  if (a.reference) {
    run("plateaus38 (reference, paper sizes)", laserseq::geometry::make_plateaus_workpiece(), a);
    if (a.seeds.size() > 1) seed_table(laserseq::geometry::make_plateaus_workpiece(), a);
  }
  std::fflush(stdout);
  if (a.dense) {
    try {
      run("dense: 380 contours on the same footprint", dense_workpiece(), a, a.dense_samples);
    } catch (const laserseq::Error& e) {
      std::printf("dense variant: %s\n", e.what());
    }
  }
  return 0;
}
