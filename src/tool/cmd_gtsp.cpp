// `laserseq gtsp FILE`: solve a GTSPLIB instance and print its value, gap and time.

#include <cmath>
#include <cstdio>
#include <laserseq/core/error.hpp>
#include <laserseq/gtsp.hpp>
#include <limits>
#include <memory>
#include <string>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

struct GtspArgs {
  std::string file;
  double time_limit = 10.0;
  std::int64_t iterations = 0;
  std::uint64_t seed = 1;
  double optimum = std::numeric_limits<double>::quiet_NaN();
  bool stop_at_optimum = false;
  std::string tour_out;
  std::string warm_start;
  bool verbose = false;
};

int run_gtsp(const GtspArgs& a) {
  const gtsp::DenseInstance inst = gtsp::read_gtsplib(a.file);
  gtsp::SolverOptions opt;
  if (!(a.time_limit >= 0)) throw Error("gtsp: --time-limit must be >= 0 s (0 for none), got " + std::to_string(a.time_limit));
  if (a.time_limit == 0 && a.iterations == 0 && !(a.stop_at_optimum && std::isfinite(a.optimum)))
    throw Error("gtsp: --time-limit 0 (none) needs --iterations N or --stop-at-optimum with --optimum, or the "
                "solver never stops");
  if (a.iterations < 0) throw Error("gtsp: --iterations must be >= 0 (0 for none)");
  opt.time_limit = a.time_limit > 0 ? a.time_limit : std::numeric_limits<double>::infinity();
  opt.iteration_limit = a.iterations;
  opt.seed = a.seed;
  if (a.stop_at_optimum && std::isfinite(a.optimum)) opt.target = a.optimum;
  if (!a.warm_start.empty()) opt.warm_start = gtsp::read_tour(a.warm_start);
  if (a.verbose) {
    opt.progress = [](const gtsp::Progress& p) {
      std::fprintf(stderr, "  generation %6lld  %8.3f s  best %.10g\n", static_cast<long long>(p.iteration), p.elapsed,
                   p.best_cost);
      return true;
    };
  }
  std::printf("instance   %s: %d nodes, %d sets, %s\n", inst.name().c_str(), inst.node_count(), inst.cluster_count(),
              inst.symmetric() ? "symmetric" : "asymmetric");
  const gtsp::Solution s = gtsp::solve(inst, opt);
  std::printf("value      %.10g\n", s.cost);
  if (std::isfinite(a.optimum)) {
    std::printf("optimum    %.10g (gap %.4f %%)\n", a.optimum, 100.0 * (s.cost - a.optimum) / std::abs(a.optimum));
  }
  std::printf("time       %.3f s to best, %.3f s in all (%s)\n", s.stats.time_to_best, s.stats.time_total,
              gtsp::to_string(s.stats.stop_reason));
  std::printf("search     %lld generations, %lld local searches, %lld restarts, seed %llu\n",
              static_cast<long long>(s.stats.iterations), static_cast<long long>(s.stats.local_searches),
              static_cast<long long>(s.stats.restarts), static_cast<unsigned long long>(a.seed));
  if (!a.tour_out.empty()) {
    gtsp::write_tour(a.tour_out, s.tour, inst.name(), s.cost);
    std::printf("tour       written to %s\n", a.tour_out.c_str());
  }
  return 0;
}

}  // namespace

Command add_gtsp_command(CLI::App& app) {
  auto args = std::make_shared<GtspArgs>();
  CLI::App* sub = app.add_subcommand("gtsp", "Solve a GTSPLIB instance (E-GTSP) with the built-in solver");
  sub->add_option("file", args->file, "GTSPLIB file (.gtsp)")->required()->check(CLI::ExistingFile);
  sub->add_option("--time-limit", args->time_limit, "Time limit in seconds (0 for none)")->capture_default_str();
  sub->add_option("--iterations", args->iterations, "Generation limit (0 for none)")->capture_default_str();
  sub->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  sub->add_option("--optimum", args->optimum, "Known optimum or best-known value, to print the gap");
  sub->add_flag("--stop-at-optimum", args->stop_at_optimum, "Stop as soon as the --optimum value is reached");
  sub->add_option("--tour", args->tour_out, "Write the best tour as a TSPLIB TOUR file");
  sub->add_option("--warm-start", args->warm_start, "Start from the tour in this TSPLIB TOUR file")
      ->check(CLI::ExistingFile);
  sub->add_flag("-v,--verbose", args->verbose, "Print progress on stderr");
  return {sub, [args] { return run_gtsp(*args); }};
}

}  // namespace laserseq::tool
