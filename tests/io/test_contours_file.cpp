#include <gtest/gtest.h>

#include <filesystem>
#include <laserseq/geometry/workpiece.hpp>
#include <laserseq/io/contours_file.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

namespace {

using laserseq::Vec3;
using laserseq::geometry::Contour;
using laserseq::io::LengthUnit;
using laserseq::io::WriteOptions;

const std::string kBase = R"({
  "format": "laserseq/contours", "version": 1, "unit": "mm",
  "contours": [
    {"id": "a", "closed": true, "points": [[0, 0, 0], [100, 0, 0], [100, 50, 0], [0, 50, 0]], "normal": [0, 0, 1]},
    {"id": "b", "points": [[0, 0, 10], [10, 0, 10], [20, 5, 10]], "normals": [[0, 0, 1], [0, 0, 2], [0, 0.1, 1]],
     "process": {"speed": 50, "max_travel_deg": 4, "work_deg": [-2, 3]}}
  ]
})";

// kBase with the one occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  return laserseq::io::testing::edited(kBase, from, to);
}

using laserseq::io::testing::expect_same_contours;

TEST(ContoursFile, ReadsAndConvertsUnits) {
  const auto c = laserseq::io::parse_contours(kBase);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c[0].closed());
  EXPECT_FALSE(c[1].closed());
  EXPECT_TRUE(c[0].point(1).isApprox(Vec3(0.1, 0, 0)));
  EXPECT_NEAR(c[0].length(), 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(c[0].process().speed, 0.1);   // the default
  EXPECT_DOUBLE_EQ(c[1].process().speed, 0.05);  // mm/s
  EXPECT_NEAR(c[1].process().incidence.travel_max, 4 * std::numbers::pi / 180, 1e-15);
  EXPECT_NEAR(c[1].process().incidence.work_min, -2 * std::numbers::pi / 180, 1e-15);
  EXPECT_TRUE(c[1].normal(2).isApprox(Vec3(0, 0.1, 1).normalized()));
  // The same file in metres gives the same contours.
  std::string m = kBase;
  m.replace(m.find("\"mm\""), 4, "\"m\"");
  const auto cm = laserseq::io::parse_contours(m);
  EXPECT_TRUE(cm[0].point(1).isApprox(Vec3(100, 0, 0)));
  // mm → m → mm gives back the numbers.
  for (LengthUnit u : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
    const auto again = laserseq::io::parse_contours(laserseq::io::format_contours(c, {u, -1}));
    expect_same_contours(c, again, 1e-15);
  }
}

TEST(ContoursFile, RoundTripsEveryProcessForm) {
  std::vector<Contour> cs = laserseq::geometry::make_sheet_workpiece().contours;
  laserseq::geometry::ProcessData cone;
  cone.incidence = laserseq::geometry::IncidenceLimits::cone_of(0.1);
  cone.speed = 0.25;
  laserseq::geometry::ProcessData asym;
  asym.incidence.travel_min = -0.05;
  asym.incidence.travel_max = 0.12;
  asym.rotation_min = -1;
  asym.rotation_max = 2;
  cs[1] = cs[1].with_process(cone);
  cs[2] = cs[2].with_process(asym);
  cs.push_back(Contour("3d", {Vec3(0, 0, 0), Vec3(0.01, 0.001, 0.002), Vec3(0.02, 0.0, 0.005)},
                       {Vec3(0, 0, 1), Vec3(0.1, 0, 1), Vec3(0, 0.2, 1)}));
  for (LengthUnit u : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
    const std::string text = laserseq::io::format_contours(cs, {u, -1});
    expect_same_contours(cs, laserseq::io::parse_contours(text), u == LengthUnit::kMetre ? 0.0 : 1e-15);
  }
  // Shared process data is written once at the top.
  const auto sheet = laserseq::geometry::make_sheet_workpiece().contours;
  const std::string text = laserseq::io::format_contours(sheet);
  EXPECT_EQ(text.find("\"process\""), text.rfind("\"process\""));
  expect_same_contours(sheet, laserseq::io::parse_contours(text), 1e-15);
  // Through a file, rounded to µm.
  const auto file = std::filesystem::temp_directory_path() / "laserseq_test_contours.json";
  laserseq::io::write_contours(file, sheet, {LengthUnit::kMillimetre, 3});
  expect_same_contours(sheet, laserseq::io::read_contours(file), 0.9e-6);
  std::filesystem::remove(file);
}

void expect_error(const std::string& text, const std::string& fragment) {
  laserseq::io::testing::expect_parse_error(
      [](const std::string& t, const std::string& s) { return laserseq::io::parse_contours(t, s); }, text, "part.json",
      fragment);
}

TEST(ContoursFile, MalformedFilesNameTheJsonPath) {
  expect_error("{\"format\": \"laserseq/contours\",\n \"version\": 1,,}", "part.json:2:");
  expect_error("[1, 2]", "expected a JSON object");
  expect_error(edited(R"("format": "laserseq/contours", )", ""), "format: missing required field");
  expect_error(edited("laserseq/contours", "laserseq/cell"), "format: expected \"laserseq/contours\"");
  expect_error(edited("\"version\": 1", "\"version\": 2"), "version: version 2 is newer");
  expect_error(edited("\"version\": 1", "\"version\": 1.5"), "version: expected an integer");
  expect_error(edited(R"("unit": "mm",)", ""), "unit: missing required field");
  expect_error(edited(R"("unit": "mm")", R"("unit": "inch")"), "unit: expected \"m\" or \"mm\"");
  expect_error(edited("[20, 5, 10]", "[20, \"x\", 10]"), "contours[1].points[2][1]: expected a number, got \"x\"");
  expect_error(edited("[20, 5, 10]", "[20, 5]"), "contours[1].points[2]: expected 3 values, got 2");
  expect_error(edited(R"("id": "a", )", ""), "contours[0].id: missing required field");
  expect_error(edited(R"("id": "b")", R"("id": "a")"), "contours[1].id: \"a\" is already the id of contours[0]");
  expect_error(edited(R"("closed": true)", R"("closed": 1)"), "contours[0].closed: expected true or false");
  expect_error(edited("\"speed\": 50", "\"speed\": -5"), "contours[1].process.speed: speed must be positive");
  expect_error(edited("[-2, 3]", "[3, -2]"), "contours[1].process.work_deg: lower limit 3° exceeds upper limit -2°");
  expect_error(edited(R"("max_travel_deg": 4)", R"("max_travel_deg": 4, "travel_deg": [1, 2])"),
               "contours[1].process.travel_deg: give either");
  expect_error(edited(R"("max_travel_deg": 4)", R"("max_incidence_deg": 4, "max_travel_deg": 4)"),
               "contours[1].process.max_incidence_deg: give either a cone");
  expect_error(edited("[100, 50, 0]", "[100, 0, 0]"), "contours[0].points[2]: contour \"a\": point 2: repeats point 1");
  expect_error(edited("[0, 0, 1]}", "[0, 0, 0]}"),
               "contours[0].normal: contour \"a\": point 0: normal has zero length");
  expect_error(edited("[[0, 0, 1], [0, 0, 2]", "[[5, 0, 0], [0, 0, 2]"),
               "contours[1].normals[0]: contour \"b\": point 0: normal is parallel");
  expect_error(edited("[[0, 0, 1], [0, 0, 2], [0, 0.1, 1]]", "[[0, 0, 1]]"),
               "contours[1].normals: expected one normal per point");
  expect_error(edited(R"(, "normal": [0, 0, 1])", ""), "contours[0]: missing required field: \"normal\"");
  expect_error(edited("[[0, 0, 0], [100, 0, 0], [100, 50, 0], [0, 50, 0]]", "[[0, 0, 0]]"),
               "contours[0].points: contour \"a\": needs at least 2 points");
  expect_error(edited("[[0, 0, 10], [10, 0, 10], [20, 5, 10]]", "[[0, 0, 10], [10, 0, 1e999], [20, 5, 10]]"),
               "invalid JSON: number overflow parsing '1e999'");
}

TEST(ContoursFile, UnknownFieldsAreErrorsOrWarnings) {
  const std::string text = edited(R"("id": "b")", R"("id": "b", "colour": "red")");
  expect_error(text, "contours[1].colour: unknown field");
  laserseq::io::Warnings w;
  const auto c =
      laserseq::io::parse_contours(edited(R"("unit": "mm")", R"("unit": "mm", "author": "me")"), "x.json", &w);
  EXPECT_EQ(c.size(), 2u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("x.json: author: unknown field"), std::string::npos) << w[0];
  w.clear();
  (void)laserseq::io::parse_contours(edited("\"speed\": 50", "\"speed\": 50, \"power\": 3"), "x.json", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("contours[1].process.power"), std::string::npos) << w[0];
}

TEST(ContoursFile, MissingFileAndDuplicateIdsOnWrite) {
  EXPECT_THROW((void)laserseq::io::read_contours("/nonexistent/contours.json"), laserseq::Error);
  const auto sheet = laserseq::geometry::make_sheet_workpiece().contours;
  std::vector<Contour> twice{sheet[0], sheet[0]};
  EXPECT_THROW((void)laserseq::io::format_contours(twice), laserseq::Error);
}

}  // namespace
