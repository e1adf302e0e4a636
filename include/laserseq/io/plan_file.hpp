#pragma once
/// @file
/// Plan files (`"format": "laserseq/plan"`, version 2; version 1 files are read as plans of the reference
/// cell's nine joints): the joints, the processing order with its configurations and trajectories, the
/// moves between tasks, the metrics, the solver's statistics, whether the plan covers every contour, and
/// the cell it was planned for (embedded, or a path and a digest). `PlanDescription` is plain data in SI
/// units; the pipeline that fills it lives in the sequencing module. docs/file-formats.md defines every
/// field.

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
#include "laserseq/kinematics/joint_info.hpp"

namespace laserseq::io {

/// A configuration of the planned system, one value per joint of `PlanDescription::joints` (rad for a
/// revolute joint, m for a prismatic one): for the reference cell a1…a6, φ1, φ2 (mechanical), δ.
using PlanConfig = Eigen::VectorXd;

/// One sample of a trajectory.
struct TrajectoryPoint {
  double t = 0;                       ///< time, s (from the start of the task or move)
  PlanConfig q;                       ///< configuration at t
};

/// One contour processed: where it starts, in which direction, and how the joints move meanwhile.
struct PlanTask {
  std::string contour;                                            ///< contour id
  geometry::Direction direction = geometry::Direction::kForward;  ///< relative to the contour's point order
  double entry_sigma = 0;                                         ///< σ where processing starts, [0, 1]
  PlanConfig entry;                                               ///< configuration at the start
  PlanConfig exit;                                                ///< configuration at the end
  std::vector<TrajectoryPoint> trajectory;                        ///< times non-decreasing
};

/// The idle move from one task's exit to the next task's entry.
struct IntertaskMove {
  std::string from;                         ///< contour id of the task before
  std::string to;                           ///< contour id of the task after
  double time = 0;                          ///< duration, s
  std::vector<TrajectoryPoint> trajectory;  ///< optional samples of the move
};

/// Figures of merit of a plan (docs/file-formats.md, "metrics"). Times in s, lengths in m; NaN where not
/// computed (not written to the file, and absent fields read back as NaN). The times are physical: a move
/// takes max_j |Δq_j| / v_j (every joint at its speed limit, synchronised), whatever metric the tour was
/// optimised for; `objective` is the value of that metric over the tour, under its name.
struct PlanMetrics {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();  ///< "not computed"
  std::string objective_metric;   ///< the name of the reconfiguration metric the tour minimised
  double objective = kUnset;      ///< Σ of that metric over the intertask moves (its own unit)
  /// A lower bound on `objective` over every feasible tour of the planned E-GTSP (the sampled
  /// configurations at the plan's entry points; sequencing/bound.hpp), same unit; NaN when not computed.
  double objective_lower_bound = kUnset;
  double process_time = kUnset;   ///< laser on
  double intertask_time = kUnset; ///< idle moves between tasks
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
  /// The joints of every configuration, in order; empty means the reference cell's nine
  /// (kinematics::reference_joints()), which is what a version 1 file holds.
  std::vector<kinematics::JointInfo> joints;
  /// False when the plan leaves out contours that could have been planned (the run was cancelled or ran
  /// out of time: they are in `skipped` with that reason); true for a plan of every contour, less those
  /// skipped as unreachable on request.
  bool complete = true;
  std::string incomplete_reason;         ///< why not complete (empty when complete)
  std::vector<PlanTask> sequence;        ///< tasks in processing order
  std::vector<SkippedContour> skipped;   ///< contours left out, with the reason (empty for a complete plan)
  std::vector<IntertaskMove> intertask;  ///< moves between consecutive tasks (sequence.size() − 1 of them)
  PlanMetrics metrics;                   ///< figures of merit
  SolverRecord solver;                   ///< solver statistics
  PlanCellReference cell;                ///< the cell planned for
  std::string contours_path;             ///< optional contour file, as written
  std::string contours_digest;           ///< its file_digest, when contours_path is set
};

/// The joints of a plan: its own, or the reference cell's nine when it names none.
[[nodiscard]] std::vector<kinematics::JointInfo> plan_joints(const PlanDescription& plan);

/// The plan of a plan file. Throws laserseq::Error naming the file and JSON path for malformed JSON, a wrong
/// format or version, a missing or mistyped field, a configuration without one value per joint, a σ outside [0, 1],
/// negative or decreasing times, or an intertask move that does not join consecutive tasks; unknown fields as
/// in common.hpp; a file that is not a regular file or is larger than `limits.plan`.
PlanDescription read_plan(const std::filesystem::path& file, Warnings* warnings = nullptr,
                          const ReadLimits& limits = {});

/// read_plan from text; `source` names it in messages.
PlanDescription parse_plan(std::string_view text, std::string_view source = "<plan>", Warnings* warnings = nullptr);

/// The text of a plan file; configurations are written with revolute joints in degrees and prismatic ones
/// in the unit. Throws laserseq::Error for a configuration whose size is not the joint count.
std::string format_plan(const PlanDescription& plan, const WriteOptions& options = {});

/// Writes format_plan to `file`; throws laserseq::Error when it cannot be written.
void write_plan(const std::filesystem::path& file, const PlanDescription& plan, const WriteOptions& options = {});

/// A digest of a file's bytes, "fnv1a64:" and 16 hex digits: enough to notice that a referenced cell or
/// contour file changed (not a cryptographic hash). Throws laserseq::Error when the file cannot be read, is
/// not a regular file or is larger than `max_bytes`.
std::string file_digest(const std::filesystem::path& file, std::uint64_t max_bytes = ReadLimits{}.contours);

}  // namespace laserseq::io
