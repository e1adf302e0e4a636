// `laserseq plan`: contours and a cell in, a checked plan out (the tool's main job). With no arguments it
// plans the built-in reference workpiece (examples/plateaus38, made in memory by its generator). SIGINT and
// SIGTERM cancel the run cleanly: the best checked plan so far is written (marked incomplete), exit 130.

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <laserseq/geometry.hpp>
#include <laserseq/gtsp/tsplib.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning.hpp>
#include <laserseq/sequencing/plan_svg.hpp>
#include <memory>
#include <stop_token>
#include <string>
#include <thread>

#include "commands.hpp"
#include "report_support.hpp"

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
  std::string report;
  std::string unit = "mm";
  std::string metric = "auto";
  std::string sequencer = "contours";  // PlanOptions::sequencer
  double deadline = std::numeric_limits<double>::infinity();
  sequencing::PlanOptions options;
  bool quiet = false;
  bool no_check = false;
  bool accelerations = false;
};

// Progress on stderr: a line per step, redrawn in place on a terminal, one line per finished step otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  void operator()(const sequencing::PlanProgress& p) {
    if (quiet_) return;
    const auto step = static_cast<int>(p.step);
    if (step != step_ || p.run != last_.run || p.pool != last_.pool) {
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
    if (last_.pool)
      std::fprintf(stderr, "pool: ");
    else if (last_.run > 0)
      std::fprintf(stderr, "run %zu: ", last_.run + 1);
    const char* clear = tty_ ? "\033[K" : "";
    if (last_.step == sequencing::Step::kSolve) {
      std::fprintf(stderr, "[%d/5] %-15s generation %zu  %5.2f s  %s%s", step_ + 1, sequencing::to_string(last_.step),
                   last_.done, t, detail_.c_str(), clear);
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

// SIGINT and SIGTERM, waited for on a thread of their own (they are blocked everywhere else), turned into a
// stop request: the pipeline stops at its next check, on whichever thread it is.
class SignalStop {
 public:
  SignalStop() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    // Blocked before any worker thread starts, so that they inherit the mask.
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    watcher_ = std::thread([this] {
      const timespec tick{0, 50'000'000};
      while (!done_.load()) {
        const int sig = sigtimedwait(&set_, nullptr, &tick);
        if (sig == SIGINT || sig == SIGTERM) {
          signal_.store(sig);
          source_.request_stop();
          return;
        }
      }
    });
  }
  ~SignalStop() {
    done_.store(true);
    watcher_.join();
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;
  [[nodiscard]] std::stop_token token() const { return source_.get_token(); }
  [[nodiscard]] int signal() const { return signal_.load(); }

 private:
  sigset_t set_{}, old_{};
  std::stop_source source_;
  std::atomic<bool> done_{false};
  std::atomic<int> signal_{0};
  std::thread watcher_;
};

void print_summary(const sequencing::PlanResult& r, double wall) {
  std::printf("\nsteps (wall time, s)\n");
  for (const sequencing::Step s : sequencing::kSteps)
    std::printf("  %-16s %8.3f\n", sequencing::to_string(s), r.times[s]);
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
  std::printf("  E-GTSP            %zu nodes, %zu clusters, objective (%s) %.4f, penalty %.1f\n", r.graph.nodes,
              r.graph.clusters, r.graph.metric.c_str(), r.tour_cost, r.graph.penalty);
  if (r.bound.computed() && std::isfinite(r.bound.value))
    std::printf("  lower bound       %.4f (%s, %.3f s): gap ≤ %.1f %% of the objective (the E-GTSP over these\n"
                "                    configurations and entry points)\n",
                r.bound.value, r.bound.method.c_str(), r.bound.seconds, 100.0 * r.bound.gap(r.tour_cost));
  std::printf("  solver            %s, %lld %s, best after %.3f s of %.3f s (%s), %zu verification round%s\n",
              r.plan.solver.name.c_str(), static_cast<long long>(r.solver.iterations),
              r.plan.solver.name == "memetic" ? "generations" : "kicks", r.solver.time_to_best, r.solver.time_total,
              gtsp::to_string(r.solver.stop_reason), r.verification.rounds, r.verification.rounds == 1 ? "" : "s");
  if (r.entry_choice.rounds > 0) {
    const std::string joint = r.entry_choice.candidates > 0
                                  ? ", joint: " + std::to_string(r.entry_choice.candidates) + " entry points in its last E-GTSP" +
                                        (r.entry_choice.pieces > 0
                                             ? " (" + std::to_string(r.entry_choice.pieces) + " shared pieces)"
                                             : std::string())
                                  : std::string();
    std::printf("  entry points      %zu round%s (%zu kept), %zu contour trials%s, %zu entry points moved, objective "
                "%.4f -> %.4f, %.3f s%s\n",
                r.entry_choice.rounds, r.entry_choice.rounds == 1 ? "" : "s", r.entry_choice.kept, r.entry_choice.tried,
                joint.c_str(), r.entry_choice.moved, r.entry_choice.before, r.entry_choice.after, r.entry_choice.seconds,
                r.entry_choice.undone ? "; undone: a moved contour failed its checks there, and the plan at step 1's "
                                        "points planned more"
                                      : "");
  }
  if (!r.runs.empty()) {
    const auto& kept = r.runs[r.chosen_run];
    const std::size_t made = static_cast<std::size_t>(
        std::count_if(r.runs.begin(), r.runs.end(), [](const sequencing::RunSummary& s) { return !s.pooled; }));
    if (kept.pooled)
      std::printf("  runs              %zu, the plan is their pool's (the best run's instance, seed %llu); objective per run:",
                  made, static_cast<unsigned long long>(kept.seed));
    else
      std::printf("  runs              %zu, the plan is run %zu's (seed %llu); objective per run:", made,
                  r.chosen_run + 1, static_cast<unsigned long long>(kept.seed));
    for (const auto& run : r.runs) {
      if (run.pooled) std::printf(" | pool");
      if (run.tasks == 0)
        std::printf(" %s", sequencing::to_string(run.status));
      else if (run.tasks != kept.tasks)
        std::printf(" %.4f (%zu contours)", run.cost, run.tasks);
      else
        std::printf(" %.4f", run.cost);
    }
    std::printf("\n");
  }
  if (!r.runs.empty() && r.runs.back().pooled)
    std::printf("  pool              +%zu configurations of the runs' plans on %zu contours (%zu kept their old "
                "connectivity, the new one lost every pair); %zu at %zu other entry points, %zu contours planned "
                "there; %.3f s\n",
                r.pool.configurations, r.pool.contours, r.pool.kept_as_were, r.pool.other_points, r.pool.points,
                r.pool.moved, r.runs.back().seconds);
  if (r.refinement.rounds > 0)
    std::printf("  refinement        %zu round%s (%zu kept), %zu of %zu moves shortened (to %.4f if all connected), "
                "+%zu configurations, objective %.4f -> %.4f, %.3f s\n",
                r.refinement.rounds, r.refinement.rounds == 1 ? "" : "s", r.refinement.kept, r.refinement.shortened,
                r.refinement.moves, r.refinement.refined_cost, r.refinement.configurations, r.refinement.before, r.refinement.after,
                r.refinement.seconds);
  std::string rebuilt;
  for (const auto& c : r.contours)
    if (c.checked_while_processing) rebuilt += (rebuilt.empty() ? "" : ", ") + c.id;
  if (!rebuilt.empty()) std::printf("  checked while processing (a trajectory failed the checks): %s\n", rebuilt.c_str());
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
  if (!(a.deadline > 0)) throw Error("plan: --deadline must be positive (seconds; inf for none)");
  a.options.sequencer = a.sequencer == "memetic" ? sequencing::Sequencer::kMemetic : sequencing::Sequencer::kContourSearch;
  if (a.options.max_draws_per_point < a.options.samples_per_point)
    throw Error("plan: --max-draws (" + std::to_string(a.options.max_draws_per_point) + ") must be at least --samples (" +
                std::to_string(a.options.samples_per_point) + ")");
  if (a.options.pool_runs && a.options.runs < 2)
    throw Error("plan: --pool needs --runs of at least 2 (one run has nothing to pool)");
  if (a.options.runs > 1 && (!a.export_gtsp.empty() || !a.import_tour.empty()))
    throw Error("plan: --runs " + std::to_string(a.options.runs) + " cannot go with --export-gtsp or --import-tour: " +
                "an E-GTSP and its tour are one run's (export or import with --runs 1 and the run's --seed)");
  if (!a.report.empty()) (void)embedded_report_scripts();  // before the work: no plan without the page asked for
  io::CellDescription cell;
  std::vector<geometry::Contour> contours;
  std::string source;
  planning::CellPlanningOptions checks;
  if (a.contours.empty()) {
    geometry::Workpiece w = geometry::make_example_workpiece("plateaus38");
    cell = io::example_cell(w);
    contours = w.contours;
    source = "the built-in reference workpiece plateaus38";
  } else {
    io::Warnings warnings;
    contours = io::read_contours(a.contours, &warnings);
    cell = io::read_cell(a.cell, &warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "laserseq: warning: %s\n", w.c_str());
    source = a.contours;
    io::check_point_spacing(contours, a.options.ladder.resolution, a.contours, "--resolution");
    // Mesh paths in a cell are relative to the cell file's folder, not to the working directory.
    checks.cell_folder = std::filesystem::absolute(a.cell).parent_path();
  }
  if (a.accelerations) {
    try {
      cell = io::with_default_accelerations(std::move(cell));
    } catch (const Error& e) {
      throw Error(std::string("plan --accelerations: ") + e.what());
    }
  }
  if (!a.quiet) std::fprintf(stderr, "planning %zu contours of %s\n", contours.size(), source.c_str());
  const SignalStop signals;
  std::vector<std::string> mesh_warnings;
  checks.world.mesh_warnings = &mesh_warnings;
  if (a.metric == "per-joint-time") checks.timing = cost::MoveTiming::kSpeed;
  if (a.metric == "synchronised") checks.timing = cost::MoveTiming::kAcceleration;
  const planning::CellPlanning planning(cell, contours, a.options, checks);
  for (const auto& w : mesh_warnings) std::fprintf(stderr, "laserseq: warning: %s\n", w.c_str());
  ProgressPrinter printer(a.quiet);
  sequencing::PlanControl control;
  control.progress = [&printer](const sequencing::PlanProgress& p) { printer(p); };
  control.stop = StopCondition(signals.token()).with_timeout(a.deadline);
  auto stopped = [&](Interruption why, const std::optional<sequencing::Step>& in) {
    if (why == Interruption::kNone) return;
    const char* step = in ? sequencing::to_string(*in) : "?";
    if (signals.signal() != 0)
      std::fprintf(stderr, "laserseq: plan: interrupted by %s during the %s step\n",
                   signals.signal() == SIGINT ? "SIGINT" : "SIGTERM", step);
    else
      std::fprintf(stderr, "laserseq: plan: the deadline of %g s passed during the %s step\n", a.deadline, step);
  };
  const auto prepared = planning.prepare(control);
  if (prepared.status() != sequencing::PlanStatus::kOk) {
    printer.finish();
    stopped(prepared.interrupted(), prepared.interrupted_in());
    std::fprintf(stderr, "laserseq: plan: %s: %s\n", sequencing::to_string(prepared.status()), prepared.message().c_str());
    if (prepared.status() == sequencing::PlanStatus::kUnreachable)
      std::fprintf(stderr, "laserseq: plan: use --skip-unreachable to plan the other contours\n");
    if (prepared.status() == sequencing::PlanStatus::kCancelled && signals.signal() != 0) return 130;
    return prepared.status() == sequencing::PlanStatus::kError ? 1 : 2;
  }
  if (!a.export_gtsp.empty()) {
    const double scale = planning.write_gtsplib(prepared, a.export_gtsp, "laserseq configuration E-GTSP of " + source);
    if (!a.quiet)
      std::fprintf(stderr, "wrote %s (%zu nodes, %zu sets, scale %g)\n", a.export_gtsp.c_str(), prepared.nodes(),
                   prepared.clusters(), scale);
  }
  sequencing::PlanResult r;
  if (!a.import_tour.empty()) {
    printer.finish();
    std::string name;
    const std::vector<int> tour = gtsp::read_tour(a.import_tour, {}, &name);
    switch (planning::tour_identity(name, prepared.identity())) {
      case planning::TourIdentity::kMatches:
        break;
      case planning::TourIdentity::kOther:
        throw Error(a.import_tour + ": the tour is of another E-GTSP (its NAME \"" + name + "\" names " +
                    "another instance than this run's " + planning::instance_name(prepared.identity()) +
                    ": another seed, other options or contours; export with --export-gtsp and solve it again)");
      case planning::TourIdentity::kUnknown:
        std::fprintf(stderr,
                     "laserseq: warning: %s: its NAME carries no laserseq instance identity: it cannot be told "
                     "whether the tour is of this run's E-GTSP (%s); it is checked like a solved one\n",
                     a.import_tour.c_str(), planning::instance_name(prepared.identity()).c_str());
        break;
    }
    r = planning.decode(prepared, tour);
  } else {
    r = planning.solve(prepared, control);
  }
  printer.finish();
  stopped(r.interrupted, r.interrupted_in);
  const bool cancelled = signals.signal() != 0;
  if (!a.write_tour.empty() && !r.tour.empty())
    gtsp::write_tour(a.write_tour, r.tour, planning::instance_name(r.identity) + ".tour", r.tour_cost);
  if (!r.ok() && !r.has_plan()) {
    std::fprintf(stderr, "laserseq: plan: %s: %s\n", sequencing::to_string(r.status), r.message.c_str());
    if (cancelled) return 130;
    return r.status == sequencing::PlanStatus::kError ? 1 : 2;
  }
  if (!r.ok()) std::fprintf(stderr, "laserseq: plan: %s: %s\n", sequencing::to_string(r.status), r.message.c_str());
  io::WriteOptions wo;
  wo.unit = a.unit == "m" ? io::LengthUnit::kMetre : io::LengthUnit::kMillimetre;
  if (!a.out.empty() && !a.contours.empty()) {
    // The contour file, relative to the plan's folder, so that `laserseq check PLAN` finds it.
    const auto folder = std::filesystem::absolute(a.out).parent_path();
    r.plan.contours_path = std::filesystem::absolute(a.contours).lexically_relative(folder).generic_string();
    r.plan.contours_digest = io::file_digest(a.contours);
  }
  if (!a.out.empty()) io::write_plan(a.out, r.plan, wo);
  if (!a.svg.empty()) {
    sequencing::PlanSvgOptions so;
    so.canvas.title = "laserseq plan of " + source + ": " + std::to_string(r.plan.sequence.size()) +
                      " contours, cycle " + std::to_string(r.plan.metrics.cycle_time).substr(0, 6) + " s" +
                      (r.plan.complete ? "" : " (incomplete)");
    sequencing::write_plan_svg(a.svg, io::make_system(planning.cell()), r.plan, planning.world_contours(), so);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  print_summary(r, wall);
  int rc = 0;
  sequencing::CheckReport check;
  if (!a.no_check) {
    check = sequencing::check_plan(r.plan, contours, cell,
                                   sequencing::check_options_for(a.options.interpolation_tolerance));
    std::printf("\ncheck: %s\n", check.summary().c_str());
    if (!check.ok()) rc = 1;
  }
  if (!a.report.empty())
    write_run_report(a.report, r, cell, contours, checks.cell_folder, a.no_check ? nullptr : &check, source);
  if (a.no_check && !r.plan.skipped.empty()) {  // (the check lists them otherwise)
    std::printf("\nskipped contours:\n");
    for (const auto& s : r.plan.skipped) std::printf("  %s: %s\n", s.contour.c_str(), s.reason.c_str());
  }
  if (!a.out.empty()) std::printf("\nwrote %s", a.out.c_str());
  if (!a.svg.empty()) std::printf("%s%s", a.out.empty() ? "\nwrote " : " and ", a.svg.c_str());
  if (!a.out.empty() || !a.svg.empty()) std::printf("%s\n", r.plan.complete ? "" : " (incomplete plan)");
  if (!a.report.empty()) std::printf("wrote %s\n", a.report.c_str());
  if (cancelled) return 130;
  if (rc == 0 && !r.plan.complete) return 2;  // a deadline left contours out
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
  sub->add_option("--report", a.report,
                  "HTML report of the plan to write: the cell in 3-D posed along the program, the sequence, "
                  "metrics, charts, the checker's verdict (laserseq report)");
  sub->add_option("--unit", a.unit, "Length unit of the plan file")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  sub->add_option("--seed", a.options.seed, "Seed of every randomised step")->capture_default_str();
  sub->add_option("--runs", a.options.runs,
                  "Independent runs of the whole pipeline, each with its own seed (derived from --seed); the best "
                  "plan is kept (1 … 64)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{64}))
      ->capture_default_str();
  sub->add_flag("--pool", a.options.pool_runs,
                "With --runs above 1: pool the runs — their plans' configurations added to the best run's instance, "
                "searched again; the pooled plan is kept where it is better");
  sub->add_option("--threads", a.options.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0u, 1024u))
      ->capture_default_str();
  sub->add_option("--deadline", a.deadline,
                  "Wall-clock bound of the whole run, s: the best checked plan found by then is written (inf: none)")
      ->capture_default_str();
  sub->add_option("--time-limit", a.options.time_limit,
                  "Wall-clock safety net per E-GTSP solve, s (inf: none; when it bites the plan depends on the machine)")
      ->capture_default_str();
  sub->add_option("--sequencer", a.sequencer,
                  "Step 4's search: contours (moves on the contours' order, their configurations found exactly) or "
                  "memetic (the E-GTSP solver on the configuration nodes)")
      ->check(CLI::IsMember({"contours", "memetic"}))
      ->capture_default_str();
  sub->add_option("--kicks", a.options.contour_search.kicks, "Contour search: kicks at most per chain (0: none)")
      ->capture_default_str();
  sub->add_option("--search-stall", a.options.contour_search.stall,
                  "Contour search: stop a chain after this many kicks without improvement (0: never)")
      ->capture_default_str();
  sub->add_option("--chains", a.options.contour_search.chains,
                  "Contour search: independent chains, the best wins (run on the threads; the plan does not depend on "
                  "their number)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{64}))
      ->capture_default_str();
  sub->add_option("--entry-rounds", a.options.entry_choice.rounds,
                  "Rounds of choosing closed contours' entry points again after the search: other points tried per "
                  "contour, the cheapest between its neighbours kept, the search again (0: step 1's points; 0 … 64)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{64}))
      ->capture_default_str();
  sub->add_option("--entry-alternatives", a.options.entry_choice.alternatives,
                  "Entry choice: other entry points tried per closed contour and round (0: only the present one, "
                  "with the neighbours' robot poses held there; 0 … 64)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{64}))
      ->capture_default_str();
  sub->add_option_function<std::string>(
         "--entry-mode", [&a](const std::string& v) { a.options.entry_choice.joint = v == "joint"; },
         "Entry choice: joint (every contour's entry points side by side in one E-GTSP, the search chooses) or "
         "greedy (per contour the cheapest between its neighbours in the tour, then the search)")
      ->check(CLI::IsMember({"joint", "greedy"}))
      ->default_str(sequencing::PlanOptions{}.entry_choice.joint ? "joint" : "greedy");
  sub->add_option_function<std::string>(
         "--entry-ladders", [&a](const std::string& v) { a.options.entry_choice.share_pieces = v == "shared"; },
         "Entry choice, joint, 2 or more alternatives: shared (a contour cut at its alternative points into pieces, "
         "each piece built once, every alternative's reachability the chains round the contour) or own (a ladder "
         "from each alternative)")
      ->check(CLI::IsMember({"shared", "own"}))
      ->default_str(sequencing::PlanOptions{}.entry_choice.share_pieces ? "shared" : "own");
  sub->add_option("--refine", a.options.refinement.rounds,
                  "Rounds of refining the tour's configurations within their redundancy, connecting them and "
                  "searching again (0: none; 0 … 64)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{64}))
      ->capture_default_str();
  sub->add_option("--refine-evaluations", a.options.refinement.evaluations,
                  "Refinement: metric evaluations per intertask move (10 … 10^6)")
      ->check(CLI::Range(std::size_t{10}, std::size_t{1000000}))
      ->capture_default_str();
  sub->add_option("--refine-margin", a.options.refinement.margin,
                  "Refinement: margin kept inside the scanner ranges and the incidence limits, a fraction of each "
                  "range [0, 0.5)")
      ->check(CLI::Range(0.0, 0.499))
      ->capture_default_str();
  sub->add_option("--refine-reach", a.options.refinement.reach,
                  "Refinement: how far a robot joint may move from its configuration, s at its speed limit (> 0)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--refine-window", a.options.refinement.window,
                  "Refinement: also the moves from each task to the tasks within this many places of it in the tour, "
                  "for the orders the next search could make (0: the tour's moves only; 0 … 64)")
      ->check(CLI::Range(std::size_t{0}, std::size_t{64}))
      ->capture_default_str();
  sub->add_option("--iterations", a.options.iteration_limit, "Memetic solver: generation limit per solve (0: none)")
      ->capture_default_str();
  sub->add_option("--stall", a.options.stall_limit,
                  "Memetic solver: stop after this many generations without improvement (0: never)")
      ->capture_default_str();
  sub->add_option("--population", a.options.population_size,
                  "Memetic solver: tours in its population (0: picked from the instance size; at most 10000)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  sub->add_option("--entry-candidates", a.options.entry_candidates,
                  "Candidate entry points per closed contour (1 … 10000)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000}))
      ->capture_default_str();
  sub->add_option("--entry-stall", a.options.entry_stall,
                  "Stop the entry-point solver after this many generations without improvement")
      ->capture_default_str();
  sub->add_option("--standoff", a.options.standoff, "Projection of the entry candidates along the normal, m")
      ->capture_default_str();
  sub->add_option("--samples", a.options.samples_per_point, "Configurations per entry and exit point (1 … 10000)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000}))
      ->capture_default_str();
  sub->add_option("--max-draws", a.options.max_draws_per_point,
                  "Draws per entry and exit point before it is called unreachable (at least --samples; 1 … 10^7)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}))
      ->capture_default_str();
  // Ranges that keep the connectivity step's loops (steps per contour, samples per layer) bounded.
  sub->add_option("--resolution", a.options.ladder.resolution,
                  "Trajectory and motion-check step along a contour, m (1e-5 … 0.1)")
      ->check(CLI::Range(1e-5, 0.1))
      ->capture_default_str();
  sub->add_option("--layer-spacing", a.options.ladder.layer_spacing,
                  "Distance between connectivity layers, m (1e-4 … 10)")
      ->check(CLI::Range(1e-4, 10.0))
      ->capture_default_str();
  sub->add_option("--samples-per-layer", a.options.ladder.samples_per_layer,
                  "Sampled configurations per layer (1 … 10000)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000}))
      ->capture_default_str();
  sub->add_option("--interpolation-tolerance", a.options.interpolation_tolerance,
                  "Largest spot-to-contour distance between trajectory samples with the joints interpolated "
                  "linearly, m (samples are inserted where it is larger; 0: no refinement)")
      ->capture_default_str();
  sub->add_option("--probe-pairs", a.options.probe_pairs,
                  "Trajectories per contour direction checked for collision right after the connectivity step "
                  "(a failing contour is rebuilt with collision checked while processing; 0: only after the solve)")
      ->capture_default_str();
  sub->add_option("--verify-rounds", a.options.verify_rounds,
                  "Rounds of solve, verify, remove what failed (1 … 1000)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000}))
      ->capture_default_str();
  sub->add_option("--metric", a.metric,
                  "What the E-GTSP minimises: auto (the synchronised trapezoidal move time when the cell gives "
                  "accelerations, else per-joint time), per-joint-time, synchronised")
      ->check(CLI::IsMember({"auto", "per-joint-time", "synchronised"}))
      ->capture_default_str();
  sub->add_flag("--skip-unreachable", a.options.skip_unreachable,
                "Leave out contours that cannot be processed (listed in the plan) instead of failing");
  sub->add_option("--export-gtsp", a.export_gtsp, "Write the configuration E-GTSP as a GTSPLIB file (for GLKH)");
  sub->add_option("--import-tour", a.import_tour, "Decode this TOUR file (of the exported E-GTSP) instead of solving")
      ->check(CLI::ExistingFile);
  sub->add_option("--write-tour", a.write_tour, "Write the E-GTSP tour as a TOUR file");
  sub->add_flag("--accelerations", a.accelerations,
                "Add the default acceleration limits where the cell gives none (the KR 120 R2500 pro's: KUKA's figures "
                "for its sibling KR 120 R2700-2; the scanner's planning figures): synchronised moves, smoothed tasks");
  sub->add_flag("--no-check", a.no_check, "Do not re-check the plan");
  sub->add_flag("-q,--quiet", a.quiet, "No progress on stderr");
  return {sub, [args] { return run_plan(*args); }};
}

}  // namespace laserseq::tool
