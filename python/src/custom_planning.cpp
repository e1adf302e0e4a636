// The pipeline with a Python metric and/or sampler: BasicCellPlanning over the adapters of callbacks.hpp,
// instantiated here only (the heavy translation unit of the module), for a monotone and a general metric.
// A part the user did not write in Python is the built-in one behind the same adapter (MetricSource::builtin,
// PythonSampler's uniform sampler), so that two instantiations serve every combination.

#include <mutex>

#include <laserseq/planning/basic_cell_planning.hpp>

#include "callbacks.hpp"

namespace laserseq::python {

namespace {

// The SamplerSource of the running custom plan (PythonSampler is made from a seed alone).
std::mutex g_run_mutex;                             // one custom plan at a time
std::shared_ptr<const SamplerSource> g_sampler;     // set while it runs, under g_run_mutex
std::mutex g_sampler_mutex;                         // guards g_sampler's reads from the workers

template <bool Monotone>
sequencing::PlanResult run(const io::CellDescription& cell, const std::vector<geometry::Contour>& contours,
                           const sequencing::PlanOptions& options, const planning::CellPlanningOptions& checks,
                           std::shared_ptr<const MetricSource> metric, const sequencing::PlanControl& control) {
  using Metric = PythonMetric<Monotone>;
  static_assert(sequencing::PlanMetric<Metric, io::CellSystem>);
  static_assert(sequencing::PlanSampler<PythonSampler>);
  const planning::BasicCellPlanning<Metric, PythonSampler> planning(cell, contours, options, Metric(std::move(metric)),
                                                                    checks);
  return planning.plan(control);
}

}  // namespace

PythonSampler::PythonSampler(std::uint64_t seed) : builtin_(seed) {
  {
    const std::lock_guard lock(g_sampler_mutex);
    source_ = g_sampler;
  }
  if (!source_ || !source_->factory) return;
  source_->errors->throw_if_failed();
  const CallbackGil gil;
  try {
    object_ = std::make_shared<SharedObject>(source_->factory->object(seed));
  } catch (py::error_already_set& e) {
    source_->errors->fail(e);
  }
}

sequencing::PlanResult plan_custom(const io::CellDescription& cell, const std::vector<geometry::Contour>& contours,
                                   const sequencing::PlanOptions& options, const planning::CellPlanningOptions& checks,
                                   std::shared_ptr<const MetricSource> metric, bool monotone,
                                   std::shared_ptr<const SamplerSource> sampler, const sequencing::PlanControl& control) {
  const std::lock_guard run_lock(g_run_mutex);
  struct Installed {
    explicit Installed(std::shared_ptr<const SamplerSource> s) {
      const std::lock_guard lock(g_sampler_mutex);
      g_sampler = std::move(s);
    }
    ~Installed() {
      const std::lock_guard lock(g_sampler_mutex);
      g_sampler.reset();
    }
    Installed(const Installed&) = delete;
    Installed& operator=(const Installed&) = delete;
  } installed(std::move(sampler));
  return monotone ? run<true>(cell, contours, options, checks, std::move(metric), control)
                  : run<false>(cell, contours, options, checks, std::move(metric), control);
}

}  // namespace laserseq::python
