// Tests of GTSPLIB / TSPLIB reading and writing and of TOUR files.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "laserseq/gtsp/tsplib.hpp"

namespace laserseq::gtsp {
namespace {

namespace fs = std::filesystem;

const fs::path kDataDir = fs::path(LASERSEQ_SHARED_DATA_DIR) / "gtsplib";

struct BestKnown {
  int nodes = 0;
  int sets = 0;
  std::string type;
  double value = 0.0;
  std::string status;
};

std::map<std::string, BestKnown> load_best_known() {
  std::ifstream in(kDataDir / "best_known.tsv");
  std::map<std::string, BestKnown> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string name;
    BestKnown b;
    if (row >> name >> b.nodes >> b.sets >> b.type >> b.value >> b.status) out[name] = b;
  }
  return out;
}

DenseInstance parse(const std::string& text, const std::string& source = "test.gtsp") {
  std::istringstream in(text);
  return read_gtsplib(in, source);
}

// The what() of the Error that reading `text` throws ("" when it does not throw).
std::string read_error(const std::string& text, const std::string& source = "bad.gtsp") {
  try {
    parse(text, source);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string tour_error_text(const std::string& text, const std::string& source = "bad.tour") {
  try {
    std::istringstream in(text);
    read_tour(in, source);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Exact optimum by dynamic programming over the clusters (Held-Karp lifted to node level): the oracle
// that ties the distance functions to the proven optima of best_known.tsv without needing tours.
double exact_optimum(const DenseInstance& inst) {
  const Clustering& cl = inst.clustering();
  const int n = inst.node_count();
  const int m = inst.cluster_count();
  int start = 0;
  for (int c = 1; c < m; ++c)
    if (cl.size(c) < cl.size(start)) start = c;
  std::vector<int> bit(static_cast<std::size_t>(m), -1);
  for (int c = 0, k = 0; c < m; ++c)
    if (c != start) bit[static_cast<std::size_t>(c)] = k++;
  const std::size_t states = std::size_t{1} << (m - 1);
  const std::size_t full = states - 1;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dp(states * static_cast<std::size_t>(n));
  auto cell = [&](std::size_t mask, int v) -> double& { return dp[mask * static_cast<std::size_t>(n) + v]; };
  auto bit_of = [&](int v) { return bit[static_cast<std::size_t>(cl.cluster_of(v))]; };
  double best = inf;
  for (const int s : cl.members(start)) {
    std::fill(dp.begin(), dp.end(), inf);
    for (int v = 0; v < n; ++v)
      if (bit_of(v) >= 0) cell(std::size_t{1} << bit_of(v), v) = inst.cost(s, v);
    for (std::size_t mask = 1; mask <= full; ++mask) {
      for (int v = 0; v < n; ++v) {
        const int bv = bit_of(v);
        if (bv < 0 || !(mask >> bv & 1U)) continue;
        const double dv = cell(mask, v);
        if (dv == inf) continue;
        for (int u = 0; u < n; ++u) {
          const int bu = bit_of(u);
          if (bu < 0 || (mask >> bu & 1U)) continue;
          double& du = cell(mask | std::size_t{1} << bu, u);
          du = std::min(du, dv + inst.cost(v, u));
        }
      }
    }
    for (int v = 0; v < n; ++v)
      if (bit_of(v) >= 0) best = std::min(best, cell(full, v) + inst.cost(v, s));
  }
  return best;
}

// A small instance of 2-point sets over the given coordinates, for the metric tests.
std::string coord_file(const std::string& type, const std::vector<std::pair<double, double>>& xy) {
  std::ostringstream s;
  s << "NAME : metric\nTYPE : GTSP\nDIMENSION : " << xy.size() << "\nGTSP_SETS : 1\nEDGE_WEIGHT_TYPE : " << type
    << "\nNODE_COORD_SECTION\n";
  s.precision(17);
  for (std::size_t i = 0; i < xy.size(); ++i) s << i + 1 << " " << xy[i].first << " " << xy[i].second << "\n";
  s << "GTSP_SET_SECTION\n1";
  for (std::size_t i = 0; i < xy.size(); ++i) s << " " << i + 1;
  s << " -1\nEOF\n";
  return s.str();
}

// ---------------------------------------------------------------------------------------------------
// The library

TEST(GtsplibLibrary, EveryFileLoadsWithTheCountsOfBestKnown) {
  const auto best = load_best_known();
  ASSERT_GE(best.size(), 100U);
  int files = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& entry : fs::directory_iterator(kDataDir)) {
    if (entry.path().extension() != ".gtsp") continue;
    ++files;
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(stem);
    const DenseInstance inst = read_gtsplib(entry.path());
    const auto it = best.find(stem);
    ASSERT_NE(it, best.end()) << "no best_known.tsv row";
    EXPECT_EQ(inst.node_count(), it->second.nodes);
    EXPECT_EQ(inst.cluster_count(), it->second.sets);
    EXPECT_FALSE(inst.name().empty());
    // Every symmetric (GTSP) file must come out symmetric; the asymmetric ones all really are.
    EXPECT_EQ(inst.symmetric(), it->second.type == "GTSP");
    for (int i = 0; i < inst.node_count(); ++i) ASSERT_EQ(inst.cost(i, i), 0.0);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("load_seconds", std::to_string(seconds));
  EXPECT_EQ(files, static_cast<int>(best.size())) << "every best_known.tsv row has its file";
}

TEST(GtsplibLibrary, ExactOptimaOfSmallInstancesEqualTheProvenValues) {
  // Covers GEO (burma, ulysses), ATT (att48), EUC_2D (berlin52, eil51, st70), EXPLICIT FULL_MATRIX (br17,
  // ftv, p43, ry48p), LOWER_DIAG_ROW (gr, hk48, fri26, dantzig42) and UPPER_ROW (bayg29, brazil58), and
  // the ftv files whose DIMENSION is one more than the number in their name.
  const auto best = load_best_known();
  int checked = 0;
  for (const auto& [name, b] : best) {
    if (b.status != "proven" || b.sets > 14 || b.nodes > 200) continue;
    SCOPED_TRACE(name);
    const DenseInstance inst = read_gtsplib(kDataDir / (name + ".gtsp"));
    EXPECT_EQ(exact_optimum(inst), b.value);
    ++checked;
  }
  EXPECT_EQ(checked, 29);
}

TEST(GtsplibLibrary, KnownEntriesOfTsplibMatrices) {
  // burma14 (GEO): TSPLIB's own explicit table has d(1,2) = 153, d(1,3) = 510.
  const DenseInstance burma = read_gtsplib(kDataDir / "3burma14.gtsp");
  EXPECT_EQ(burma.cost(0, 1), 153.0);
  EXPECT_EQ(burma.cost(0, 2), 510.0);
  EXPECT_EQ(burma.name(), "3burma14");
  // br17 has 9999 on the diagonal of its FULL_MATRIX: read as 0.
  const DenseInstance br = read_gtsplib(kDataDir / "4br17.gtsp");
  EXPECT_EQ(br.cost(0, 0), 0.0);
  EXPECT_FALSE(br.symmetric());
}

// ---------------------------------------------------------------------------------------------------
// Distance functions

TEST(GtsplibMetric, Euc2dRoundsToNearest) {
  const DenseInstance inst = parse(coord_file("EUC_2D", {{0, 0}, {3, 4}, {1, 1}, {2.5, 0}}));
  EXPECT_EQ(inst.cost(0, 1), 5.0);
  EXPECT_EQ(inst.cost(0, 2), 1.0);  // sqrt 2 = 1.41
  EXPECT_EQ(inst.cost(1, 2), 4.0);  // sqrt 13 = 3.61
  EXPECT_EQ(inst.cost(0, 3), 3.0);  // 2.5 rounds up
  EXPECT_EQ(inst.cost(3, 0), 3.0);
  EXPECT_TRUE(inst.symmetric());
}

TEST(GtsplibMetric, Ceil2dRoundsUp) {
  const DenseInstance inst = parse(coord_file("CEIL_2D", {{0, 0}, {3, 4}, {1, 1}, {3, 4.001}}));
  EXPECT_EQ(inst.cost(0, 1), 5.0);
  EXPECT_EQ(inst.cost(0, 2), 2.0);
  EXPECT_EQ(inst.cost(1, 2), 4.0);
  EXPECT_EQ(inst.cost(0, 3), 6.0);
}

TEST(GtsplibMetric, AttIsPseudoEuclideanRoundedUp) {
  const DenseInstance inst = parse(coord_file("ATT", {{0, 0}, {10, 0}, {30, 40}, {30, 10}}));
  EXPECT_EQ(inst.cost(0, 1), 4.0);   // sqrt(10) = 3.16: nint 3 < r, so 4
  EXPECT_EQ(inst.cost(0, 2), 16.0);  // sqrt(250) = 15.81: nint 16 >= r
  EXPECT_EQ(inst.cost(0, 3), 10.0);  // sqrt(100) = 10 exactly
}

TEST(GtsplibMetric, GeoTruncatesDegreesAndReadsMinutes) {
  // On the equator, 1 degree of longitude: RRR * PI / 180 = 111.32, + 1, truncated: 112.
  // 0.30 is 30 minutes: 55.66 + 1 -> 56. 10.50 is 10 degrees 50 minutes = 10.8333 degrees of latitude:
  // 1206.01 + 1 -> 1207 (rounding the degrees instead, 11 - 50/60*..., would give 1132).
  const DenseInstance inst = parse(coord_file("GEO", {{0, 0}, {0, 1.0}, {0, 0.30}, {10.50, 0}, {-10.50, 0}}));
  EXPECT_EQ(inst.cost(0, 1), 112.0);
  EXPECT_EQ(inst.cost(0, 2), 56.0);
  EXPECT_EQ(inst.cost(0, 3), 1207.0);
  EXPECT_EQ(inst.cost(0, 4), 1207.0);
}

TEST(GtsplibMetric, FunctionFormatWithCoordinatesIsIgnored) {
  std::string text = coord_file("EUC_2D", {{0, 0}, {3, 4}});
  text.insert(text.find("NODE_COORD_SECTION"), "EDGE_WEIGHT_FORMAT : FUNCTION\n");
  EXPECT_EQ(parse(text).cost(0, 1), 5.0);
}

TEST(GtsplibMetric, UnknownEdgeWeightTypeNamesTheLine) {
  const std::string msg = read_error(coord_file("EUC_3D", {{0, 0}, {3, 4}}));
  EXPECT_NE(msg.find("bad.gtsp:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("EUC_3D"), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------------------
// EXPLICIT formats: one symmetric 4x4 matrix in every format

const double kSym[4][4] = {{0, 1, 2, 3}, {1, 0, 4, 5}, {2, 4, 0, 6}, {3, 5, 6, 0}};

std::string explicit_file(const std::string& format, const std::string& weights, const std::string& type = "GTSP") {
  return "NAME : explicit\nTYPE : " + type + "\nDIMENSION : 4\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\n" +
         "EDGE_WEIGHT_FORMAT : " + format + "\nEDGE_WEIGHT_SECTION\n" + weights +
         "GTSP_SET_SECTION\n1 1 2 -1\n2 3 4 -1\nEOF\n";
}

TEST(GtsplibExplicit, EveryFormatGivesTheSameMatrix) {
  const std::map<std::string, std::string> formats = {
      {"FULL_MATRIX", "0 1 2 3\n1 0 4 5\n2 4 0 6\n3 5 6 0\n"},
      {"UPPER_ROW", "1 2 3\n4 5\n6\n"},
      {"LOWER_ROW", "1\n2 4\n3 5 6\n"},
      {"UPPER_DIAG_ROW", "0 1 2 3\n0 4 5\n0 6\n0\n"},
      {"LOWER_DIAG_ROW", "0\n1 0\n2 4 0\n3 5 6 0\n"},
      {"LOWER_COL", "1 2 3 4 5 6\n"},  // = UPPER_ROW; weights may run across lines freely
      {"UPPER_COL", "1 2 4 3 5 6\n"},  // = LOWER_ROW
  };
  for (const auto& [format, weights] : formats) {
    SCOPED_TRACE(format);
    const DenseInstance inst = parse(explicit_file(format, weights));
    ASSERT_EQ(inst.node_count(), 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) EXPECT_EQ(inst.cost(i, j), kSym[i][j]) << i << "," << j;
    EXPECT_TRUE(inst.symmetric());
  }
}

TEST(GtsplibExplicit, FullMatrixKeepsAsymmetryAndZeroesTheDiagonal) {
  const DenseInstance inst =
      parse(explicit_file("FULL_MATRIX", "9999 1 2 3\n7 9999 4 5\n2 4 9999 6\n3 5 6 9999\n", "AGTSP"));
  EXPECT_EQ(inst.cost(0, 1), 1.0);
  EXPECT_EQ(inst.cost(1, 0), 7.0);
  EXPECT_EQ(inst.cost(2, 2), 0.0);
  EXPECT_FALSE(inst.symmetric());
  // TYPE does not decide symmetry; the matrix does.
  EXPECT_TRUE(parse(explicit_file("FULL_MATRIX", "0 1 2 3\n1 0 4 5\n2 4 0 6\n3 5 6 0\n", "AGTSP")).symmetric());
}

TEST(GtsplibExplicit, RealWeightsAreRead) {
  // (Negative weights are refused: tests/io/test_hostile_input.cpp.)
  const DenseInstance inst = parse(explicit_file("UPPER_ROW", "1.5 2e1 3e-1\n4.25 +5\n6\n"));
  EXPECT_EQ(inst.cost(0, 1), 1.5);
  EXPECT_EQ(inst.cost(2, 0), 20.0);
  EXPECT_EQ(inst.cost(0, 3), 0.3);
  EXPECT_EQ(inst.cost(1, 3), 5.0);
}

// ---------------------------------------------------------------------------------------------------
// Header quirks of the GTSPLIB files

TEST(GtsplibQuirks, KeywordsWithAndWithoutColonAndFreeTextTypes) {
  const std::string body =
      "DIMENSION:4\nGTSP_SETS :2 \nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT : UPPER_ROW \n"
      "EDGE_WEIGHT_SECTION\n1 2 3\n4 5\n6\nGTSP_SET_SECTION:\n2 4\n 3 -1\n1 1\n2\n-1\nEOF\nanything after EOF\n";
  for (const std::string type : {"TYPE  AGTSP", "TYPE : GTSP (M.~Hofmeister)", "TYPE : TSP", "TYPE: ATSP"}) {
    SCOPED_TRACE(type);
    const DenseInstance inst = parse("NAME:quirky\n" + type + "\nCOMMENT : x : y\n" + body);
    EXPECT_EQ(inst.name(), "quirky");
    EXPECT_EQ(inst.cluster_count(), 2);
    // Set ids in any order, members spanning lines, in the order given.
    EXPECT_EQ(inst.clustering().to_lists(), (std::vector<std::vector<int>>{{0, 1}, {3, 2}}));
    EXPECT_EQ(inst.cost(3, 2), 6.0);
  }
}

TEST(GtsplibQuirks, NameFallsBackToTheSourceStem) {
  std::string text = explicit_file("UPPER_ROW", "1 2 3\n4 5\n6\n");
  text.erase(0, text.find('\n') + 1);  // drop the NAME line
  EXPECT_EQ(parse(text, "/some/dir/12abc34.gtsp").name(), "12abc34");
}

TEST(GtsplibQuirks, WrongTypeIsRejected) {
  const std::string msg = read_error("NAME : t\nTYPE : CVRP\n");
  EXPECT_NE(msg.find("bad.gtsp:2:"), std::string::npos) << msg;
}

// ---------------------------------------------------------------------------------------------------
// Malformed files: each error names the file and the line

struct Malformed {
  const char* what;
  std::string text;
  std::string where;  // "bad.gtsp:LINE:"
  std::string says;   // part of the message
};

std::vector<Malformed> malformed_cases() {
  const std::string head =
      "NAME : m\nTYPE : GTSP\nDIMENSION : 4\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
      "EDGE_WEIGHT_FORMAT : UPPER_ROW\n";                              // lines 1-6
  const std::string weights = "EDGE_WEIGHT_SECTION\n1 2 3\n4 5\n6\n";  // lines 7-10
  const std::string coords = "NODE_COORD_SECTION\n1 0 0\n2 0 1\n3 1 0\n4 1 1\n";
  const std::string euc_head = "NAME : m\nTYPE : GTSP\nDIMENSION : 4\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EUC_2D\n";
  return {
      {"node in two clusters", head + weights + "GTSP_SET_SECTION\n1 1 2 -1\n2 3\n2 4 -1\nEOF\n",
       "bad.gtsp:14:", "node 2 is in set 1 and in set 2"},
      {"node in no cluster", head + weights + "GTSP_SET_SECTION\n1 1 2 -1\n2 3 -1\nEOF\n",
       "bad.gtsp:11:", "node 4 is in no set"},
      {"no GTSP_SET_SECTION", head + weights + "EOF\n", "bad.gtsp:11:", "expected GTSP_SET_SECTION"},
      {"no EDGE_WEIGHT_SECTION", head + "GTSP_SET_SECTION\n1 1 2 -1\n2 3 4 -1\nEOF\n",
       "bad.gtsp:10:", "expected EDGE_WEIGHT_SECTION"},
      {"no NODE_COORD_SECTION", euc_head + "GTSP_SET_SECTION\n1 1 2 -1\n2 3 4 -1\n",
       "bad.gtsp:8:", "expected NODE_COORD_SECTION"},
      {"non-numeric weight", head + "EDGE_WEIGHT_SECTION\n1 2 3\n4 x5\n6\nGTSP_SET_SECTION\n1 1 2 -1\n2 3 4 -1\n",
       "bad.gtsp:9:", "found 'x5'"},
      {"NaN weight", head + "EDGE_WEIGHT_SECTION\n1 2 3\n4 5\nnan\nGTSP_SET_SECTION\n1 1 2 -1\n2 3 4 -1\n",
       "bad.gtsp:10:", "found 'nan'"},
      {"truncated matrix", head + "EDGE_WEIGHT_SECTION\n1 2 3\n4 5\nGTSP_SET_SECTION\n1 1 2 -1\n2 3 4 -1\n",
       "bad.gtsp:10:", "truncated"},
      {"matrix truncated by end of file", head + "EDGE_WEIGHT_SECTION\n1 2 3\n4 5\n", "bad.gtsp:9:", "truncated"},
      {"missing DIMENSION",
       "NAME : m\nTYPE : GTSP\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : UPPER_ROW\n" + weights,
       "bad.gtsp:6:", "expected DIMENSION"},
      {"missing DIMENSION, no section", "NAME : m\nTYPE : GTSP\n", "bad.gtsp:2:", "expected DIMENSION"},
      {"GTSP_SETS larger than the sets given", head + weights + "GTSP_SET_SECTION\n1 1 2 3 4 -1\nEOF\n",
       "bad.gtsp:11:", "GTSP_SETS : 2 (line 4) but GTSP_SET_SECTION gives 1 sets"},
      {"GTSP_SETS smaller than the sets given", head + weights + "GTSP_SET_SECTION\n1 1 -1\n2 2 -1\n3 3 4 -1\n",
       "bad.gtsp:14:", "set id 3 is outside 1..2 (GTSP_SETS)"},
      {"unknown edge-weight type", "NAME : m\nTYPE : GTSP\nDIMENSION : 4\nEDGE_WEIGHT_TYPE : XRAY1\n",
       "bad.gtsp:4:", "XRAY1"},
      {"unknown edge-weight format", "NAME : m\nDIMENSION : 4\nEDGE_WEIGHT_FORMAT : LOWER_DIAG_COLUMN\n",
       "bad.gtsp:3:", "LOWER_DIAG_COLUMN"},
      {"set node id out of range", head + weights + "GTSP_SET_SECTION\n1 1 2 -1\n2 3 5 -1\n",
       "bad.gtsp:13:", "names node 5, outside 1..4"},
      {"coordinate node id out of range", euc_head + "NODE_COORD_SECTION\n1 0 0\n2 0 1\n0 1 0\n4 1 1\n",
       "bad.gtsp:9:", "node id 0 is outside 1..4"},
      {"coordinate given twice", euc_head + "NODE_COORD_SECTION\n1 0 0\n2 0 1\n2 1 0\n4 1 1\n",
       "bad.gtsp:9:", "node 2 is given twice"},
      {"coordinates truncated", euc_head + "NODE_COORD_SECTION\n1 0 0\n2 0 1\nGTSP_SET_SECTION\n1 1 2 -1\n",
       "bad.gtsp:9:", "has 2 of the DIMENSION 4 nodes"},
      {"non-numeric coordinate", euc_head + "NODE_COORD_SECTION\n1 0 0\n2 0 y\n", "bad.gtsp:8:", "found 'y'"},
      {"empty set", head + weights + "GTSP_SET_SECTION\n1 1 2 3 4 -1\n2 -1\n", "bad.gtsp:13:", "set 2 is empty"},
      {"set given twice", head + weights + "GTSP_SET_SECTION\n1 1 2 -1\n1 3 4 -1\n",
       "bad.gtsp:13:", "set 1 is given twice"},
      {"set without -1", head + weights + "GTSP_SET_SECTION\n1 1 2 -1\n2 3 4\nEOF\n",
       "bad.gtsp:14:", "expected a node id or -1, found 'EOF'"},
      {"format missing before the section", "NAME : m\nDIMENSION : 4\nEDGE_WEIGHT_TYPE : EXPLICIT\n" + weights,
       "bad.gtsp:4:", "expected EDGE_WEIGHT_FORMAT"},
      {"garbage keyword", head + "HELLO : world\n", "bad.gtsp:7:", "found 'HELLO'"},
      {"number where a keyword belongs", head + weights + "7\n", "bad.gtsp:11:", "expected a keyword, found '7'"},
      {"bad DIMENSION", "NAME : m\nDIMENSION : four\n", "bad.gtsp:2:", "after DIMENSION, found 'four'"},
      {"zero DIMENSION", "NAME : m\nDIMENSION : 0\n", "bad.gtsp:2:", "after DIMENSION, found '0'"},
  };
}

TEST(GtsplibErrors, EveryMalformedCaseNamesFileAndLine) {
  for (const Malformed& c : malformed_cases()) {
    SCOPED_TRACE(c.what);
    const std::string msg = read_error(c.text);
    ASSERT_FALSE(msg.empty()) << "did not throw";
    EXPECT_EQ(msg.rfind(c.where, 0), 0U) << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
  }
}

TEST(GtsplibErrors, PathOverloadNamesThePath) {
  const fs::path path = fs::path(testing::TempDir()) / "laserseq_bad_instance.gtsp";
  {
    std::ofstream out(path);
    out << "NAME : m\nTYPE : GTSP\nDIMENSION : 2\nGTSP_SETS : 1\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
           "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1\n1 zero\n";
  }
  try {
    read_gtsplib(path);
    FAIL() << "did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":9:"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(GtsplibErrors, NonexistentFile) {
  const fs::path path = fs::path(testing::TempDir()) / "laserseq_no_such_file.gtsp";
  fs::remove(path);
  try {
    read_gtsplib(path);
    FAIL() << "did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_gtsplib(fs::path(testing::TempDir())), Error);  // a directory
}

// ---------------------------------------------------------------------------------------------------
// Writing

void expect_same_instance(const DenseInstance& a, const DenseInstance& b) {
  ASSERT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.clustering().to_lists(), b.clustering().to_lists());
  EXPECT_EQ(a.symmetric(), b.symmetric());
  EXPECT_EQ(a.name(), b.name());
  for (int i = 0; i < a.node_count(); ++i)
    for (int j = 0; j < a.node_count(); ++j) ASSERT_EQ(a.cost(i, j), b.cost(i, j)) << i << "," << j;
}

GtsplibWriteOptions with_scale(double scale) {
  GtsplibWriteOptions o;
  o.scale = scale;
  return o;
}
GtsplibWriteOptions with_max_weight(std::int64_t max_weight) {
  GtsplibWriteOptions o;
  o.max_weight = max_weight;
  return o;
}
GtsplibWriteOptions with_comment(const std::string& comment) {
  GtsplibWriteOptions o;
  o.comment = comment;
  return o;
}

DenseInstance round_trip(const DenseInstance& inst, const GtsplibWriteOptions& opt = {}) {
  std::ostringstream out;
  write_gtsplib(out, inst, opt);
  return parse(out.str(), "round_trip.gtsp");
}

TEST(GtsplibWrite, SymmetricRoundTrip) {
  const DenseInstance inst = read_gtsplib(kDataDir / "11berlin52.gtsp");
  ASSERT_TRUE(inst.symmetric());
  expect_same_instance(inst, round_trip(inst));
}

TEST(GtsplibWrite, AsymmetricRoundTripThroughAFile) {
  const DenseInstance inst = read_gtsplib(kDataDir / "10ftv47.gtsp");
  ASSERT_FALSE(inst.symmetric());
  const fs::path path = fs::path(testing::TempDir()) / "laserseq_round_trip.gtsp";
  write_gtsplib(path, inst, with_comment("round trip\nsecond line"));
  expect_same_instance(inst, read_gtsplib(path));
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line) && lines.size() < 9) lines.push_back(line);
  const std::vector<std::string> header = {"NAME : 10ftv47",
                                           "TYPE : AGTSP",
                                           "COMMENT : round trip second line",
                                           "DIMENSION : 48",
                                           "GTSP_SETS : 10",
                                           "EDGE_WEIGHT_TYPE : EXPLICIT",
                                           "EDGE_WEIGHT_FORMAT : FULL_MATRIX",
                                           "EDGE_WEIGHT_SECTION"};
  EXPECT_EQ(std::vector<std::string>(lines.begin(), lines.begin() + 8), header);
  EXPECT_EQ(lines[8].rfind("0 ", 0), 0U) << "diagonal written as 0: " << lines[8];
  fs::remove(path);
}

TEST(GtsplibWrite, RealCostsScaledBy1000) {
  // Costs with three decimals (k / 1000, asymmetric): at scale 1000 the file holds exactly k.
  const int n = 6;
  auto k_of = [](int i, int j) { return 1000 + 123 * i + 41 * j * j; };
  DenseCost cost(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) cost.at(i, j) = k_of(i, j) / 1000.0;
  const DenseInstance inst(Clustering(n, {{0, 5}, {1, 2}, {3}, {4}}), cost, Symmetry::Asymmetric, "real");
  const DenseInstance back = round_trip(inst, with_scale(1000.0));
  ASSERT_EQ(back.node_count(), n);
  EXPECT_EQ(back.clustering().to_lists(), inst.clustering().to_lists());
  EXPECT_FALSE(back.symmetric());
  EXPECT_EQ(back.name(), "real");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(back.cost(i, j), i == j ? 0.0 : k_of(i, j)) << i << "," << j;
      EXPECT_NEAR(back.cost(i, j) / 1000.0, inst.cost(i, j), 1e-12);
    }
  EXPECT_EQ(back.cost(0, 1), 1041.0);
}

TEST(GtsplibWrite, SymmetricRealInstanceKeepsItsSymmetry) {
  const int n = 4;
  DenseCost cost(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) cost.at(i, j) = 0.5 * (i + j) + 0.001;
  const DenseInstance inst(Clustering(n, {{0, 1}, {2}, {3}}), cost, Symmetry::Symmetric, "sym");
  const DenseInstance back = round_trip(inst, with_scale(1000.0));
  EXPECT_TRUE(back.symmetric());
  EXPECT_EQ(back.cost(1, 3), 2001.0);
}

struct NanDiagonal {
  double operator()(int i, int j) const {
    return i == j ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(i * 10 + j);
  }
};

TEST(GtsplibWrite, TheDiagonalIsNeverAskedFor) {
  const Instance<NanDiagonal> inst(Clustering(3, {{0}, {1, 2}}), NanDiagonal{}, Symmetry::Asymmetric, "diag");
  std::ostringstream out;
  write_gtsplib(out, inst);
  const DenseInstance back = parse(out.str());
  EXPECT_EQ(back.cost(2, 1), 21.0);
  EXPECT_EQ(back.cost(1, 1), 0.0);
  EXPECT_EQ(gtsplib_scale_to_fit(inst), 1e5);  // max 21 * 10^5 = 2.1e6 <= 10^7
}

DenseInstance two_node(double c01, double c10 = 1.0) {
  DenseCost cost(2);
  cost.at(0, 1) = c01;
  cost.at(1, 0) = c10;
  return {Clustering(2, {{0}, {1}}), cost, Symmetry::Asymmetric, "two"};
}

std::string write_error(const DenseInstance& inst, const GtsplibWriteOptions& opt = {}) {
  try {
    std::ostringstream out;
    write_gtsplib(out, inst, opt);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GtsplibWrite, OverflowNaNAndNegativeThrowNamingThePair) {
  // 20000 * 1000 = 2e7 > 10^7.
  std::string msg = write_error(two_node(20000.0), with_scale(1000.0));
  EXPECT_NE(msg.find("cost(1, 2) = 20000"), std::string::npos) << msg;
  EXPECT_NE(msg.find("scale 1000"), std::string::npos) << msg;
  EXPECT_NE(msg.find("10000000"), std::string::npos) << msg;
  msg = write_error(two_node(1.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_NE(msg.find("cost(2, 1) = nan"), std::string::npos) << msg;
  EXPECT_NE(write_error(two_node(-1.0)).find("cost(1, 2) = -1"), std::string::npos);
  EXPECT_FALSE(write_error(two_node(std::numeric_limits<double>::infinity())).empty());
  // Far beyond the range of long long: must be caught before llround.
  EXPECT_FALSE(write_error(two_node(1e300), with_scale(1e6)).empty());
  // Boundaries: 10^7 + 0.4 rounds to 10^7 (allowed), 10^7 + 0.5 rounds to 10^7 + 1.
  EXPECT_EQ(write_error(two_node(10'000'000.4)), "");
  EXPECT_FALSE(write_error(two_node(10'000'000.5)).empty());
  EXPECT_EQ(write_error(two_node(2.5), with_max_weight(3)), "");
  EXPECT_FALSE(write_error(two_node(3.5), with_max_weight(3)).empty());
  // Invalid options.
  EXPECT_FALSE(write_error(two_node(1.0), with_scale(0.0)).empty());
  EXPECT_FALSE(write_error(two_node(1.0), with_scale(std::numeric_limits<double>::quiet_NaN())).empty());
}

TEST(GtsplibWrite, FailedWriteLeavesNoFile) {
  const fs::path path = fs::path(testing::TempDir()) / "laserseq_failed_write.gtsp";
  EXPECT_THROW(write_gtsplib(path, two_node(-5.0)), Error);
  EXPECT_FALSE(fs::exists(path));
}

TEST(GtsplibWrite, ScaleToFitPicksTheLargestPowerOfTenThatFits) {
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(12.3)), 1e5);       // 1.23e6 fits, 1.23e7 does not
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(5.0)), 1e6);        // capped at 10^6
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(9.9999996)), 1e6);  // 9999999.6 rounds to 10^7: fits
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(10.000001)), 1e5);  // 10000001 does not
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(123456.0)), 10.0);
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(9'999'999.0)), 1.0);
  EXPECT_EQ(gtsplib_scale_to_fit(two_node(12.3), 1000), 10.0);  // 123 fits 1000, 1230 does not
  EXPECT_THROW(gtsplib_scale_to_fit(two_node(2e7)), Error);
  EXPECT_THROW(gtsplib_scale_to_fit(two_node(std::numeric_limits<double>::quiet_NaN())), Error);
  EXPECT_THROW(gtsplib_scale_to_fit(two_node(-1.0)), Error);
  // The chosen scale writes; ten times it overflows.
  const DenseInstance inst = two_node(12.3, 7.7);
  const double s = gtsplib_scale_to_fit(inst);
  EXPECT_EQ(write_error(inst, with_scale(s)), "");
  EXPECT_FALSE(write_error(inst, with_scale(10 * s)).empty());
}

// ---------------------------------------------------------------------------------------------------
// TOUR files

TEST(Tour, WriteReadRoundTrip) {
  const std::vector<int> tour = {4, 0, 17, 3, 2};
  std::ostringstream out;
  write_tour(out, tour, "t", 1234.5);
  const std::string text = out.str();
  EXPECT_NE(text.find("COMMENT : Length = 1234.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("TYPE : TOUR\nDIMENSION : 5\nTOUR_SECTION\n5\n1\n18\n4\n3\n-1\nEOF\n"), std::string::npos)
      << text;
  std::istringstream in(text);
  EXPECT_EQ(read_tour(in, "t.tour"), tour);

  std::ostringstream no_cost;
  write_tour(no_cost, tour, "t");
  EXPECT_EQ(no_cost.str().find("COMMENT"), std::string::npos);
}

TEST(Tour, PathRoundTripAndIntegerLength) {
  const fs::path path = fs::path(testing::TempDir()) / "laserseq_round_trip.tour";
  const std::vector<int> tour = {1, 0, 2};
  write_tour(path, tour, "p", 10398.0);
  EXPECT_EQ(read_tour(path), tour);
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("COMMENT : Length = 10398\n"), std::string::npos) << s.str();
  fs::remove(path);
}

TEST(Tour, ReadsGlkhOutputAndToleratesMissingDimension) {
  const std::string glkh =
      "NAME : 40d198.10557.tour\nCOMMENT : Length = 10557\nCOMMENT : Found by GLKH [Keld Helsgaun] Mon Jan  1\n"
      "TYPE : TOUR\nDIMENSION : 3\nTOUR_SECTION\n198\n1\n7\n-1\nEOF\n";
  std::istringstream a(glkh);
  EXPECT_EQ(read_tour(a, "glkh.tour"), (std::vector<int>{197, 0, 6}));
  std::istringstream b("TYPE: TOUR\nTOUR_SECTION\n2 3\n1\n");  // no DIMENSION, no -1, no EOF
  EXPECT_EQ(read_tour(b, "short.tour"), (std::vector<int>{1, 2, 0}));
}

TEST(Tour, MalformedToursNameFileAndLine) {
  struct Case {
    const char* what;
    std::string text;
    std::string where;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"garbage in the section", "NAME : t\nTOUR_SECTION\n1\n2x\n-1\n", "bad.tour:4:", "found '2x'"},
      {"garbage line", "NAME : t\n%%\nTOUR_SECTION\n1\n-1\n", "bad.tour:2:", "found '%%'"},
      {"missing TOUR_SECTION", "NAME : t\nTYPE : TOUR\nDIMENSION : 2\nEOF\n", "bad.tour:4:", "expected TOUR_SECTION"},
      {"DIMENSION mismatch", "NAME : t\nDIMENSION : 3\nTOUR_SECTION\n1\n2\n-1\nEOF\n",
       "bad.tour:2:", "DIMENSION : 3 but TOUR_SECTION lists 2 nodes"},
      {"node id 0", "TOUR_SECTION\n1\n0\n-1\n", "bad.tour:3:", "found 0"},
      {"not a tour", "NAME : t\nTYPE : GTSP\n", "bad.tour:2:", "expected TYPE : TOUR"},
      {"bad DIMENSION", "DIMENSION : -2\nTOUR_SECTION\n1\n-1\n", "bad.tour:1:", "after DIMENSION"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string msg = tour_error_text(c.text);
    ASSERT_FALSE(msg.empty()) << "did not throw";
    EXPECT_EQ(msg.rfind(c.where, 0), 0U) << msg;
    EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
  }
}

TEST(Tour, PathOverloadErrors) {
  const fs::path missing = fs::path(testing::TempDir()) / "laserseq_no_such.tour";
  fs::remove(missing);
  try {
    read_tour(missing);
    FAIL() << "did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  const fs::path bad = fs::path(testing::TempDir()) / "laserseq_bad.tour";
  {
    std::ofstream out(bad);
    out << "NAME : t\nTYPE : TOUR\nTOUR_SECTION\n1\nbanana\n-1\n";
  }
  try {
    read_tour(bad);
    FAIL() << "did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ":5:"), std::string::npos) << e.what();
  }
  fs::remove(bad);
}

}  // namespace
}  // namespace laserseq::gtsp
