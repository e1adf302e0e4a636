// `laserseq make-workpiece NAME --out DIR`: writes the built-in example workpieces (contour file and cell
// file) from their deterministic generators; this is how examples/plateaus38, sheet, walls and pipe are made.

#include <cstdio>
#include <filesystem>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <memory>
#include <string>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

struct WorkpieceArgs {
  std::string name;
  std::string out;
  std::uint64_t seed = 38;
  std::string svg;
  bool accelerations = false;
};

int run_workpiece(const WorkpieceArgs& a) {
  geometry::Workpiece w;
  if (a.name == "plateaus38") {
    geometry::PlateausOptions o;
    o.seed = a.seed;
    w = geometry::make_plateaus_workpiece(o);
    w.name = "plateaus38";
  } else {
    try {
      w = geometry::make_example_workpiece(a.name);
    } catch (const Error& e) {
      throw Error(std::string("make-workpiece: ") + e.what());
    }
  }
  std::filesystem::create_directories(a.out);
  const std::filesystem::path dir(a.out);
  io::WriteOptions opt;
  opt.unit = io::LengthUnit::kMillimetre;
  opt.decimals = 3;
  io::write_contours(dir / "contours.json", w.contours, opt);
  const io::CellDescription cell = a.accelerations ? io::with_default_accelerations(io::example_cell(w)) : io::example_cell(w);
  io::write_cell(dir / "cell.json", cell, opt);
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
  sub->add_option("name", args->name, "plateaus38 (the reference workpiece), sheet (tutorials), walls (a box with walls at "
                  "30° to 75° and a clamp: hard contours) or pipe (non-planar contours)")->required();
  sub->add_option("--out", args->out, "Folder to write contours.json and cell.json into")->required();
  sub->add_option("--seed", args->seed, "Seed of the plateaus38 generator")->capture_default_str();
  sub->add_option("--svg", args->svg, "Also draw the contours to this SVG file");
  sub->add_flag("--accelerations", args->accelerations,
                "Give the cell acceleration limits: the KR 120 R2500 pro's defaults (KUKA's figures for its sibling "
                "KR 120 R2700-2) and the scanner's planning figures; moves and tasks are then timed with them");
  return {sub, [args] { return run_workpiece(*args); }};
}

}  // namespace laserseq::tool
