// `laserseq export PLAN --format csv|joint-trajectory|krl [--cycle S] [--cell FILE] [--contours FILE] --out FILE`:
// the plan as one continuous program on a controller cycle (sequencing/program.hpp), written in an export
// format (io/program.hpp).
// Exit codes: 0 written, 1 the plan, the cell or an option is invalid, or a file cannot be written.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <laserseq/core/error.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sequencing/program.hpp>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string plan;
  std::string format = "csv";
  std::string cell;
  std::string contours;
  std::string out;
  std::string name;
  double cycle = 0.004;
  int decimals = 6;
  bool linear = false;
  bool quiet = false;
};

fs::path existing(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": the " + std::string(what) + " file does not exist");
  return path;
}

// A file the plan records, relative to the plan's folder; empty when it is not there (with a warning when
// it changed since the plan was made).
fs::path recorded(const fs::path& plan_file, const std::string& path, const std::string& digest) {
  if (path.empty()) return {};
  fs::path p = fs::path(path).is_absolute() ? fs::path(path) : plan_file.parent_path() / path;
  std::error_code ec;
  if (!fs::exists(p, ec)) return {};
  if (!digest.empty() && io::file_digest(p) != digest)
    std::fprintf(stderr, "laserseq: warning: %s has changed since the plan was made\n", p.string().c_str());
  return p;
}

// The KRL program name: --name, or the output's stem when it is a KRL name, or the default.
std::string program_name(const ExportArgs& a) {
  if (!a.name.empty()) return a.name;
  const std::string stem = fs::path(a.out).stem().string();
  bool ok = !stem.empty() && stem.size() <= 24 && (std::isalpha(static_cast<unsigned char>(stem[0])) || stem[0] == '_');
  for (char c : stem) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  return ok ? stem : io::ProgramWriteOptions{}.name;
}

int run_export(const ExportArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const io::ProgramWriters writers = io::ProgramWriters::with_builtins();
  const io::ProgramWriter& writer = writers.at(a.format);
  sequencing::ProgramOptions options;
  options.cycle = a.cycle;
  options.spline = !a.linear;
  options.validate("--cycle");

  io::Warnings warnings;
  const fs::path plan_file = existing(a.plan, "plan");
  const io::PlanDescription plan = io::read_plan(plan_file, &warnings);
  io::CellDescription cell;
  fs::path cell_file;
  if (!a.cell.empty()) {
    cell_file = existing(a.cell, "cell");
    cell = io::read_cell(cell_file, &warnings);
  } else if (plan.cell.cell) {
    cell = *plan.cell.cell;
  } else if (!(cell_file = recorded(plan_file, plan.cell.path, plan.cell.digest)).empty()) {
    cell = io::read_cell(cell_file, &warnings);
  } else {
    throw Error(plan_file.string() + ": cell: the plan embeds no cell and its cell file is not found (give --cell FILE)");
  }
  fs::path contours_file;
  if (!a.contours.empty()) {
    contours_file = existing(a.contours, "contour");
  } else if (!(contours_file = recorded(plan_file, plan.contours_path, plan.contours_digest)).empty()) {
  } else if (!cell_file.empty() && !cell.workpiece.contours.empty()) {
    const fs::path p = cell_file.parent_path() / cell.workpiece.contours;
    std::error_code ec;
    if (fs::exists(p, ec)) contours_file = p;
  }
  std::vector<geometry::Contour> contours;
  if (!contours_file.empty()) contours = io::read_contours(contours_file, &warnings);
  else
    warnings.push_back(plan_file.string() + ": no contour file known: the incidence is not computed (give --contours FILE)");
  for (const auto& w : warnings) std::fprintf(stderr, "laserseq: warning: %s\n", w.c_str());

  const auto built = std::chrono::steady_clock::now();
  const sequencing::ProgramResult result = sequencing::make_program(plan, cell, contours, options);
  const auto made = std::chrono::steady_clock::now();
  io::ProgramWriteOptions wo;
  wo.decimals = a.decimals;
  wo.name = program_name(a);
  const auto files = io::write_program_files(writer, result.program, a.out, wo);
  const auto end = std::chrono::steady_clock::now();

  if (!a.quiet) {
    const auto& p = result.program;
    const auto& r = result.report;
    const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
    std::printf("program    %zu cycles of %g s, %.3f s (%zu segments: %zu tasks, %zu moves)\n", p.samples.size(),
                p.cycle, p.duration(), p.segments.size(), plan.sequence.size(), p.segments.size() - plan.sequence.size());
    std::printf("timing     %.6f s of segments + %.6f s rounding each segment up to whole cycles\n",
                r.unrounded_duration, r.rounding);
    if (r.moves_lengthened > 0)
      std::printf("moves      %zu intertask moves take longer than the plan says (+%.6f s in all): the plan was timed "
                  "without the accelerations\n",
                  r.moves_lengthened, r.lengthened_by);
    if (a.linear) {
      std::printf("tasks      joint-linear between samples (--linear)\n");
    } else {
      std::printf("tasks      cubic splines on %zu of %zu sample intervals, the spot within %.3g m of the samples' "
                  "path at every cycle (tolerance %.3g m); joint-linear on %zu (a joint at its speed limit), %zu "
                  "(the spline off the path) and %zu (past a joint's position limit), in %zu of %zu tasks\n",
                  r.intervals - r.linear_for_speed - r.linear_for_path - r.linear_for_limits, r.intervals,
                  r.max_spline_deviation, r.interpolation_tolerance, r.linear_for_speed, r.linear_for_path,
                  r.linear_for_limits, r.linear_tasks.size(), plan.sequence.size());
    }
    if (!r.retimed_tasks.empty())
      std::printf("corners    %zu tasks retimed so that their sharp corners fall on cycles (+%.6f s, a stretch "
                  "slowed by at most %.1f %%)\n",
                  r.retimed_tasks.size(), r.retimed_by, 100 * (r.max_slowdown - 1));
    std::printf("samples    every plan sample within %.3g m of the program's path%s\n", r.max_sample_miss,
                r.missed_samples ? (" except " + std::to_string(r.missed_samples)).c_str() : "");
    for (const auto& f : files) {
      std::error_code ec;
      const auto size = fs::file_size(f, ec);
      std::printf("wrote      %s (%ju bytes)\n", f.string().c_str(), static_cast<std::uintmax_t>(size));
    }
    std::printf("time       %.1f ms reading, %.1f ms building, %.1f ms writing\n", ms(built - start), ms(made - built),
                ms(end - made));
  }
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write a plan as one continuous program on a controller cycle — from the cell's home through every contour "
      "and back — as CSV, a ROS joint trajectory (JSON) or a KUKA KRL program with a scanner command list. Exit "
      "code 0: written; 1: invalid input");
  sub->add_option("plan", a->plan, "Plan file (laserseq/plan)")->required();
  sub->add_option("--format", a->format, "csv, joint-trajectory or krl")
      ->check(CLI::IsMember({"csv", "joint-trajectory", "krl"}))
      ->capture_default_str();
  sub->add_option("--cycle", a->cycle, "Controller cycle, s, in (0, 1] (e.g. 0.004 or 0.012)")->capture_default_str();
  sub->add_option("--cell", a->cell, "Cell file (default: the cell embedded in the plan, or the file it records)");
  sub->add_option("--contours", a->contours,
                  "Contour file, for the incidence (default: the one the plan records, or the cell's)");
  sub->add_option("--out", a->out, "File to write (KRL: also <stem>_scanner.csv beside it)")->required();
  sub->add_option("--decimals", a->decimals, "Decimals of degrees and mm (JSON: of rad and m, 3 more); -1: exact")
      ->check(CLI::Range(-1, 12))
      ->capture_default_str();
  sub->add_option("--name", a->name, "KRL program name (default: the output file's stem)");
  sub->add_flag("--linear", a->linear, "Interpolate the tasks joint-linearly between samples instead of by splines");
  sub->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  return {sub, [a] { return run_export(*a); }};
}

}  // namespace laserseq::tool
