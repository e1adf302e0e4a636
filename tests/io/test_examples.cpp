// The shipped examples: they are what the generators make, they read cleanly, and the reference cell
// reaches every contour point within the incidence limits.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "io/io_test_util.hpp"

namespace {

using laserseq::Pose;
using laserseq::geometry::Contour;

const std::string kExamples = std::string(LASERSEQ_SOURCE_DIR) + "/examples/";

using laserseq::io::testing::expect_same_contours;

TEST(Examples, ShippedContoursAreTheGeneratorsOutput) {
  // Regenerate with: laserseq make-workpiece plateaus38 --out examples/plateaus38 (and sheet).
  // The shipped files hold rounded numbers: points within 1e-9, normals within 1e-8.
  expect_same_contours(laserseq::io::read_contours(kExamples + "plateaus38/contours.json"),
                       laserseq::geometry::make_plateaus_workpiece().contours, 1e-9, 1e-8);
  expect_same_contours(laserseq::io::read_contours(kExamples + "sheet/contours.json"),
                       laserseq::geometry::make_sheet_workpiece().contours, 1e-9, 1e-8);
}

TEST(Examples, ShippedCellsReadAndBuild) {
  for (const char* name : {"plateaus38", "sheet"}) {
    const auto cell = laserseq::io::read_cell(kExamples + name + "/cell.json");  // strict: no unknown fields
    EXPECT_EQ(cell.robot.model, laserseq::io::kDefaultRobotModel);
    EXPECT_EQ(cell.workpiece.contours, "contours.json");
    EXPECT_FALSE(cell.workpiece.collision.empty());
    const auto sys = laserseq::io::make_system(cell);
    EXPECT_TRUE(sys.robot().limits().upper.isApprox(laserseq::kinematics::kr120r2500pro_limits().upper, 1e-9));
  }
}

TEST(Examples, ShippedCellsAreTheExampleCells) {
  // The cell files are io::example_cell of the generated workpieces, rounded: same poses and geometry.
  const std::pair<const char*, laserseq::geometry::Workpiece> cases[] = {
      {"plateaus38", laserseq::geometry::make_plateaus_workpiece()},
      {"sheet", laserseq::geometry::make_sheet_workpiece()}};
  for (const auto& [name, w] : cases) {
    auto wp = w;
    wp.name = name;
    const auto shipped = laserseq::io::read_cell(kExamples + name + "/cell.json");
    const auto made = laserseq::io::example_cell(wp);
    EXPECT_TRUE(shipped.workpiece.pose.isApprox(made.workpiece.pose, 1e-9)) << name;
    ASSERT_EQ(shipped.workpiece.collision.size(), made.workpiece.collision.size()) << name;
    for (std::size_t i = 0; i < made.workpiece.collision.size(); ++i) {
      EXPECT_EQ(shipped.workpiece.collision[i].name, made.workpiece.collision[i].name);
      EXPECT_TRUE(shipped.workpiece.collision[i].pose.isApprox(made.workpiece.collision[i].pose, 1e-6));
      EXPECT_TRUE(shipped.workpiece.collision[i].size.isApprox(made.workpiece.collision[i].size, 1e-6));
    }
    ASSERT_EQ(shipped.obstacles.size(), made.obstacles.size()) << name;
    EXPECT_EQ(shipped.name, made.name);
  }
}

struct Reach {
  std::size_t points = 0, reachable = 0;
  std::size_t everywhere = 0;  // reachable at every (α, β) tried, not only at one
};

// For every point of every contour resampled at 1 mm: is there a beam within the contour's incidence limits
// (α, β on the limits' centre, corners and edge midpoints; Z_R in 15° steps; scanner at rest) for which the
// 9-DOF system has an IK solution inside the joint limits? Also counts the points reachable at every one of
// those (α, β), a margin against placing the workpiece at the edge of the workspace. Solutions are checked
// by FK.
Reach reachability(const std::string& name) {
  const auto cell = laserseq::io::read_cell(kExamples + name + "/cell.json");
  const auto contours =
      laserseq::io::contours_in_world(cell, laserseq::io::read_contours(kExamples + name + "/contours.json"));
  const auto sys = laserseq::io::make_system(cell);
  const Eigen::Vector3d u = Eigen::Vector3d::Zero();
  Reach r;
  for (const Contour& c0 : contours) {
    const Contour c = c0.resampled(0.001);
    const auto& lim = c.process().incidence;
    std::vector<std::pair<double, double>> angles{{0, 0}};
    for (double a : {lim.travel_min, 0.0, lim.travel_max})
      for (double b : {lim.work_min, 0.0, lim.work_max})
        if (lim.admits(a, b) && (a != 0 || b != 0)) angles.emplace_back(a, b);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Pose kerf = c.frame(i);
      std::size_t hits = 0;
      for (const auto& [a, b] : angles) {
        bool found = false;
        for (int z = 0; z < 24 && !found; ++z) {
          const laserseq::kinematics::Incidence inc{a, b, -std::numbers::pi + z * std::numbers::pi / 12};
          laserseq::kinematics::OpwModel::Solutions sols;
          if (sys.inverse(laserseq::kinematics::beam_frame(kerf, inc), u, sols) == 0) continue;
          const auto q = decltype(sys)::compose(sols[0], u);
          EXPECT_TRUE(sys.limits().contains(q, 1e-12));
          EXPECT_LE((sys.forward(q).translation() - kerf.translation()).norm(), 1e-9);
          const auto got = sys.incidence(q, kerf);
          EXPECT_NEAR(got.travel, a, 1e-9);  // the beam is the one asked for, within the limits
          EXPECT_NEAR(got.work, b, 1e-9);
          found = true;
        }
        hits += found ? 1 : 0;
      }
      ++r.points;
      r.reachable += hits > 0 ? 1 : 0;
      r.everywhere += hits == angles.size() ? 1 : 0;
    }
  }
  return r;
}

TEST(Examples, EveryContourPointIsReachableWithinTheIncidenceLimits) {
  for (const char* name : {"plateaus38", "sheet"}) {
    const Reach r = reachability(name);
    std::printf("%s: %zu points at 1 mm, %zu reachable (%.4f), %zu at every incidence sample (%.4f)\n", name, r.points,
                r.reachable, static_cast<double>(r.reachable) / static_cast<double>(r.points), r.everywhere,
                static_cast<double>(r.everywhere) / static_cast<double>(r.points));
    EXPECT_GT(r.points, 1000u);
    EXPECT_EQ(r.reachable, r.points) << name;
    EXPECT_EQ(r.everywhere, r.points) << name;
  }
}

// The small examples of docs/file-formats.md, in order: a contour file, a cell file, a plan file.
TEST(Examples, DocumentedExamplesRead) {
  std::ifstream in(std::string(LASERSEQ_SOURCE_DIR) + "/docs/file-formats.md");
  ASSERT_TRUE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> blocks;
  for (auto at = doc.find("```json\n"); at != std::string::npos; at = doc.find("```json\n", at + 1)) {
    const auto begin = at + 8;
    blocks.push_back(doc.substr(begin, doc.find("```", begin) - begin));
  }
  ASSERT_EQ(blocks.size(), 3u);
  const auto contours = laserseq::io::parse_contours(blocks[0], "docs contours");
  ASSERT_EQ(contours.size(), 2u);
  EXPECT_TRUE(contours[0].closed());
  EXPECT_NEAR(contours[0].length(), 0.12, 1e-12);
  const auto cell = laserseq::io::parse_cell(blocks[1], "docs cell");
  EXPECT_NO_THROW((void)laserseq::io::make_system(cell));
  const auto plan = laserseq::io::parse_plan(blocks[2], "docs plan");
  EXPECT_EQ(plan.sequence.size(), 2u);
  EXPECT_NEAR(plan.sequence[0].entry[8], 0.0035, 1e-15);
}

}  // namespace
