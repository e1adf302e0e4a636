// Serial chain: forward kinematics and link frames against the product of joint transforms, the Jacobian
// against finite differences, construction errors.

#include <gtest/gtest.h>

#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <laserseq/kinematics/serial_chain.hpp>
#include <laserseq/testing/jacobian.hpp>
#include <limits>
#include <numbers>

#include "random_joints.hpp"

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using laserseq::Vec3;

using laserseq::testing::finite_difference_jacobian;

// A 7-joint chain with two prismatic joints and skewed axes and origins.
lk::SerialChain<7> mixed_chain() {
  std::array<lk::ChainJoint, 7> j;
  Rng rng(5);
  for (int i = 0; i < 7; ++i) {
    auto& jt = j[static_cast<std::size_t>(i)];
    jt.origin = Pose::Identity();
    jt.origin.translation() = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0, 0.5));
    jt.origin.linear() =
        Eigen::AngleAxisd(rng.uniform(-1, 1), Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 1).normalized())
            .toRotationMatrix();
    jt.axis = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    jt.type = (i == 1 || i == 4) ? lk::JointType::kPrismatic : lk::JointType::kRevolute;
  }
  Pose tip = Pose::Identity();
  tip.translation() = Vec3(0.1, 0.0, 0.2);
  return lk::SerialChain<7>(j, tip, lk::JointLimits<7>::symmetric(std::numbers::pi, 1.0));
}

TEST(SerialChain, JacobianMatchesFiniteDifferencesOnTheKr120) {
  const auto chain = lk::kr120r2500pro_chain();
  Rng rng(11);
  for (int k = 0; k < 500; ++k) {
    Eigen::Matrix<double, 6, 1> q;
    for (int i = 0; i < 6; ++i) q[i] = rng.uniform(chain.limits().lower[i], chain.limits().upper[i]);
    const auto j = chain.jacobian(q);
    ASSERT_LT((j - finite_difference_jacobian(chain, q)).cwiseAbs().maxCoeff(), 1e-7) << q.transpose();
  }
}

TEST(SerialChain, JacobianMatchesFiniteDifferencesWithPrismaticJoints) {
  const auto chain = mixed_chain();
  EXPECT_FALSE(chain.revolute(1));
  EXPECT_TRUE(chain.revolute(2));
  Rng rng(12);
  for (int k = 0; k < 500; ++k) {
    Eigen::Matrix<double, 7, 1> q;
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(-3, 3);
    Pose p;
    lk::SerialChain<7>::Jacobian j;
    chain.forward_jacobian(q, p, j);
    ASSERT_TRUE(p.isApprox(chain.forward(q), 1e-15));
    ASSERT_LT((j - finite_difference_jacobian(chain, q)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

// Forward kinematics and link frames equal the textbook product origin_1·Rot(axis_1, q_1)·…·tip for every
// kind of joint the chain treats specially: axes along ±x, ±y, ±z or skewed, origins with and without
// rotation, revolute and prismatic.
TEST(SerialChain, ForwardMatchesTheProductOfJointTransforms) {
  Rng rng(13);
  const std::array<Vec3, 7> axes{Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(),
                                 Vec3::UnitZ(), -Vec3::UnitZ(), Vec3(0.3, -0.5, 0.8)};
  for (int trial = 0; trial < 40; ++trial) {
    std::array<lk::ChainJoint, 6> j;
    for (std::size_t i = 0; i < 6; ++i) {
      j[i].origin = Pose::Identity();
      j[i].origin.translation() = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0, 0.5));
      if (rng.uniform01() < 0.5)
        j[i].origin.linear() = Eigen::AngleAxisd(rng.uniform(-2, 2), Vec3(rng.uniform(-1, 1), 1, 0.5).normalized())
                                   .toRotationMatrix();
      j[i].axis = axes[rng.below(axes.size())];
      j[i].type = rng.uniform01() < 0.15 ? lk::JointType::kPrismatic : lk::JointType::kRevolute;
    }
    Pose tip = Pose::Identity();
    tip.translation() = Vec3(0.05, 0.02, 0.3);
    const lk::SerialChain<6> chain(j, tip, lk::JointLimits<6>::symmetric(std::numbers::pi, 1.0));
    for (int k = 0; k < 25; ++k) {
      Eigen::Matrix<double, 6, 1> q;
      for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-3, 3);
      Pose t = Pose::Identity();
      const auto frames = chain.link_frames(q);
      for (std::size_t i = 0; i < 6; ++i) {
        Pose motion = Pose::Identity();
        const Vec3 a = j[i].axis.normalized();
        if (j[i].type == lk::JointType::kRevolute)
          motion.linear() = Eigen::AngleAxisd(q[static_cast<int>(i)], a).toRotationMatrix();
        else
          motion.translation() = q[static_cast<int>(i)] * a;
        t = t * j[i].origin * motion;
        ASSERT_LT((frames[i + 1].matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-13) << trial << " " << i;
      }
      ASSERT_LT((chain.forward(q).matrix() - (t * tip).matrix()).cwiseAbs().maxCoeff(), 1e-13) << trial;
    }
  }
}

using laserseq::kinematics::testing::Q6;
using laserseq::kinematics::testing::random_q6;

TEST(LinkFrames, ComposeToTheTipAndFollowTheJoints) {
  const auto chain = lk::kr120r2500pro_chain();
  Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    const Q6 q = random_q6(rng);
    const auto f = chain.link_frames(q);
    EXPECT_TRUE(f[0].isApprox(Pose::Identity(), 0.0));
    for (int i = 0; i < 6; ++i) {
      const auto& jt = chain.joints()[static_cast<std::size_t>(i)];
      const Pose expect = f[static_cast<std::size_t>(i)] * jt.origin * Eigen::AngleAxisd(q[i], jt.axis);
      EXPECT_TRUE(f[static_cast<std::size_t>(i) + 1].isApprox(expect, 1e-14)) << k << " " << i;
    }
    EXPECT_TRUE((f[6] * chain.tip()).isApprox(chain.forward(q), 1e-14));
  }
  // Known frames at q = 0: link_3 at (1.5, 0, 0.675), the wrist links at (2.5, 0, 0.634), all unrotated.
  const auto z = chain.link_frames(Q6::Zero());
  EXPECT_TRUE(z[3].translation().isApprox(Vec3(1.5, 0, 0.675), 1e-15));
  EXPECT_TRUE(z[5].translation().isApprox(Vec3(2.5, 0, 0.634), 1e-15));
  for (const Pose& p : z) EXPECT_TRUE(p.linear().isIdentity(0.0));
}

TEST(SerialChain, PrismaticJointTranslatesAlongItsAxis) {
  std::array<lk::ChainJoint, 1> j{{{Pose::Identity(), Vec3(0, 0, 2), lk::JointType::kPrismatic}}};
  const lk::SerialChain<1> c(j, Pose::Identity(), lk::JointLimits<1>::symmetric(1.0, 1.0));
  EXPECT_LT((c.forward(Eigen::Matrix<double, 1, 1>(0.3)).translation() - Vec3(0, 0, 0.3)).norm(), 1e-15);
}

TEST(SerialChain, InvalidDescriptionsAreRejected) {
  std::array<lk::ChainJoint, 1> j{{{Pose::Identity(), Vec3::Zero(), lk::JointType::kRevolute}}};
  const auto l = lk::JointLimits<1>::symmetric(1.0, 1.0);
  EXPECT_THROW(lk::SerialChain<1>(j, Pose::Identity(), l), laserseq::Error);
  j[0].axis = Vec3::UnitZ();
  j[0].origin.linear() = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(lk::SerialChain<1>(j, Pose::Identity(), l), laserseq::Error);
  j[0].origin = Pose::Identity();
  auto bad = l;
  bad.lower[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lk::SerialChain<1>(j, Pose::Identity(), bad), laserseq::Error);
  EXPECT_NO_THROW(lk::SerialChain<1>(j, Pose::Identity(), l));
}

}  // namespace
