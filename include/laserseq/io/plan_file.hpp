#pragma once
/// @file
/// Plan files (`"format": "laserseq/plan"`, version 1): the processing order with its configurations and
/// trajectories, the moves between tasks, the metrics, the solver's statistics, and the cell it was planned
/// for (embedded, or a path and a digest). `PlanDescription` is plain data in SI units; the pipeline that
/// fills it lives in the sequencing module.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/common.hpp"

namespace laserseq::io {

/// A configuration of the remote laser system: a1…a6 (rad), φ1, φ2 (mechanical, rad), δ (m).
using PlanConfig = Eigen::Matrix<double, 9, 1>;

/// One sample of a trajectory.
struct TrajectoryPoint {
  double t = 0;                       ///< time, s (from the start of the task or move)
  PlanConfig q = PlanConfig::Zero();  ///< configuration at t
};

/// One contour processed: where it starts, in which direction, and how the joints move meanwhile.
struct PlanTask {
  std::string contour;                                            ///< contour id
  geometry::Direction direction = geometry::Direction::kForward;  ///< relative to the contour's point order
  double entry_sigma = 0;                                         ///< σ where processing starts, [0, 1]
  PlanConfig entry = PlanConfig::Zero();                          ///< configuration at the start
  PlanConfig exit = PlanConfig::Zero();                           ///< configuration at the end
  std::vector<TrajectoryPoint> trajectory;                        ///< times non-decreasing
};

/// The idle move from one task's exit to the next task's entry.
struct IntertaskMove {
  std::string from;                         ///< contour id of the task before
  std::string to;                           ///< contour id of the task after
  double time = 0;                          ///< duration, s
  std::vector<TrajectoryPoint> trajectory;  ///< optional samples of the move
};

/// Figures of merit of a plan (DESIGN.md, Files). Times in s, lengths in m; NaN where not computed (not
/// written to the file, and absent fields read back as NaN).
struct PlanMetrics {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();  ///< "not computed"
  double process_time = kUnset;                                               ///< laser on
  double intertask_time = kUnset;                                             ///< idle moves between tasks
  double reconfiguration_time = kUnset;     ///< all reconfiguration time (within and between tasks)
  double intertask_share = kUnset;          ///< intertask_time / reconfiguration_time
  double flange_travel = kUnset;            ///< Cartesian flange travel in all, m
  double intertask_flange_travel = kUnset;  ///< of it between tasks, m
  double cycle_time = kUnset;               ///< process + intertask
  std::map<std::string, double> extra;      ///< further named figures (written as they are, no unit conversion)
};

/// What the solver reports about its run.
struct SolverRecord {
  std::string name;                     ///< e.g. "memetic"
  std::uint64_t seed = 0;               ///< the seed used
  std::map<std::string, double> stats;  ///< named statistics, e.g. "time_total", "iterations"
};

/// The cell a plan was made for: embedded, or referred to by path and digest.
struct PlanCellReference {
  std::optional<CellDescription> cell;  ///< embedded cell
  std::string path;                     ///< cell file, as written (relative to the plan file)
  std::string digest;                   ///< file_digest of that file
};

/// A contour the plan leaves out (the planner was asked to skip unreachable contours), and why.
struct SkippedContour {
  std::string contour;  ///< contour id
  std::string reason;   ///< why it could not be planned
};

/// A whole plan, SI units. Plain data.
struct PlanDescription {
  std::vector<PlanTask> sequence;        ///< tasks in processing order
  std::vector<SkippedContour> skipped;   ///< contours left out, with the reason (empty for a complete plan)
  std::vector<IntertaskMove> intertask;  ///< moves between consecutive tasks (sequence.size() − 1 of them)
  PlanMetrics metrics;                   ///< figures of merit
  SolverRecord solver;                   ///< solver statistics
  PlanCellReference cell;                ///< the cell planned for
  std::string contours_path;             ///< optional contour file, as written
  std::string contours_digest;           ///< its file_digest, when contours_path is set
};

/// The plan of a plan file. Throws laserseq::Error naming the file and JSON path for malformed JSON, a wrong
/// format or version, a missing or mistyped field, a configuration without 9 values, a σ outside [0, 1],
/// negative or decreasing times, or an intertask move that does not join consecutive tasks; unknown fields as
/// in common.hpp.
PlanDescription read_plan(const std::filesystem::path& file, Warnings* warnings = nullptr);

/// read_plan from text; `source` names it in messages.
PlanDescription parse_plan(std::string_view text, std::string_view source = "<plan>", Warnings* warnings = nullptr);

/// The text of a plan file; configurations are written as a1…a6, φ1, φ2 in degrees and δ in the unit.
std::string format_plan(const PlanDescription& plan, const WriteOptions& options = {});

/// Writes format_plan to `file`; throws laserseq::Error when it cannot be written.
void write_plan(const std::filesystem::path& file, const PlanDescription& plan, const WriteOptions& options = {});

/// A digest of a file's bytes, "fnv1a64:" and 16 hex digits: enough to notice that a referenced cell or
/// contour file changed (not a cryptographic hash). Throws laserseq::Error when the file cannot be read.
std::string file_digest(const std::filesystem::path& file);

}  // namespace laserseq::io
