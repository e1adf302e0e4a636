// The robot side of the world: capsules and the head housing (SerialChain::link_frames and
// kinematics::opw_chain are tested with the kinematics).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <laserseq/collision/robot.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/kinematics/robots.hpp>
#include <string>
#include <vector>
#include <variant>

#include "collision/collision_test_util.hpp"

namespace {

using laserseq::Pose;
using laserseq::Vec3;
namespace kin = laserseq::kinematics;
namespace col = laserseq::collision;
TEST(Capsules, SpanTheLinksSegments) {
  const auto chain = kin::kr120r2500pro_chain();
  const col::RobotGeometry g = col::robot_capsules(col::testing::kr120_links());
  ASSERT_EQ(g.links.size(), 7u);
  // base → joint 1, link i → joint i + 1, link 6 → flange; links 4 and 5 have no length: spheres.
  const std::array<double, 7> lengths{0.675, 0.35, 1.15, std::hypot(1.0, 0.041), 0, 0, 0.215};
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(g.links[i].size(), 1u);
    const col::Shape& s = g.links[i][0];
    EXPECT_EQ(s.name, col::kKr120LinkNames[i]);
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
    EXPECT_EQ(g.links[i][0].name, col::kKr120LinkNames[i]);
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

namespace laserseq::collision {
namespace {

// Any robot gets capsules: one radius per link, named after the links when one is wrong.
TEST(RobotCapsules, ARadiusPerLinkNamedWhenWrong) {
  const RobotLinks track(testing::kr120_on_track(), testing::track_link_names());
  auto radii = testing::track_radii();
  const RobotGeometry g = robot_capsules(track, radii);
  ASSERT_EQ(g.links.size(), 8u);
  EXPECT_EQ(g.links[0][0].name, "rail");
  const auto& rail = std::get<Capsule>(g.links[0][0].geometry);
  EXPECT_EQ(rail.radius, 0.15);
  EXPECT_NEAR(rail.length, testing::kCarriageHeight, 1e-15);
  auto expect_error = [&](const std::vector<double>& r, const std::string& fragment) {
    try {
      (void)robot_capsules(track, r);
      ADD_FAILURE() << fragment;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  radii[1] = -0.1;
  expect_error(radii, "the radius of carriage must be positive (value -0.1)");
  radii[1] = std::numeric_limits<double>::infinity();
  expect_error(radii, "the radius of carriage must be positive");
  expect_error({0.1, 0.2}, "2 radii for a robot of 8 links (rail, carriage, link_1");
  // The KR 120's default radii do not fit a robot of 8 links.
  EXPECT_THROW((void)robot_capsules(track), Error);
}

// The OPW model's capsules are those of its equivalent chain, bit for bit (what the cell worlds used).
TEST(RobotCapsules, OfAnOpwModelAreThoseOfItsChain) {
  const kinematics::OpwModel robot = kinematics::kuka_kr120r2500pro();
  const RobotGeometry a = robot_capsules(robot);
  const RobotGeometry b = robot_capsules(testing::kr120_arm());
  ASSERT_EQ(a.links.size(), 7u);
  ASSERT_EQ(b.links.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(a.links[i][0].name, kKr120LinkNames[i]);
    EXPECT_EQ(b.links[i][0].name, "link_" + std::to_string(i));  // a bare chain has no names
    EXPECT_EQ(a.links[i][0].pose.matrix(), b.links[i][0].pose.matrix()) << i;
    EXPECT_EQ(a.links[i][0].geometry.index(), b.links[i][0].geometry.index()) << i;
  }
}

TEST(RobotMeshes, ReadOneFilePerLinkName) {
  const auto folder = std::filesystem::temp_directory_path() / "laserseq_robot_meshes";
  std::filesystem::create_directories(folder);
  write_stl(folder / "rail.stl", box_mesh(Vec3(4000, 300, 200)));  // mm
  write_stl(folder / "carriage.stl", box_mesh(Vec3(600, 600, 300)));
  const RobotGeometry g = robot_meshes(folder, {"rail", "carriage"}, 1e-3);
  ASSERT_EQ(g.links.size(), 2u);
  EXPECT_EQ(g.links[1][0].name, "carriage");
  EXPECT_TRUE(std::get<Mesh>(g.links[0][0].geometry).mesh->bounds().max().isApprox(Vec3(2.0, 0.15, 0.1), 1e-12));
  try {
    (void)robot_meshes(folder, {"rail", "carriage", "link_1"}, 1e-3);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("link_1.stl: missing link mesh"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace laserseq::collision
