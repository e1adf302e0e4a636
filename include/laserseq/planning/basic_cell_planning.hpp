#pragma once
/// @file
/// Planning for a cell description (io::CellDescription) with any metric and sampling policy: the cell's
/// 9-DOF system, the contours moved from the workpiece frame into the world, the cell's collision world
/// (robot links, head housing, workpiece, fixtures) and every check of PlanChecks, and plans that embed the
/// cell. `CellPlanning` (cell_planning.hpp) is this template for the default metric and sampler, compiled
/// once into the library; include this header for another metric or sampler.
///
/// Example (an integrator's metric through every check of the cell):
/// @code
/// laserseq::planning::BasicCellPlanning<MyMetric> planning(cell, contours, options, MyMetric(...));
/// const laserseq::sequencing::PlanResult r = planning.plan();   // r.plan.metrics.objective is MyMetric's
/// @endcode

#include <type_traits>
#include <concepts>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "laserseq/collision/cell_world.hpp"
#include "laserseq/cost/metrics.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/cell_system.hpp"
#include "laserseq/planning/checked_planning.hpp"
#include "laserseq/planning/checks.hpp"
#include "laserseq/sampling/samplers.hpp"

namespace laserseq::planning {

/// The pipeline on a cell description (see the file comment).
///
/// Thread safety: immutable after construction; `prepare`, `solve`, `decode` and `plan` may run
/// concurrently. Neither copyable nor movable.
template <sequencing::PlanMetric<io::CellSystem> Metric = cost::MoveTime<9>,
          sequencing::PlanSampler Sampler = sampling::UniformSampler>
class BasicCellPlanning {
 public:
  using Checked = CheckedPlanning<io::CellSystem, Metric, Sampler>;  ///< the pipeline with its checks
  using PreparedType = typename Checked::PreparedType;                 ///< steps 1–3

  /// Planning for `cell` and `contours` (in the workpiece frame, as read from a contour file), optimising
  /// `metric`. Throws laserseq::Error for a cell that cannot be built (or its collision world: a missing
  /// mesh) or invalid options.
  BasicCellPlanning(io::CellDescription cell, const std::vector<geometry::Contour>& contours,
                    sequencing::PlanOptions options, Metric metric, const CellPlanningOptions& checks = {});

  /// The same with the metric made from the cell's joint limits (e.g. cost::PerJointTime<9>; a
  /// cost::MoveTime<9> times as `checks.timing` says, by default with accelerations when the cell has them).
  BasicCellPlanning(io::CellDescription cell, const std::vector<geometry::Contour>& contours,
                    sequencing::PlanOptions options, const CellPlanningOptions& checks = {})
    requires std::constructible_from<Metric, const kinematics::JointLimits<9>&>
      : BasicCellPlanning(std::move(cell), contours, std::move(options), default_metric(cell, checks), checks) {}

  BasicCellPlanning(const BasicCellPlanning&) = delete;             ///< not copyable
  BasicCellPlanning& operator=(const BasicCellPlanning&) = delete;  ///< not copyable

  /// The cell.
  [[nodiscard]] const io::CellDescription& cell() const noexcept { return cell_; }
  /// The cell's system.
  [[nodiscard]] const io::CellSystem& system() const noexcept { return checked_.system(); }
  /// The contours in the world frame.
  [[nodiscard]] const std::vector<geometry::Contour>& world_contours() const noexcept {
    return checked_.world_contours();
  }
  /// The pipeline with its checks.
  [[nodiscard]] const Checked& checked() const noexcept { return checked_; }

  // The members that run the pipeline are defined below the class, not in it: for the default metric and
  // sampler they are compiled once into laserseq::planning (the explicit instantiation at the end of this
  // file), and a unit that uses BasicCellPlanning<> links them instead of instantiating the pipeline again.

  /// Steps 1–3 and the E-GTSP.
  [[nodiscard]] PreparedType prepare(const sequencing::PlanControl& control = {}) const;
  /// Solves with the built-in solver, decodes and verifies; the plan embeds the cell.
  [[nodiscard]] sequencing::PlanResult solve(const PreparedType& p, const sequencing::PlanControl& control = {}) const;
  /// Decodes a tour from elsewhere; the plan embeds the cell.
  [[nodiscard]] sequencing::PlanResult decode(const PreparedType& p, std::span<const int> tour) const;
  /// The whole pipeline; the plan embeds the cell.
  [[nodiscard]] sequencing::PlanResult plan(const sequencing::PlanControl& control = {}) const;

 private:
  static std::optional<collision::World> world_of(const io::CellDescription& cell, const CellPlanningOptions& o) {
    if (!o.collision && !o.line_of_sight) return std::nullopt;
    return collision::make_world(cell, o.cell_folder, o.world);
  }
  static Metric default_metric(const io::CellDescription& cell, const CellPlanningOptions& checks) {
    const auto limits = io::make_system(cell).limits();
    if constexpr (std::is_same_v<Metric, cost::MoveTime<9>>) {
      if (checks.timing) return Metric(limits, *checks.timing);
    }
    return Metric(limits);
  }
  sequencing::PlanResult with_cell(sequencing::PlanResult r) const {
    r.plan.cell.cell = cell_;
    // A URDF robot's file by its absolute path: the plan is read from another folder than the cell.
    if (auto& u = r.plan.cell.cell->robot.urdf; u && !u->resolved.empty()) u->file = u->resolved;
    return r;
  }

  io::CellDescription cell_;
  Checked checked_;
};

template <sequencing::PlanMetric<io::CellSystem> Metric, sequencing::PlanSampler Sampler>
BasicCellPlanning<Metric, Sampler>::BasicCellPlanning(io::CellDescription cell,
                                                      const std::vector<geometry::Contour>& contours,
                                                      sequencing::PlanOptions options, Metric metric,
                                                      const CellPlanningOptions& checks)
    : cell_(std::move(cell)),
      checked_(io::make_system(cell_), io::contours_in_world(cell_, contours), world_of(cell_, checks),
               std::move(options), std::move(metric), checks) {}

template <sequencing::PlanMetric<io::CellSystem> Metric, sequencing::PlanSampler Sampler>
auto BasicCellPlanning<Metric, Sampler>::prepare(const sequencing::PlanControl& control) const -> PreparedType {
  return checked_.prepare(control);
}

template <sequencing::PlanMetric<io::CellSystem> Metric, sequencing::PlanSampler Sampler>
sequencing::PlanResult BasicCellPlanning<Metric, Sampler>::solve(const PreparedType& p,
                                                                 const sequencing::PlanControl& control) const {
  return with_cell(checked_.solve(p, control));
}

template <sequencing::PlanMetric<io::CellSystem> Metric, sequencing::PlanSampler Sampler>
sequencing::PlanResult BasicCellPlanning<Metric, Sampler>::decode(const PreparedType& p,
                                                                  std::span<const int> tour) const {
  return with_cell(checked_.decode(p, tour));
}

template <sequencing::PlanMetric<io::CellSystem> Metric, sequencing::PlanSampler Sampler>
sequencing::PlanResult BasicCellPlanning<Metric, Sampler>::plan(const sequencing::PlanControl& control) const {
  return with_cell(checked_.plan(control));
}

/// The default metric and sampler (CellPlanning's), compiled once into laserseq::planning
/// (src/planning/cell_planning.cpp).
extern template class BasicCellPlanning<cost::MoveTime<9>, sampling::UniformSampler>;

}  // namespace laserseq::planning
