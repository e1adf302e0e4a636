// build_all: the same results as one build per job, in job order, whatever the thread count; progress
// reports every job once; invalid jobs throw.

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <stop_token>
#include <string_view>
#include <laserseq/connectivity.hpp>
#include <mutex>
#include <set>
#include <span>
#include <vector>

#include "connectivity/ladder_oracle.hpp"

namespace {

using namespace ladder_oracle;  // NOLINT: the test's own oracle namespace

struct Jobs {
  std::vector<const lg::Contour*> contours;
  std::vector<std::vector<Config>> entries, exits;
  std::vector<lc::ConnectivityJob<Config>> jobs;
  explicit Jobs(const std::vector<std::string>& ids) {
    const auto& ref = reference();
    for (std::size_t i = 0; i < ids.size(); ++i) {
      contours.push_back(&ref.contour(ids[i]));
      entries.push_back(entries_of(ref.sys, *contours.back(), 20, 100 + i));
      exits.push_back(exits_of(ref.sys, *contours.back(), 20, 200 + i));
    }
    for (std::size_t i = 0; i < ids.size(); ++i) jobs.emplace_back(*contours[i], entries[i], exits[i], 300 + i);
  }
  [[nodiscard]] std::span<const lc::ConnectivityJob<Config>> span() const { return jobs; }
};

TEST(BuildAll, SameAsOneBuildPerJobWhateverTheThreads) {
  const Jobs j({"o09", "c04", "o05", "c12", "o02"});
  const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{});
  const auto one = lc::build_all(builder, j.span(), 1);
  const auto two = lc::build_all(builder, j.span(), 2);
  const auto many = lc::build_all(builder, j.span(), 8);  // more threads than jobs: both sides of a contour at once
  const auto hw = lc::build_all(builder, j.span(), 0);
  ASSERT_EQ(one.size(), j.jobs.size());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < j.jobs.size(); ++i) {
    const auto& job = j.jobs[i];
    const auto single = builder.build(*job.contour, job.entries, job.exits, job.seed);
    EXPECT_EQ(one[i].matrix().costs(), single.matrix().costs()) << i;
    EXPECT_EQ(two[i].matrix().costs(), single.matrix().costs()) << i;
    EXPECT_EQ(many[i].matrix().costs(), single.matrix().costs()) << i;
    EXPECT_EQ(hw[i].matrix().costs(), single.matrix().costs()) << i;
    EXPECT_EQ(two[i].report().nodes, single.report().nodes) << i;
    EXPECT_EQ(one[i].matrix().entries(), job.entries.size());
    pairs += one[i].matrix().finite_pairs();
    // The results own what trajectory extraction needs.
    for (std::size_t e = 0; e < job.entries.size(); ++e)
      for (std::size_t x = 0; x < job.exits.size(); ++x)
        if (two[i].matrix().reachable(e, x)) {
          const auto t = two[i].trajectory(e, x);
          ASSERT_TRUE(t.has_value());
          EXPECT_TRUE(t->q.front() == job.entries[e]);
          EXPECT_TRUE(t->q.back() == job.exits[x]);
          e = job.entries.size() - 1;  // one per job is enough
          break;
        }
  }
  EXPECT_GT(pairs, 0u);
}

TEST(BuildAll, ProgressCountsEveryJobOnce) {
  const Jobs j({"o09", "c04", "o02", "o04"});
  const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{});
  std::vector<std::size_t> done;
  std::set<std::size_t> totals;
  const auto r = lc::build_all(builder, j.span(), 2, [&](std::size_t d, std::size_t total) {
    done.push_back(d);  // called under build_all's mutex: no lock needed here
    totals.insert(total);
  });
  ASSERT_EQ(r.size(), 4u);
  ASSERT_EQ(done.size(), 4u);
  for (std::size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i], i + 1);
  EXPECT_EQ(totals, std::set<std::size_t>{4});
}

TEST(BuildAll, NoJobsAndInvalidJobs) {
  const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{});
  EXPECT_TRUE(lc::build_all(builder, std::span<const lc::ConnectivityJob<Config>>{}, 2).empty());
  Jobs j({"o09", "c04"});
  j.jobs.push_back(lc::ConnectivityJob<Config>{});  // no contour
  EXPECT_THROW((void)lc::build_all(builder, j.span(), 2), laserseq::Error);
  // A job whose entries are not on its contour: the builder's error comes through.
  Jobs k({"o09", "c04", "o05"});
  k.jobs[1].entries = k.exits[0];
  try {
    (void)lc::build_all(builder, k.span(), 2);
    ADD_FAILURE() << "no throw";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("c04"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

// A filter that throws at its n-th call (counted over every thread), to see that the exception comes out of
// build_all on the calling thread, with every worker joined (no std::terminate), with 1, 2 and 3 threads.
struct ThrowingFilter {
  std::shared_ptr<std::atomic<long>> calls = std::make_shared<std::atomic<long>>(0);
  long at = 1000;
  bool operator()(const Config&) const {
    if (calls->fetch_add(1) == at) throw std::runtime_error("filter broke");
    return true;
  }
  [[nodiscard]] std::string_view name() const noexcept { return "throwing"; }
};

TEST(BuildAll, AFilterThatThrowsInAnyThreadComesOutAsItsException) {
  const Jobs j({"o09", "c04", "o05", "o02"});
  for (const unsigned threads : {1u, 2u, 3u}) {
    for (const long at : {0L, 500L, 20'000L}) {
      const ls::FilterChain chain(ThrowingFilter{std::make_shared<std::atomic<long>>(0), at});
      const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{}, chain);
      try {
        (void)lc::build_all(builder, j.span(), threads);
        ADD_FAILURE() << "no throw with " << threads << " threads at call " << at;
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "filter broke");
      }
    }
  }
}

TEST(BuildAll, AProgressCallbackThatThrowsStopsTheBuild) {
  const Jobs j({"o09", "c04", "o05", "o02"});
  const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{});
  for (const unsigned threads : {1u, 2u, 3u}) {
    EXPECT_THROW((void)lc::build_all(builder, j.span(), threads,
                                     [](std::size_t done, std::size_t) {
                                       if (done == 2) throw std::logic_error("stop here");
                                     }),
                 std::logic_error);
  }
}

// A filter that requests the stop at its n-th call, so that the cancellation arrives while builds run.
struct CancellingFilter {
  std::shared_ptr<std::stop_source> cancel;
  std::shared_ptr<std::atomic<long>> calls = std::make_shared<std::atomic<long>>(0);
  long at = 0;
  bool operator()(const Config&) const {
    if (calls->fetch_add(1) == at) cancel->request_stop();
    return true;
  }
};

TEST(BuildAll, CancellationLeavesTheUnbuiltJobsMarked) {
  const Jobs j({"o09", "c04", "o05", "o02", "c12"});
  // One thread: a stop requested after the first job's progress report leaves exactly the others unbuilt.
  {
    const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{});
    std::stop_source cancel;
    const auto r = lc::build_all(
        builder, j.span(), 1,
        [&](std::size_t done, std::size_t) {
          if (done == 1) cancel.request_stop();
        },
        laserseq::StopCondition(cancel.get_token()));
    std::size_t built = 0;
    for (const auto& c : r) built += c.report().interrupted == laserseq::Interruption::kNone ? 1 : 0;
    EXPECT_EQ(built, 1u);
  }
  // Several threads: a stop requested from inside the builds (a filter) interrupts the running ones and
  // leaves the unstarted ones marked; whatever was built to the end is a whole result.
  for (const unsigned threads : {2u, 3u}) {
    auto cancel = std::make_shared<std::stop_source>();
    const ls::FilterChain chain(CancellingFilter{cancel, std::make_shared<std::atomic<long>>(0), 2000});
    const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{}, chain);
    const auto r = lc::build_all(builder, j.span(), threads, {}, laserseq::StopCondition(cancel->get_token()));
    ASSERT_EQ(r.size(), j.jobs.size());
    std::size_t built = 0, interrupted = 0;
    for (const auto& c : r) {
      if (c.report().interrupted == laserseq::Interruption::kNone) {
        ++built;
        EXPECT_GT(c.matrix().finite_pairs(), 0u);
      } else {
        ++interrupted;
        EXPECT_EQ(c.report().interrupted, laserseq::Interruption::kCancelled);
        EXPECT_EQ(c.matrix().finite_pairs(), 0u);
        EXPECT_FALSE(c.report().reason.empty());
      }
    }
    EXPECT_GE(interrupted, j.jobs.size() - threads) << threads;
    EXPECT_EQ(built + interrupted, j.jobs.size());
  }
  // A condition that has already stopped builds nothing.
  const lc::LadderBuilder builder(reference().sys, lc::LadderOptions{});
  std::stop_source cancelled;
  cancelled.request_stop();
  const auto none = lc::build_all(builder, j.span(), 2, {}, laserseq::StopCondition(cancelled.get_token()));
  for (const auto& c : none) EXPECT_EQ(c.report().interrupted, laserseq::Interruption::kCancelled);
  // A deadline in the past likewise, with its own reason.
  const auto late = lc::build_all(builder, j.span(), 2, {}, laserseq::StopCondition().with_timeout(0.0));
  for (const auto& c : late) EXPECT_EQ(c.report().interrupted, laserseq::Interruption::kDeadline);
}

}  // namespace
