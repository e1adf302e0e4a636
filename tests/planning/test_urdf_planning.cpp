// URDF robots through the whole cell pipeline: the KR 120's URDF plans exactly the built-in model's plan
// (same seed), and a second robot, ABB's IRB 2400 from its public ROS-Industrial URDF (tool0 with x out of
// the flange), plans the sheet and passes the checker, also when the plan is read back from its file.

#include <gtest/gtest.h>

#include <filesystem>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/io/urdf.hpp>
#include <laserseq/planning.hpp>
#include <laserseq/core/random.hpp>
#include <laserseq/collision/cell_world.hpp>
#include <laserseq/kinematics/numeric_ik.hpp>
#include <laserseq/kinematics/opw_fit.hpp>
#include <laserseq/planning/checked_planning.hpp>
#include <laserseq/sequencing/check_system.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace sq = laserseq::sequencing;
namespace io = laserseq::io;
using laserseq::planning::CellPlanning;

const std::filesystem::path kShared(LASERSEQ_SHARED_DATA_DIR);
const std::filesystem::path kSource(LASERSEQ_SOURCE_DIR);

sq::PlanOptions small() {
  sq::PlanOptions o;
  o.entry_candidates = 12;
  o.samples_per_point = 30;
  o.ladder.samples_per_layer = 20;
  o.ladder.layer_spacing = 0.02;
  o.threads = 2;
  o.seed = 1;
  return o;
}

// The plan file's text with `cell` embedded and the solver's clock readings left out (to compare two plans
// but for the cell they name and how long they took).
std::string text_of(sq::PlanResult r, const io::CellDescription& cell) {
  r.plan.cell.cell = cell;
  r.plan.solver.stats.erase("time_to_best");
  r.plan.solver.stats.erase("time_total");
  return io::format_plan(r.plan, io::WriteOptions{io::LengthUnit::kMetre, -1});
}

}  // namespace

TEST(urdf_planning, TheKr120UrdfPlansTheBuiltInModelsPlan) {
  laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  // Every third contour (every sixth under the sanitizers): the same code paths, a shorter test.
#ifdef LASERSEQ_SANITIZED
  constexpr std::size_t kEvery = 6;
#else
  constexpr std::size_t kEvery = 3;
#endif
  std::vector<laserseq::geometry::Contour> contours;
  for (std::size_t i = 0; i < w.contours.size(); i += kEvery) contours.push_back(w.contours[i]);
  const io::CellDescription builtin = io::example_cell(w);
  io::CellDescription cell = builtin;
  cell.robot.kind = "urdf";
  cell.robot.model.clear();
  cell.robot.urdf = io::UrdfRobotDescription{};
  cell.robot.urdf->file = "robots/kuka_kr120r2500pro/kr120r2500pro.urdf";
  io::resolve_urdf(cell, kShared);
  ASSERT_TRUE(cell.robot.limits);  // the cell's (the data README's), not the URDF's KR 16-2 figures

  const sq::PlanResult a = CellPlanning(builtin, contours, small()).plan();
  const sq::PlanResult b = CellPlanning(cell, contours, small()).plan();
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_EQ(b.plan.sequence.size(), contours.size());
  // Bit for bit: order, directions, configurations, trajectories, moves and metrics.
  EXPECT_EQ(text_of(a, builtin), text_of(b, builtin));
  EXPECT_EQ(a.plan.metrics.intertask_time, b.plan.metrics.intertask_time);
  // The plan names its URDF by its absolute path, and passes the checker with the cell it embeds.
  ASSERT_TRUE(b.plan.cell.cell && b.plan.cell.cell->robot.urdf);
  EXPECT_TRUE(std::filesystem::path(b.plan.cell.cell->robot.urdf->file).is_absolute());
  EXPECT_TRUE(sq::check_plan(b.plan, contours, cell).ok());
}

TEST(urdf_planning, TheIrb2400FromItsPublicUrdfPlansTheSheetAndPassesTheChecker) {
  const std::filesystem::path cell_file = kSource / "tests" / "data" / "urdf" / "irb2400_sheet_cell.json";
  const io::CellDescription cell = io::read_cell(cell_file);
  ASSERT_TRUE(cell.robot.urdf && cell.robot.urdf->opw);
  const std::vector<laserseq::geometry::Contour> contours = io::read_contours(kSource / "examples" / "sheet" / "contours.json");
  laserseq::planning::CellPlanningOptions checks;
  checks.cell_folder = cell_file.parent_path();
  const sq::PlanResult r = CellPlanning(cell, contours, small(), checks).plan();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.plan.complete);
  EXPECT_EQ(r.plan.sequence.size(), contours.size());
  const sq::CheckReport check = sq::check_plan(r.plan, contours, cell);
  EXPECT_TRUE(check.ok()) << check.summary();
  // Through the plan file, read from another folder: the embedded cell finds its URDF.
  const auto dir = std::filesystem::temp_directory_path() / "laserseq_test_urdf_planning";
  std::filesystem::create_directories(dir);
  io::write_plan(dir / "plan.json", r.plan);
  const io::PlanDescription back = io::read_plan(dir / "plan.json");
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(back.cell.cell && back.cell.cell->robot.urdf && back.cell.cell->robot.urdf->opw);
  EXPECT_TRUE(sq::check_plan(back, contours, *back.cell.cell).ok());
  // The head sits on tool0's x axis (its z out of the flange): the spot is 0.7 m ahead of the flange along it.
  const io::CellSystem sys = io::make_system(cell);
  const auto& q = r.plan.sequence.front().entry;
  const laserseq::Pose flange = sys.flange(q);
  const laserseq::Vec3 spot = sys.forward(q).translation();
  EXPECT_GT((spot - flange.translation()).dot(flange.linear().col(2)), 0.6);
}

TEST(urdf_planning, TheUrdfsCollisionGeometryIsTheMeshFoldersAndMissingMeshesAreNamed) {
  const laserseq::geometry::Workpiece w = laserseq::geometry::make_plateaus_workpiece();
  io::CellDescription folder = io::example_cell(w);
  folder.robot.collision = io::RobotCollisionDescription{};
  folder.robot.collision->meshes = (kShared / "robots" / "kuka_kr120r2500pro" / "collision").string();
  io::CellDescription urdf = folder;
  urdf.robot.kind = "urdf";
  urdf.robot.model.clear();
  urdf.robot.urdf = io::UrdfRobotDescription{};
  urdf.robot.urdf->file = "robots/kuka_kr120r2500pro/kr120r2500pro.urdf";
  urdf.robot.collision = io::RobotCollisionDescription{};
  urdf.robot.collision->urdf = true;
  io::resolve_urdf(urdf, kShared);
  const laserseq::collision::World a = laserseq::collision::make_world(folder, {});
  const laserseq::collision::World b = laserseq::collision::make_world(urdf, {});
  ASSERT_EQ(a.bodies(), b.bodies());
  const io::CellSystem sys = io::make_system(folder);
  laserseq::Rng rng(9);
  int touching = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q(9);
    for (int j = 0; j < 9; ++j) q[j] = rng.uniform(sys.limits().lower[j], sys.limits().upper[j]);
    const auto pa = a.body_poses(q), pb = b.body_poses(q);
    // The head to 1e-11: the file writes tool0's quarter turn to 12 digits.
    for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_LT((pa[i].matrix() - pb[i].matrix()).norm(), 1e-11) << i;
    const auto ca = a.contacts(q), cb = b.contacts(q);
    ASSERT_EQ(ca.size(), cb.size()) << "configuration " << k;
    for (std::size_t i = 0; i < ca.size(); ++i) {
      EXPECT_EQ(ca[i].second, cb[i].second);
      EXPECT_EQ(ca[i].first, cb[i].first);  // both named after the links
    }
    touching += !ca.empty();
  }
  EXPECT_GT(touching, 10);  // the comparison saw contacts, not only free configurations
  // The IRB 2400's meshes are not in the repository: asking for them names the link and the file.
  io::CellDescription irb = io::read_cell(kSource / "tests" / "data" / "urdf" / "irb2400_sheet_cell.json");
  irb.robot.collision->urdf = true;
  try {
    (void)laserseq::collision::make_world(irb, {});
    ADD_FAILURE() << "no error for missing meshes";
  } catch (const laserseq::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("link \"base_link\""), std::string::npos) << m;
    EXPECT_NE(m.find("base_link.stl"), std::string::npos) << m;
  }
}

TEST(urdf_planning, AChainThatIsNotOrthoParallelPlansWithTheNumericInverse) {
  // The KR 120's URDF with its wrist made non-spherical: axis 5 moved 20 mm off axis 4.
  std::ifstream in(kShared / "robots" / "kuka_kr120r2500pro" / "kr120r2500pro.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string from = "<origin rpy=\"0 0 0\" xyz=\"0 0 0\"/>\n    <parent link=\"link_4\"/>";
  ASSERT_NE(urdf.find(from), std::string::npos);
  urdf.replace(urdf.find(from), from.size(), "<origin rpy=\"0 0 0\" xyz=\"0 0 0.02\"/>\n    <parent link=\"link_4\"/>");
  const io::UrdfRobot robot = io::parse_urdf(urdf, "offset-wrist.urdf", kShared / "robots" / "kuka_kr120r2500pro");
  const auto chain = robot.chain(laserseq::kinematics::kr120r2500pro_limits());
  const laserseq::kinematics::OpwFit fit = laserseq::kinematics::fit_opw(chain);
  ASSERT_FALSE(fit.parameters);
  EXPECT_NE(fit.reason.find("axes 4 and 5 do not intersect"), std::string::npos) << fit.reason;
  // A cell file cannot plan it, and says how it can be planned.
  laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
#ifdef LASERSEQ_SANITIZED
  w.contours.erase(w.contours.begin() + 2, w.contours.end());  // the same code paths, a shorter test
#endif
  const io::CellDescription cell = io::example_cell(w);
  {
    const auto dir = std::filesystem::temp_directory_path() / "laserseq_test_urdf_offset_wrist";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "robot.urdf") << urdf;
    io::CellDescription c = cell;
    c.robot.kind = "urdf";
    c.robot.model.clear();
    c.robot.urdf = io::UrdfRobotDescription{};
    c.robot.urdf->file = "robot.urdf";
    std::string message;
    try {
      (void)io::parse_cell(io::format_cell(c), "offset.json", nullptr, dir);
    } catch (const laserseq::Error& e) {
      message = e.what();
    }
    std::filesystem::remove_all(dir);
    EXPECT_NE(message.find("offset.json: robot.urdf"), std::string::npos) << message;
    EXPECT_NE(message.find("not ortho-parallel (axes 4 and 5 do not intersect"), std::string::npos) << message;
    EXPECT_NE(message.find("NumericIkRobot"), std::string::npos) << message;
  }

  // Through the library: the chain with the numeric inverse, the cell's scanner, capsules from its link
  // frames, the cell's workpiece and fixtures.
  using Robot = laserseq::kinematics::NumericIkRobot<6>;
  using System = laserseq::kinematics::RemoteLaserSystem<Robot, laserseq::kinematics::TwoMirrorScanner>;
  const System system(Robot(chain, laserseq::kinematics::NumericIkOptions{.starts = 8}), io::make_scanner(cell),
                      cell.robot.base);
  const laserseq::collision::World world = laserseq::collision::make_world(
      system, laserseq::collision::robot_capsules(system.robot()), {laserseq::collision::HeadHousing{}.shape()},
      laserseq::collision::environment_shapes(cell, {}));
  const std::vector<laserseq::geometry::Contour> contours = io::contours_in_world(cell, w.contours);
  sq::PlanOptions options = small();
  const laserseq::planning::CheckedPlanning<System> planning(system, contours, world, options,
                                                            laserseq::cost::MoveTime<9>(system.limits()));
  const sq::PlanResult r = planning.plan();
  ASSERT_TRUE(r.ok()) << sq::to_string(r.status) << ": " << r.message;
  EXPECT_EQ(r.plan.sequence.size(), contours.size());
  const sq::CheckReport check = sq::check_plan(r.plan, contours, system);
  EXPECT_TRUE(check.ok()) << check.summary();
}
