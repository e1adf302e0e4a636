// The one parallel loop (core/detail/parallel.hpp) and the stop condition: every item once, `done` on the
// calling thread only, the lowest-numbered item's exception after every worker is joined, an exception of
// `done` likewise, no item started once the condition says stop — with 1, 2, 3 and 8 threads.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <string>
#include <laserseq/core/detail/parallel.hpp>
#include <laserseq/core/stop.hpp>
#include <mutex>
#include <set>
#include <stdexcept>
#include <stop_token>
#include <thread>
#include <vector>

namespace {

using laserseq::Interruption;
using laserseq::StopCondition;
using laserseq::detail::parallel_for;

TEST(StopCondition, CancellationDeadlineAndNeither) {
  EXPECT_EQ(StopCondition().check(), Interruption::kNone);
  EXPECT_EQ(StopCondition().with_timeout(std::numeric_limits<double>::infinity()).check(), Interruption::kNone);
  EXPECT_FALSE(StopCondition().with_timeout(std::numeric_limits<double>::quiet_NaN()).deadline().has_value());
  EXPECT_EQ(StopCondition().with_timeout(0.0).check(), Interruption::kDeadline);
  EXPECT_EQ(StopCondition().with_timeout(-3.0).check(), Interruption::kDeadline);
  EXPECT_EQ(StopCondition().with_timeout(100.0).check(), Interruption::kNone);
  EXPECT_GT(StopCondition().with_timeout(100.0).seconds_left(), 99.0);
  std::stop_source s;
  const StopCondition c(s.get_token());
  EXPECT_EQ(c.check(), Interruption::kNone);
  s.request_stop();
  EXPECT_EQ(c.check(), Interruption::kCancelled);
  EXPECT_EQ(c.with_timeout(0.0).check(), Interruption::kCancelled);  // cancellation is named first
  // The earlier deadline wins.
  const auto far = StopCondition().with_timeout(100.0);
  EXPECT_LT(far.with_timeout(1.0).seconds_left(), 2.0);
  EXPECT_GT(far.with_timeout(1000.0).seconds_left(), 99.0);
}

TEST(ParallelFor, EveryItemOnceAndDoneOnTheCallingThread) {
  for (const unsigned threads : {1u, 2u, 3u, 8u}) {
    const std::size_t n = 200;
    std::vector<std::atomic<int>> hits(n);
    std::vector<std::size_t> done;
    const auto caller = std::this_thread::get_id();
    bool done_elsewhere = false;
    const auto run = parallel_for(
        n, threads, StopCondition(), [&](std::size_t i, unsigned w) {
          EXPECT_LT(w, threads);
          hits[i].fetch_add(1);
        },
        [&](std::size_t i) {
          done_elsewhere = done_elsewhere || std::this_thread::get_id() != caller;
          done.push_back(i);
        });
    EXPECT_TRUE(run.complete(n));
    EXPECT_EQ(run.interrupted, Interruption::kNone);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << i;
    EXPECT_EQ(std::set<std::size_t>(done.begin(), done.end()).size(), n);
    EXPECT_FALSE(done_elsewhere);
  }
}

TEST(ParallelFor, TheLowestThrowingItemsExceptionAfterEveryWorkerJoined) {
  for (const unsigned threads : {1u, 2u, 3u, 8u}) {
    std::atomic<int> running{0};
    try {
      (void)parallel_for(
          64, threads, StopCondition(),
          [&](std::size_t i, unsigned) {
            running.fetch_add(1);
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            running.fetch_sub(1);
            if (i == 5 || i == 9) throw std::runtime_error("item " + std::to_string(i));
          },
          [](std::size_t) {});
      ADD_FAILURE() << "no throw";
    } catch (const std::runtime_error& e) {
      // Items are handed out in order and a started item always finishes, so item 5 has run (and thrown)
      // whenever item 9 has: its exception is the one that comes out.
      EXPECT_STREQ(e.what(), "item 5");
    }
    EXPECT_EQ(running.load(), 0);  // every worker has returned
  }
}

TEST(ParallelFor, AThrowingDoneStopsTheLoopAndComesOut) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    std::atomic<std::size_t> ran{0};
    EXPECT_THROW((void)parallel_for(
                     1000, threads, StopCondition(),
                     [&](std::size_t, unsigned) {
                       ran.fetch_add(1);
                       std::this_thread::sleep_for(std::chrono::microseconds(50));
                     },
                     [](std::size_t) { throw std::logic_error("progress broke"); }),
                 std::logic_error);
    EXPECT_LT(ran.load(), 1000u) << threads;
  }
}

TEST(ParallelFor, StopsHandingOutItemsWhenCancelled) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    std::stop_source cancel;
    std::atomic<std::size_t> ran{0};
    const auto run = parallel_for(
        1000, threads, StopCondition(cancel.get_token()),
        [&](std::size_t, unsigned) {
          if (ran.fetch_add(1) == 10) cancel.request_stop();
        },
        [](std::size_t) {});
    EXPECT_FALSE(run.complete(1000));
    EXPECT_EQ(run.interrupted, Interruption::kCancelled);
    EXPECT_LE(ran.load(), 10u + threads);
    EXPECT_EQ(run.completed, ran.load());
  }
  const auto late = parallel_for(10, 2, StopCondition().with_timeout(0.0), [](std::size_t, unsigned) {}, [](std::size_t) {});
  EXPECT_EQ(late.completed, 0u);
  EXPECT_EQ(late.interrupted, Interruption::kDeadline);
}

TEST(ParallelFor, TakesItemsInTheGivenOrder) {
  const std::vector<std::size_t> order{3, 1, 4, 0, 2};
  std::vector<std::size_t> seen;
  (void)parallel_for(5, 1, StopCondition(), [&](std::size_t i, unsigned) { seen.push_back(i); }, [](std::size_t) {},
                     order);
  EXPECT_EQ(seen, order);
}

}  // namespace
