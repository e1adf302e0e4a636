// End-to-end benchmark of the E-GTSP solver on GTSPLIB: runs every selected instance with several
// seeds and a time limit, and prints a table (instance, nodes, sets, best known, min / median cost,
// median gap, median time to best, runs reaching the best known) with a summary per group.
//
//   bench_gtsplib [--data DIR] [--set all|small|glns45|asym|large|NAME,NAME,...] [--seeds K] [--first-seed S]
//                 [--time-per-node S] [--max-time S] [--stop-at-best-known] [--jobs J] [--cpu-time] [--runs]
//                 [--population N] [--restart-after N] [--no-gain-criterion]
//
// The time limit of a run is nodes × time-per-node seconds (default 0.01, the n/100 s of the GLNS
// comparison), capped by --max-time. Each run is single-threaded; --jobs runs that many at once.
// --cpu-time measures the limit and the times in thread CPU time, for a machine that is not idle.
// `large` is the library's instances of 1,000 nodes and more and the generated ones above it
// (generated.hpp: 1,173–3,038 nodes), whose gaps are to the best tour found for them (no best known
// exists); a generated instance's name also works in a list. --runs also prints every run (instance, seed,
// cost, gap, time to best, time, generations, local searches). --population and --restart-after set the
// solver's (0: its own, from the instance's size), to measure other sizes against them. --no-gain-criterion
// turns the local search's gain criterion off (SolverOptions::gain_criterion).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <laserseq/gtsp.hpp>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "generated.hpp"

namespace {

struct Known {
  std::string name;
  int nodes = 0, sets = 0;
  bool asymmetric = false;
  double best = 0;
  std::string status;
  const laserseq_bench::GeneratedSpec* generated = nullptr;  // made by generated.hpp, not read
};

const char* const kGlns45[] = {
    "31pr152",  "32u159",   "35ftv170",  "35si175",   "36brg180",   "39rat195",  "40d198",    "40kroa200", "40krob200",
    "41gr202",  "45ts225",  "45tsp225",  "46gr229",   "46pr226",    "53gil262",  "53pr264",   "56a280",    "60pr299",
    "64lin318", "65rbg323", "72rbg358",  "80rd400",   "81rbg403",   "84fl417",   "87gr431",   "88pr439",   "89pcb442",
    "89rbg443", "99d493",   "107ali535", "107att532", "107si535",   "113pa561",  "115rat575", "115u574",   "131p654",
    "132d657",  "134gr666", "145u724",   "157rat783", "200dsj1000", "201pr1002", "207si1032", "212u1060",  "217vm1084"};

std::vector<Known> read_known(const std::filesystem::path& tsv) {
  std::ifstream in(tsv);
  if (!in) throw laserseq::Error("cannot open " + tsv.string());
  std::vector<Known> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    Known k;
    std::string type;
    if (s >> k.name >> k.nodes >> k.sets >> type >> k.best >> k.status) {
      k.asymmetric = type == "AGTSP";
      out.push_back(k);
    }
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Run {
  double cost = 0, time_to_best = 0, time_total = 0;
  std::int64_t generations = 0, local_searches = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path data = std::filesystem::path(LASERSEQ_SHARED_DATA_DIR) / "gtsplib";
  std::string selection = "all";
  int seeds = 5;
  int first_seed = 1;
  double per_node = 0.01;
  double max_time = 1e9;
  bool stop_at_best = false;
  int jobs = 1;
  bool cpu_time = false;
  bool print_runs = false;
  int population = 0, restart_after = 0;
  bool gain_criterion = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value after %s\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data")
      data = value();
    else if (a == "--set")
      selection = value();
    else if (a == "--seeds")
      seeds = std::stoi(value());
    else if (a == "--first-seed")
      first_seed = std::stoi(value());
    else if (a == "--time-per-node")
      per_node = std::stod(value());
    else if (a == "--max-time")
      max_time = std::stod(value());
    else if (a == "--stop-at-best-known")
      stop_at_best = true;
    else if (a == "--jobs")
      jobs = std::max(1, std::stoi(value()));
    else if (a == "--cpu-time")
      cpu_time = true;
    else if (a == "--runs")
      print_runs = true;
    else if (a == "--population")
      population = std::max(0, std::stoi(value()));
    else if (a == "--restart-after")
      restart_after = std::max(0, std::stoi(value()));
    else if (a == "--no-gain-criterion")
      gain_criterion = false;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }

  auto known = read_known(data / "best_known.tsv");
  for (const auto& g : laserseq_bench::kGenerated) {
    Known k;
    k.name = g.name;
    k.nodes = g.nodes;
    k.sets = (g.nodes + 4) / 5;
    k.best = g.reference;
    k.status = "generated";
    k.generated = &g;
    known.push_back(k);
  }
  std::vector<Known> chosen;
  const std::set<std::string> glns(std::begin(kGlns45), std::end(kGlns45));
  std::set<std::string> named;
  if (selection != "all" && selection != "small" && selection != "glns45" && selection != "asym" &&
      selection != "large") {
    std::istringstream s(selection);
    for (std::string x; std::getline(s, x, ',');) named.insert(x);
  }
  for (const auto& k : known) {
    const bool take = (selection == "all" && !k.generated) || (selection == "small" && k.sets <= 25) ||
                      (selection == "large" && k.nodes >= 1000) ||
                      (selection == "glns45" && glns.count(k.name)) || (selection == "asym" && k.asymmetric) ||
                      named.count(k.name);
    if (take) chosen.push_back(k);
  }
  if (chosen.empty()) {
    std::fprintf(stderr, "no instance selected by '%s'\n", selection.c_str());
    return 2;
  }

  std::vector<std::vector<Run>> runs(chosen.size(), std::vector<Run>(static_cast<std::size_t>(seeds)));
  std::atomic<std::size_t> next{0};
  std::mutex io;
  auto worker = [&]() {
    for (;;) {
      const std::size_t job = next++;
      if (job >= chosen.size() * static_cast<std::size_t>(seeds)) return;
      const std::size_t i = job / static_cast<std::size_t>(seeds);
      const int seed = static_cast<int>(job % static_cast<std::size_t>(seeds));
      const auto inst = chosen[i].generated ? laserseq_bench::generate_instance(*chosen[i].generated)
                                            : laserseq::gtsp::read_gtsplib(data / (chosen[i].name + ".gtsp"));
      laserseq::gtsp::SolverOptions opt;
      opt.time_limit = std::min(max_time, per_node * inst.node_count());
      opt.seed = static_cast<std::uint64_t>(seed + first_seed);
      if (cpu_time) opt.clock = laserseq::gtsp::SolverOptions::Clock::ThreadCpu;
      opt.population_size = population;
      opt.restart_after = restart_after;
      opt.gain_criterion = gain_criterion;
      if (stop_at_best && chosen[i].best > 0) opt.target = chosen[i].best;
      const auto sol = laserseq::gtsp::solve(inst, opt);
      const std::string bad = laserseq::gtsp::tour_error(inst, sol.tour);
      if (!bad.empty()) {
        std::lock_guard lock(io);
        std::fprintf(stderr, "%s seed %d: invalid tour: %s\n", chosen[i].name.c_str(), seed, bad.c_str());
        std::exit(1);
      }
      runs[i][static_cast<std::size_t>(seed)] = {sol.cost, sol.stats.time_to_best, sol.stats.time_total,
                                                   sol.stats.iterations, sol.stats.local_searches};
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  if (print_runs) {
    for (std::size_t i = 0; i < chosen.size(); ++i)
      for (std::size_t s = 0; s < runs[i].size(); ++s)
        std::printf("run %-12s seed %3d cost %12.0f gap %8.3f %% ttb %8.3f s time %8.3f s gens %7lld ls %8lld\n",
                    chosen[i].name.c_str(), static_cast<int>(s) + first_seed, runs[i][s].cost,
                    100.0 * (runs[i][s].cost - chosen[i].best) / chosen[i].best, runs[i][s].time_to_best,
                    runs[i][s].time_total, static_cast<long long>(runs[i][s].generations),
                    static_cast<long long>(runs[i][s].local_searches));
    std::printf("\n");
  }
  std::printf("%-12s %6s %5s %10s %10s %10s %8s %8s %8s %5s\n", "instance", "nodes", "sets", "best_known", "min",
              "median", "gap_med%", "gap_avg%", "ttb_med", "hits");
  struct Group {
    int instances = 0, with_hit = 0, runs = 0, hit_runs = 0;
    double gap_sum = 0;
  };
  std::map<std::string, Group> groups;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    std::vector<double> cost, ttb;
    int hits = 0;
    double gap_sum = 0;
    for (const auto& r : runs[i]) {
      cost.push_back(r.cost);
      ttb.push_back(r.time_to_best);
      hits += r.cost <= chosen[i].best + 1e-6;
      gap_sum += 100.0 * (r.cost - chosen[i].best) / chosen[i].best;
    }
    const double med = median(cost);
    std::printf("%-12s %6d %5d %10.0f %10.0f %10.1f %8.3f %8.3f %8.3f %2d/%-2d\n", chosen[i].name.c_str(),
                chosen[i].nodes, chosen[i].sets, chosen[i].best, *std::min_element(cost.begin(), cost.end()), med,
                100.0 * (med - chosen[i].best) / chosen[i].best, gap_sum / seeds, median(ttb), hits, seeds);
    std::vector<std::string> in_groups{"all"};
    if (chosen[i].sets <= 25) in_groups.emplace_back("sets<=25");
    if (glns.count(chosen[i].name)) in_groups.emplace_back("glns45");
    if (chosen[i].asymmetric) in_groups.emplace_back("asymmetric");
    if (chosen[i].nodes >= 1000) in_groups.emplace_back("n>=1000");
    if (chosen[i].generated) in_groups.emplace_back("generated");
    for (const auto& g : in_groups) {
      auto& G = groups[g];
      ++G.instances;
      G.with_hit += hits > 0;
      G.runs += seeds;
      G.hit_runs += hits;
      G.gap_sum += gap_sum;
    }
  }
  std::printf("\nsummary (time limit %.3g s per node, %s, seeds %d-%d%s)\n", per_node,
              cpu_time ? "thread CPU time" : "wall time", first_seed, first_seed + seeds - 1,
              stop_at_best ? ", runs stop at the best known" : "");
  for (const auto& [name, G] : groups) {
    std::printf("  %-11s %3d instances: mean gap %.4f %%, best known reached on %d/%d instances, in %d/%d runs\n",
                name.c_str(), G.instances, G.gap_sum / G.runs, G.with_hit, G.instances, G.hit_runs, G.runs);
  }
  return 0;
}
