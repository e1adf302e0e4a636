// The compiled default pipeline: BasicCellPlanning for the move-time metric and the uniform sampler,
// instantiated once here so that a consumer's translation unit includes only planning/cell_planning.hpp.
#include "laserseq/planning/cell_planning.hpp"

#include <utility>

#include "laserseq/gtsp/tsplib.hpp"
#include "laserseq/planning/basic_cell_planning.hpp"
#include "laserseq/sequencing/baseline.hpp"

namespace laserseq::planning {

using Default = BasicCellPlanning<cost::MoveTime<9>, sampling::UniformSampler>;
// Its one instantiation (basic_cell_planning.hpp declares it extern): what CellPlanning and every unit that
// uses BasicCellPlanning<> link.
template class BasicCellPlanning<cost::MoveTime<9>, sampling::UniformSampler>;

namespace {
constexpr std::string_view kPrefix = "laserseq-";
constexpr std::size_t kHexDigits = 16;
}  // namespace

std::string instance_name(const std::string& identity) {
  const auto colon = identity.find(':');
  return std::string(kPrefix) + (colon == std::string::npos ? identity : identity.substr(colon + 1));
}

TourIdentity tour_identity(std::string_view tour_name, const std::string& identity) {
  if (!identity.empty() && tour_name.find(instance_name(identity)) != std::string_view::npos)
    return TourIdentity::kMatches;
  for (auto at = tour_name.find(kPrefix); at != std::string_view::npos; at = tour_name.find(kPrefix, at + 1)) {
    const std::string_view rest = tour_name.substr(at + kPrefix.size());
    if (rest.size() >= kHexDigits &&
        rest.substr(0, kHexDigits).find_first_not_of("0123456789abcdef") == std::string_view::npos)
      return TourIdentity::kOther;
  }
  return TourIdentity::kUnknown;
}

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
const std::string& CellPlanning::Prepared::identity() const noexcept {
  static const std::string none;
  return impl_ ? impl_->prepared.identity : none;
}

const sequencing::TourBound& CellPlanning::Prepared::bound() const noexcept {
  static const sequencing::TourBound kNone;  // an empty Prepared: immutable, nothing computed
  return impl_ ? impl_->prepared.bound : kNone;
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

std::vector<int> CellPlanning::nearest_neighbour_tour(const Prepared& p) const {
  if (!p.impl_) throw Error("CellPlanning::nearest_neighbour_tour: nothing was prepared");
  const auto& prepared = p.impl_->prepared;
  if (!prepared.graph)
    throw Error("CellPlanning::nearest_neighbour_tour: no E-GTSP was built (" + prepared.message + ")");
  return sequencing::nearest_neighbour_tour(impl_->planning.system(), *prepared.graph, prepared.processed,
                                            prepared.entry_points.order);
}

sequencing::PlanResult CellPlanning::plan(const sequencing::PlanControl& control) const {
  return impl_->planning.plan(control);
}

double CellPlanning::write_gtsplib(const Prepared& p, const std::filesystem::path& file,
                                   const std::string& comment) const {
  if (!p.impl_) throw Error("CellPlanning::write_gtsplib: nothing was prepared");
  const auto& prepared = p.impl_->prepared;
  if (!prepared.graph) throw Error("CellPlanning::write_gtsplib: no E-GTSP was built (" + prepared.message + ")");
  const auto inst = sequencing::make_instance(prepared.graph, instance_name(prepared.identity));
  gtsp::GtsplibWriteOptions wo;
  wo.scale = gtsp::gtsplib_scale_to_fit(inst);
  wo.comment = comment + "; costs times " + std::to_string(wo.scale);
  gtsp::write_gtsplib(file, inst, wo);
  return wo.scale;
}

}  // namespace laserseq::planning
