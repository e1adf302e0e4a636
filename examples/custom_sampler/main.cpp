// An integrator's own RedundancySampler: an additive-recurrence (Kronecker / "R_d") sequence, with the
// incidence held perpendicular for the first draws and only then opened to the full limits. It plugs in as
// a template parameter — no base class, no virtual call: first into laserseq::sampling::ConfigurationSampler
// at one kerf frame, then into the whole pipeline (laserseq::planning::BasicCellPlanning), which draws every
// configuration of step 2 and every ladder layer of step 3 with it, with every check of the cell (collision,
// line of sight, intertask moves, the plan checker); the plan is checked again at the end.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <laserseq/geometry.hpp>
#include <laserseq/io.hpp>
#include <laserseq/planning/basic_cell_planning.hpp>
#include <laserseq/sampling.hpp>
#include <laserseq/sequencing/check.hpp>
#include <vector>

namespace {

namespace ls = laserseq::sampling;

/// Roberts' R_6 sequence: x_i = frac(x_0 + i·(1/g, 1/g², …, 1/g⁶)) with g the root of g⁷ = g + 1, started
/// at a seed-derived offset; the first `perpendicular_draws` samples have α = β = 0. Not thread-safe
/// (holds an index): one per thread — the pipeline makes one per point and per layer from a seed.
class KroneckerSampler {
 public:
  explicit KroneckerSampler(std::uint64_t seed, std::uint64_t perpendicular_draws = 8)
      : perpendicular_(perpendicular_draws) {
    double g = 1.5;
    for (int i = 0; i < 50; ++i) g = std::pow(1.0 + g, 1.0 / 7.0);
    double a = 1.0;
    laserseq::Rng rng(seed);
    for (std::size_t d = 0; d < ls::kRedundancyDim; ++d) {
      a /= g;
      alpha_[d] = a;
      x_[d] = rng.uniform01();
    }
  }

  /// The next sample inside `limits` (the RedundancySampler requirement).
  ls::RedundancySample next(const ls::RedundancyLimits& limits) noexcept {
    for (std::size_t d = 0; d < ls::kRedundancyDim; ++d) {
      x_[d] += alpha_[d];
      if (x_[d] >= 1.0) x_[d] -= 1.0;
    }
    ls::RedundancySample s = limits.map_unit(x_);
    if (count_++ < perpendicular_) s.travel = s.work = 0.0;
    return s;
  }

 private:
  ls::UnitPoint alpha_{}, x_{};
  std::uint64_t perpendicular_ = 0, count_ = 0;
};
static_assert(ls::RedundancySampler<KroneckerSampler>);
static_assert(laserseq::sequencing::PlanSampler<KroneckerSampler>);  // seedable: the pipeline can use it

}  // namespace

int main() {
  const auto cell = laserseq::io::default_cell();
  const auto sys = laserseq::io::make_system(cell);
  using Sys = laserseq::io::CellSystem;

  // A kerf frame 1.6 m in front of the robot, 0.3 m up, normal up, cutting along +y.
  laserseq::Pose kerf = laserseq::Pose::Identity();
  kerf.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  kerf.translation() = Eigen::Vector3d(1.6, 0.0, 0.3);

  const auto limits = ls::RedundancyLimits::from(laserseq::geometry::ProcessData{}, sys.scanner().limits());
  const ls::FilterChain filters(ls::JointLimitFilter<9>{sys.limits()},
                                ls::predicate([](const Sys::Config& q) { return q[4] > 0.0; }, "wrist a5 > 0"));
  const ls::ConfigurationSampler sampler(sys, limits, filters);

  KroneckerSampler policy(2024, 10);
  ls::SamplingWorkspace<Sys> ws;
  std::vector<Sys::Config> out;
  out.reserve(20);
  const ls::SamplingStats st = sampler.collect(kerf, 20, 10000, policy, ws, out);

  std::printf("%s: %zu valid configurations in %llu draws (complete: %s)\n", cell.name.c_str(), out.size(),
              static_cast<unsigned long long>(st.draws), st.complete ? "yes" : "no");
  std::printf("  no IK solution: %llu draws, outside limits: %llu draws\n", static_cast<unsigned long long>(st.no_ik),
              static_cast<unsigned long long>(st.outside_limits));
  for (std::size_t i = 0; i < st.filter_count; ++i)
    std::printf("  rejected by %.*s: %llu configurations\n", static_cast<int>(st.filter_names[i].size()),
                st.filter_names[i].data(), static_cast<unsigned long long>(st.rejected[i]));
  for (std::size_t i = 0; i < out.size() && i < 3; ++i) {
    const auto a = sys.incidence(out[i], kerf);
    const double err = (sys.forward(out[i]).translation() - kerf.translation()).norm();
    std::printf("  q%zu: a1 %.3f rad, travel %.2f deg, work %.2f deg, focus error %.1e m\n", i, out[i][0],
                a.travel * 180 / std::numbers::pi, a.work * 180 / std::numbers::pi, err);
  }
  if (!st.complete || !st.consistent()) return 1;

  // The whole pipeline with this sampler, on the sheet example, with every check of its cell.
  laserseq::geometry::Workpiece sheet = laserseq::geometry::make_sheet_workpiece();
  const laserseq::io::CellDescription sheet_cell = laserseq::io::example_cell(sheet);
  laserseq::sequencing::PlanOptions options;
  options.samples_per_point = 30;
  options.entry_candidates = 24;
  options.ladder.samples_per_layer = 20;
  const laserseq::planning::BasicCellPlanning<laserseq::cost::PerJointTime<9>, KroneckerSampler> planning(
      sheet_cell, sheet.contours, options);
  const laserseq::sequencing::PlanResult r = planning.plan();
  if (!r.ok()) {
    std::printf("planning with the Kronecker sampler failed (%s): %s\n", laserseq::sequencing::to_string(r.status),
                r.message.c_str());
    return 1;
  }
  const auto check = laserseq::sequencing::check_plan(r.plan, sheet.contours, sheet_cell);
  std::printf("\nplanned %zu contours of the sheet with the Kronecker sampler: %llu draws in step 2 (%.1f %% valid), "
              "intertask time %.3f s, cycle %.3f s; check: %s\n",
              r.plan.sequence.size(), static_cast<unsigned long long>(r.sampling.draws),
              100.0 * r.sampling.valid_draw_fraction(), r.plan.metrics.intertask_time, r.plan.metrics.cycle_time,
              check.ok() ? "plan OK" : check.summary().c_str());
  return check.ok() ? 0 : 1;
}
