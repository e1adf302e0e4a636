// The world of a cell file: the reference cell's objects, its robot geometry choices, mesh obstacles read
// once, and collision-filtered sampling at contour points of the reference workpiece.
#include <gtest/gtest.h>

#include <filesystem>
#include <laserseq/collision.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sampling.hpp>
#include <string>
#include <variant>
#include <vector>

#include "collision/collision_test_util.hpp"

namespace laserseq::collision {
namespace {

const std::filesystem::path kCellFolder = std::filesystem::path(LASERSEQ_SOURCE_DIR) / "examples" / "plateaus38";

io::CellDescription reference_cell() { return io::read_cell(kCellFolder / "cell.json"); }

CellWorldOptions mesh_options() {
  CellWorldOptions o;
  o.robot = RobotShapes::kMeshes;
  o.mesh_folder = testing::kr120_mesh_folder();
  return o;
}

TEST(CellWorld, HoldsTheCellsObjects) {
  const io::CellDescription cell = reference_cell();
  const auto env = environment_shapes(cell, kCellFolder);
  ASSERT_EQ(env.size(), 8u);
  const std::vector<std::string> names{"P1", "P2", "P3", "P4", "P5", "P6", "base", "table"};
  for (std::size_t i = 0; i < env.size(); ++i) EXPECT_EQ(env[i].name, names[i]);
  EXPECT_TRUE(env[0].pose.isApprox(cell.workpiece.pose * cell.workpiece.collision[0].pose, 1e-15));
  EXPECT_TRUE(env[7].pose.isApprox(cell.obstacles[0].pose, 1e-15));
  EXPECT_TRUE(std::get<Box>(env[7].geometry).size.isApprox(Vec3(0.9, 1.5, 0.3), 1e-15));
  const World w = make_world(cell, kCellFolder);  // no robot.collision in the file: capsules
  EXPECT_EQ(w.environment_size(), 8u);
  EXPECT_EQ(w.allowed_pairs().size(), 4u);
  // The chain is the OPW robot's: the world's focus is the system's.
  const io::CellSystem sys = io::make_system(cell);
  const testing::Config q = testing::config_deg({10, -80, 100, 20, 40, -30}, 3, -4, 0.02);
  EXPECT_LE((w.focus(q).matrix() - sys.forward(q).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  Workspace ws;
  EXPECT_FALSE(w.first_contact(testing::home(), ws).has_value());
  EXPECT_FALSE(make_world(cell, kCellFolder, mesh_options()).first_contact(testing::home(), ws).has_value());
}

TEST(CellWorld, AnObstacleInTheWayIsNamed) {
  io::CellDescription cell = reference_cell();
  io::CollisionObject pillar;
  pillar.name = "pillar";
  pillar.size = Vec3(0.1, 0.1, 0.1);
  pillar.pose = Pose(Eigen::Translation3d(1.7, 0, 1.784));  // at home the head is at x 1.565 … 1.765
  cell.obstacles.push_back(pillar);
  Workspace ws;
  for (const auto& o : {CellWorldOptions{}, mesh_options()}) {
    const World w = make_world(cell, kCellFolder, o);  // a contact's names live in its world
    const auto c = w.first_contact(testing::home(), ws);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->first, "head");
    EXPECT_EQ(c->second, "pillar");
  }
}

TEST(CellWorld, RobotGeometryAndHousingFromTheCell) {
  io::CellDescription cell = reference_cell();
  cell.robot.collision = io::RobotCollisionDescription{testing::kr120_mesh_folder().string(), io::LengthUnit::kMetre, {}};
  const RobotGeometry meshes = robot_geometry(cell, kCellFolder);
  EXPECT_TRUE(std::holds_alternative<Mesh>(meshes.links[2][0].geometry));
  cell.robot.collision = io::RobotCollisionDescription{"", io::LengthUnit::kMetre, {0.5, 0.4, 0.3, 0.2, 0.15, 0.1, 0.05}};
  const RobotGeometry caps = robot_geometry(cell, kCellFolder);
  EXPECT_EQ(std::get<Capsule>(caps.links[2][0].geometry).radius, 0.3);
  EXPECT_EQ(std::get<Sphere>(caps.links[4][0].geometry).radius, 0.15);
  // Options win over the cell.
  EXPECT_TRUE(std::holds_alternative<Mesh>(robot_geometry(cell, kCellFolder, mesh_options()).links[1][0].geometry));
  // A box 5 mm beyond the default housing's +x face, at home: touched only by a 0.3 m wide housing.
  const World probe = make_world(reference_cell(), kCellFolder);
  const Pose head = probe.body_poses(testing::home())[probe.head_body()];
  io::CollisionObject box;
  box.name = "box";
  box.size = Vec3::Constant(0.05);
  box.pose = head * Pose(Eigen::Translation3d(0.125 + 0.005 + 0.025, 0, -0.1));
  io::CellDescription c = reference_cell();
  c.obstacles.push_back(box);
  Workspace ws;
  EXPECT_FALSE(make_world(c, kCellFolder).first_contact(testing::home(), ws).has_value());
  c.scanner.housing = Vec3(0.3, 0.2, 0.2);
  const World wide = make_world(c, kCellFolder);
  const auto hit = wide.first_contact(testing::home(), ws);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->second, "box");
  // Another OPW robot gets scaled capsules.
  io::CellDescription kr16 = reference_cell();
  kr16.robot.model = "KUKA KR 16-2";
  const World small = make_world(kr16, kCellFolder);
  EXPECT_EQ(small.robot().rest_offsets()[2].x(), 0.68);  // link 2 → joint 3: c2 of the KR 16-2
  EXPECT_EQ(small.robot().link_names()[0], "base_link");
}

TEST(CellWorld, MeshObstaclesAreReadOnceAndNamedWhenMissing) {
  const auto folder = std::filesystem::temp_directory_path() / "laserseq_cell_world";
  std::filesystem::create_directories(folder);
  write_stl(folder / "fixture.stl", box_mesh(Vec3(200, 100, 50)), StlFormat::kAscii);  // in mm
  io::CellDescription cell = reference_cell();
  io::CollisionObject m;
  m.shape = io::CollisionObject::Shape::kMesh;
  m.path = "fixture.stl";
  m.mesh_unit = io::LengthUnit::kMillimetre;
  m.pose = Pose(Eigen::Translation3d(1.0, 1.0, 0.0));
  cell.obstacles = {m, m};  // instead of the table
  const auto env = environment_shapes(cell, folder);
  ASSERT_EQ(env.size(), 9u);
  EXPECT_EQ(env[7].name, "obstacle[0]");
  EXPECT_EQ(env[8].name, "obstacle[1]");
  const auto& a = std::get<Mesh>(env[7].geometry).mesh;
  EXPECT_EQ(a.get(), std::get<Mesh>(env[8].geometry).mesh.get());  // one read, shared
  EXPECT_TRUE(a->bounds().max().isApprox(Vec3(0.1, 0.05, 0.025), 1e-12));
  (void)make_world(cell, folder);
  cell.obstacles[1].path = "missing.stl";
  try {
    (void)make_world(cell, folder);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.stl: the STL file does not exist"), std::string::npos) << e.what();
  }
  // A mesh path that is a directory names it; zero-area facets go to the warning list.
  std::filesystem::create_directories(folder / "sub");
  cell.obstacles[1].path = "sub";
  try {
    (void)environment_shapes(cell, folder);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (folder / "sub").string() + ": is a directory, expected a STL file");
  }
  TriangleMesh sliver = box_mesh(Vec3(200, 100, 50));
  sliver.triangles.push_back({0, 0, 1});
  write_stl(folder / "sliver.stl", sliver, StlFormat::kAscii);
  cell.obstacles[1].path = "sliver.stl";
  std::vector<std::string> warnings;
  const auto shapes = environment_shapes(cell, folder, &warnings);
  EXPECT_EQ(std::get<Mesh>(shapes[8].geometry).mesh->size(), 12u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], (folder / "sliver.stl").string() +
                             ": 1 of 13 facets have zero area and were dropped (the first: triangle 12, 0-based)");
  std::filesystem::remove_all(folder);
}

TEST(CellWorld, LinkMeshesOfTheWrongUnitAreRefused) {
  io::CellDescription cell = reference_cell();
  // The KR 120's meshes are in metres: declared as mm, the robot would be 1000× too small.
  cell.robot.collision =
      io::RobotCollisionDescription{testing::kr120_mesh_folder().string(), io::LengthUnit::kMillimetre, {}};
  try {
    (void)robot_geometry(cell, kCellFolder);
    ADD_FAILURE();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the robot's link meshes span at most 0.00"), std::string::npos) << what;
    EXPECT_NE(what.find("is their unit right (robot.collision.unit)?"), std::string::npos) << what;
  }
  CellWorldOptions o = mesh_options();
  o.mesh_metres_per_unit = 1e-3;
  EXPECT_THROW((void)robot_geometry(cell, kCellFolder, o), Error);
}

TEST(CellWorld, FilteredSamplingKeepsFreeConfigurationsThatSeeTheirSpot) {
  const io::CellDescription cell = reference_cell();
  const io::CellSystem sys = io::make_system(cell);
  const World world = make_world(cell, kCellFolder, mesh_options());
  const auto contours = io::contours_in_world(cell, io::read_contours(kCellFolder / "contours.json"));
  using Sys = io::CellSystem;
  auto run = [&](std::vector<Sys::Config>& out) {
    sampling::SamplingStats total;
    bool first = true;
    sampling::SamplingWorkspace<Sys> ws;
    sampling::UniformSampler policy(9);
    for (std::size_t c = 0; c < contours.size(); c += 5) {
      const sampling::ConfigurationSampler cs(
          sys, sampling::RedundancyLimits::from(contours[c].process(), sys.scanner().limits()),
          sampling::FilterChain(sampling::JointLimitFilter<9>{sys.limits()}, CollisionChecker(world), BeamChecker(world)));
      const auto st = cs.collect(contours[c].frame(0), 20, 2000, policy, ws, out);
      EXPECT_TRUE(st.consistent());
      if (first) total = cs.empty_stats();
      first = false;
      total += st;
    }
    return total;
  };
  std::vector<Sys::Config> a, b;
  const auto st = run(a);
  (void)run(b);
  EXPECT_EQ(a, b);  // deterministic
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(st.filter_names[1], "collision");
  EXPECT_EQ(st.filter_names[2], "beam line of sight");
  for (const auto& q : a) {
    EXPECT_TRUE(world.contacts(q).empty());
    EXPECT_TRUE(world.beam_clear(q));
  }
}

}  // namespace
}  // namespace laserseq::collision
