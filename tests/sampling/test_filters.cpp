// Filter composition: the first rejecting filter is blamed, names are reported, predicates compose.

#include <gtest/gtest.h>

#include <laserseq/sampling.hpp>

namespace {

namespace ls = laserseq::sampling;
using Q = Eigen::Matrix<double, 3, 1>;

struct Unnamed {
  bool operator()(const Q& q) const noexcept { return q[2] < 1.0; }
};
static_assert(ls::ValidityChecker<Unnamed, Q>);
static_assert(ls::ValidityChecker<ls::JointLimitFilter<3>, Q>);

TEST(FilterChain, BlamesTheFirstRejectingFilter) {
  ls::JointLimitFilter<3> lim{laserseq::kinematics::JointLimits<3>::symmetric(2.0, 1.0)};
  int calls = 0;
  const ls::FilterChain chain(lim, ls::predicate([](const Q& q) { return q[0] >= 0; }, "x positive"),
                              ls::predicate([&calls](const Q&) { return ++calls, true; }), Unnamed{});
  static_assert(decltype(chain)::kSize == 4);
  EXPECT_EQ(chain.first_rejecting(Q(0.5, 0, 0)), 4u);
  EXPECT_TRUE(chain(Q(0.5, 0, 0)));
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(chain.first_rejecting(Q(3.0, 0, 0)), 0u);   // joint limits first
  EXPECT_EQ(chain.first_rejecting(Q(-1.0, 0, 0)), 1u);  // then the predicate
  EXPECT_EQ(chain.first_rejecting(Q(0.5, 0, 1.5)), 3u);
  EXPECT_EQ(calls, 3);  // short-circuit: the third filter ran only when the first two accepted
  const auto names = chain.names();
  EXPECT_EQ(names[0], "joint limits");
  EXPECT_EQ(names[1], "x positive");
  EXPECT_EQ(names[2], "user check");
  EXPECT_EQ(names[3], "unnamed filter");
}

TEST(FilterChain, EmptyChainAcceptsEverything) {
  const ls::FilterChain<> chain;
  EXPECT_EQ(chain.first_rejecting(Q(1e9, 0, 0)), 0u);
  EXPECT_TRUE(chain(Q(1e9, 0, 0)));
}

TEST(JointLimitFilter, ToleranceWidensTheLimits) {
  ls::JointLimitFilter<3> f{laserseq::kinematics::JointLimits<3>::symmetric(1.0, 1.0), 0.1};
  EXPECT_TRUE(f(Q(1.05, 0, 0)));
  EXPECT_FALSE(f(Q(1.15, 0, 0)));
}

}  // namespace
