#pragma once
/// @file
/// Planning for a cell description (io::CellDescription): the 9-DOF system of the cell, the contours moved
/// from the workpiece frame into the world, the default reconfiguration metric, the cell's collision world
/// (robot links, head housing, workpiece, fixtures) and the beam's line of sight as checks on every sampled
/// and every trajectory configuration, and the plan recording the cell it was made for — what the
/// `laserseq plan` tool and CAM software that describe their cell as data use. Needs `laserseq::collision`.
///
/// Example (everything in memory, no files):
/// @code
/// laserseq::geometry::Workpiece w = laserseq::geometry::make_sheet_workpiece();
/// laserseq::sequencing::CellPlanning planning(laserseq::io::example_cell(w), w.contours, {});  // with collisions
/// laserseq::sequencing::PlanResult r = planning.plan();
/// if (!r.ok()) std::cerr << r.message << "\n";
/// @endcode

#include <cmath>
#include <filesystem>
#include <string>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/collision/cell_world.hpp"
#include "laserseq/collision/checkers.hpp"

#include "laserseq/cost/metrics.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/cell_system.hpp"
#include "laserseq/sequencing/check.hpp"
#include "laserseq/sequencing/planner.hpp"

namespace laserseq::sequencing {

/// A validity check that may be switched off: accepts everything when it holds no checker. Thread-safe
/// when the checker is.
template <class Check>
struct OptionalCheck {
  std::optional<Check> check;  ///< the checker, or nothing
  /// The checker's verdict, or true.
  bool operator()(const Eigen::Matrix<double, 9, 1>& q) const noexcept { return !check || (*check)(q); }
  /// The checker's verdict from the poses the caller knows (when it can use them), or true.
  bool operator()(const Eigen::Matrix<double, 9, 1>& q, const sampling::KnownPoses& known) const noexcept {
    return !check || sampling::check_with(*check, q, known);
  }
  /// The checker's name.
  [[nodiscard]] std::string_view name() const noexcept { return check ? check->name() : "(off)"; }
};

/// What CellPlanning checks besides the pipeline's own limits.
struct CellPlanningOptions {
  bool collision = true;      ///< robot, head, workpiece and fixtures must not collide
  bool line_of_sight = true;  ///< the beam must reach its spot through no workpiece or fixture
  /// Check collision at every motion-check step of the connectivity step too (about 15× slower on the
  /// reference workpiece). Off: it is checked at every sampled configuration and at every sample of the
  /// plan's trajectories, and a failing pair is removed and the tour solved again
  /// (PlanOptions::verify_rounds) — the plan is checked either way.
  bool collision_while_processing = false;
  /// Check the line of sight at every motion-check step of the connectivity step too (on by default: a
  /// segment test, under a microsecond). Off, it is treated like collision above; where contours are close
  /// (a plateau shading its neighbour's edge) that leaves many reachable pairs the verification rejects.
  bool line_of_sight_while_processing = true;
  /// Check collision along every intertask move too (the joint-linear move between two tasks, at steps of
  /// `move_step` in the robot joints); a colliding move is forbidden and the tour solved again. Needs
  /// `collision`.
  bool check_moves = true;
  double move_step = 0.01;  ///< rad, largest robot-joint step between the checked configurations of a move
  /// The cell file's folder (mesh paths in the cell are relative to it).
  std::filesystem::path cell_folder = ".";
  collision::CellWorldOptions world;  ///< link geometry (default: as the cell says, else capsules)
};

/// The pipeline on a cell description. Holds the cell, its system and the world-frame contours.
///
/// Thread safety: immutable after construction; `prepare`, `solve`, `decode` and `plan` may run
/// concurrently. Neither copyable nor movable (the planner refers to the system and the cell it holds).
class CellPlanning {
 public:
  using Metric = cost::PerJointTime<9>;                        ///< the default reconfiguration metric
  /// Checks on every configuration: collision, then the beam's line of sight.
  using Filters = sampling::FilterChain<OptionalCheck<collision::CollisionChecker>, OptionalCheck<collision::BeamChecker>>;
  using PlannerType = Planner<io::CellSystem, Metric, Filters, Filters>;  ///< the planner
  using PreparedType = PlannerType::PreparedType;              ///< steps 1–3

  /// Planning for `cell` and `contours` (in the workpiece frame, as read from a contour file). Throws
  /// laserseq::Error for a cell that cannot be built (or its collision world: a missing mesh) or invalid
  /// options.
  CellPlanning(io::CellDescription cell, std::vector<geometry::Contour> contours, PlanOptions options,
               const CellPlanningOptions& checks = {})
      : cell_(std::move(cell)),
        system_(std::make_unique<io::CellSystem>(io::make_system(cell_))),
        contours_(io::contours_in_world(cell_, contours)),
        planner_(make_planner(*system_, cell_, std::move(options), checks, move_checker_)) {
    if (!(checks.move_step > 0) || !std::isfinite(checks.move_step))
      throw Error("CellPlanning: move_step must be positive and finite (value " + std::to_string(checks.move_step) + ")");
    if (move_checker_ && checks.check_moves) {
      planner_->set_move_check([this, step = checks.move_step](const PlannerType::Config& a,
                                                               const PlannerType::Config& b) -> std::string {
        const double span = (b.head<6>() - a.head<6>()).cwiseAbs().maxCoeff();
        const auto n = static_cast<std::size_t>(std::ceil(span / step));
        for (std::size_t i = 1; i < n; ++i) {
          const double s = static_cast<double>(i) / static_cast<double>(n);
          const PlannerType::Config q = a + s * (b - a);
          if ((*move_checker_)(q)) continue;
          const auto c = move_checker_->world().first_contact(q, collision::thread_workspace());
          return "collision" + (c ? " of " + std::string(c->first) + " and " + std::string(c->second) : std::string()) +
                 " at " + std::to_string(static_cast<int>(std::lround(100 * s))) + " % of the move";
        }
        return {};
      });
    }
    // The plan must pass the independent checker: a task it rejects (e.g. an incidence a hair outside the
    // limits where the checker's kerf frame at a vertex differs from the ladder's) is re-planned without
    // that entry/exit pair.
    planner_->set_verifier([this, workpiece = contours](const io::PlanDescription& plan) {
      io::PlanDescription p = plan;
      p.cell.cell = cell_;
      const CheckReport rep = check_plan(p, workpiece, cell_);
      std::vector<std::size_t> tasks;
      for (const Violation& v : rep.violations)
        if (!v.intertask && v.task != Violation::npos) tasks.push_back(v.task);
      return tasks;
    });
  }

  CellPlanning(const CellPlanning&) = delete;             ///< not copyable
  CellPlanning& operator=(const CellPlanning&) = delete;  ///< not copyable

  /// The cell.
  [[nodiscard]] const io::CellDescription& cell() const noexcept { return cell_; }
  /// The cell's system.
  [[nodiscard]] const io::CellSystem& system() const noexcept { return *system_; }
  /// The contours in the world frame.
  [[nodiscard]] const std::vector<geometry::Contour>& world_contours() const noexcept { return contours_; }
  /// The planner.
  [[nodiscard]] const PlannerType& planner() const noexcept { return *planner_; }

  /// Steps 1–3 and the E-GTSP.
  [[nodiscard]] PreparedType prepare(const PlanProgressFn& progress = {}) const {
    return planner_->prepare(contours_, progress);
  }
  /// Solves with the built-in solver and decodes; the plan embeds the cell.
  [[nodiscard]] PlanResult solve(const PreparedType& p, const PlanProgressFn& progress = {}) const {
    return with_cell(planner_->solve(p, progress));
  }
  /// Decodes a tour from elsewhere; the plan embeds the cell.
  [[nodiscard]] PlanResult decode(const PreparedType& p, std::span<const int> tour) const {
    return with_cell(planner_->decode(p, tour));
  }
  /// The whole pipeline.
  [[nodiscard]] PlanResult plan(const PlanProgressFn& progress = {}) const { return solve(prepare(progress), progress); }

 private:
  static std::unique_ptr<PlannerType> make_planner(const io::CellSystem& sys, const io::CellDescription& cell,
                                                   PlanOptions options, const CellPlanningOptions& o,
                                                   std::optional<collision::CollisionChecker>& move_checker) {
    OptionalCheck<collision::CollisionChecker> c, lc;
    OptionalCheck<collision::BeamChecker> b, lb;
    if (o.collision || o.line_of_sight) {
      const collision::World world = collision::make_world(cell, o.cell_folder, o.world);
      if (o.collision) c.check.emplace(world);
      if (o.collision) move_checker.emplace(world);
      if (o.line_of_sight) b.check.emplace(world);
      if (o.collision_while_processing) lc = c;
      if (o.line_of_sight_while_processing) lb = b;
    }
    return std::make_unique<PlannerType>(sys, std::move(options), Metric(sys.limits()), Filters(c, b), Filters(lc, lb));
  }

  PlanResult with_cell(PlanResult r) const {
    r.plan.cell.cell = cell_;
    return r;
  }

  io::CellDescription cell_;
  std::optional<collision::CollisionChecker> move_checker_;  // the intertask moves' check (declared before planner_)
  std::unique_ptr<io::CellSystem> system_;
  std::vector<geometry::Contour> contours_;
  std::unique_ptr<PlannerType> planner_;
};

}  // namespace laserseq::sequencing
