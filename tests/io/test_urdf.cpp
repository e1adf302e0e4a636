// URDF robots: the reader against the hand-written models of the same robots, fit_opw against the
// published parameter sets, and malformed files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <laserseq/io/cell_file.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/io/urdf.hpp>
#include <laserseq/kinematics/opw_chain.hpp>
#include <laserseq/kinematics/opw_fit.hpp>
#include <laserseq/kinematics/robots.hpp>

#include "kinematics/urdf_chain.hpp"
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace ls = laserseq;
using ls::io::UrdfReadOptions;

namespace {

const std::filesystem::path kKr120 = std::filesystem::path(LASERSEQ_SHARED_DATA_DIR) / "robots" / "kuka_kr120r2500pro" /
                                     "kr120r2500pro.urdf";
const std::filesystem::path kIrb2400 = std::filesystem::path(LASERSEQ_SOURCE_DIR) / "tests" / "data" / "urdf" /
                                       "abb_irb2400.urdf";

std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with the first `from` replaced by `to` (the test fails when `from` is not there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the laserseq::Error that `f` throws (empty when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ls::Error& e) {
    return e.what();
  }
  return {};
}

Eigen::Matrix<double, 6, 1> random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> a(-std::numbers::pi, std::numbers::pi);
  Eigen::Matrix<double, 6, 1> q;
  for (int j = 0; j < 6; ++j) q[j] = a(rng);
  return q;
}

// Frobenius norm of the difference of the rotations (about √2 × the angle between them, and free of the
// rounding that acos of a trace near 3 adds).
double rotation_error(const ls::Pose& a, const ls::Pose& b) { return (a.linear() - b.linear()).norm(); }

// Every length, offset and sign equal as a double.
void expect_identical(const ls::kinematics::OpwParameters& got, const ls::kinematics::OpwParameters& want) {
  const double g[7] = {got.a1, got.a2, got.b, got.c1, got.c2, got.c3, got.c4};
  const double w[7] = {want.a1, want.a2, want.b, want.c1, want.c2, want.c3, want.c4};
  const char* names[7] = {"a1", "a2", "b", "c1", "c2", "c3", "c4"};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(g[i], w[i]) << names[i];
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(got.offsets[j], want.offsets[j]) << "joint " << j + 1;
    EXPECT_EQ(got.signs[j], want.signs[j]) << "joint " << j + 1;
  }
}

}  // namespace

TEST(urdf_reader, Kr120ChainEqualsTheOpwModel) {
  const ls::io::UrdfRobot r = ls::io::read_urdf(kKr120);
  // The tests' own URDF scanner (tests/kinematics/urdf_chain.hpp), an independent reading of the file.
  const auto oracle = ls::test::urdf_chain<6>(kKr120.string(), "base_link", "tool0", ls::kinematics::kr120r2500pro_limits());
  EXPECT_EQ(r.name, "kuka_kr120r2500pro");
  EXPECT_EQ(r.joint_names[0], "joint_a1");
  EXPECT_EQ(r.joint_names[5], "joint_a6");
  EXPECT_EQ(r.links[0].name, "base_link");
  EXPECT_EQ(r.links[6].name, "link_6");
  ASSERT_TRUE(r.limits.has_value()) << r.limits_problem;
  const auto chain = r.chain(ls::kinematics::kr120r2500pro_limits());
  const auto opw = ls::kinematics::kuka_kr120r2500pro();
  std::mt19937_64 rng(7);
  double worst_p = 0, worst_r = 0, worst_oracle = 0;
  for (int k = 0; k < 10000; ++k) {
    const auto q = random_q(rng);
    const ls::Pose a = chain.forward(q), b = opw.forward(q);
    worst_p = std::max(worst_p, (a.translation() - b.translation()).norm());
    worst_r = std::max(worst_r, rotation_error(a, b));
    worst_oracle = std::max(worst_oracle, (a.matrix() - oracle.forward(q).matrix()).norm());
  }
  EXPECT_LT(worst_oracle, 1e-12);
  EXPECT_LT(worst_p, 1e-12);
  // The file writes tool0's quarter turn as 1.57079632679 (π/2 to 12 digits; the OPW model's is π/2):
  // 5e-12 is the file's own precision.
  EXPECT_LT(worst_r, 1e-11);
  // And the link frames are the OPW model's (the meshes of the URDF go with either).
  const auto q = random_q(rng);
  const auto fa = chain.link_frames(q), fb = opw.link_frames(q);
  for (std::size_t i = 0; i < fa.size(); ++i)
    EXPECT_LT((fa[i].matrix() - fb[i].matrix()).norm(), 1e-12) << "link " << i;
}

TEST(urdf_reader, CollisionMeshesOfThePackageAreFoundNextToTheFile) {
  UrdfReadOptions o;
  o.collision = true;
  const ls::io::UrdfRobot r = ls::io::read_urdf(kKr120, o);
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(r.links[i].shapes.size(), 1u) << r.links[i].name;
    const auto& obj = r.links[i].shapes[0].object;
    EXPECT_EQ(obj.shape, ls::io::CollisionObject::Shape::kMesh);
    EXPECT_EQ(std::filesystem::path(obj.path).filename(), r.links[i].name + ".stl");
    EXPECT_TRUE(std::filesystem::is_regular_file(obj.path)) << obj.path;
  }
  // Without the collision option the meshes are not looked for.
  const std::string moved = replaced(text_of(kKr120), "collision/link_3.stl", "nowhere/link_3.stl");
  EXPECT_NO_THROW((void)ls::io::parse_urdf(moved, "moved.urdf", kKr120.parent_path()));
  const std::string e = error_of([&] { (void)ls::io::parse_urdf(moved, "moved.urdf", kKr120.parent_path(), o); });
  EXPECT_NE(e.find("link \"link_3\""), std::string::npos) << e;
  EXPECT_NE(e.find("not found"), std::string::npos) << e;
  // A package folder given by the user is looked in first.
  UrdfReadOptions p = o;
  p.packages["kuka_kr120_support"] = "/nonexistent";
  EXPECT_NO_THROW((void)ls::io::read_urdf(kKr120, p));
}

TEST(urdf_opw_fit, Kr120GivesTheBuiltInParametersExactly) {
  const auto chain = ls::io::read_urdf(kKr120).chain(ls::kinematics::kr120r2500pro_limits());
  const ls::kinematics::OpwFit fit = ls::kinematics::fit_opw(chain);
  ASSERT_TRUE(fit.parameters) << fit.reason;
  // Bit for bit: the same inverse kinematics, so the same samples and the same plan.
  expect_identical(*fit.parameters, ls::kinematics::kr120r2500pro_parameters());
  EXPECT_TRUE(fit.flange_T_tip.matrix().isIdentity(0.0));
  EXPECT_LT(fit.max_position_error, 1e-12);
}

TEST(urdf_opw_fit, Irb2400GivesTheDataReadmeSetAndATurnedTip) {
  const ls::io::UrdfRobot r = ls::io::read_urdf(kIrb2400);
  ASSERT_TRUE(r.limits) << r.limits_problem;
  const auto chain = r.chain();
  const ls::kinematics::OpwFit fit = ls::kinematics::fit_opw(chain);
  ASSERT_TRUE(fit.parameters) << fit.reason;
  ls::kinematics::OpwParameters want{};
  for (const auto& s : ls::kinematics::opw_parameter_sets())
    if (s.name == "ABB IRB 2400-10") want = s.parameters;
  const auto& got = *fit.parameters;
  expect_identical(got, want);
  // tool0 has x out of the flange: the OPW flange's z is tool0's x.
  EXPECT_LT((fit.flange_T_tip.linear() * ls::Vec3::UnitX() - ls::Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT(fit.flange_T_tip.translation().norm(), 1e-15);
  const ls::kinematics::OpwModel model(got, chain.limits());
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k) {
    ls::kinematics::OpwModel::Solutions sols;  // inverse appends
    const auto q = random_q(rng);
    const ls::Pose tip = chain.forward(q);
    EXPECT_LT((tip.matrix() - (model.forward(q) * fit.flange_T_tip).matrix()).norm(), 1e-12);
    // FK → IK → FK through the closed form, on the URDF's tip.
    const int n = model.inverse(tip * fit.flange_T_tip.inverse(), sols);
    for (int s = 0; s < n; ++s) {
      const auto& qs = sols[static_cast<std::size_t>(s)];
      EXPECT_LT((chain.forward(qs).matrix() - tip.matrix()).norm(), 1e-9);
    }
  }
}

TEST(urdf_opw_fit, EveryPublishedSetRoundTripsThroughItsChain) {
  std::mt19937_64 rng(11);
  for (const auto& set : ls::kinematics::opw_parameter_sets()) {
    const auto chain = ls::kinematics::opw_chain(set.parameters, ls::kinematics::kr120r2500pro_limits());
    const auto fit = ls::kinematics::fit_opw(chain);
    ASSERT_TRUE(fit.parameters) << set.name << ": " << fit.reason;
    const ls::kinematics::OpwModel a(set.parameters, chain.limits()), b(*fit.parameters, chain.limits());
    for (int k = 0; k < 100; ++k) {
      const auto q = random_q(rng);
      EXPECT_LT((a.forward(q).matrix() - (b.forward(q) * fit.flange_T_tip).matrix()).norm(), 1e-12) << set.name;
    }
  }
}

TEST(urdf_opw_fit, ChainsThatAreNotOrthoParallelSayWhy) {
  const std::string kr = text_of(kKr120);
  auto reason = [&](const std::string& from, const std::string& to) {
    const auto chain = ls::io::parse_urdf(replaced(kr, from, to), "t.urdf", kKr120.parent_path())
                           .chain(ls::kinematics::kr120r2500pro_limits());
    return ls::kinematics::fit_opw(chain).reason;
  };
  // Axis 3 tilted.
  EXPECT_NE(reason("<axis xyz=\"0 1 0\"/>\n    <limit effort=\"0\" lower=\"-2.26892802759",
                   "<axis xyz=\"0 1 0.1\"/>\n    <limit effort=\"0\" lower=\"-2.26892802759")
                .find("axes 2 and 3"),
            std::string::npos);
  // The wrist not spherical: axis 5 moved off axis 4 (a UR-like offset).
  const std::string wrist = reason("<origin rpy=\"0 0 0\" xyz=\"0 0 0\"/>\n    <parent link=\"link_4\"/>",
                                   "<origin rpy=\"0 0 0\" xyz=\"0 0 0.1\"/>\n    <parent link=\"link_4\"/>");
  EXPECT_NE(wrist.find("axes 4 and 5"), std::string::npos) << wrist;
}

TEST(urdf_reader, MalformedFilesNameTheElement) {
  const std::string kr = text_of(kKr120);
  const auto folder = kKr120.parent_path();
  auto error = [&](const std::string& text, const UrdfReadOptions& o = {}) {
    return error_of([&] { (void)ls::io::parse_urdf(text, "bad.urdf", folder, o); });
  };
  // A missing joint: link_3 hangs from nothing.
  {
    const auto b = kr.find("<joint name=\"joint_a3\"");
    const auto e = kr.find("</joint>", b) + 8;
    std::string t = kr;
    t.erase(b, e - b);
    const std::string m = error(t);
    EXPECT_NE(m.find("bad.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("link_3"), std::string::npos) << m;
  }
  // A cycle: base_link made the child of link_6.
  {
    const std::string t = replaced(kr, "</robot>",
                                   "<joint name=\"loop\" type=\"fixed\"><parent link=\"link_6\"/><child "
                                   "link=\"base_link\"/></joint></robot>");
    const std::string m = error(t);
    EXPECT_NE(m.find("bad.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("its joints form a cycle"), std::string::npos) << m;
    EXPECT_NE(m.find("base_link → link_6"), std::string::npos) << m;
  }
  // A collision mesh that is not STL, when the collision geometry is read.
  {
    UrdfReadOptions o;
    o.collision = true;
    const std::string m = error(replaced(kr, "collision/link_2.stl", "collision/link_2.dae"), o);
    EXPECT_NE(m.find("link \"link_2\""), std::string::npos) << m;
    EXPECT_NE(m.find("not an STL file"), std::string::npos) << m;
  }
  // NaN in an origin.
  {
    const std::string m = error(replaced(kr, "xyz=\"0 0 0.675\"", "xyz=\"nan 0 0.675\""));
    EXPECT_NE(m.find("joint_a1"), std::string::npos) << m;
  }
  // NaN in an axis.
  {
    const std::string m = error(replaced(kr, "<axis xyz=\"0 0 -1\"/>", "<axis xyz=\"0 0 nan\"/>"));
    EXPECT_FALSE(m.empty());
    EXPECT_NE(m.find("bad.urdf"), std::string::npos) << m;
  }
  // Not XML at all, and a wrong tip.
  EXPECT_NE(error("<robot").find("not a valid URDF"), std::string::npos);
  UrdfReadOptions flange;
  flange.tip_link = "flange";
  EXPECT_NE(error(kr, flange).find("no link \"flange\""), std::string::npos);
  // Five moving joints to link_5.
  UrdfReadOptions short_chain;
  short_chain.tip_link = "link_5";
  EXPECT_NE(error(kr, short_chain).find("has 5 moving joints"), std::string::npos);
  // A floating joint on the chain.
  EXPECT_NE(error(replaced(kr, "<joint name=\"joint_a4\" type=\"revolute\">", "<joint name=\"joint_a4\" type=\"floating\">"))
                .find("joint \"joint_a4\" is floating"),
            std::string::npos);
  // A continuous joint has no limits: the chain reads, its limits do not.
  const auto cont = ls::io::parse_urdf(
      replaced(kr, "<joint name=\"joint_a6\" type=\"revolute\">", "<joint name=\"joint_a6\" type=\"continuous\">"), "c.urdf",
      folder);
  EXPECT_FALSE(cont.limits);
  EXPECT_NE(cont.limits_problem.find("joint_a6"), std::string::npos) << cont.limits_problem;
  EXPECT_NE(error_of([&] { (void)cont.chain(); }).find("continuous"), std::string::npos);
  // A file that is not there.
  EXPECT_NE(error_of([] { (void)ls::io::read_urdf("/nonexistent/robot.urdf"); }).find("cannot open"), std::string::npos);
}

TEST(urdf_cell, ACellNamingTheKr120UrdfBuildsTheBuiltInSystem) {
  ls::io::CellDescription builtin = ls::io::default_cell();
  ls::io::CellDescription cell = builtin;
  cell.robot.kind = "urdf";
  cell.robot.model.clear();
  cell.robot.urdf = ls::io::UrdfRobotDescription{};
  cell.robot.urdf->file = kKr120.filename().string();
  cell.robot.limits = ls::io::describe_limits(ls::kinematics::kr120r2500pro_limits());
  // Not resolved yet: a clear error, not a robot.
  EXPECT_NE(error_of([&] { (void)ls::io::make_system(cell); }).find("not resolved"), std::string::npos);
  // Through the cell file's text, relative to the URDF's folder.
  const std::string text = ls::io::format_cell(cell);
  EXPECT_NE(text.find("\"kind\": \"urdf\""), std::string::npos);
  const ls::io::CellDescription read = ls::io::parse_cell(text, "kr120-urdf.json", nullptr, kKr120.parent_path());
  ASSERT_TRUE(read.robot.urdf && read.robot.urdf->opw);
  EXPECT_EQ(read.robot.urdf->file, kKr120.filename().string());
  const auto a = ls::io::make_system(builtin), b = ls::io::make_system(read);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 1000; ++k) {
    ls::io::CellSystem::Config q;
    for (int j = 0; j < 9; ++j) q[j] = 0.1 * u(rng) + (j < 6 ? u(rng) : 0.0);
    // The same bits: the same inverse kinematics and samples downstream.
    EXPECT_TRUE(a.forward(q).matrix() == b.forward(q).matrix());
  }
  // Without joint_limits the URDF's own (KR 16-2's, for this file) are used, and the reader says so.
  ls::io::CellDescription own = read;
  own.robot.limits.reset();
  EXPECT_NEAR(ls::io::robot_limits(own).upper[0], 3.22885911619, 1e-12);
  ls::io::Warnings warnings;
  (void)ls::io::parse_cell(ls::io::format_cell(own), "own.json", &warnings, kKr120.parent_path());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("own.json: robot.joint_limits not given: the URDF's limits"), std::string::npos)
      << warnings[0];
  warnings.clear();
  (void)ls::io::parse_cell(text, "given.json", &warnings, kKr120.parent_path());
  EXPECT_TRUE(warnings.empty());
  // A missing file and a non-OPW chain name the cell and the field.
  std::string missing = replaced(text, kKr120.filename().string(), "nothere.urdf");
  const std::string m = error_of([&] { (void)ls::io::parse_cell(missing, "c.json", nullptr, kKr120.parent_path()); });
  EXPECT_NE(m.find("c.json: robot.urdf"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
  // collision "urdf" only for URDF robots.
  std::string opw_text = ls::io::format_cell(builtin);
  opw_text = replaced(opw_text, "\"joint_limits\"", "\"collision\": {\"urdf\": true}, \"joint_limits\"");
  EXPECT_NE(error_of([&] { (void)ls::io::parse_cell(opw_text, "o.json"); }).find("only a robot of kind"), std::string::npos);
}
