#pragma once
// Two plans are the same plan: the same contours in the same order and direction, from the same entry
// points, with bit-identical configurations along every trajectory, and the same cycle time.

#include <gtest/gtest.h>

#include <cstddef>
#include <laserseq/io/plan_file.hpp>

namespace laserseq::testing {

inline void expect_same_plan(const io::PlanDescription& a, const io::PlanDescription& b) {
  ASSERT_EQ(a.sequence.size(), b.sequence.size());
  for (std::size_t k = 0; k < a.sequence.size(); ++k) {
    EXPECT_EQ(a.sequence[k].contour, b.sequence[k].contour);
    EXPECT_EQ(a.sequence[k].direction, b.sequence[k].direction);
    EXPECT_EQ(a.sequence[k].entry_sigma, b.sequence[k].entry_sigma);
    EXPECT_EQ(a.sequence[k].entry, b.sequence[k].entry);
    EXPECT_EQ(a.sequence[k].exit, b.sequence[k].exit);
    ASSERT_EQ(a.sequence[k].trajectory.size(), b.sequence[k].trajectory.size());
    for (std::size_t i = 0; i < a.sequence[k].trajectory.size(); ++i)
      EXPECT_EQ(a.sequence[k].trajectory[i].q, b.sequence[k].trajectory[i].q);
  }
  EXPECT_EQ(a.metrics.cycle_time, b.metrics.cycle_time);
}

}  // namespace laserseq::testing
