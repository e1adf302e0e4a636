// Numeric IK: on the KR 120 chain it finds the OPW solutions; on a redundant chain its solutions are valid.

#include <gtest/gtest.h>

#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/numeric_ik.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <numbers>

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using laserseq::Vec3;
using Q = Eigen::Matrix<double, 6, 1>;

bool contains(const lk::SolutionSet<6, 64>& sols, const Q& q, double tol) {
  for (const auto& s : sols) {
    if ((s - q).lpNorm<Eigen::Infinity>() <= tol) return true;
  }
  return false;
}

TEST(NumericIk, FindsTheOpwSolutionsOnTheKr120Chain) {
  const auto opw = lk::kuka_kr120r2500pro();
  lk::NumericIkOptions options;
  options.starts = 48;
  const lk::NumericIkRobot<6> numeric(lk::kr120r2500pro_chain(), options);
  auto ws = numeric.make_workspace();
  Rng rng(77);
  int found_all = 0;
  const int poses = 6;
  for (int k = 0; k < poses; ++k) {
    Q q;
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(opw.limits().lower[j], opw.limits().upper[j]);
    const Pose pose = opw.forward(q);
    lk::OpwModel::Solutions expected;
    lk::NumericIkRobot<6>::Solutions got;
    opw.inverse(pose, expected);
    numeric.inverse(pose, got, ws);
    ASSERT_FALSE(got.empty());
    // Every numeric solution is an OPW solution (the closed form is complete) ...
    for (const auto& s : got) EXPECT_TRUE(contains(expected, s, 1e-7)) << s.transpose();
    // ... and the original configuration is found.
    EXPECT_TRUE(contains(got, q, 1e-7)) << q.transpose();
    bool all = true;
    for (const auto& s : expected) all = all && contains(got, s, 1e-7);
    found_all += all ? 1 : 0;
  }
  // The starts are random: ask for every branch on most poses, not on all.
  EXPECT_GE(found_all, poses - 1);
}

TEST(NumericIk, IsDeterministicAndHonoursHints) {
  const lk::NumericIkRobot<6> numeric(lk::kr120r2500pro_chain(), lk::NumericIkOptions{.starts = 8});
  const auto opw = lk::kuka_kr120r2500pro();
  Q q;
  q << 0.4, -1.2, 0.9, 1.0, 0.6, -0.5;
  const Pose pose = opw.forward(q);
  lk::NumericIkRobot<6>::Solutions a, b, c;
  numeric.inverse(pose, a);
  numeric.inverse(pose, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  auto ws = numeric.make_workspace();
  const Q hint = q + Q::Constant(0.01);
  numeric.inverse(pose, c, ws, std::span<const Q>(&hint, 1));
  EXPECT_TRUE(contains(c, q, 1e-7));
}

TEST(NumericIk, RedundantChainSolutionsMeetThePose) {
  // KR 120 with an extra prismatic track under it: 7 joints.
  const auto kr = lk::kr120r2500pro_chain();
  std::array<lk::ChainJoint, 7> j;
  j[0] = {Pose::Identity(), Vec3::UnitX(), lk::JointType::kPrismatic};
  for (int i = 0; i < 6; ++i) j[static_cast<std::size_t>(i + 1)] = kr.joints()[static_cast<std::size_t>(i)];
  lk::JointLimits<7> l;
  l.lower << -1.0, kr.limits().lower;
  l.upper << 1.0, kr.limits().upper;
  l.max_velocity << 1.0, kr.limits().max_velocity;
  const lk::NumericIkRobot<7> robot(lk::SerialChain<7>(j, kr.tip(), l), lk::NumericIkOptions{.starts = 8});
  Eigen::Matrix<double, 7, 1> q;
  q << 0.3, 0.2, -1.1, 0.8, 0.5, 0.9, -0.3;
  const Pose pose = robot.forward(q);
  lk::NumericIkRobot<7>::Solutions sols;
  ASSERT_GT(robot.inverse(pose, sols), 0);
  for (const auto& s : sols) {
    EXPECT_TRUE(l.contains(s));
    EXPECT_LT((robot.forward(s).translation() - pose.translation()).norm(), 1e-9);
  }
}

TEST(NumericIk, UnreachablePoseAndBadOptions) {
  const lk::NumericIkRobot<6> numeric(lk::kr120r2500pro_chain(), lk::NumericIkOptions{.starts = 4});
  Pose far = Pose::Identity();
  far.translation() = Vec3(10, 0, 0);
  lk::NumericIkRobot<6>::Solutions sols;
  EXPECT_EQ(numeric.inverse(far, sols), 0);
  EXPECT_THROW(lk::NumericIkRobot<6>(lk::kr120r2500pro_chain(), lk::NumericIkOptions{.starts = 0}), laserseq::Error);
  lk::NumericIkOptions bad;
  bad.position_tolerance = -1;
  EXPECT_THROW(lk::NumericIkRobot<6>(lk::kr120r2500pro_chain(), bad), laserseq::Error);
}

}  // namespace
