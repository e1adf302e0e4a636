// `laserseq make-workpiece NAME --out DIR`: writes the built-in example workpieces (contour file and cell
// file) from their deterministic generators; this is how examples/plateaus38 and examples/sheet are made.

#include <cstdio>
#include <filesystem>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

struct WorkpieceArgs {
  std::string name;
  std::string out;
  std::uint64_t seed = 38;
  std::string svg;
};

Pose translation(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Vec3(x, y, z);
  return p;
}

io::CollisionObject box(const std::string& name, const Pose& pose, const Vec3& size) {
  io::CollisionObject o;
  o.name = name;
  o.shape = io::CollisionObject::Shape::kBox;
  o.pose = pose;
  o.size = size;
  return o;
}

// The cell: the default robot at the world origin facing +x, and the workpiece on a table in front of it,
// its long side across the robot (workpiece x along world y), table top 0.3 m above the floor, footprint
// from 1.0 m to 1.0 m + footprint_y in front of axis 1 and centred on it. At that distance the KR 120
// R2500 pro reaches every point of plateaus38 with the head 0.7 m above it at ±6° (tests/io/test_examples).
io::CellDescription example_cell(const geometry::Workpiece& w) {
  io::CellDescription c = io::default_cell();
  c.name = w.name + ": " + c.name;
  constexpr double kNear = 1.0, kTable = 0.3;
  c.workpiece.pose = translation(kNear + w.footprint_y, -w.footprint_x / 2, kTable);
  c.workpiece.pose.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix();
  c.workpiece.contours = "contours.json";
  for (const auto& p : w.plateaus) {
    // A 20 mm plate under each face; a flat sheet is 2 mm thick.
    const double t = w.plateaus.size() == 1 ? 0.002 : 0.02;
    c.workpiece.collision.push_back(box(p.name, p.frame * translation(0, 0, -t / 2), Vec3(p.size_x, p.size_y, t)));
  }
  if (w.plateaus.size() > 1) {
    c.workpiece.collision.push_back(box("base", translation(w.footprint_x / 2, w.footprint_y / 2, 0.025),
                                        Vec3(w.footprint_x, w.footprint_y, 0.05)));
  }
  const Pose centre = c.workpiece.pose * translation(w.footprint_x / 2, w.footprint_y / 2, 0);
  c.obstacles.push_back(box("table", translation(centre.translation().x(), centre.translation().y(), kTable / 2),
                            Vec3(w.footprint_y + 0.1, w.footprint_x + 0.1, kTable)));
  return c;
}

int run_workpiece(const WorkpieceArgs& a) {
  geometry::Workpiece w;
  if (a.name == "plateaus38") {
    geometry::PlateausOptions o;
    o.seed = a.seed;
    w = geometry::make_plateaus_workpiece(o);
    w.name = "plateaus38";
  } else if (a.name == "sheet") {
    w = geometry::make_sheet_workpiece();
  } else {
    throw Error("make-workpiece: unknown workpiece \"" + a.name + "\" (known: plateaus38, sheet)");
  }
  std::filesystem::create_directories(a.out);
  const std::filesystem::path dir(a.out);
  io::WriteOptions opt;
  opt.unit = io::LengthUnit::kMillimetre;
  opt.decimals = 3;
  io::write_contours(dir / "contours.json", w.contours, opt);
  io::write_cell(dir / "cell.json", example_cell(w), opt);
  std::printf("wrote %s and %s (%zu contours)\n", (dir / "contours.json").c_str(), (dir / "cell.json").c_str(),
              w.contours.size());
  if (!a.svg.empty()) {
    io::SvgOptions s;
    s.title = w.name;
    io::write_contours_svg(a.svg, w.contours, s);
    std::printf("drew %s\n", a.svg.c_str());
  }
  return 0;
}

}  // namespace

Command add_workpiece_command(CLI::App& app) {
  auto args = std::make_shared<WorkpieceArgs>();
  CLI::App* sub =
      app.add_subcommand("make-workpiece", "Write a built-in example workpiece: contour file and cell file");
  sub->add_option("name", args->name, "plateaus38 (the reference workpiece) or sheet (tutorials)")->required();
  sub->add_option("--out", args->out, "Folder to write contours.json and cell.json into")->required();
  sub->add_option("--seed", args->seed, "Seed of the plateaus38 generator")->capture_default_str();
  sub->add_option("--svg", args->svg, "Also draw the contours to this SVG file");
  return {sub, [args] { return run_workpiece(*args); }};
}

}  // namespace laserseq::tool
