// The robot side of the world: SerialChain::link_frames, the OPW robot's equivalent chain (its tip is
// OpwModel::forward, its frames the URDF's for the KR 120), capsules and the head housing.
#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/collision/robot.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <string>
#include <variant>

#include "collision/collision_test_util.hpp"

namespace {

using laserseq::Pose;
using laserseq::Vec3;
namespace kin = laserseq::kinematics;
namespace col = laserseq::collision;
using Q6 = Eigen::Matrix<double, 6, 1>;

Q6 random_q(laserseq::Rng& rng, double range = 3.0) {
  Q6 q;
  for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-range, range);
  return q;
}

TEST(LinkFrames, ComposeToTheTipAndFollowTheJoints) {
  const auto chain = kin::kr120r2500pro_chain();
  laserseq::Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    const Q6 q = random_q(rng);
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

TEST(OpwChain, TipIsOpwForwardForEveryParameterSet) {
  laserseq::Rng rng(2);
  const auto limits = kin::JointLimits<6>::symmetric(4.0, 1.0);
  for (const auto& set : kin::opw_parameter_sets()) {
    const kin::OpwModel model(set.parameters, limits);
    const auto chain = col::opw_chain(set.parameters, limits);
    for (int k = 0; k < 500; ++k) {
      const Q6 q = random_q(rng, 4.0);
      const Pose a = chain.forward(q), b = model.forward(q);
      EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-9) << set.name << " " << k;
    }
  }
}

TEST(OpwChain, Kr120FramesAreTheUrdfFrames) {
  const auto urdf = kin::kr120r2500pro_chain();
  const auto chain = col::opw_chain(kin::kr120r2500pro_parameters(), kin::kr120r2500pro_limits());
  for (int i = 0; i < 6; ++i) {
    const auto& a = chain.joints()[static_cast<std::size_t>(i)];
    const auto& b = urdf.joints()[static_cast<std::size_t>(i)];
    EXPECT_TRUE(a.origin.isApprox(b.origin, 1e-15)) << i;
    EXPECT_TRUE(a.axis.isApprox(b.axis, 1e-15)) << i;
  }
  laserseq::Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const Q6 q = random_q(rng);
    const auto fa = chain.link_frames(q), fb = urdf.link_frames(q);
    for (std::size_t i = 0; i < fa.size(); ++i)
      EXPECT_LE((fa[i].matrix() - fb[i].matrix()).cwiseAbs().maxCoeff(), 1e-12) << k << " " << i;
  }
}

TEST(Capsules, SpanTheLinksSegments) {
  const auto chain = kin::kr120r2500pro_chain();
  const col::RobotGeometry g = col::robot_capsules(chain);
  // base → joint 1, link i → joint i + 1, link 6 → flange; links 4 and 5 have no length: spheres.
  const std::array<double, 7> lengths{0.675, 0.35, 1.15, std::hypot(1.0, 0.041), 0, 0, 0.215};
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(g.links[i].size(), 1u);
    const col::Shape& s = g.links[i][0];
    EXPECT_EQ(s.name, col::kLinkNames[i]);
    const Vec3 end = i < 6 ? Vec3(chain.joints()[i].origin.translation()) : Vec3(chain.tip().translation());
    if (lengths[i] == 0) {
      ASSERT_TRUE(std::holds_alternative<col::Sphere>(s.geometry)) << i;
      EXPECT_EQ(std::get<col::Sphere>(s.geometry).radius, col::kKr120CapsuleRadii[i]);
      continue;
    }
    ASSERT_TRUE(std::holds_alternative<col::Capsule>(s.geometry)) << i;
    const auto& c = std::get<col::Capsule>(s.geometry);
    EXPECT_NEAR(c.length, lengths[i], 1e-15) << i;
    // The capsule's axis ends are the link origin and the next joint.
    EXPECT_LE((s.pose * Vec3(0, 0, -0.5 * c.length)).norm(), 1e-15) << i;
    EXPECT_LE((s.pose * Vec3(0, 0, 0.5 * c.length) - end).norm(), 1e-15) << i;
  }
  auto radii = col::kKr120CapsuleRadii;
  radii[3] = 0;
  EXPECT_THROW((void)col::robot_capsules(chain, radii), laserseq::Error);
}

TEST(HeadHousing, LowerFaceHoldsTheBeamExit) {
  const col::HeadHousing h;
  const col::Shape s = h.shape();
  EXPECT_EQ(s.name, "head");
  ASSERT_TRUE(std::holds_alternative<col::Box>(s.geometry));
  EXPECT_TRUE(std::get<col::Box>(s.geometry).size.isApprox(Vec3(0.25, 0.2, 0.2)));
  EXPECT_TRUE((s.pose * Vec3(0, 0, 0.1)).isZero(1e-15));  // centre of the lower face: the head origin
  col::HeadHousing bad;
  bad.size.y() = -0.1;
  EXPECT_THROW((void)bad.shape(), laserseq::Error);
}

TEST(RobotMeshes, LoadTheKr120AndNameAMissingFile) {
  const col::RobotGeometry g = col::robot_meshes(col::testing::kr120_mesh_folder());
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(g.links[i].size(), 1u);
    EXPECT_EQ(g.links[i][0].name, col::kLinkNames[i]);
    EXPECT_TRUE(std::holds_alternative<col::Mesh>(g.links[i][0].geometry));
  }
  try {
    (void)col::robot_meshes("/nonexistent/meshes");
    ADD_FAILURE();
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/meshes/base_link.stl: missing link mesh"), std::string::npos)
        << e.what();
  }
}

}  // namespace
