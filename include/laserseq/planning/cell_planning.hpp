#pragma once
/// @file
/// `CellPlanning`: the whole pipeline for a cell description with the default metric (cost::MoveTime: the plan's
/// move time, synchronised with accelerations when the cell gives them, else per-joint time) and
/// sampling policy (uniform), compiled once into `laserseq::planning` — a translation unit that plans a
/// cell includes only this light header (no template of the pipeline, no FCL), and compiles in seconds.
/// Every check of BasicCellPlanning is made (collision, line of sight, intertask moves, the plan checker).
/// For another metric or sampler use BasicCellPlanning (basic_cell_planning.hpp).
///
/// Example (everything in memory, no files):
/// @code
/// laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
/// laserseq::planning::CellPlanning planning(laserseq::io::example_cell(w), w.contours, {});
/// std::stop_source cancel;
/// laserseq::sequencing::PlanControl control;
/// control.stop = laserseq::StopCondition(cancel.get_token()).with_timeout(10.0);
/// const laserseq::sequencing::PlanResult r = planning.plan(control);
/// if (!r.ok()) std::cerr << r.message << "\n";
/// @endcode

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/stop.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/planning/checks.hpp"
#include "laserseq/sequencing/options.hpp"
#include "laserseq/sequencing/result.hpp"

namespace laserseq::planning {

/// The GTSPLIB NAME of an exported E-GTSP of `identity` (CellPlanning::Prepared::identity):
/// "laserseq-" and its 16 hex digits.
[[nodiscard]] std::string instance_name(const std::string& identity);

/// What a TOUR file's NAME says of the instance it was made for: kMatches when it carries `identity`
/// (GLKH writes "NAME : <instance name>.<cost>.tour"), kOther when it carries another laserseq identity,
/// kUnknown when it carries none (a tour from a tool that does not keep the name).
enum class TourIdentity { kMatches, kOther, kUnknown };
/// See TourIdentity.
[[nodiscard]] TourIdentity tour_identity(std::string_view tour_name, const std::string& identity);

/// The pipeline on a cell description, default metric and sampler, compiled (see the file comment).
///
/// Thread safety: immutable after construction; `prepare`, `solve`, `decode`, `plan` and `write_gtsplib`
/// may run concurrently. Movable, not copyable.
class CellPlanning {
 public:
  /// What `prepare` found (steps 1–3 and the E-GTSP): opaque, for `solve`, `decode` and `write_gtsplib`.
  /// Cheap to copy (shared, immutable).
  class Prepared {
   public:
    /// kOk when an E-GTSP was built.
    [[nodiscard]] sequencing::PlanStatus status() const noexcept;
    /// Why not ok.
    [[nodiscard]] const std::string& message() const noexcept;
    /// Nodes of the E-GTSP (0 when none was built).
    [[nodiscard]] std::size_t nodes() const noexcept;
    /// Clusters of the E-GTSP (0 when none was built).
    [[nodiscard]] std::size_t clusters() const noexcept;
    /// What stopped steps 1–3 early (cancellation, the deadline), if anything.
    [[nodiscard]] Interruption interrupted() const noexcept;
    /// The step it stopped, when it did.
    [[nodiscard]] std::optional<sequencing::Step> interrupted_in() const noexcept;
    /// The E-GTSP's identity ("fnv1a64:" and 16 hex digits; empty when none was built): write_gtsplib names
    /// the instance "laserseq-" and those digits, GLKH keeps the name in its tours, and `laserseq plan
    /// --import-tour` compares it.
    [[nodiscard]] const std::string& identity() const noexcept;
    /// The lower bound on the E-GTSP (sequencing/bound.hpp; not computed when none was built or
    /// PlanOptions::bound is off).
    [[nodiscard]] const sequencing::TourBound& bound() const noexcept;
    /// Private state.
    struct Impl;

   private:
    friend class CellPlanning;
    std::shared_ptr<const Impl> impl_;
  };

  /// Planning for `cell` and `contours` (in the workpiece frame, as read from a contour file). Throws
  /// laserseq::Error for a cell that cannot be built (or its collision world: a missing mesh) or invalid
  /// options.
  CellPlanning(io::CellDescription cell, const std::vector<geometry::Contour>& contours,
               sequencing::PlanOptions options, const CellPlanningOptions& checks = {});
  ~CellPlanning();
  CellPlanning(CellPlanning&&) noexcept;             ///< movable
  CellPlanning& operator=(CellPlanning&&) noexcept;  ///< movable

  /// The cell.
  [[nodiscard]] const io::CellDescription& cell() const noexcept;
  /// The contours in the world frame.
  [[nodiscard]] const std::vector<geometry::Contour>& world_contours() const noexcept;

  /// Steps 1–3 and the E-GTSP.
  [[nodiscard]] Prepared prepare(const sequencing::PlanControl& control = {}) const;
  /// Solves with the built-in solver, decodes and verifies; the plan embeds the cell.
  [[nodiscard]] sequencing::PlanResult solve(const Prepared& p, const sequencing::PlanControl& control = {}) const;
  /// Decodes a tour from elsewhere (one node per cluster of the E-GTSP, in visiting order; the plan embeds
  /// the cell) and verifies its plan with every check a solved plan gets (status kInfeasible, no plan, when
  /// it fails). Throws laserseq::Error when it is not a tour of the instance.
  [[nodiscard]] sequencing::PlanResult decode(const Prepared& p, std::span<const int> tour) const;
  /// The CAM baseline's tour of the prepared E-GTSP (sequencing/baseline.hpp: the contours in Cartesian
  /// nearest-neighbour order, each with its reachable entry/exit pair nearest to the nominal pose); `decode`
  /// gives its checked plan. Throws laserseq::Error when no E-GTSP was built.
  [[nodiscard]] std::vector<int> nearest_neighbour_tour(const Prepared& p) const;
  /// The whole pipeline.
  [[nodiscard]] sequencing::PlanResult plan(const sequencing::PlanControl& control = {}) const;
  /// Writes the prepared E-GTSP as a GTSPLIB file (AGTSP, integer costs scaled to fit; NAME "laserseq-" and
  /// the identity's hex digits, the scale and `comment` in its COMMENT) that GLKH reads; returns the scale. Throws laserseq::Error when no E-GTSP
  /// was built or the file cannot be written.
  double write_gtsplib(const Prepared& p, const std::filesystem::path& file, const std::string& comment) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace laserseq::planning
