#pragma once
/// @file
/// The connectivity of many contours at once, in parallel over contours, deterministically.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "laserseq/connectivity/ladder.hpp"
#include "laserseq/core/detail/parallel.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/stop.hpp"
#include "laserseq/geometry/contour.hpp"

namespace laserseq::connectivity {

/// One contour to build: the contour (world frame), its entry and exit configurations and the seed. Holds
/// pointers and spans only: what they refer to must outlive `build_all`. A plain value type.
template <class Config>
struct ConnectivityJob {
  const geometry::Contour* contour = nullptr;  ///< the contour, processed from σ = 0 to σ = 1
  std::span<const Config> entries;             ///< configurations valid at σ = 0
  std::span<const Config> exits;               ///< configurations valid at σ = 1
  std::uint64_t seed = 0;                      ///< fixes the layer samples

  /// An empty job (no contour: build_all rejects it).
  ConnectivityJob() = default;
  /// A job for `c`.
  ConnectivityJob(const geometry::Contour& c, std::span<const Config> entry_configs,
                  std::span<const Config> exit_configs, std::uint64_t job_seed)
      : contour(&c), entries(entry_configs), exits(exit_configs), seed(job_seed) {}
};

/// Builds every job with `builder` on `threads` threads (0: the hardware's concurrency) and returns the
/// results in job order. The results do not depend on the thread count. Contours are shared out one at a
/// time, longest first (shortest first when `stop` has a deadline, so that as many as possible finish); when
/// there are more threads than jobs, a contour's entry and exit sides are swept at once. `progress(done, total)`, when given, is called once per finished job with `done` counting
/// 1 … total, on the calling thread only (never concurrently) — keep it short.
///
/// Stopping: `stop` is asked before every job and, inside a build, before every layer; a job it stopped
/// (or never started) has an empty matrix and `report().interrupted` set. Throws laserseq::Error for a job
/// without a contour; rethrows the exception of the lowest-numbered job that threw (invalid entries or
/// exits, see LadderBuilder::build, or a user's filter or sampler), or of `progress`, once every thread has
/// stopped.
template <class System, class Filters, class Policy>
std::vector<ContourConnectivity<System>> build_all(const LadderBuilder<System, Filters, Policy>& builder,
                                                   std::span<const ConnectivityJob<typename System::Config>> jobs,
                                                   unsigned threads,
                                                   const std::function<void(std::size_t, std::size_t)>& progress = {},
                                                   const StopCondition& stop = {}) {
  const std::size_t n = jobs.size();
  for (std::size_t i = 0; i < n; ++i)
    if (jobs[i].contour == nullptr) throw Error("connectivity::build_all: job " + std::to_string(i) + " has no contour");
  std::vector<ContourConnectivity<System>> out(n);
  if (n == 0) return out;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const unsigned workers = laserseq::detail::worker_count(threads, n);
  const unsigned per_job = workers < threads ? 2u : 1u;

  // Longest contours first, so that a long one does not start last; under a deadline shortest first, so that
  // as many contours as possible are built by then (the order changes no result, only which finish).
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const bool shortest_first = stop.deadline().has_value();
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double la = jobs[a].contour->length(), lb = jobs[b].contour->length();
    return shortest_first ? la < lb : la > lb;
  });
  std::size_t done = 0;
  std::vector<char> built(n, 0);  // written by the worker of each job, read after they are joined
  const laserseq::detail::ParallelRun run = laserseq::detail::parallel_for(
      n, workers, stop,
      [&](std::size_t i, unsigned) {
        const auto& job = jobs[i];
        out[i] = builder.build(*job.contour, job.entries, job.exits, job.seed, per_job, stop);
        built[i] = 1;
      },
      [&](std::size_t) {
        if (progress) progress(++done, n);
      },
      order);
  if (!run.complete(n))
    for (std::size_t i = 0; i < n; ++i)
      if (!built[i]) out[i] = ContourConnectivity<System>::interrupted_result(run.interrupted);
  return out;
}

}  // namespace laserseq::connectivity
