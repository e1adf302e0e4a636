// The compiled default pipeline: BasicCellPlanning for the per-joint-time metric and the uniform sampler,
// instantiated once here so that a consumer's translation unit includes only planning/cell_planning.hpp.
#include "laserseq/planning/cell_planning.hpp"

#include <utility>

#include "laserseq/gtsp/tsplib.hpp"
#include "laserseq/planning/basic_cell_planning.hpp"

namespace laserseq::planning {

using Default = BasicCellPlanning<cost::PerJointTime<9>, sampling::UniformSampler>;

struct CellPlanning::Impl {
  Impl(io::CellDescription cell, const std::vector<geometry::Contour>& contours, sequencing::PlanOptions options,
       const CellPlanningOptions& checks)
      : planning(std::move(cell), contours, std::move(options), checks) {}
  Default planning;
};

struct CellPlanning::Prepared::Impl {
  Default::PreparedType prepared;
};

sequencing::PlanStatus CellPlanning::Prepared::status() const noexcept {
  return impl_ ? impl_->prepared.status : sequencing::PlanStatus::kError;
}

const std::string& CellPlanning::Prepared::message() const noexcept {
  static const std::string none = "nothing was prepared";
  return impl_ ? impl_->prepared.message : none;
}

std::size_t CellPlanning::Prepared::nodes() const noexcept {
  return impl_ && impl_->prepared.graph ? impl_->prepared.graph->q.size() : 0;
}

std::size_t CellPlanning::Prepared::clusters() const noexcept {
  return impl_ && impl_->prepared.graph ? impl_->prepared.graph->clusters.size() : 0;
}

Interruption CellPlanning::Prepared::interrupted() const noexcept {
  return impl_ ? impl_->prepared.interrupted : Interruption::kNone;
}

std::optional<sequencing::Step> CellPlanning::Prepared::interrupted_in() const noexcept {
  return impl_ ? impl_->prepared.interrupted_in : std::nullopt;
}

CellPlanning::CellPlanning(io::CellDescription cell, const std::vector<geometry::Contour>& contours,
                           sequencing::PlanOptions options, const CellPlanningOptions& checks)
    : impl_(std::make_unique<Impl>(std::move(cell), contours, std::move(options), checks)) {}

CellPlanning::~CellPlanning() = default;
CellPlanning::CellPlanning(CellPlanning&&) noexcept = default;
CellPlanning& CellPlanning::operator=(CellPlanning&&) noexcept = default;

const io::CellDescription& CellPlanning::cell() const noexcept { return impl_->planning.cell(); }
const std::vector<geometry::Contour>& CellPlanning::world_contours() const noexcept {
  return impl_->planning.world_contours();
}

CellPlanning::Prepared CellPlanning::prepare(const sequencing::PlanControl& control) const {
  Prepared p;
  p.impl_ = std::make_shared<const Prepared::Impl>(Prepared::Impl{impl_->planning.prepare(control)});
  return p;
}

sequencing::PlanResult CellPlanning::solve(const Prepared& p, const sequencing::PlanControl& control) const {
  if (!p.impl_) throw Error("CellPlanning::solve: nothing was prepared");
  return impl_->planning.solve(p.impl_->prepared, control);
}

sequencing::PlanResult CellPlanning::decode(const Prepared& p, std::span<const int> tour) const {
  if (!p.impl_) throw Error("CellPlanning::decode: nothing was prepared");
  return impl_->planning.decode(p.impl_->prepared, tour);
}

sequencing::PlanResult CellPlanning::plan(const sequencing::PlanControl& control) const {
  return impl_->planning.plan(control);
}

double CellPlanning::write_gtsplib(const Prepared& p, const std::filesystem::path& file,
                                   const std::string& comment) const {
  if (!p.impl_) throw Error("CellPlanning::write_gtsplib: nothing was prepared");
  const auto inst = p.impl_->prepared.instance();
  gtsp::GtsplibWriteOptions wo;
  wo.scale = gtsp::gtsplib_scale_to_fit(inst);
  wo.comment = comment + "; costs times " + std::to_string(wo.scale);
  gtsp::write_gtsplib(file, inst, wo);
  return wo.scale;
}

}  // namespace laserseq::planning
