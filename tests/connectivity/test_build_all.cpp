// build_all: the same results as one build per job, in job order, whatever the thread count; progress
// reports every job once; invalid jobs throw.

#include <gtest/gtest.h>

#include <cstddef>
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
