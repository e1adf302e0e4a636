#pragma once
// Private: the one parallel loop of laserseq (configurations, connectivity, the E-GTSP's penalty bound).
// One rule for every caller (docs/design.md, "Threads, cancellation and deadlines"):
// - work items are independent and their results depend on the item only (its own seed), so the results
//   do not depend on the thread count or the scheduling;
// - the stop condition is asked before every item is started; a running item is not interrupted here (its
//   body asks the condition itself where it runs long);
// - an exception from an item stops the handing out of items; once every worker has been joined, the
//   exception of the lowest-numbered item that threw is rethrown (an exception from `done` after that);
// - `done(i)` runs on the calling thread only, never concurrently, in completion order — what a progress
//   callback needs — and a `done` that throws is treated like an item that threw;
// - every thread is joined on every path: nothing here can end in std::terminate.

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "laserseq/core/stop.hpp"

namespace laserseq::detail {

/// The number of workers for `requested` threads (0 = the hardware's concurrency), at most `work` (and 1).
[[nodiscard]] inline unsigned worker_count(unsigned requested, std::size_t work) noexcept {
  unsigned t = requested == 0 ? std::max(1u, std::thread::hardware_concurrency()) : requested;
  if (work < t) t = static_cast<unsigned>(std::max<std::size_t>(work, 1));
  return t;
}

/// How a parallel loop ended.
struct ParallelRun {
  std::size_t completed = 0;                     ///< items whose body returned
  Interruption interrupted = Interruption::kNone;  ///< why items were left unstarted, if they were
  /// True when every item ran.
  [[nodiscard]] bool complete(std::size_t n) const noexcept { return completed == n; }
};

/// Calls body(i, worker) for every i in [0, n), on `threads` workers (see worker_count; worker in
/// [0, workers)), taking the items in the order `order` gives (every index once; empty: 0, 1, …), and
/// done(i) on the calling thread after each item (see the file comment for stopping and exceptions).
template <class Body, class Done>
ParallelRun parallel_for(std::size_t n, unsigned threads, const StopCondition& stop, Body&& body, Done&& done,
                         std::span<const std::size_t> order = {}) {
  ParallelRun run;
  const unsigned workers = worker_count(threads, n);
  auto item = [&](std::size_t k) { return order.empty() ? k : order[k]; };
  if (workers <= 1) {
    for (std::size_t k = 0; k < n; ++k) {
      if (const Interruption why = stop.check(); why != Interruption::kNone) {
        run.interrupted = why;
        return run;
      }
      body(item(k), 0u);
      ++run.completed;
      done(item(k));
    }
    return run;
  }

  std::mutex mutex;
  std::condition_variable changed;
  std::size_t next = 0;          // the next position in `order` to hand out
  bool abort = false;            // an item or `done` threw: hand out nothing more
  unsigned running = 0;          // workers that have not returned
  std::vector<std::size_t> finished;  // items finished and not yet reported
  std::size_t error_item = n;         // the lowest item that threw
  std::exception_ptr error, done_error;
  Interruption interrupted = Interruption::kNone;

  auto work = [&](unsigned w) {
    for (;;) {
      std::size_t i = 0;
      {
        std::lock_guard lock(mutex);
        if (abort || next >= n) break;
        if (const Interruption why = stop.check(); why != Interruption::kNone) {
          interrupted = why;
          break;
        }
        i = item(next++);
      }
      try {
        body(i, w);
      } catch (...) {
        std::lock_guard lock(mutex);
        abort = true;
        if (i < error_item) {
          error_item = i;
          error = std::current_exception();
        }
        break;
      }
      {
        std::lock_guard lock(mutex);
        finished.push_back(i);
      }
      changed.notify_one();
    }
    {
      std::lock_guard lock(mutex);
      --running;
    }
    changed.notify_one();
  };

  std::vector<std::thread> pool;
  pool.reserve(workers);
  {
    // Joins whatever was started, also when starting a thread throws.
    struct Joiner {
      std::vector<std::thread>& pool;
      std::mutex& mutex;
      bool& abort;
      ~Joiner() {
        {
          std::lock_guard lock(mutex);
          abort = true;
        }
        for (auto& t : pool)
          if (t.joinable()) t.join();
      }
    } joiner{pool, mutex, abort};
    for (unsigned w = 0; w < workers; ++w) {
      {
        std::lock_guard lock(mutex);
        ++running;
      }
      try {
        pool.emplace_back(work, w);
      } catch (...) {
        std::lock_guard lock(mutex);
        --running;
        if (pool.empty()) throw;  // not even one worker: nothing ran (the Joiner has nothing to join)
        break;                    // fewer workers than asked: the others take the items
      }
    }
    // Report finished items as they come, until every worker has returned.
    std::vector<std::size_t> batch;
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait(lock, [&] { return !finished.empty() || running == 0; });
      batch.swap(finished);
      const bool last = running == 0;
      lock.unlock();
      for (const std::size_t i : batch) {
        ++run.completed;
        if (done_error) continue;
        try {
          done(i);
        } catch (...) {
          done_error = std::current_exception();
          std::lock_guard inner(mutex);
          abort = true;
        }
      }
      batch.clear();
      lock.lock();
      if (last && finished.empty()) break;
    }
  }
  if (error) std::rethrow_exception(error);
  if (done_error) std::rethrow_exception(done_error);
  run.interrupted = run.completed == n ? Interruption::kNone : interrupted;
  return run;
}

}  // namespace laserseq::detail
