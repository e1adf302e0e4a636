// Writes the hostile inputs of the `laserseq` CLI tests (issue 18), each a small variation of the sheet
// example (examples/sheet), into DIR:
//   contours.json, cell.json          one small circle and the sheet cell: a plan of them succeeds
//   fifo.json                          a FIFO nobody writes to
//   huge_limits_cell.json              joint limits of ±1e308°
//   obstacle_dir_cell.json             an obstacle mesh whose path is a directory (meshdir/)
//   obstacle_fifo_cell.json            an obstacle mesh whose path is a FIFO (fifo.stl)
//   obstacle_huge_cell.json            an obstacle mesh with a triangle spanning ±1e200 mm (huge.stl)
//   obstacle_degenerate_cell.json      an obstacle mesh with two zero-area facets (degenerate.stl)
//   robot_mm_cell.json                 the KR 120 link meshes (in metres) declared as mm
//   unreachable_cell.json              the workpiece 20 m away: no point can be reached
//   rotation_fixed.json                an open line with rotation_deg [30, 30], which cannot hold reversed
//   dense_circle.json                  a circle of r = 200 mm in 10⁶ points (1.3 µm apart)
//   huge_normal.json, huge_coordinate.json   a normal of [1e308, 1e308, 1e308]; a coordinate of 1e300
//   huge_dimension.gtsp                a 200-byte GTSPLIB file declaring DIMENSION : 1000000
//   huge_weight.gtsp, negative_weight.gtsp   weights of 1e308 and −7
//   rel/                               a cell naming its obstacle mesh, robot mesh folder and contours
//                                      relative to itself; decoy/a/b/ holds garbage files named like the
//                                      mesh and the contours (the robot mesh folder, resolved against it,
//                                      would not exist)
// The KR 120 meshes come from SHARED (the shared data folder).

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <laserseq/collision/mesh.hpp>
#include <laserseq/io.hpp>
#include <numbers>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace io = laserseq::io;
using laserseq::Vec3;

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

void make_fifo(const fs::path& file) {
  fs::remove(file);
  if (::mkfifo(file.c_str(), 0600) != 0) throw std::runtime_error(file.string() + ": mkfifo failed");
}

// A closed circle of `n` points, radius r (m), centred at c, in the plane z = 0, normal +z.
laserseq::geometry::Contour circle(const std::string& id, const Vec3& c, double r, std::size_t n,
                                   const laserseq::geometry::ProcessData& process = {}) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    pts.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a), c.z());
  }
  return laserseq::geometry::Contour(id, std::move(pts), {Vec3::UnitZ()}, laserseq::geometry::Closure::kClosed,
                                     process);
}

io::CollisionObject mesh_obstacle(const std::string& path) {
  io::CollisionObject o;
  o.name = "fixture";
  o.shape = io::CollisionObject::Shape::kMesh;
  o.path = path;
  o.mesh_unit = io::LengthUnit::kMillimetre;
  o.pose = laserseq::Pose(Eigen::Translation3d(-1.5, -1.5, 0.0));  // behind the robot, out of its way
  return o;
}

// A small tetrahedron (mm), or one whose last facets have zero area.
std::string tetra_stl(double size, bool degenerate) {
  std::string s = "solid t\n";
  auto facet = [&](Vec3 a, Vec3 b, Vec3 c) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (const Vec3& v : {a, b, c}) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "vertex %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      s += buf;
    }
    s += "endloop\nendfacet\n";
  };
  const Vec3 o(0, 0, 0), x(size, 0, 0), y(0, size, 0), z(0, 0, size);
  facet(o, y, x);
  facet(o, x, z);
  facet(o, z, y);
  facet(x, y, z);
  if (degenerate) {
    facet(o, x, x);          // two equal corners
    facet(o, x, 2.0 * x);    // collinear
  }
  return s + "endsolid t\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DIR SHARED\n", argv[0]);
    return 2;
  }
  try {
    const fs::path dir = argv[1];
    const fs::path kuka = fs::absolute(fs::path(argv[2]) / "robots" / "kuka_kr120r2500pro" / "collision");
    fs::create_directories(dir);
    const io::CellDescription sheet = io::read_cell(fs::path(LASERSEQ_SOURCE_DIR) / "examples/sheet/cell.json");
    // One circle of r = 50 mm on the sheet, the sheet's process.
    const auto sheet_contours = io::read_contours(fs::path(LASERSEQ_SOURCE_DIR) / "examples/sheet/contours.json");
    const auto process = sheet_contours.front().process();
    const std::vector<laserseq::geometry::Contour> one{circle("c", Vec3(0.3, 0.2, 0.0), 0.05, 64, process)};
    io::write_contours(dir / "contours.json", one);
    io::CellDescription cell = sheet;
    cell.workpiece.contours = "contours.json";
    io::write_cell(dir / "cell.json", cell);
    make_fifo(dir / "fifo.json");

    // Joint limits of ±1e308°: written by hand (write_cell refuses them).
    std::string huge = io::format_cell(sheet);
    const std::string lower = "\"lower_deg\": [-185.0", upper = "\"upper_deg\": [185.0";
    huge.replace(huge.find(lower), lower.size(), "\"lower_deg\": [-1e308");
    huge.replace(huge.find(upper), upper.size(), "\"upper_deg\": [1e308");
    write_text(dir / "huge_limits_cell.json", huge);

    fs::create_directories(dir / "meshdir");
    make_fifo(dir / "fifo.stl");
    write_text(dir / "huge.stl", "solid h\nfacet normal 0 0 1\nouter loop\nvertex -1e200 -1e200 0\n"
                                 "vertex 1e200 -1e200 0\nvertex 0 1e200 0\nendloop\nendfacet\nendsolid h\n");
    write_text(dir / "degenerate.stl", tetra_stl(100.0, true));
    for (const auto& [name, path] : {std::pair{"obstacle_dir_cell.json", "meshdir"},
                                     std::pair{"obstacle_fifo_cell.json", "fifo.stl"},
                                     std::pair{"obstacle_huge_cell.json", "huge.stl"},
                                     std::pair{"obstacle_degenerate_cell.json", "degenerate.stl"}}) {
      io::CellDescription c = sheet;
      c.obstacles.push_back(mesh_obstacle(path));
      io::write_cell(dir / name, c);
    }
    io::CellDescription mm = sheet;
    mm.robot.collision = io::RobotCollisionDescription{fs::relative(kuka, dir).string(), io::LengthUnit::kMillimetre, {}};
    io::write_cell(dir / "robot_mm_cell.json", mm);
    io::CellDescription far = sheet;
    far.workpiece.pose.translation() = Vec3(20.0, 0.0, 0.3);
    far.workpiece.collision.clear();
    io::write_cell(dir / "unreachable_cell.json", far);

    auto fixed = process;
    fixed.rotation_min = fixed.rotation_max = 30.0 * std::numbers::pi / 180.0;
    io::write_contours(dir / "rotation_fixed.json",
                       {laserseq::geometry::Contour("l", {Vec3(0.25, 0.2, 0.0), Vec3(0.3, 0.2, 0.0), Vec3(0.35, 0.21, 0.0)},
                                                    {Vec3::UnitZ()}, laserseq::geometry::Closure::kOpen, fixed)});
    io::write_contours(dir / "dense_circle.json", {circle("dense", Vec3(0.3, 0.2, 0.0), 0.2, 1'000'000, process)});

    std::string contours_text = io::format_contours(one);
    std::string normal = contours_text;
    normal.replace(normal.find("\"normal\": [0.0, 0.0, 1.0]"), std::string("\"normal\": [0.0, 0.0, 1.0]").size(),
                   "\"normal\": [1e308, 1e308, 1e308]");
    write_text(dir / "huge_normal.json", normal);
    std::string coordinate = contours_text;
    const auto p = coordinate.find('[', coordinate.find("\"points\": [") + std::string("\"points\": [").size()) + 1;
    coordinate.replace(p, coordinate.find(',', p) - p, "1e300");
    write_text(dir / "huge_coordinate.json", coordinate);

    write_text(dir / "huge_dimension.gtsp",
               "NAME : huge\nTYPE : GTSP\nDIMENSION : 1000000\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
               "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 1\n1 0\nGTSP_SET_SECTION\n1 1 -1\n2 2 -1\nEOF\n");
    const std::string head = "NAME : w\nTYPE : GTSP\nDIMENSION : 3\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
                             "EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n";
    const std::string tail = "GTSP_SET_SECTION\n1 1 -1\n2 2 3 -1\nEOF\n";
    write_text(dir / "huge_weight.gtsp", head + "0 1 2\n1 0 1e308\n2 1 0\n" + tail);
    write_text(dir / "negative_weight.gtsp", head + "0 1 2\n1 0 -7\n2 1 0\n" + tail);

    // Paths relative to the file that names them: rel/cell.json names fixture.stl, its robot mesh folder and
    // contours.json relative to rel/; the working directory decoy/a/b/ holds garbage files of those names.
    const fs::path rel = dir / "rel", decoy = dir / "decoy" / "a" / "b";
    fs::create_directories(rel);
    fs::create_directories(decoy);
    write_text(rel / "fixture.stl", tetra_stl(100.0, false));
    io::write_contours(rel / "contours.json", one);
    io::CellDescription relcell = sheet;
    relcell.obstacles.push_back(mesh_obstacle("fixture.stl"));
    relcell.robot.collision = io::RobotCollisionDescription{fs::relative(kuka, rel).string(), io::LengthUnit::kMetre, {}};
    relcell.workpiece.contours = "contours.json";
    io::write_cell(rel / "cell.json", relcell);
    for (const char* name : {"fixture.stl", "contours.json", "cell.json"}) write_text(decoy / name, "garbage\n");
    std::printf("wrote the hostile inputs to %s\n", dir.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hostile_inputs_writer: %s\n", e.what());
    return 1;
  }
}
