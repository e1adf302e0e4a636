// End-to-end connectivity on the reference workpiece (examples/plateaus38): for each of the 38 contours,
// 100 entry and 100 exit configurations (configuration sampler at the contour's start point and at its end
// point, a closed contour's start point again), then the ladder builder with the default options. Prints,
// per contour, the ladder's size, the reachable pairs (next to the reference paper's 86 … 9,771 of 10,000)
// and the time on one thread (goal: <= 50 ms for a 300 mm contour without collision checking); then the
// total on 1 and 2 threads and the peak memory; with the collision module (laserseq::collision, FCL), the
// same with its CollisionChecker and BeamChecker (KR 120 meshes) in the filters.
//
// Usage: bench_connectivity [--repeat N] [--spacing m] [--samples n] [--nodes n] [--hubs n] [--no-collision]

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <laserseq/connectivity.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <span>
#include <string>
#include <vector>
#ifdef LASERSEQ_HAVE_COLLISION
#include <laserseq/collision.hpp>
#endif

namespace {

namespace lc = laserseq::connectivity;
namespace ls = laserseq::sampling;
namespace lio = laserseq::io;
using Sys = lio::CellSystem;
using Config = Sys::Config;
constexpr const char* kCellFolder = LASERSEQ_SOURCE_DIR "/examples/plateaus38";
constexpr std::size_t kConfigurations = 100;

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

struct Workpiece {
  lio::CellDescription cell = lio::read_cell(std::string(kCellFolder) + "/cell.json");
  Sys sys = lio::make_system(cell);
  std::vector<laserseq::geometry::Contour> contours;
  Workpiece() {
    for (const auto& c :
         lio::contours_in_world(cell, lio::read_contours(std::string(kCellFolder) + "/contours.json")))
      contours.push_back(c.resampled(0.001));
  }
};

// Entries and exits of every contour, sampled with `filters`.
template <class Filters>
void sample_endpoints(const Workpiece& w, const Filters& filters, std::vector<std::vector<Config>>& entries,
                      std::vector<std::vector<Config>>& exits) {
  entries.assign(w.contours.size(), {});
  exits.assign(w.contours.size(), {});
  ls::SamplingWorkspace<Sys> ws;
  for (std::size_t c = 0; c < w.contours.size(); ++c) {
    const auto& ct = w.contours[c];
    const ls::ConfigurationSampler cs(w.sys, ls::RedundancyLimits::from(ct.process(), w.sys.scanner().limits()),
                                      filters);
    ls::UniformSampler pe(laserseq::Rng::split(11, c)), px(laserseq::Rng::split(12, c));
    cs.collect(ct.frame(0), kConfigurations, 1000000, pe, ws, entries[c]);
    cs.collect(ct.closed() ? ct.frame(0) : ct.frame(ct.size() - 1), kConfigurations, 1000000, px, ws, exits[c]);
  }
}

struct Run {
  std::vector<lc::ContourReport> reports;
  double seconds = 0;  // wall time of build_all
};

// build_all over every contour, best of `repeat` runs (per contour and in total).
template <class Builder>
Run run(const Builder& builder, const Workpiece& w, const std::vector<std::vector<Config>>& entries,
        const std::vector<std::vector<Config>>& exits, unsigned threads, int repeat) {
  std::vector<lc::ConnectivityJob<Config>> jobs;
  for (std::size_t c = 0; c < w.contours.size(); ++c) jobs.emplace_back(w.contours[c], entries[c], exits[c], c);
  Run best;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = lc::build_all(builder, std::span<const lc::ConnectivityJob<Config>>(jobs), threads);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (k == 0) {
      best.seconds = s;
      for (const auto& r : res) best.reports.push_back(r.report());
    } else {
      best.seconds = std::min(best.seconds, s);
      for (std::size_t i = 0; i < res.size(); ++i)
        best.reports[i].seconds = std::min(best.reports[i].seconds, res[i].report().seconds);
    }
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  lc::LadderOptions opt;
  int repeat = 3;
  bool collision = true;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const double v = i + 1 < argc ? std::atof(argv[i + 1]) : 0.0;
    if (k == "--no-collision") {
      collision = false;
      continue;
    }
    if (i + 1 >= argc) break;
    ++i;
    if (k == "--repeat") repeat = std::max(1, static_cast<int>(v));
    if (k == "--spacing") opt.layer_spacing = v;
    if (k == "--samples") opt.samples_per_layer = static_cast<std::size_t>(v);
    if (k == "--nodes") opt.max_nodes_per_layer = static_cast<std::size_t>(v);
    if (k == "--hubs") opt.hub_rotations = static_cast<std::size_t>(v);
  }
  const Workpiece w;
  std::vector<std::vector<Config>> entries, exits;
  sample_endpoints(w, ls::FilterChain<>(), entries, exits);
  const lc::LadderBuilder builder(w.sys, opt);
  const double rss_before = peak_rss_mb();
  const Run one = run(builder, w, entries, exits, 1, repeat);
  const Run two = run(builder, w, entries, exits, 2, repeat);
  const double rss_after = peak_rss_mb();

  bool with_collision = false;
  Run coll;
  double coll_one = 0;
#ifdef LASERSEQ_HAVE_COLLISION
  namespace lcol = laserseq::collision;
  if (collision) {
    lcol::CellWorldOptions o;
    o.robot = lcol::RobotShapes::kMeshes;
    o.mesh_folder = LASERSEQ_SHARED_DATA_DIR "/robots/kuka_kr120r2500pro/collision";
    const lcol::World world = lcol::make_world(w.cell, kCellFolder, o);
    const auto filters = ls::FilterChain(lcol::CollisionChecker(world), lcol::BeamChecker(world));
    std::vector<std::vector<Config>> ce, cx;
    sample_endpoints(w, filters, ce, cx);
    const lc::LadderBuilder cbuilder(w.sys, opt, filters);
    coll = run(cbuilder, w, ce, cx, 2, 1);
    coll_one = 0;
    for (const auto& r : coll.reports) coll_one += r.seconds;
    with_collision = true;
  }
#else
  (void)collision;
#endif

  std::printf("Connectivity on plateaus38: %zu contours, %zu entries x %zu exits each; layer spacing %.0f mm, "
              "resolution %.0f mm, %zu samples + %zu hub rotations per layer, at most %zu nodes per layer\n",
              w.contours.size(), kConfigurations, kConfigurations, opt.layer_spacing * 1e3, opt.resolution * 1e3,
              opt.samples_per_layer, opt.hub_rotations, opt.max_nodes_per_layer);
  std::printf("%-4s %-6s %7s %6s %6s %8s %7s %6s %8s %8s", "id", "kind", "len_mm", "layers", "nodes", "edges",
              "pairs", "paper", "ms_1thr", "KB");
  if (with_collision) std::printf(" | %7s %9s", "pairs_c", "ms_c");
  std::printf("\n");
  std::size_t pairs = 0, pairs_c = 0, unreachable = 0;
  for (std::size_t i = 0; i < w.contours.size(); ++i) {
    const auto& c = w.contours[i];
    const auto& r = one.reports[i];
    pairs += r.finite_pairs;
    unreachable += r.finite_pairs == 0 ? 1 : 0;
    std::printf("%-4s %-6s %7.1f %6zu %6zu %8zu %7zu %6s %8.2f %8.1f", c.id().c_str(), c.closed() ? "closed" : "open",
                c.length() * 1e3, r.layers, r.nodes, r.edges_tested, r.finite_pairs,
                r.finite_pairs >= 86 && r.finite_pairs <= 9771 ? "in" : (r.finite_pairs < 86 ? "below" : "above"),
                r.seconds * 1e3, static_cast<double>(r.bytes) / 1024.0);
    if (with_collision) {
      pairs_c += coll.reports[i].finite_pairs;
      std::printf(" | %7zu %9.1f", coll.reports[i].finite_pairs, coll.reports[i].seconds * 1e3);
    }
    if (r.finite_pairs == 0) std::printf("  %s", r.reason.c_str());
    std::printf("\n");
  }
  std::size_t lo = static_cast<std::size_t>(-1), hi = 0;
  for (const auto& r : one.reports) {
    lo = std::min(lo, r.finite_pairs);
    hi = std::max(hi, r.finite_pairs);
  }
  std::printf("pairs: %zu in all, %zu ... %zu per contour (paper: 86 ... 9,771 of 10,000), %zu contours with none\n",
              pairs, lo, hi, unreachable);
  std::printf("total (best of %d): %.3f s on 1 thread, %.3f s on 2 threads\n", repeat, one.seconds, two.seconds);
  std::printf("peak RSS: %.1f MB (%.1f MB before the builds)\n", rss_after, rss_before);
  if (with_collision)
    std::printf("with collision (CollisionChecker + BeamChecker, meshes): %zu pairs, %.1f s on 2 threads (%.1f s of "
                "contour builds)\n",
                pairs_c, coll.seconds, coll_one);
  else
    std::printf("collision: not measured (laserseq::collision %s)\n",
#ifdef LASERSEQ_HAVE_COLLISION
                "skipped with --no-collision"
#else
                "is missing"
#endif
    );
  return 0;
}
