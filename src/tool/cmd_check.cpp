// `laserseq check PLAN [--contours F] [--cell F]`: re-verifies a plan from scratch and prints the verdict.
// Exit codes: 0 the plan passes, 1 it has violations, 2 it cannot be checked (a file that is missing or
// malformed, no cell or contour file known).

#include <cstdio>
#include <filesystem>
#include <laserseq/core/error.hpp>
#include <laserseq/io.hpp>
#include <laserseq/sequencing/check.hpp>
#include <memory>
#include <string>

#include "commands.hpp"

namespace laserseq::tool {

namespace {

namespace fs = std::filesystem;

struct CheckArgs {
  std::string plan;
  std::string contours;
  std::string cell;
  sequencing::CheckOptions options;
  bool quiet = false;
  bool allow_changed = false;  // a referenced file whose digest differs is a warning, not an error
  bool allow_empty = false;    // a plan that processes no contour passes
};

// A file the plan refers to, relative to the plan's folder. One that changed since the plan was made is an
// error (the plan was not made for it), or with `allow_changed` a warning.
fs::path referenced(const fs::path& plan_file, const std::string& path, const std::string& digest, const char* what,
                    bool allow_changed) {
  fs::path p = fs::path(path).is_absolute() ? fs::path(path) : plan_file.parent_path() / path;
  if (!fs::exists(p))
    throw Error(plan_file.string() + ": the " + what + " file it was planned with, " + p.string() +
                ", does not exist (give --" + what + " FILE)");
  if (digest.empty()) return p;
  const std::string now = io::file_digest(p);
  if (now == digest) return p;
  const std::string msg = p.string() + " has changed since the plan was made (digest " + now + ", plan " +
                          plan_file.string() + " records " + digest + ")";
  if (!allow_changed) throw Error(msg + "; --allow-changed-files checks the plan against it as it is now");
  std::fprintf(stderr, "laserseq: warning: %s\n", msg.c_str());
  return p;
}

// A file named on the command line; a missing one is bad input (exit 2) like a malformed one (the reader
// refuses one that is not a regular file, naming what it is).
fs::path given(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": the " + std::string(what) + " file does not exist");
  return path;
}

int check(const CheckArgs& a) {
  io::Warnings warnings;
  const fs::path plan_file = given(a.plan, "plan");
  const io::PlanDescription plan = io::read_plan(plan_file, &warnings);

  io::CellDescription cell;
  std::string cell_source;
  fs::path cell_file;
  if (!a.cell.empty()) {
    cell_file = given(a.cell, "cell");
  } else if (plan.cell.cell) {
    cell = *plan.cell.cell;
    cell_source = "embedded in the plan";
  } else if (!plan.cell.path.empty()) {
    cell_file = referenced(plan_file, plan.cell.path, plan.cell.digest, "cell", a.allow_changed);
  } else {
    throw Error(plan_file.string() + ": the plan records no cell (give --cell FILE)");
  }
  if (!cell_file.empty()) {
    cell = io::read_cell(cell_file, &warnings);
    cell_source = cell_file.string();
  }

  fs::path contours_file;
  if (!a.contours.empty()) {
    contours_file = given(a.contours, "contour");
  } else if (!plan.contours_path.empty()) {
    contours_file = referenced(plan_file, plan.contours_path, plan.contours_digest, "contours", a.allow_changed);
  } else if (!cell.workpiece.contours.empty() && !cell_file.empty()) {
    contours_file = cell_file.parent_path() / cell.workpiece.contours;  // the cell's own reference
  } else {
    throw Error(plan_file.string() + ": the plan records no contour file (give --contours FILE)");
  }
  const auto contours = io::read_contours(contours_file, &warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "laserseq: warning: %s\n", w.c_str());

  const sequencing::CheckReport report = sequencing::check_plan(plan, contours, cell, a.options);
  if (!a.quiet) {
    std::printf("plan       %s\n", plan_file.string().c_str());
    std::printf("contours   %s\n", contours_file.string().c_str());
    std::printf("cell       %s\n", cell_source.c_str());
  }
  std::fputs(report.summary().c_str(), stdout);
  if (!report.ok()) return 1;
  if (plan.sequence.empty() && !a.allow_empty) {
    std::printf("plan FAILED: it processes no contour (%zu skipped); --allow-empty passes such a plan\n",
                plan.skipped.size());
    return 1;
  }
  return 0;
}

int run_check(const CheckArgs& a) {
  // Input errors exit with 2, not main's 1, which here means "violations".
  try {
    return check(a);
  } catch (const Error& e) {
    std::fprintf(stderr, "laserseq: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace

Command add_check_command(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "Re-verify a plan from scratch: spot on the contours, incidence, joint limits and speeds, timing, every "
      "contour once. Exit code 0: the plan passes; 1: violations; 2: the plan cannot be checked");
  // Files are checked by the command itself, so that a missing one exits with 2 like a malformed one.
  sub->add_option("plan", args->plan, "Plan file (laserseq/plan)")->required();
  sub->add_option("--contours", args->contours,
                  "Contour file (default: the one the plan records, relative to the plan file)");
  sub->add_option("--cell", args->cell, "Cell file (default: the cell embedded in the plan, or the file it records)");
  auto& o = args->options;
  sub->add_option("--position-tolerance", o.position_tolerance, "Largest focus-to-contour distance, m")
      ->capture_default_str();
  sub->add_option("--angle-tolerance", o.angle_tolerance, "Slack on the incidence limits, rad")->capture_default_str();
  sub->add_option("--joint-tolerance", o.joint_tolerance, "Slack on the joint position limits, rad or m")
      ->capture_default_str();
  sub->add_option("--speed-tolerance", o.speed_tolerance, "Relative slack on the joint speed limits")
      ->capture_default_str();
  sub->add_option("--max-gap", o.max_gap, "Largest arc-length step between trajectory samples, m")
      ->capture_default_str();
  sub->add_option("--time-tolerance", o.time_tolerance, "Relative slack of the timing at the process speed")
      ->capture_default_str();
  sub->add_option("--max-violations", o.max_violations, "Violations listed (the rest are counted)")
      ->capture_default_str();
  sub->add_flag("-q,--quiet", args->quiet, "Print only the verdict, not the files checked");
  sub->add_flag("--allow-changed-files", args->allow_changed,
                "Check against the recorded cell or contour file even if it changed since the plan was made "
                "(a warning instead of exit 2)");
  sub->add_flag("--allow-empty", args->allow_empty, "Pass a plan that processes no contour (otherwise a violation)");
  return {sub, [args] { return run_check(*args); }, 2};
}

}  // namespace laserseq::tool
