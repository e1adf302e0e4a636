// `laserseq draw --contours FILE --svg OUT`: a picture of a workpiece's contours seen from above.

#include <cstdio>
#include <laserseq/io.hpp>
#include <memory>
#include <string>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

struct DrawArgs {
  std::string contours;
  std::string svg;
  std::string title;
  double width = 1400;
  bool no_labels = false;
};

int run_draw(const DrawArgs& a) {
  io::Warnings warnings;
  const auto contours = io::read_contours(a.contours, &warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "laserseq: warning: %s\n", w.c_str());
  io::SvgOptions opt;
  opt.title = a.title.empty() ? a.contours : a.title;
  opt.width_px = a.width;
  opt.labels = !a.no_labels;
  io::write_contours_svg(a.svg, contours, opt);
  std::size_t closed = 0;
  for (const auto& c : contours) closed += c.closed() ? 1 : 0;
  std::printf("drew %zu contours (%zu closed, %zu open) to %s\n", contours.size(), closed, contours.size() - closed,
              a.svg.c_str());
  return 0;
}

}  // namespace

Command add_draw_command(CLI::App& app) {
  auto args = std::make_shared<DrawArgs>();
  CLI::App* sub = app.add_subcommand("draw", "Draw the contours of a contour file, seen from above, as SVG");
  sub->add_option("--contours", args->contours, "Contour file (laserseq/contours)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--svg", args->svg, "SVG file to write")->required();
  sub->add_option("--title", args->title, "Title above the drawing (default: the contour file's name)");
  sub->add_option("--width", args->width, "Width of the drawing in pixels")->capture_default_str();
  sub->add_flag("--no-labels", args->no_labels, "Do not write the contour ids");
  return {sub, [args] { return run_draw(*args); }};
}

}  // namespace laserseq::tool
