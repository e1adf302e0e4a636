// Python callbacks inside the planner (see callbacks.hpp).

#include "callbacks.hpp"

#include <pybind11/numpy.h>

#include <cstring>

namespace laserseq::python {

namespace {

// Keeps the thread state of a thread Python did not make, from its first callback to the thread's end
// (the pipeline joins its workers before a plan returns, with the GIL released, so the end can take it).
struct ThreadState {
  ThreadState() {
    py::gil_scoped_acquire gil;
    gil.inc_ref();  // outlives `gil`: pybind11 keeps it in its thread-local slot and finds it next time
  }
  ~ThreadState() {
    py::gil_scoped_acquire gil;
    gil.dec_ref();  // the count drops to zero with `gil`: the thread state is cleared and deleted
  }
  ThreadState(const ThreadState&) = delete;
  ThreadState& operator=(const ThreadState&) = delete;
};

// "ValueError: boom" of the exception being fetched (GIL held).
std::string describe(const py::error_already_set& e) {
  std::string type = "exception";
  try {
    type = py::str(e.type().attr("__name__")).cast<std::string>();
  } catch (const std::exception&) {
  }
  std::string message;
  try {
    message = py::str(e.value()).cast<std::string>();
  } catch (const std::exception&) {
  }
  return message.empty() ? type : type + ": " + message;
}

bool same(const sampling::RedundancyLimits& a, const sampling::RedundancyLimits& b) noexcept {
  const auto& i = a.incidence;
  const auto& j = b.incidence;
  return i.shape == j.shape && i.travel_min == j.travel_min && i.travel_max == j.travel_max &&
         i.work_min == j.work_min && i.work_max == j.work_max && i.cone == j.cone &&
         a.rotation_min == b.rotation_min && a.rotation_max == b.rotation_max && a.scanner_lower == b.scanner_lower &&
         a.scanner_upper == b.scanner_upper;
}

}  // namespace

KeptThreadState::KeptThreadState() {
  if (PyGILState_GetThisThreadState() != nullptr) return;  // a Python thread (e.g. the one that called plan)
  thread_local const ThreadState kept;
  (void)kept;
}

void CallbackErrors::fail(py::error_already_set& e) {
  const std::string what = describe(e);
  if (!failed_.exchange(true)) first_.emplace(std::move(e));
  throw CallbackFailed(what);
}

void CallbackErrors::fail(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  py::error_already_set e;
  fail(e);
}

void CallbackErrors::raise_if_any() {
  if (!first_) return;
  py::error_already_set e = std::move(*first_);
  first_.reset();
  throw e;
}

SharedObject::~SharedObject() {
  const CallbackGil gil;
  object = py::object();
}

double MetricSource::call(const io::CellSystem::Config& a, const io::CellSystem::Config& b) const {
  errors->throw_if_failed();
  const CallbackGil gil;
  try {
    py::array_t<double> pa(9), pb(9);
    std::memcpy(pa.mutable_data(), a.data(), 9 * sizeof(double));
    std::memcpy(pb.mutable_data(), b.data(), 9 * sizeof(double));
    const py::object r = fn->object(pa, pb);
    const double v = PyFloat_AsDouble(r.ptr());
    if (v == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    return v;
  } catch (py::error_already_set& e) {
    errors->fail(e);
  }
}

sampling::RedundancySample PythonSampler::next(const sampling::RedundancyLimits& limits) {
  if (!object_) return builtin_.next(limits);
  source_->errors->throw_if_failed();
  const CallbackGil gil;
  try {
    // The limits of a point or a layer stay the same over its draws: one Python object for them.
    if (!limits_ || !same(last_, limits)) {
      limits_ = std::make_shared<SharedObject>(py::cast(limits));
      last_ = limits;
    }
    const py::object r = object_->object.attr("next")(limits_->object);
    double v[6];
    if (py::isinstance<py::array>(r) || PySequence_Check(r.ptr())) {
      const py::sequence s = py::reinterpret_borrow<py::sequence>(r);
      if (s.size() != 6)
        source_->errors->fail(PyExc_ValueError, "the sampler's next() returned " + std::to_string(s.size()) +
                                                    " values; 6 expected ([work, travel, rotation, phi1, phi2, delta])");
      for (std::size_t i = 0; i < 6; ++i) {
        v[i] = PyFloat_AsDouble(py::object(s[i]).ptr());
        if (v[i] == -1.0 && PyErr_Occurred()) throw py::error_already_set();
      }
    } else {
      source_->errors->fail(PyExc_TypeError, "the sampler's next() returned a " +
                                                 std::string(Py_TYPE(r.ptr())->tp_name) +
                                                 "; a sequence of 6 floats expected ([work, travel, rotation, phi1, "
                                                 "phi2, delta])");
    }
    sampling::RedundancySample sample;
    sample.work = v[0];
    sample.travel = v[1];
    sample.rotation = v[2];
    sample.scanner = Eigen::Vector3d(v[3], v[4], v[5]);
    return sample;
  } catch (py::error_already_set& e) {
    source_->errors->fail(e);
  }
}

}  // namespace laserseq::python
