#pragma once
// Private: a static-partition parallel loop for the pipeline's steps. Each index's work must depend only
// on the index (its own seed), so the results are the same whatever the thread count.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace laserseq::sequencing::detail {

/// The number of worker threads for `requested` (0 = hardware concurrency), at most `work`.
inline unsigned worker_count(unsigned requested, std::size_t work) {
  unsigned t = requested == 0 ? std::max(1u, std::thread::hardware_concurrency()) : requested;
  if (work < t) t = static_cast<unsigned>(std::max<std::size_t>(work, 1));
  return t;
}

/// Calls body(i, worker) for i in [0, n) on `threads` workers (dynamic, in index order); `done(i)` is called
/// on the calling thread after each finished index, in completion order. The first exception is rethrown
/// after all workers stopped.
template <class Body, class Done>
void parallel_for(std::size_t n, unsigned threads, Body&& body, Done&& done) {
  const unsigned t = worker_count(threads, n);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      body(i, 0u);
      done(i);
    }
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::vector<std::size_t> finished;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto work = [&](unsigned w) {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        body(i, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      finished.push_back(i);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (unsigned w = 1; w < t; ++w) pool.emplace_back(work, w);
  // The calling thread works too, and reports what has finished between its own items.
  std::size_t reported = 0;
  for (;;) {
    const std::size_t i = next.fetch_add(1);
    if (i >= n || failed.load()) break;
    try {
      body(i, 0u);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      failed = true;
      break;
    }
    std::vector<std::size_t> batch;
    {
      std::lock_guard<std::mutex> lock(mu);
      finished.push_back(i);
      batch.assign(finished.begin() + static_cast<std::ptrdiff_t>(reported), finished.end());
      reported = finished.size();
    }
    for (const std::size_t k : batch) done(k);
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  for (std::size_t k = reported; k < finished.size(); ++k) done(finished[k]);
}

}  // namespace laserseq::sequencing::detail
