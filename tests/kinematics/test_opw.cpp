// OPW model: the KR 120 R2500 pro against its URDF, and FK → IK → FK round trips for every parameter set.

#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/opw.hpp>
#include <laserseq/kinematics/opw_chain.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "random_joints.hpp"
#include "urdf_chain.hpp"

namespace {

namespace lk = laserseq::kinematics;
using laserseq::Pose;
using laserseq::Rng;
using laserseq::Vec3;
using Q = lk::OpwModel::Joints;
constexpr double kPi = std::numbers::pi;

const std::string kUrdf = std::string(LASERSEQ_SHARED_DATA_DIR) + "/robots/kuka_kr120r2500pro/kr120r2500pro.urdf";

double angle_between(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

Q random_in(Rng& rng, const lk::JointLimits<6>& l) {
  Q q;
  for (int j = 0; j < 6; ++j) q[j] = rng.uniform(l.lower[j], l.upper[j]);
  return q;
}

// True when a and b are the same configuration, or, at (near) a wrist singularity, the same up to the
// wrist's null space: then only θ4 + θ6 (θ5 ≈ 0) or θ4 − θ6 (θ5 ≈ ±π) is defined.
bool same_configuration(const lk::OpwParameters& p, const Q& a, const Q& b, double tol) {
  if ((a - b).lpNorm<Eigen::Infinity>() <= tol) return true;
  auto theta = [&](const Q& q, int j) { return q[j] * p.signs[j] - p.offsets[j]; };
  const double t5 = theta(a, 4);
  if (std::abs(std::sin(t5)) > 1e-4) return false;
  for (int j : {0, 1, 2}) {
    if (std::abs(a[j] - b[j]) > tol) return false;
  }
  const double sgn = std::cos(t5) > 0 ? 1.0 : -1.0;
  const double inv_a = theta(a, 3) + sgn * theta(a, 5), inv_b = theta(b, 3) + sgn * theta(b, 5);
  const double d = std::remainder(inv_a - inv_b, 2 * kPi);
  return std::abs(d) <= tol && std::abs(std::sin(theta(b, 4))) <= 1e-4 + tol;
}

struct ParameterSet {
  std::string name;
  lk::OpwParameters p;
  lk::JointLimits<6> limits;
};

// The KR 120 with its own limits; the other sets (which have no limits in the data) with test limits that
// reach every branch and make a4 and a6 wider than 2π.
std::vector<ParameterSet> parameter_sets() {
  std::vector<ParameterSet> sets;
  for (const auto& r : lk::opw_parameter_sets()) {
    lk::JointLimits<6> l;
    if (r.name == "KUKA KR 120 R2500 pro") {
      l = lk::kr120r2500pro_limits();
    } else {
      const double w = 350.0 * kPi / 180.0;
      l.lower << -kPi, -kPi, -kPi, -w, -kPi, -w;
      l.upper << kPi, kPi, kPi, w, kPi, w;
    }
    sets.push_back({std::string(r.name), r.parameters, l});
  }
  return sets;
}

TEST(Kr120, ZeroAndHomePosesOfTheDataReadme) {
  const auto robot = lk::kuka_kr120r2500pro();
  const Pose zero = robot.forward(Q::Zero());
  EXPECT_LT((zero.translation() - Vec3(2.715, 0, 0.634)).norm(), 1e-12);
  EXPECT_LT((zero.linear().col(2) - Vec3::UnitX()).norm(), 1e-12);
  Q home;
  home << 0, -kPi / 2, kPi / 2, 0, 0, 0;
  EXPECT_LT((robot.forward(home).translation() - Vec3(1.565, 0, 1.784)).norm(), 1e-12);
}

TEST(Kr120, ForwardEqualsTheUrdfChainTool0) {
  const auto urdf = laserseq::test::urdf_chain<6>(kUrdf, "base_link", "tool0", lk::kr120r2500pro_limits());
  const auto robot = lk::kuka_kr120r2500pro();
  const auto chain = lk::kr120r2500pro_chain();
  // The URDF writes the tool0 rotation as 1.57079632679 (π/2 to 12 digits): 5e-12 is the file's precision.
  constexpr double kFileTolerance = 1e-11;
  EXPECT_LT((robot.forward(Q::Zero()).matrix() - urdf.forward(Q::Zero()).matrix()).cwiseAbs().maxCoeff(),
            kFileTolerance);
  Rng rng(2024);
  double worst_opw = 0, worst_chain = 0, worst_opw_chain = 0;
  for (int i = 0; i < 10000; ++i) {
    Q q;
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-2 * kPi, 2 * kPi);
    const Eigen::Matrix4d oracle = urdf.forward(q).matrix();
    worst_opw = std::max(worst_opw, (robot.forward(q).matrix() - oracle).cwiseAbs().maxCoeff());
    worst_chain = std::max(worst_chain, (chain.forward(q).matrix() - oracle).cwiseAbs().maxCoeff());
    worst_opw_chain =
        std::max(worst_opw_chain, (chain.forward(q).matrix() - robot.forward(q).matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_opw, kFileTolerance);
  EXPECT_LT(worst_chain, kFileTolerance);
  EXPECT_LT(worst_opw_chain, 1e-13);  // the hand-written chain uses π/2 exactly
}

TEST(Kr120, LimitsAreTheDataReadmeFigures) {
  const auto l = lk::kuka_kr120r2500pro().limits();
  constexpr double d = kPi / 180;
  EXPECT_DOUBLE_EQ(l.lower[1], -140 * d);
  EXPECT_DOUBLE_EQ(l.upper[1], -5 * d);
  EXPECT_DOUBLE_EQ(l.upper[2], 155 * d);
  EXPECT_DOUBLE_EQ(l.upper[3], 350 * d);
  EXPECT_DOUBLE_EQ(l.max_velocity[5], 284 * d);
  EXPECT_EQ(lk::kuka_kr120r2500pro().max_solutions(), 64u);  // 8 branches × 2 copies of a1, a4, a6
}

class OpwRoundTrip : public ::testing::TestWithParam<int> {
 protected:
  ParameterSet set_ = parameter_sets()[static_cast<std::size_t>(GetParam())];
  lk::OpwModel robot_{set_.p, set_.limits};

  // FK → IK → FK on q: every solution reproduces the pose, the original is among them.
  void round_trip(const Q& q) {
    const Pose pose = robot_.forward(q);
    lk::OpwModel::Solutions sols;
    const int n = robot_.inverse(pose, sols);
    ASSERT_FALSE(sols.overflowed());
    ASSERT_LE(static_cast<std::size_t>(n), robot_.max_solutions());
    bool found = false;
    for (const auto& s : sols) {
      ASSERT_TRUE(set_.limits.contains(s));
      const Pose ps = robot_.forward(s);
      ASSERT_LE((ps.translation() - pose.translation()).norm(), 1e-9) << set_.name << ": " << s.transpose();
      ASSERT_LE(angle_between(ps, pose), 1e-9) << set_.name << ": " << s.transpose();
      found = found || same_configuration(set_.p, q, s, 1e-8);
    }
    ASSERT_TRUE(found) << set_.name << ": q = " << q.transpose() << " not among " << n << " solutions";
  }
};

TEST_P(OpwRoundTrip, TenThousandRandomConfigurations) {
  Rng rng(100 + static_cast<std::uint64_t>(GetParam()));
  for (int i = 0; i < 10000; ++i) {
    ASSERT_NO_FATAL_FAILURE(round_trip(random_in(rng, set_.limits)));
  }
}

TEST_P(OpwRoundTrip, NearTheWristSingularity) {
  Rng rng(200 + static_cast<std::uint64_t>(GetParam()));
  for (int i = 0; i < 2000; ++i) {
    Q q = random_in(rng, set_.limits);
    const int k = rng.uniform_int(1, 16);
    // θ5 = q5·sign5 − offset5 = ±10^-k, or exactly 0.
    const double t5 = k == 16 ? 0.0 : (rng.below(2) ? 1.0 : -1.0) * std::pow(10.0, -k);
    q[4] = (t5 + set_.p.offsets[4]) * set_.p.signs[4];
    if (!set_.limits.contains(q)) continue;
    ASSERT_NO_FATAL_FAILURE(round_trip(q));
  }
}

TEST_P(OpwRoundTrip, EveryExistingBranchReproducesThePose) {
  Rng rng(300 + static_cast<std::uint64_t>(GetParam()));
  lk::OpwModel::Branches b;
  for (int i = 0; i < 2000; ++i) {
    Q q;
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-kPi, kPi);
    const Pose pose = robot_.forward(q);
    const unsigned mask = robot_.branches(pose, b);
    ASSERT_NE(mask, 0u);
    for (int k = 0; k < 8; ++k) {
      if (!((mask >> k) & 1u)) {
        ASSERT_TRUE(b[static_cast<std::size_t>(k)].hasNaN());
        continue;
      }
      const Pose pk = robot_.forward(b[static_cast<std::size_t>(k)]);
      ASSERT_LE((pk.translation() - pose.translation()).norm(), 1e-9);
      ASSERT_LE(angle_between(pk, pose), 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllParameterSets, OpwRoundTrip, ::testing::Range(0, 8), [](const auto& param_info) {
  std::string n = parameter_sets()[static_cast<std::size_t>(param_info.param)].name;
  for (auto& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return n;
});

using laserseq::kinematics::testing::Q6;
using laserseq::kinematics::testing::random_q6;

TEST(OpwChain, TipIsOpwForwardForEveryParameterSet) {
  Rng rng(2);
  const auto limits = lk::JointLimits<6>::symmetric(4.0, 1.0);
  for (const auto& set : lk::opw_parameter_sets()) {
    const lk::OpwModel model(set.parameters, limits);
    const auto chain = lk::opw_chain(set.parameters, limits);
    for (int k = 0; k < 500; ++k) {
      const Q6 q = random_q6(rng, 4.0);
      const Pose a = chain.forward(q), b = model.forward(q);
      EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-9) << set.name << " " << k;
    }
  }
}

TEST(OpwChain, Kr120FramesAreTheUrdfFrames) {
  const auto urdf = lk::kr120r2500pro_chain();
  const auto chain = lk::opw_chain(lk::kr120r2500pro_parameters(), lk::kr120r2500pro_limits());
  for (int i = 0; i < 6; ++i) {
    const auto& a = chain.joints()[static_cast<std::size_t>(i)];
    const auto& b = urdf.joints()[static_cast<std::size_t>(i)];
    EXPECT_TRUE(a.origin.isApprox(b.origin, 1e-15)) << i;
    EXPECT_TRUE(a.axis.isApprox(b.axis, 1e-15)) << i;
  }
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const Q6 q = random_q6(rng);
    const auto fa = chain.link_frames(q), fb = urdf.link_frames(q);
    for (std::size_t i = 0; i < fa.size(); ++i)
      EXPECT_LE((fa[i].matrix() - fb[i].matrix()).cwiseAbs().maxCoeff(), 1e-12) << k << " " << i;
  }
}

TEST(Opw, BranchesOutOfReachAreDropped) {
  const auto robot = lk::kuka_kr120r2500pro();
  lk::OpwModel::Branches b;
  // Wrist centre 2.0 m in front of axis 1 at shoulder height: the front shoulder reaches it (1.65 m from
  // axis 2), the back shoulder would need 2.35 m > c2 + |(a2, c3)| = 2.15 m.
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix();  // flange z along +x
  pose.translation() = Vec3(2.0 + 0.215, 0.0, 0.675);
  const unsigned mask = robot.branches(pose, b);
  EXPECT_EQ(mask, 0x0Fu);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((robot.forward(b[static_cast<std::size_t>(k)]).matrix() - pose.matrix()).norm(), 1e-12);
  }
  // Out of reach altogether.
  pose.translation() = Vec3(3.0, 0.0, 0.675);
  EXPECT_EQ(robot.branches(pose, b), 0u);
  lk::OpwModel::Solutions sols;
  EXPECT_EQ(robot.inverse(pose, sols), 0);
}

TEST(Opw, CopiesOfWideJointsAreSolutionsToo) {
  const auto robot = lk::kuka_kr120r2500pro();
  Q q;
  q << 0.1, -1.0, 0.5, 3.0, 0.8, -4.0;  // a4 − 2π and a6 + 2π are inside ±350° as well
  lk::OpwModel::Solutions sols;
  robot.inverse(robot.forward(q), sols);
  for (const double d4 : {0.0, -2 * kPi}) {
    for (const double d6 : {0.0, 2 * kPi}) {
      Q c = q;
      c[3] += d4;
      c[5] += d6;
      bool found = false;
      for (const auto& s : sols) found |= (s - c).lpNorm<Eigen::Infinity>() < 1e-9;
      EXPECT_TRUE(found) << c.transpose();
    }
  }
}

TEST(Opw, AppendsAndFlagsOverflow) {
  const auto robot = lk::kuka_kr120r2500pro();
  Q q;
  q << 0.1, -1.0, 0.5, 3.0, 0.8, -4.0;
  lk::SolutionSet<6, 3> small;
  const int n = robot.inverse(robot.forward(q), small);
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(small.full());
  EXPECT_TRUE(small.overflowed());
  small.clear();
  EXPECT_FALSE(small.overflowed());
}

TEST(Opw, InvalidParametersAreRejected) {
  auto p = lk::kr120r2500pro_parameters();
  auto l = lk::kr120r2500pro_limits();
  l.lower[2] = l.upper[2] + 0.1;
  EXPECT_THROW(lk::OpwModel(p, l), laserseq::Error);
  l = lk::kr120r2500pro_limits();
  l.upper[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lk::OpwModel(p, l), laserseq::Error);
  l = lk::kr120r2500pro_limits();
  l.max_velocity[4] = 0;
  EXPECT_THROW(lk::OpwModel(p, l), laserseq::Error);
  l = lk::kr120r2500pro_limits();
  p.signs[3] = 2;
  EXPECT_THROW(lk::OpwModel(p, l), laserseq::Error);
  p = lk::kr120r2500pro_parameters();
  p.c2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lk::OpwModel(p, l), laserseq::Error);
  try {
    l.lower[2] = l.upper[2] + 0.1;
    lk::OpwModel bad(lk::kr120r2500pro_parameters(), l);
    FAIL();
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
  }
}

TEST(Opw, NanPoseGivesNoSolution) {
  const auto robot = lk::kuka_kr120r2500pro();
  Pose p = Pose::Identity();
  p.linear()(0, 0) = std::numeric_limits<double>::quiet_NaN();
  p.translation() = Vec3(1.5, 0, 1.5);
  lk::OpwModel::Solutions sols;
  EXPECT_EQ(robot.inverse(p, sols), 0);
}

}  // namespace
