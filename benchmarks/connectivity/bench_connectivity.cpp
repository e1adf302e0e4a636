// End-to-end connectivity on the reference workpiece (examples/plateaus38): for each of the 38 contours,
// 100 entry and 100 exit configurations (configuration sampler at the contour's start point and at its end
// point, a closed contour's start point again), then the ladder builder with the default options. Prints,
// per contour, the ladder's size, the reachable pairs (next to the reference paper's 86 … 9,771 of 10,000)
// and the time on one thread (goal: <= 50 ms for a 300 mm contour without collision checking); then the
// total on 1 and 2 threads and the peak memory; with the collision module (laserseq::collision, FCL), the
// same with its CollisionChecker and BeamChecker (KR 120 meshes) in the filters.
//
// Usage: bench_connectivity [--repeat N] [--spacing m] [--samples n] [--nodes n] [--hubs n] [--no-collision]
//                           [--beam-only] [--beam-declared] [--no-free] [--one-thread] [--contours I,J,…] [--dump FILE]
//                           [--traj-stride N] [--collision-repeat N] [--cpu-time]
// --beam-only: the collision run with the BeamChecker alone (the ladder filters of `laserseq plan`);
// --beam-declared: the same, the checker declaring kIgnoresScannerJoints (connectivity/detail/motion.hpp);
// --no-free: skip the runs without filters; --one-thread: skip the 2-thread runs (the collision run then
// uses 1 thread); --contours: only these contours (indices into plateaus38, 0-based; for short profiling
// runs); --dump: write per run and contour the report figures and an FNV-1a hash of the reachability
// matrix (and, with --traj-stride N > 0, of the trajectories of every N-th reachable pair), to compare two
// builds of the library for identical results. --collision-repeat: best of N for the collision run too (per
// contour; its "contour builds" figure is then the sum of per-contour bests, robust to a loaded machine).
// --cpu-time: one thread only, each contour built on the main thread and timed by its thread CPU time
// (best of the repeats; no matrix hashes in --dump): the figure least disturbed by other processes.

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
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
void sample_endpoints(const Workpiece& w, const std::vector<std::size_t>& ids, const Filters& filters,
                      std::vector<std::vector<Config>>& entries, std::vector<std::vector<Config>>& exits) {
  entries.assign(w.contours.size(), {});
  exits.assign(w.contours.size(), {});
  ls::SamplingWorkspace<Sys> ws;
  for (std::size_t c = 0; c < w.contours.size(); ++c) {
    const auto& ct = w.contours[c];
    const ls::ConfigurationSampler cs(w.sys, ls::RedundancyLimits::from(ct.process(), w.sys.scanner().limits()),
                                      filters);
    ls::UniformSampler pe(laserseq::Rng::split(11, ids[c])), px(laserseq::Rng::split(12, ids[c]));
    cs.collect(ct.frame(0), kConfigurations, 1000000, pe, ws, entries[c]);
    cs.collect(ct.closed() ? ct.frame(0) : ct.frame(ct.size() - 1), kConfigurations, 1000000, px, ws, exits[c]);
  }
}

struct Run {
  std::vector<lc::ContourReport> reports;
  std::vector<std::uint64_t> matrix_hash, traj_hash;  // per contour, of the first run
  std::vector<std::size_t> traj_count;                // trajectories hashed per contour
  double seconds = 0;                                 // wall time of build_all
};

// FNV-1a over bytes.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void f64(double v) { bytes(&v, sizeof v); }
};

std::vector<std::size_t> g_ids;  // plateaus38 index of each contour run (the job seed)
std::size_t g_traj_stride = 0;  // hash every N-th reachable pair's trajectory (0: none)

// build_all over every contour, best of `repeat` runs (per contour and in total).
bool g_cpu_time = false;  // --cpu-time: one thread, contour by contour, thread CPU time

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <class Builder>
Run run(const Builder& builder, const Workpiece& w, const std::vector<std::vector<Config>>& entries,
        const std::vector<std::vector<Config>>& exits, unsigned threads, int repeat) {
  if (g_cpu_time && threads == 1) {
    // Each contour built on this thread, timed by its CPU time (best of `repeat`): what a build costs,
    // whatever else the machine runs. The reports' `seconds` become those CPU times.
    Run best;
    for (std::size_t c = 0; c < w.contours.size(); ++c) {
      double t_best = 1e300;
      for (int k = 0; k < repeat; ++k) {
        const double t0 = thread_cpu_seconds();
        const auto r = builder.build(w.contours[c], entries[c], exits[c], g_ids[c]);
        const double t = thread_cpu_seconds() - t0;
        t_best = std::min(t_best, t);
        if (k == 0) {
          best.reports.push_back(r.report());
          best.matrix_hash.push_back(0);
          best.traj_hash.push_back(0);
          best.traj_count.push_back(0);
        }
      }
      best.reports[c].seconds = t_best;
      best.seconds += t_best;
    }
    return best;
  }
  std::vector<lc::ConnectivityJob<Config>> jobs;
  for (std::size_t c = 0; c < w.contours.size(); ++c) jobs.emplace_back(w.contours[c], entries[c], exits[c], g_ids[c]);
  Run best;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = lc::build_all(builder, std::span<const lc::ConnectivityJob<Config>>(jobs), threads);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (k == 0) {
      best.seconds = s;
      for (const auto& r : res) {
        best.reports.push_back(r.report());
        Fnv m, t;
        const auto& mx = r.matrix();
        for (const double c : mx.costs()) m.f64(c);
        std::size_t n = 0, seen = 0;
        if (g_traj_stride > 0)
          for (std::size_t e = 0; e < mx.entries(); ++e)
            for (std::size_t x = 0; x < mx.exits(); ++x) {
              if (!mx.reachable(e, x) || seen++ % g_traj_stride != 0) continue;
              const auto tr = r.trajectory(e, x);
              if (!tr) {
                t.f64(-1.0);
                continue;
              }
              ++n;
              for (std::size_t i = 0; i < tr->size(); ++i) {
                t.f64(tr->t[i]);
                t.f64(tr->sigma[i]);
                for (int j = 0; j < tr->q[i].size(); ++j) t.f64(tr->q[i][j]);
              }
            }
        best.matrix_hash.push_back(m.h);
        best.traj_hash.push_back(t.h);
        best.traj_count.push_back(n);
      }
    } else {
      best.seconds = std::min(best.seconds, s);
      for (std::size_t i = 0; i < res.size(); ++i)
        best.reports[i].seconds = std::min(best.reports[i].seconds, res[i].report().seconds);
    }
  }
  return best;
}

#ifdef LASERSEQ_HAVE_COLLISION
// The BeamChecker declaring that its verdict does not depend on the scanner joints (it answers from the
// flange pose and the spot; see sampling::ignores_scanner_joints), for --beam-declared.
struct DeclaredBeam {
  laserseq::collision::BeamChecker check;
  static constexpr bool kIgnoresScannerJoints = true;
  bool operator()(const Config& q) const noexcept { return check(q); }
  bool operator()(const Config& q, const ls::KnownPoses& known) const noexcept { return check(q, known); }
  [[nodiscard]] std::string_view name() const noexcept { return check.name(); }
};
#endif

void dump(std::FILE* f, const char* name, const Workpiece& w, const Run& r) {
  for (std::size_t i = 0; i < r.reports.size(); ++i) {
    const auto& p = r.reports[i];
    std::fprintf(f, "%s %s pairs %zu matrix %016llx traj %zu %016llx nodes %zu edges %zu valid %zu sampled %zu "
                 "continued %zu cut %zu reason \"%s\"\n",
                 name, w.contours[i].id().c_str(), p.finite_pairs, static_cast<unsigned long long>(r.matrix_hash[i]),
                 r.traj_count[i], static_cast<unsigned long long>(r.traj_hash[i]), p.nodes, p.edges_tested,
                 p.edges_valid, p.sampled, p.continued, p.cut_layer, p.reason.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  lc::LadderOptions opt;
  int repeat = 3, collision_repeat = 1;
  bool collision = true, beam_only = false, beam_declared = false, free_runs = true, two_threads = true;
  std::vector<std::size_t> subset;
  std::string dump_file;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const double v = i + 1 < argc ? std::atof(argv[i + 1]) : 0.0;
    if (k == "--cpu-time") {
      g_cpu_time = true;
      two_threads = false;
      continue;
    }
    if (k == "--no-collision" || k == "--beam-only" || k == "--beam-declared" || k == "--no-free" ||
        k == "--one-thread") {
      collision = collision && k != "--no-collision";
      beam_only = beam_only || k == "--beam-only" || k == "--beam-declared";
      beam_declared = beam_declared || k == "--beam-declared";
      free_runs = free_runs && k != "--no-free";
      two_threads = two_threads && k != "--one-thread";
      continue;
    }
    if (i + 1 >= argc) break;
    ++i;
    if (k == "--contours") {
      const std::string list = argv[i];
      std::size_t at = 0;
      while (at < list.size()) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        subset.push_back(static_cast<std::size_t>(std::stoul(list.substr(at, comma - at))));
        at = comma + 1;
      }
    }
    if (k == "--dump") dump_file = argv[i];
    if (k == "--traj-stride") g_traj_stride = static_cast<std::size_t>(v);
    if (k == "--repeat") repeat = std::max(1, static_cast<int>(v));
    if (k == "--collision-repeat") collision_repeat = std::max(1, static_cast<int>(v));
    if (k == "--spacing") opt.layer_spacing = v;
    if (k == "--samples") opt.samples_per_layer = static_cast<std::size_t>(v);
    if (k == "--nodes") opt.max_nodes_per_layer = static_cast<std::size_t>(v);
    if (k == "--hubs") opt.hub_rotations = static_cast<std::size_t>(v);
  }
  Workpiece w;
  std::vector<std::size_t> ids(w.contours.size());  // index into plateaus38 of each contour kept
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  if (!subset.empty()) {
    std::vector<laserseq::geometry::Contour> kept;
    ids.clear();
    for (const std::size_t i : subset)
      if (i < w.contours.size()) {
        kept.push_back(w.contours[i]);
        ids.push_back(i);
      }
    w.contours = std::move(kept);
  }
  std::vector<std::vector<Config>> entries, exits;
  g_ids = ids;
  const double rss_before = peak_rss_mb();
  Run one, two;
  if (free_runs) {
    sample_endpoints(w, ids, ls::FilterChain<>(), entries, exits);
    const lc::LadderBuilder builder(w.sys, opt);
    one = run(builder, w, entries, exits, 1, repeat);
    if (two_threads) two = run(builder, w, entries, exits, 2, repeat);
  }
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
    auto measure = [&](const auto& filters) {
      std::vector<std::vector<Config>> ce, cx;
      sample_endpoints(w, ids, filters, ce, cx);
      const lc::LadderBuilder cbuilder(w.sys, opt, filters);
      coll = run(cbuilder, w, ce, cx, two_threads ? 2 : 1, collision_repeat);
    };
    if (beam_declared)
      measure(ls::FilterChain(DeclaredBeam{lcol::BeamChecker(world)}));
    else if (beam_only)
      measure(ls::FilterChain(lcol::BeamChecker(world)));
    else
      measure(ls::FilterChain(lcol::CollisionChecker(world), lcol::BeamChecker(world)));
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
  if (with_collision) std::printf(" | %7s %8s %9s", "pairs_c", "edges_c", "ms_c");
  std::printf("\n");
  std::size_t pairs = 0, pairs_c = 0, unreachable = 0;
  const lc::ContourReport none;  // the free run's columns when it was skipped
  for (std::size_t i = 0; i < w.contours.size(); ++i) {
    const auto& c = w.contours[i];
    const auto& r = free_runs ? one.reports[i] : none;
    pairs += r.finite_pairs;
    unreachable += r.finite_pairs == 0 ? 1 : 0;
    std::printf("%-4s %-6s %7.1f %6zu %6zu %8zu %7zu %6s %8.2f %8.1f", c.id().c_str(), c.closed() ? "closed" : "open",
                c.length() * 1e3, r.layers, r.nodes, r.edges_tested, r.finite_pairs,
                r.finite_pairs >= 86 && r.finite_pairs <= 9771 ? "in" : (r.finite_pairs < 86 ? "below" : "above"),
                r.seconds * 1e3, static_cast<double>(r.bytes) / 1024.0);
    if (with_collision) {
      pairs_c += coll.reports[i].finite_pairs;
      std::printf(" | %7zu %8zu %9.1f", coll.reports[i].finite_pairs, coll.reports[i].edges_tested,
                  coll.reports[i].seconds * 1e3);
    }
    if (free_runs && r.finite_pairs == 0) std::printf("  %s", r.reason.c_str());
    std::printf("\n");
  }
  if (free_runs) {
    std::size_t lo = static_cast<std::size_t>(-1), hi = 0;
    for (const auto& r : one.reports) {
      lo = std::min(lo, r.finite_pairs);
      hi = std::max(hi, r.finite_pairs);
    }
    std::printf("pairs: %zu in all, %zu ... %zu per contour (paper: 86 ... 9,771 of 10,000), %zu contours with none\n",
                pairs, lo, hi, unreachable);
    double sum_best = 0;  // per-contour minima: robust to a loaded machine
    for (const auto& r : one.reports) sum_best += r.seconds;
    std::printf("total (best of %d): %.3f s on 1 thread, %.3f s on 2 threads; %.3f s of contour builds on 1 thread "
                "(sum of per-contour bests)\n",
                repeat, one.seconds, two.seconds, sum_best);
    std::printf("peak RSS: %.1f MB (%.1f MB before the builds)\n", rss_after, rss_before);
  }
  if (with_collision)
    std::printf("with %s: %zu pairs, %.3f s on %d thread(s) (%.3f s of contour builds, best of %d)\n",
                beam_declared ? "the BeamChecker alone (declared)"
                : beam_only   ? "the BeamChecker alone"
                              : "collision (CollisionChecker + BeamChecker, meshes)",
                pairs_c,
                coll.seconds, two_threads ? 2 : 1, coll_one, collision_repeat);
  else
    std::printf("collision: not measured (laserseq::collision %s)\n",
#ifdef LASERSEQ_HAVE_COLLISION
                "skipped with --no-collision"
#else
                "is missing"
#endif
    );
  if (!dump_file.empty()) {
    std::FILE* f = std::fopen(dump_file.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", dump_file.c_str());
      return 1;
    }
    if (free_runs) dump(f, "free", w, one);
    if (free_runs && two_threads) dump(f, "free2", w, two);
    if (with_collision) dump(f, beam_only ? "beam" : "coll", w, coll);
    std::fclose(f);
  }
  return 0;
}
