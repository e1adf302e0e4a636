// STL reading and writing: round trips in both encodings, the KR 120 meshes against their own headers,
// and the errors for truncated, non-STL, non-finite, out-of-range, degenerate and non-regular files.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <laserseq/collision/mesh.hpp>
#include <laserseq/core/error.hpp>
#include <laserseq/core/random.hpp>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "collision/collision_test_util.hpp"

namespace {

using laserseq::Vec3;
using laserseq::collision::parse_stl;
using laserseq::collision::StlFormat;
using laserseq::collision::TriangleMesh;

// A random mesh whose coordinates are floats (so that a binary round trip is exact).
TriangleMesh random_mesh(std::uint64_t seed, std::size_t triangles) {
  laserseq::Rng rng(seed);
  TriangleMesh m;
  for (std::size_t i = 0; i < triangles + 2; ++i)
    m.vertices.emplace_back(static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1)),
                            static_cast<float>(rng.uniform(-1, 1)));
  for (std::size_t t = 0; t < triangles; ++t)
    m.triangles.push_back({static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(t + 1),
                           static_cast<std::uint32_t>(t + 2)});
  return m;
}

void expect_same_triangles(const TriangleMesh& a, const TriangleMesh& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t t = 0; t < a.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_LE((a.corner(t, k) - b.corner(t, k)).norm(), tol) << t << " " << k;
}

// The message of the laserseq::Error that parse_stl throws for `bytes`.
std::string error_of(const std::string& bytes, const std::string& source = "part.stl") {
  try {
    (void)parse_stl(bytes, source);
  } catch (const laserseq::Error& e) {
    return e.what();
  }
  return "no error";
}

std::string read_bytes(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Stl, BinaryRoundTripIsExactForFloats) {
  const TriangleMesh m = random_mesh(1, 40);
  const std::string bytes = laserseq::collision::format_stl(m, StlFormat::kBinary);
  EXPECT_EQ(bytes.size(), 84u + 50u * 40u);
  const TriangleMesh r = parse_stl(bytes);
  expect_same_triangles(m, r, 0.0);
  EXPECT_EQ(r.vertices.size(), m.vertices.size());  // shared vertices merged back
  // Through a file, in millimetres.
  const auto file = std::filesystem::temp_directory_path() / "laserseq_test_mesh.stl";
  laserseq::collision::write_stl(file, m.transformed(Eigen::Affine3d(Eigen::Scaling(1000.0))), StlFormat::kBinary);
  expect_same_triangles(m, laserseq::collision::read_stl(file, 1e-3), 1e-7);  // float precision of mm
  std::filesystem::remove(file);
}

TEST(Stl, AsciiRoundTripIsExact) {
  TriangleMesh m = random_mesh(2, 25);
  m.vertices[3] = Vec3(0.1, -1.0 / 3.0, 1e-17);  // not floats: the text keeps every digit
  const std::string text = laserseq::collision::format_stl(m, StlFormat::kAscii, "part");
  EXPECT_EQ(text.rfind("solid part\n", 0), 0u);
  const TriangleMesh r = parse_stl(text);
  expect_same_triangles(m, r, 0.0);
  // Binary and ASCII of the same float mesh read back the same.
  const TriangleMesh f = random_mesh(3, 10);
  expect_same_triangles(parse_stl(laserseq::collision::format_stl(f, StlFormat::kAscii)),
                        parse_stl(laserseq::collision::format_stl(f, StlFormat::kBinary)), 0.0);
}

TEST(Stl, Kr120MeshesMatchTheirHeaders) {
  std::size_t total = 0;
  for (const char* name : {"base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"}) {
    const auto file = laserseq::collision::testing::kr120_mesh_folder() / (std::string(name) + ".stl");
    const std::string bytes = read_bytes(file);
    ASSERT_GE(bytes.size(), 84u) << file;
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    const TriangleMesh m = laserseq::collision::read_stl(file);
    EXPECT_EQ(m.size(), count) << name;
    EXPECT_LT(m.vertices.size(), 3 * m.size()) << name;  // shared vertices are merged
    total += m.size();
    // Plausible link-frame extents of a 2.5 m robot: within 1.5 m of the link frame, at least 2 cm wide.
    const auto b = m.bounds();
    EXPECT_LT(b.min().cwiseAbs().maxCoeff(), 1.5) << name;
    EXPECT_LT(b.max().cwiseAbs().maxCoeff(), 1.5) << name;
    EXPECT_GT(b.sizes().minCoeff(), 0.02) << name;
    if (std::string(name) == "base_link") {
      EXPECT_NEAR(b.min().z(), 0.0, 1e-3);  // stands on the floor
    } else if (std::string(name) == "link_2") {
      EXPECT_GT(b.max().x(), 1.15);  // reaches joint 3
    } else if (std::string(name) == "link_6") {
      EXPECT_NEAR(b.max().x(), 0.215, 1e-3);  // ends at the flange
    }
  }
  EXPECT_EQ(total, 29564u);  // the data README's count
}

TEST(Stl, TruncatedFilesAreErrors) {
  const std::string bytes = laserseq::collision::format_stl(random_mesh(4, 10), StlFormat::kBinary);
  const std::string cut = bytes.substr(0, bytes.size() - 7);
  const std::string e = error_of(cut);
  EXPECT_EQ(e.rfind("part.stl: truncated binary STL", 0), 0u) << e;
  EXPECT_NE(e.find("10 triangles"), std::string::npos) << e;
  const std::string text = laserseq::collision::format_stl(random_mesh(4, 10), StlFormat::kAscii);
  const std::string a = error_of(text.substr(0, text.find("endloop", text.size() / 2)));
  EXPECT_EQ(a.rfind("part.stl: truncated ASCII STL", 0), 0u) << a;
  const std::string no_end = error_of(text.substr(0, text.rfind("endsolid")));
  EXPECT_NE(no_end.find("no \"endsolid\" after 10 facets"), std::string::npos) << no_end;
  // A truncated file on disk names its path.
  const auto file = std::filesystem::temp_directory_path() / "laserseq_truncated.stl";
  {
    std::ofstream out(file, std::ios::binary);
    out.write(cut.data(), static_cast<std::streamsize>(cut.size()));
  }
  try {
    (void)laserseq::collision::read_stl(file);
    ADD_FAILURE();
  } catch (const laserseq::Error& err) {
    EXPECT_EQ(std::string(err.what()).rfind(file.string() + ": truncated", 0), 0u) << err.what();
  }
  std::filesystem::remove(file);
  EXPECT_THROW((void)laserseq::collision::read_stl(file), laserseq::Error);  // missing
}

TEST(Stl, NonStlFilesAreErrors) {
  EXPECT_EQ(error_of("").rfind("part.stl: not an STL file", 0), 0u);
  EXPECT_EQ(error_of("{\"format\": \"laserseq/cell\"}").rfind("part.stl: not an STL file", 0), 0u);
  std::string png(1000, '\0');
  png.replace(0, 8, "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(error_of(png).rfind("part.stl: not an STL file", 0), 0u) << error_of(png);
  const std::string bad = error_of("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 q\n");
  EXPECT_NE(bad.find("expected a number, got \"q\""), std::string::npos) << bad;
  EXPECT_NE(bad.find("line 4"), std::string::npos) << bad;
}

TEST(Stl, NonFiniteVerticesNameTheTriangle) {
  TriangleMesh m = random_mesh(5, 10);
  m.vertices[7] = Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);  // corner of triangles 5, 6, 7
  const std::string e = error_of(laserseq::collision::format_stl(m, StlFormat::kBinary), "nan.stl");
  EXPECT_EQ(e.rfind("nan.stl: triangle 5 (0-based)", 0), 0u) << e;
  const std::string a = error_of(laserseq::collision::format_stl(m, StlFormat::kAscii), "nan.stl");
  EXPECT_EQ(a.rfind("nan.stl: triangle 5 (0-based)", 0), 0u) << a;
  EXPECT_THROW((void)parse_stl(laserseq::collision::format_stl(random_mesh(1, 2)), "x", 0.0), laserseq::Error);
}

TEST(Stl, BoxMeshIsAClosedOutwardSurface) {
  const Vec3 size(0.3, 0.2, 0.1);
  const TriangleMesh m = laserseq::collision::box_mesh(size);
  ASSERT_EQ(m.size(), 12u);
  double volume = 0;  // divergence theorem: positive only if every normal points out
  for (std::size_t t = 0; t < m.size(); ++t) volume += m.corner(t, 0).dot(m.corner(t, 1).cross(m.corner(t, 2))) / 6;
  EXPECT_NEAR(volume, size.prod(), 1e-15);
  EXPECT_TRUE(m.bounds().max().isApprox(0.5 * size));
}

}  // namespace

namespace {

// An ASCII STL of the given facets (corners in the file's unit).
std::string ascii_stl(const std::vector<std::array<Vec3, 3>>& facets) {
  std::ostringstream s;
  s.precision(17);
  s << "solid t\n";
  for (const auto& f : facets) {
    s << "facet normal 0 0 0\nouter loop\n";
    for (const Vec3& v : f) s << "vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    s << "endloop\nendfacet\n";
  }
  s << "endsolid t\n";
  return s.str();
}

}  // namespace

TEST(Stl, ZeroAreaFacetsAreDroppedWithAWarning) {
  const Vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const std::string text = ascii_stl({{o, y, x}, {o, x, x}, {o, x, z}, {o, x, 2.0 * x}, {o, z, y}, {x, y, z}});
  std::vector<std::string> warnings;
  const TriangleMesh m = parse_stl(text, "part.stl", 1.0, &warnings);
  EXPECT_EQ(m.size(), 4u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "part.stl: 2 of 6 facets have zero area and were dropped (the first: triangle 1, 0-based)");
  EXPECT_EQ(parse_stl(text).size(), 4u);  // without a warning list: dropped all the same
  // Nothing left, or nothing at all: an error.
  EXPECT_EQ(error_of(ascii_stl({{o, x, x}, {o, x, 2.0 * x}})),
            "part.stl: every one of its 2 facets has zero area");
  EXPECT_EQ(error_of("solid e\nendsolid e\n"), "part.stl: the STL file has no facet");
}

TEST(Stl, CoordinatesBeyondACellAreRefusedNamingTheTriangle) {
  const Vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0);
  const std::string text = ascii_stl({{o, x, y}, {Vec3(-1e200, -1e200, 0), Vec3(1e200, -1e200, 0), Vec3(0, 1e200, 0)}});
  EXPECT_EQ(error_of(text).rfind("part.stl: triangle 1 (0-based) has a coordinate of -1e+200 m, beyond ±100 m", 0), 0u)
      << error_of(text);
  // The bound is on metres: 200,000 units are 20 m at 0.1 mm per unit, 200 m in mm.
  const std::string big = ascii_stl({{o, Vec3(200000, 0, 0), Vec3(0, 1, 0)}});
  EXPECT_NO_THROW((void)parse_stl(big, "big.stl", 1e-4));
  EXPECT_THROW((void)parse_stl(big, "big.stl", 1e-3), laserseq::Error);
}

TEST(Stl, OnlyRegularFilesAreRead) {
  const auto dir = std::filesystem::temp_directory_path() / ("laserseq_stl_fifo_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "pipe.stl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto message = [](const std::filesystem::path& f) {
    try {
      (void)laserseq::collision::read_stl(f);
    } catch (const laserseq::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(fifo), fifo.string() + ": is a FIFO (named pipe), expected a STL file");
  EXPECT_EQ(message(dir), dir.string() + ": is a directory, expected a STL file");
  EXPECT_EQ(message("/dev/zero"), "/dev/zero: is a character device, expected a STL file");
  std::filesystem::remove_all(dir);
}
