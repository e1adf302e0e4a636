// The robot side of the world: capsules and the head housing (SerialChain::link_frames and
// kinematics::opw_chain are tested with the kinematics).
#include <gtest/gtest.h>

#include <cmath>
#include <laserseq/collision/robot.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <string>
#include <variant>

#include "collision/collision_test_util.hpp"

namespace {

using laserseq::Pose;
using laserseq::Vec3;
namespace kin = laserseq::kinematics;
namespace col = laserseq::collision;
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
