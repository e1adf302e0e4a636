#pragma once
// Private to the Python module: how Python code runs inside the planner, and how what it raises gets back
// to Python.
//
// The planner runs its steps on worker threads with the GIL released (module.cpp releases it around every
// plan). A Python callback (metric, sampler, progress) takes the GIL for its call only (CallbackGil). What it
// raises is fetched there, with the GIL held, into the run's CallbackErrors, and a plain C++ exception
// (CallbackFailed, no Python object in it) goes on through the pipeline, which carries it across threads
// and turns it into status kError. After the run, with the GIL back, plan() raises the stored exception —
// its own type, message and traceback. So no Python object is ever copied, moved or destroyed by the
// pipeline's exception handling without the GIL.

#include <pybind11/pybind11.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <laserseq/core/stop.hpp>
#include <laserseq/cost/metrics.hpp>
#include <laserseq/geometry/contour.hpp>
#include <laserseq/io/cell_file.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/planning/checks.hpp>
#include <laserseq/sampling/redundancy.hpp>
#include <laserseq/sampling/samplers.hpp>
#include <laserseq/sequencing/options.hpp>
#include <laserseq/sequencing/result.hpp>

namespace laserseq::python {

namespace py = pybind11;

/// What the pipeline sees of a Python exception: its type and message, no Python object.
class CallbackFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The GIL for one callback. On a thread Python does not know (the pipeline's workers) its thread state is
/// made at the first callback and kept until the thread ends, instead of being made and destroyed around
/// every call (pybind11's gil_scoped_acquire alone does that: a few µs per metric call).
struct KeptThreadState {
  KeptThreadState();  ///< makes the thread state of an unknown thread once (before the GIL is taken)
};
/// See KeptThreadState.
class CallbackGil : KeptThreadState {
 public:
  CallbackGil() = default;
  CallbackGil(const CallbackGil&) = delete;
  CallbackGil& operator=(const CallbackGil&) = delete;

 private:
  py::gil_scoped_acquire gil_;
};

/// The Python exceptions of one run. Shared by the run's callbacks (any thread); `failed` may be asked
/// without the GIL, everything else needs it. Destroy it with the GIL held.
class CallbackErrors {
 public:
  /// Keeps the exception being handled (`e`, with the GIL held) when it is the run's first, and throws
  /// CallbackFailed naming `component` and the exception.
  [[noreturn]] void fail(py::error_already_set& e);
  /// Sets a Python exception of `type` with `message`, then as fail().
  [[noreturn]] void fail(PyObject* type, const std::string& message);
  /// True once a callback raised: the others stop calling Python.
  [[nodiscard]] bool failed() const noexcept { return failed_.load(std::memory_order_relaxed); }
  /// Throws CallbackFailed when a callback raised before (without calling Python).
  void throw_if_failed() const {
    if (failed()) throw CallbackFailed("an earlier Python callback raised");
  }
  /// With the GIL: raises the first exception kept (as py::error_already_set), if any.
  void raise_if_any();

 private:
  std::atomic<bool> failed_{false};
  std::optional<py::error_already_set> first_;  // with the GIL only
};

/// A Python object that may be released on any thread: its last owner takes the GIL to drop it.
struct SharedObject {
  py::object object;  ///< the object
  explicit SharedObject(py::object o) : object(std::move(o)) {}
  SharedObject(const SharedObject&) = delete;
  SharedObject& operator=(const SharedObject&) = delete;
  ~SharedObject();
};

/// A reconfiguration metric written in Python (`fn(a, b) -> float`, a and b (9,) float64 arrays), or the
/// built-in move time when `fn` is empty.
struct MetricSource {
  std::shared_ptr<SharedObject> fn;                ///< the callable, or none
  std::optional<cost::MoveTime<9>> builtin;        ///< when there is no callable
  std::shared_ptr<CallbackErrors> errors;          ///< the run's
  std::string name;                                ///< its name in the plan's objective
  bool symmetric = false;                          ///< fn's `symmetric` attribute
  double call(const io::CellSystem::Config& a, const io::CellSystem::Config& b) const;
};

/// The CostMetric adapter: calls MetricSource. `Monotone` is what the Python metric's `monotone` attribute
/// says (the pipeline bounds its penalty from the joint ranges then, instead of every exit × entry pair).
template <bool Monotone>
class PythonMetric {
 public:
  static constexpr bool kMonotone = Monotone;  ///< see the class comment
  explicit PythonMetric(std::shared_ptr<const MetricSource> source) : source_(std::move(source)) {}
  [[nodiscard]] bool symmetric() const noexcept { return source_->builtin ? true : source_->symmetric; }
  [[nodiscard]] const std::string& name() const noexcept { return source_->name; }
  template <class A, class B>
  double operator()(const A& a, const B& b) const {
    if (source_->builtin) return (*source_->builtin)(a, b);
    return source_->call(a, b);
  }

 private:
  std::shared_ptr<const MetricSource> source_;
};

/// Where the pipeline's samplers of a run come from: a Python factory `factory(seed)` whose objects have
/// `next(limits) -> 6 floats` ([β, α, Z_R, φ1, φ2, δ]), or the built-in uniform sampler when it is empty.
struct SamplerSource {
  std::shared_ptr<SharedObject> factory;  ///< or none
  std::shared_ptr<CallbackErrors> errors;  ///< the run's
};

/// The SeededSampler adapter. The pipeline makes samplers from a seed alone, so the run's SamplerSource is
/// process-wide for the run (plan_custom holds a lock for it: runs with a Python metric or sampler go one at
/// a time).
class PythonSampler {
 public:
  explicit PythonSampler(std::uint64_t seed);
  sampling::RedundancySample next(const sampling::RedundancyLimits& limits);

 private:
  std::shared_ptr<const SamplerSource> source_;
  std::shared_ptr<SharedObject> object_;   // the Python sampler, or none
  std::shared_ptr<SharedObject> limits_;   // the last limits as a Python object (re-used while they are the same)
  sampling::RedundancyLimits last_;
  sampling::UniformSampler builtin_;
};

/// A run with a Python metric and/or sampler (custom_planning.cpp): BasicCellPlanning with the adapters.
/// Called with the GIL released.
sequencing::PlanResult plan_custom(const io::CellDescription& cell, const std::vector<geometry::Contour>& contours,
                                   const sequencing::PlanOptions& options, const planning::CellPlanningOptions& checks,
                                   std::shared_ptr<const MetricSource> metric, bool monotone,
                                   std::shared_ptr<const SamplerSource> sampler, const sequencing::PlanControl& control);

}  // namespace laserseq::python
