#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <laserseq/core/random.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/io/plan_file.hpp>
#include <string>

#include "io/io_test_util.hpp"

namespace {

using laserseq::io::LengthUnit;
using laserseq::io::PlanConfig;
using laserseq::io::PlanDescription;

PlanConfig random_q(laserseq::Rng& rng) {
  PlanConfig q(9);
  for (int j = 0; j < 8; ++j) q[j] = rng.uniform(-3, 3);
  q[8] = rng.uniform(-0.05, 0.05);
  return q;
}

PlanDescription sample_plan(bool embed_cell) {
  laserseq::Rng rng(11);
  PlanDescription p;
  const char* ids[3] = {"c01", "o02", "c03"};
  for (int k = 0; k < 3; ++k) {
    laserseq::io::PlanTask t;
    t.contour = ids[k];
    t.direction = k == 1 ? laserseq::geometry::Direction::kReverse : laserseq::geometry::Direction::kForward;
    t.entry_sigma = k == 1 ? 1.0 : rng.uniform01();
    t.entry = random_q(rng);
    t.exit = random_q(rng);
    for (int s = 0; s < (k == 2 ? 0 : 4); ++s) t.trajectory.push_back({0.1 * s + (s == 2 ? 0.0 : 0.01), random_q(rng)});
    p.sequence.push_back(t);
  }
  p.intertask = {{"c01", "o02", 0.35, {}}, {"o02", "c03", 0.8, {{0, random_q(rng)}, {0.8, random_q(rng)}}}};
  p.metrics.process_time = 12.5;
  p.metrics.intertask_time = 1.15;
  p.metrics.reconfiguration_time = 3.0;
  p.metrics.intertask_share = 1.15 / 3.0;
  p.metrics.flange_travel = 4.2;
  p.metrics.intertask_flange_travel = 1.1;
  p.metrics.cycle_time = 13.65;
  p.metrics.extra["lower_bound"] = 1.0;
  p.metrics.objective_metric = "per-joint time + settle";
  p.metrics.objective = 1.65;
  p.metrics.objective_lower_bound = 1.5;
  p.solver.name = "memetic";
  p.solver.seed = 18446744073709551615ULL;
  p.solver.stats = {{"time_total", 2.5}, {"iterations", 1234}};
  if (embed_cell) {
    p.cell.cell = laserseq::io::default_cell();
  } else {
    p.cell.path = "cell.json";
    p.cell.digest = "fnv1a64:0123456789abcdef";
    p.contours_path = "contours.json";
    p.contours_digest = "fnv1a64:fedcba9876543210";
  }
  p.skipped.push_back({"blocked", "no configuration at layer 3 (sigma 0.12): collision"});
  return p;
}

void expect_q(const PlanConfig& a, const PlanConfig& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index j = 0; j < a.size(); ++j) EXPECT_NEAR(a[j], b[j], 1e-13) << j;
}

void expect_same(const PlanDescription& a, const PlanDescription& b) {
  ASSERT_EQ(a.sequence.size(), b.sequence.size());
  for (std::size_t k = 0; k < a.sequence.size(); ++k) {
    const auto &x = a.sequence[k], &y = b.sequence[k];
    EXPECT_EQ(x.contour, y.contour);
    EXPECT_EQ(x.direction, y.direction);
    EXPECT_EQ(x.entry_sigma, y.entry_sigma);
    expect_q(x.entry, y.entry);
    expect_q(x.exit, y.exit);
    ASSERT_EQ(x.trajectory.size(), y.trajectory.size());
    for (std::size_t i = 0; i < x.trajectory.size(); ++i) {
      EXPECT_EQ(x.trajectory[i].t, y.trajectory[i].t);
      expect_q(x.trajectory[i].q, y.trajectory[i].q);
    }
  }
  ASSERT_EQ(a.skipped.size(), b.skipped.size());
  for (std::size_t k = 0; k < a.skipped.size(); ++k) {
    EXPECT_EQ(a.skipped[k].contour, b.skipped[k].contour);
    EXPECT_EQ(a.skipped[k].reason, b.skipped[k].reason);
  }
  ASSERT_EQ(a.intertask.size(), b.intertask.size());
  for (std::size_t k = 0; k < a.intertask.size(); ++k) {
    EXPECT_EQ(a.intertask[k].from, b.intertask[k].from);
    EXPECT_EQ(a.intertask[k].to, b.intertask[k].to);
    EXPECT_EQ(a.intertask[k].time, b.intertask[k].time);
    ASSERT_EQ(a.intertask[k].trajectory.size(), b.intertask[k].trajectory.size());
  }
  auto same = [](double u, double v) {
    return (std::isnan(u) && std::isnan(v)) || std::abs(u - v) <= 1e-15 * (1 + std::abs(u));
  };
  EXPECT_TRUE(same(a.metrics.process_time, b.metrics.process_time));
  EXPECT_TRUE(same(a.metrics.intertask_time, b.metrics.intertask_time));
  EXPECT_TRUE(same(a.metrics.reconfiguration_time, b.metrics.reconfiguration_time));
  EXPECT_TRUE(same(a.metrics.intertask_share, b.metrics.intertask_share));
  EXPECT_TRUE(same(a.metrics.flange_travel, b.metrics.flange_travel));
  EXPECT_TRUE(same(a.metrics.intertask_flange_travel, b.metrics.intertask_flange_travel));
  EXPECT_TRUE(same(a.metrics.cycle_time, b.metrics.cycle_time));
  EXPECT_EQ(a.metrics.extra, b.metrics.extra);
  EXPECT_EQ(a.solver.name, b.solver.name);
  EXPECT_EQ(a.solver.seed, b.solver.seed);
  EXPECT_EQ(a.solver.stats, b.solver.stats);
  EXPECT_EQ(a.cell.cell.has_value(), b.cell.cell.has_value());
  if (a.cell.cell) {
    EXPECT_TRUE(a.cell.cell->workpiece.pose.isApprox(b.cell.cell->workpiece.pose));
    EXPECT_EQ(a.cell.cell->robot.model, b.cell.cell->robot.model);
  }
  EXPECT_EQ(a.cell.path, b.cell.path);
  EXPECT_EQ(a.cell.digest, b.cell.digest);
  EXPECT_EQ(a.contours_path, b.contours_path);
  EXPECT_EQ(a.contours_digest, b.contours_digest);
  EXPECT_EQ(laserseq::io::plan_joints(a), laserseq::io::plan_joints(b));
  EXPECT_EQ(a.complete, b.complete);
  EXPECT_EQ(a.incomplete_reason, b.incomplete_reason);
  EXPECT_EQ(a.metrics.objective_metric, b.metrics.objective_metric);
  EXPECT_TRUE(same(a.metrics.objective, b.metrics.objective));
  EXPECT_TRUE(same(a.metrics.objective_lower_bound, b.metrics.objective_lower_bound));
}

TEST(PlanFile, RoundTrips) {
  for (bool embed : {true, false}) {
    PlanDescription p = sample_plan(embed);
    if (!embed) p.metrics.flange_travel = PlanDescription{}.metrics.flange_travel;  // NaN: not computed
    for (LengthUnit u : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
      const std::string text = laserseq::io::format_plan(p, {u, -1});
      expect_same(p, laserseq::io::parse_plan(text));
    }
  }
  const auto file = std::filesystem::temp_directory_path() / "laserseq_test_plan.json";
  laserseq::io::write_plan(file, sample_plan(true));
  expect_same(sample_plan(true), laserseq::io::read_plan(file));
  std::filesystem::remove(file);
}

// A plan of a 10-joint system (a track, then the arm and the scanner): the joints are written with their
// names and kinds, the prismatic ones in the file's unit, and read back; an incomplete plan says so.
// The objective's lower bound is optional (plans written before it, or without one, read as NaN) and never
// above the objective's value.
TEST(PlanFile, ObjectiveLowerBoundIsOptionalAndAtMostTheValue) {
  PlanDescription p = sample_plan(true);
  p.metrics.objective_lower_bound = PlanDescription{}.metrics.objective_lower_bound;
  const std::string without = laserseq::io::format_plan(p);
  EXPECT_TRUE(std::isnan(laserseq::io::parse_plan(without).metrics.objective_lower_bound));
  p.metrics.objective_lower_bound = p.metrics.objective;  // tight: allowed
  EXPECT_EQ(laserseq::io::parse_plan(laserseq::io::format_plan(p)).metrics.objective_lower_bound, p.metrics.objective);
  p.metrics.objective_lower_bound = 1.7;  // above the value 1.65
  try {
    (void)laserseq::io::parse_plan(laserseq::io::format_plan(p), "bad.json");
    FAIL() << "a lower bound above the objective was read";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.objective.lower_bound"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exceeds"), std::string::npos) << e.what();
  }
}

TEST(PlanFile, AnyJointCountWithNamesAndUnits) {
  PlanDescription p = sample_plan(true);
  p.joints = laserseq::kinematics::reference_joints();
  p.joints.insert(p.joints.begin(), {"track", laserseq::kinematics::JointType::kPrismatic});
  laserseq::Rng rng(5);
  auto ten = [&] {
    PlanConfig q(10);
    q << rng.uniform(0, 4), random_q(rng);
    return q;
  };
  for (auto& t : p.sequence) {
    t.entry = ten();
    t.exit = ten();
    for (auto& s : t.trajectory) s.q = ten();
  }
  for (auto& m : p.intertask)
    for (auto& s : m.trajectory) s.q = ten();
  p.complete = false;
  p.incomplete_reason = "not planned: the deadline passed before its connectivity was built";
  for (LengthUnit u : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
    const std::string text = laserseq::io::format_plan(p, {u, -1});
    EXPECT_NE(text.find("\"name\": \"track\""), std::string::npos);
    EXPECT_NE(text.find("\"complete\": false"), std::string::npos);
    expect_same(p, laserseq::io::parse_plan(text));
  }
  p.sequence[0].entry << 1.5, 3.141592653589793, 0, 0, 0, 0, 0, 0, 0, 0.01;
  const std::string mm = laserseq::io::format_plan(p, {LengthUnit::kMillimetre, 6});
  EXPECT_NE(mm.find("\"entry\": [1500.0, 180.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0]"), std::string::npos) << mm;
  // A configuration of the wrong size cannot be written, and names where.
  p.sequence[1].exit = PlanConfig::Zero(9);
  try {
    (void)laserseq::io::format_plan(p);
    ADD_FAILURE() << "no throw";
  } catch (const laserseq::Error& e) {
    EXPECT_NE(std::string(e.what()).find("task \"o02\" exit has 9 joint values, the plan has 10 joints"),
              std::string::npos)
        << e.what();
  }
}

TEST(PlanFile, ConfigurationsAreDegreesAndFileUnits) {
  PlanDescription p = sample_plan(false);
  p.sequence[0].entry << 3.141592653589793, 0, 0, 0, 0, 0, 0, 0, 0.01;
  const std::string text = laserseq::io::format_plan(p, {LengthUnit::kMillimetre, 6});
  EXPECT_NE(text.find("\"entry\": [180.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0]"), std::string::npos) << text;
}

std::string base_text() { return laserseq::io::format_plan(sample_plan(false), {LengthUnit::kMillimetre, 3}); }

// base_text with the one occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  return laserseq::io::testing::edited(base_text(), from, to);
}

// base_text with the one occurrence of `from` in sequence[0] replaced by `to`, for text that every task repeats.
std::string edited_in_first_task(const std::string& from, const std::string& to) {
  const std::string s = base_text();
  const auto second = s.find("\"contour\": \"o02\"");
  EXPECT_NE(second, std::string::npos);
  EXPECT_EQ(s.find("\"contour\": \"o02\"", second + 1), std::string::npos);
  if (second == std::string::npos) return s;
  return laserseq::io::testing::edited(s.substr(0, second), from, to) + s.substr(second);
}

void expect_error(const std::string& text, const std::string& fragment) {
  laserseq::io::testing::expect_parse_error(
      [](const std::string& t, const std::string& s) { return laserseq::io::parse_plan(t, s); }, text, "plan.json",
      "plan.json: " + fragment);
}

TEST(PlanFile, MalformedFilesNameTheJsonPath) {
  expect_error(edited("\"direction\": \"reverse\"", "\"direction\": \"sideways\""),
               "sequence[1].direction: expected \"forward\"");
  expect_error(edited("\"entry_sigma\": 1.0", "\"entry_sigma\": 1.5"), "sequence[1].entry_sigma: must lie in [0, 1]");
  expect_error(edited_in_first_task("\"entry\": [", "\"entry\": [1, "), "sequence[0].entry: expected 9 values, got 10");
  expect_error(edited("\"from\": \"o02\"", "\"from\": \"c01\""), "intertask[1].from: expected \"o02\"");
  expect_error(edited("\"time\": 0.35", "\"time\": -0.35"), "intertask[0].time: must be >= 0");
  expect_error(edited_in_first_task("[0.2, ", "[0.05, "), "sequence[0].trajectory[2][0]: times must not decrease");
  expect_error(
      edited("\"cell_file\": {\n    \"path\": \"cell.json\",\n    \"digest\": \"fnv1a64:0123456789abcdef\"\n  },\n",
             ""),
      "missing required field: \"cell\"");
  expect_error(edited("\"cycle_time\"", "\"cycle_tim\""), "metrics.cycle_tim: unknown field");
  expect_error(edited("\"process_time\": 12.5", "\"process_time\": \"long\""),
               "metrics.process_time: expected a number");
  expect_error(edited("laserseq/plan", "laserseq/contours"), "format: expected \"laserseq/plan\"");
  // An embedded cell is checked like a cell file, with the path inside the plan.
  std::string embedded = laserseq::io::format_plan(sample_plan(true), {LengthUnit::kMillimetre, 3});
  embedded.replace(embedded.find("\"mirror_spacing\": 40.0"), 22, "\"mirror_spacing\": -4.0");
  expect_error(embedded, "cell.scanner.mirror_spacing: mirror_spacing must be positive");
}

// A version 1 file (no "joints") is a plan of the reference cell's nine joints.
TEST(PlanFile, VersionOneIsTheReferenceCellsNineJoints) {
  std::string text = base_text();
  const auto a = text.find("\"version\": 2");
  ASSERT_NE(a, std::string::npos);
  text.replace(a, 12, "\"version\": 1");
  const auto j = text.find("\"joints\": [");
  const auto e = text.find("],", j);
  ASSERT_NE(j, std::string::npos);
  text.erase(j, e + 2 - j);
  const auto c = text.find("\"complete\": true,");
  ASSERT_NE(c, std::string::npos);
  text.erase(c, std::string("\"complete\": true,").size());
  const PlanDescription p = laserseq::io::parse_plan(text);
  EXPECT_TRUE(p.joints.empty());
  EXPECT_EQ(laserseq::io::plan_joints(p), laserseq::kinematics::reference_joints());
  EXPECT_EQ(p.sequence[0].entry.size(), 9);
  // Version 2 fields are unknown to version 1.
  expect_error(edited("\"version\": 2", "\"version\": 1"), "complete: unknown field");
  expect_error(edited("\"version\": 2", "\"version\": 3"), "version: version 3 is newer than this laserseq reads (2)");
  expect_error(edited("\"type\": \"prismatic\"", "\"type\": \"linear\""), "joints[8].type: expected \"revolute\" or \"prismatic\"");
}

TEST(PlanFile, FormatRejectsInconsistentPlans) {
  PlanDescription p = sample_plan(true);
  p.intertask.pop_back();
  EXPECT_THROW((void)laserseq::io::format_plan(p), laserseq::Error);
  p = sample_plan(true);
  p.cell.cell.reset();
  EXPECT_THROW((void)laserseq::io::format_plan(p), laserseq::Error);
}

TEST(PlanFile, DigestFollowsTheBytes) {
  const auto file = std::filesystem::temp_directory_path() / "laserseq_test_digest.txt";
  { std::ofstream(file) << "a"; }
  EXPECT_EQ(laserseq::io::file_digest(file), "fnv1a64:af63dc4c8601ec8c");  // FNV-1a 64 of "a"
  { std::ofstream(file) << "b"; }
  EXPECT_NE(laserseq::io::file_digest(file), "fnv1a64:af63dc4c8601ec8c");
  std::filesystem::remove(file);
  EXPECT_THROW((void)laserseq::io::file_digest(file), laserseq::Error);
}

}  // namespace
