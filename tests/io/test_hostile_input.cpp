// Hostile input to the readers of the laserseq library (issue 18): files that are not regular files or are
// too large, declared counts the file cannot hold, values out of their sensible range, and the standard
// library's failures turned into laserseq::Error. Every error must name the file and the place.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <laserseq/core/detail/input_guard.hpp>
#include <laserseq/core/input_file.hpp>
#include <laserseq/gtsp/tsplib.hpp>
#include <laserseq/io/cell_file.hpp>
#include <laserseq/io/contours_file.hpp>
#include <laserseq/io/plan_file.hpp>
#include <laserseq/sampling/stats.hpp>
#include <new>
#include <sstream>
#include <string>

#include "io/io_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using laserseq::io::testing::edited;
using laserseq::io::testing::expect_parse_error;

// A fresh folder of its own for each test.
class HostileInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("laserseq_hostile_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path f = dir_ / name;
    std::ofstream(f, std::ios::binary) << text;
    return f;
  }
  fs::path fifo(const std::string& name) const {
    const fs::path f = dir_ / name;
    EXPECT_EQ(::mkfifo(f.c_str(), 0600), 0);
    return f;
  }
  fs::path dir_;
};

// The message of the laserseq::Error `read` throws ("no error" when it does not).
template <class Read>
std::string error_of(Read&& read) {
  try {
    read();
  } catch (const laserseq::Error& e) {
    return e.what();
  }
  return "no error";
}

std::string sheet_cell() {
  std::ifstream in(fs::path(LASERSEQ_SOURCE_DIR) / "examples/sheet/cell.json");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(HostileInput, EveryReaderRefusesAFifoAtOnceNamingIt) {
  const fs::path f = fifo("pipe");
  const std::string p = f.string() + ": is a FIFO (named pipe), expected a ";
  EXPECT_EQ(error_of([&] { (void)laserseq::io::read_contours(f); }), p + "contour file");
  EXPECT_EQ(error_of([&] { (void)laserseq::io::read_cell(f); }), p + "cell file");
  EXPECT_EQ(error_of([&] { (void)laserseq::io::read_plan(f); }), p + "plan file");
  EXPECT_EQ(error_of([&] { (void)laserseq::gtsp::read_gtsplib(f); }), p + "GTSPLIB file");
  EXPECT_EQ(error_of([&] { (void)laserseq::gtsp::read_tour(f); }), p + "TOUR file");
  EXPECT_EQ(error_of([&] { (void)laserseq::io::file_digest(f); }), p + "referenced file");
}

TEST_F(HostileInput, DirectoriesDevicesAndMissingFilesAreNamed) {
  EXPECT_EQ(error_of([&] { (void)laserseq::io::read_cell(dir_); }),
            dir_.string() + ": is a directory, expected a cell file");
  EXPECT_EQ(error_of([&] { (void)laserseq::io::read_cell("/dev/zero"); }),
            "/dev/zero: is a character device, expected a cell file");
  EXPECT_EQ(error_of([&] { (void)laserseq::io::read_contours(dir_ / "none.json"); }),
            (dir_ / "none.json").string() + ": the contour file does not exist");
}

TEST_F(HostileInput, SizeLimitsArePerKindAndCanBeRaised) {
  const fs::path f = write("cell.json", sheet_cell());
  laserseq::ReadLimits small;
  small.cell = 100;
  const std::string e = error_of([&] { (void)laserseq::io::read_cell(f, nullptr, small); });
  EXPECT_EQ(e.rfind(f.string() + ": the cell file has ", 0), 0u) << e;
  EXPECT_NE(e.find("more than the limit for cell files (100 bytes; raise laserseq::ReadLimits"), std::string::npos) << e;
  EXPECT_NO_THROW((void)laserseq::io::read_cell(f));  // the default limit holds it
  const std::string bytes = laserseq::read_input_file(f, 1 << 20, "cell");
  EXPECT_EQ(bytes, sheet_cell());
}

TEST_F(HostileInput, CellJointLimitsOfHugeMagnitudeAreRefused) {
  const auto parse = [](const std::string& t, const std::string& s) { return laserseq::io::parse_cell(t, s); };
  const std::string cell = sheet_cell();
  expect_parse_error(parse, edited(cell, "\"lower_deg\": [-185.0", "\"lower_deg\": [-1e308"), "c.json",
                     "robot.joint_limits.lower_deg[0]: a joint limit must lie within ±3600° (10 turns)");
  expect_parse_error(parse, edited(cell, "\"speed_deg_s\": [136.0", "\"speed_deg_s\": [1e300"), "c.json",
                     "robot.joint_limits.speed_deg_s[0]: a speed limit must be at most 360000°/s");
  expect_parse_error(parse, edited(cell, "\"mirror_spacing\": 40.0", "\"mirror_spacing\": 1e12"), "c.json",
                     "scanner.mirror_spacing: must lie within ±100000 mm (100 m, larger than any cell)");
  expect_parse_error(parse, edited(cell, "\"position\": [1400.0, -300.0, 300.0]", "\"position\": [1e9, 0, 0]"),
                     "c.json", "workpiece.pose.position[0]: must lie within ±100000 mm");
  expect_parse_error(parse, edited(cell, "\"speed\": 600000.0", "\"speed\": 6e9"), "c.json",
                     "scanner.focus.speed: the focus speed must be at most 1e+06 mm/s");
  // The scanner mirrors' 34,377°/s and the focus' 600 m/s are in range.
  EXPECT_NO_THROW((void)laserseq::io::parse_cell(cell, "c.json"));
}

TEST_F(HostileInput, ContourCoordinatesAndNormalsAreCheckedForSense) {
  const std::string base =
      "{\"format\": \"laserseq/contours\", \"version\": 1, \"unit\": \"mm\", \"contours\": [{\"id\": \"a\", "
      "\"closed\": false, \"points\": [[0, 0, 0], [10, 0, 0], [20, 5, 0]], \"normal\": [0, 0, 1]}]}";
  const auto parse = [](const std::string& t, const std::string& s) { return laserseq::io::parse_contours(t, s); };
  expect_parse_error(parse, edited(base, "[10, 0, 0]", "[1e300, 0, 0]"), "k.json",
                     "contours[0].points[1][0]: must lie within ±100000 mm");
  // A normal of huge (or tiny) components is a direction.
  const auto big = laserseq::io::parse_contours(edited(base, "\"normal\": [0, 0, 1]", "\"normal\": [0, 1e308, 1e308]"));
  EXPECT_NEAR(big[0].normals().front().y(), std::sqrt(0.5), 1e-12);
  const auto tiny = laserseq::io::parse_contours(edited(base, "\"normal\": [0, 0, 1]", "\"normal\": [0, 0, 1e-320]"));
  EXPECT_NEAR(tiny[0].normals().front().z(), 1.0, 1e-12);
  expect_parse_error(parse, edited(base, "\"normal\": [0, 0, 1]", "\"normal\": [0, 0, 1], \"process\": {\"rotation_deg\": [1e300, 1e300]}"),
                     "k.json", "contours[0].process.rotation_deg[0]: an angle here must lie within ±3600°");
}

TEST_F(HostileInput, GtsplibDeclaredCountsAreCheckedBeforeAllocation) {
  const auto read = [](const std::string& text, const laserseq::ReadLimits& limits = {}) {
    return error_of([&] {
      std::istringstream in(text);
      (void)laserseq::gtsp::read_gtsplib(in, "g.gtsp", limits);
    });
  };
  const std::string huge =
      "NAME : huge\nTYPE : GTSP\nDIMENSION : 1000000\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
      "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1\n1 0\nGTSP_SET_SECTION\n1 1 -1\n2 2 -1\nEOF\n";
  EXPECT_EQ(read(huge).rfind("g.gtsp:3: DIMENSION 1000000 cannot be right: a GTSP_SET_SECTION of 1000000 nodes", 0), 0u)
      << read(huge);
  // A DIMENSION the file could hold, but whose dense matrix exceeds the memory limit.
  std::string sets = "GTSP_SET_SECTION\n1";
  for (int v = 1; v <= 3000; ++v) {
    sets += ' ';
    sets += std::to_string(v);
  }
  sets += " -1\nEOF\n";
  const std::string coords_head = "NAME : m\nTYPE : GTSP\nDIMENSION : 3000\nEDGE_WEIGHT_TYPE : EUC_2D\n";
  laserseq::ReadLimits small;
  small.dense_matrix = 1 << 20;
  const std::string m = read(coords_head + sets, small);
  EXPECT_EQ(m.rfind("g.gtsp:3: DIMENSION 3000: its dense cost matrix would take 72000000 bytes, more than the limit", 0), 0u)
      << m;
  // An explicit matrix too long for the rest of the file.
  const std::string w = read("NAME : w\nTYPE : GTSP\nDIMENSION : 400\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
                             "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1 2\n" + sets);
  EXPECT_NE(w.find("g.gtsp:6: EDGE_WEIGHT_SECTION: DIMENSION 400 needs 160000 weights"), std::string::npos) << w;
  const std::string s = read("NAME : s\nTYPE : GTSP\nDIMENSION : 2\nGTSP_SETS : 900000\nEDGE_WEIGHT_TYPE : EUC_2D\n"
                             "NODE_COORD_SECTION\n1 0 0\n2 1 1\nGTSP_SET_SECTION\n900000 1 -1\n2 2 -1\nEOF\n");
  EXPECT_EQ(s.rfind("g.gtsp:4: GTSP_SETS : 900000 exceeds DIMENSION 2", 0), 0u) << s;
  const std::string c = read("NAME : c\nTYPE : GTSP\nDIMENSION : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n"
                             "1 0 0\n2 1e300 1e300\nGTSP_SET_SECTION\n1 1 -1\n2 2 -1\nEOF\n");
  EXPECT_EQ(c.rfind("g.gtsp:7: NODE_COORD_SECTION: node 2 has a coordinate beyond ±1e12", 0), 0u) << c;
}

TEST_F(HostileInput, GtsplibWeightsMustBeFiniteAndNonNegative) {
  const std::string head = "NAME : w\nTYPE : GTSP\nDIMENSION : 3\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
                           "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n";
  const std::string tail = "GTSP_SET_SECTION\n1 1 -1\n2 2 3 -1\nEOF\n";
  for (const auto& [value, shown] : {std::pair{"1e308", "1e+308"}, std::pair{"-7", "-7"}}) {
    const std::string e = error_of([&] {
      std::istringstream in(head + "0 1 2\n1 0 " + value + "\n2 1 0\n" + tail);
      (void)laserseq::gtsp::read_gtsplib(in, "g.gtsp");
    });
    EXPECT_EQ(e, std::string("g.gtsp:9: EDGE_WEIGHT_SECTION: the weight of 2 -> 3 is ") + shown +
                     "; expected a weight in [0, 1e15]");
  }
  // The diagonal is never used: anything finite may stand there (9999 and -1 are common).
  std::istringstream in(head + "-1 1 2\n1 9999 1\n2 1 0\n" + tail);
  EXPECT_NO_THROW((void)laserseq::gtsp::read_gtsplib(in, "g.gtsp"));
}

TEST_F(HostileInput, StreamReadersAreBoundedToo) {
  laserseq::ReadLimits small;
  small.tour = 10;
  const std::string e = error_of([&] {
    std::istringstream in("TYPE : TOUR\nTOUR_SECTION\n1\n-1\nEOF\n");
    (void)laserseq::gtsp::read_tour(in, "t.tour", small);
  });
  EXPECT_EQ(e, "t.tour: more than 10 bytes, the limit for TOUR files (raise laserseq::ReadLimits to read it)");
}

TEST_F(HostileInput, TheStandardLibrarysInputFailuresBecomeErrorsNamingTheSource) {
  using laserseq::detail::guard_input;
  EXPECT_EQ(error_of([] { guard_input("f.json", []() -> int { throw std::bad_alloc(); }); }),
            "f.json: not enough memory to read it (is it far larger than it should be?)");
  EXPECT_EQ(error_of([] { guard_input("f.json", []() -> int { throw std::length_error("vector"); }); }),
            "f.json: too large to read (vector)");
  EXPECT_EQ(error_of([] { guard_input("f.json", []() -> int { throw laserseq::Error("f.json: x"); }); }), "f.json: x");
  // Anything else is a bug, not input: it is not disguised.
  EXPECT_THROW(guard_input("f.json", []() -> int { throw std::logic_error("bug"); }), std::logic_error);
  EXPECT_EQ(guard_input("f.json", [] { return 3; }), 3);
}

TEST(SamplingStats, HopelessOnlyWhenEveryDrawFailsForOneReason) {
  laserseq::sampling::SamplingStats st;
  st.filter_count = 2;
  st.draws = st.no_ik = 4096;
  EXPECT_TRUE(st.hopeless());
  EXPECT_FALSE(st.hopeless(5000));  // not enough draws yet
  st.no_ik = 4000;
  st.outside_limits = 96;  // two reasons: maybe something else would work
  EXPECT_FALSE(st.hopeless());
  st = {};
  st.filter_count = 2;
  st.draws = st.draws_with_solutions = 5000;
  st.solutions = 12000;
  st.rejected[1] = 12000;  // every solution by the second filter
  EXPECT_TRUE(st.hopeless());
  st.rejected[1] = 11999;
  st.rejected[0] = 1;
  EXPECT_FALSE(st.hopeless());
  st.valid = 1;
  st.rejected[1] = 12000;
  EXPECT_FALSE(st.hopeless());  // something was valid
}

}  // namespace
