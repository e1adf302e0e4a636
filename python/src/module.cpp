// The Python module `laserseq._laserseq` (re-exported by the package `laserseq`): planning, checking, the
// cell, contour and plan files, the kinematics of a cell, and Python metrics, samplers and progress
// callbacks inside the planner. docs/design.md, "Python bindings", says how threads, the GIL and exceptions
// go; tests/python/ holds the tests.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include <laserseq/geometry/workpiece.hpp>
#include <laserseq/io/cell_file.hpp>
#include <laserseq/io/cell_system.hpp>
#include <laserseq/io/contours_file.hpp>
#include <laserseq/io/example_cell.hpp>
#include <laserseq/io/plan_file.hpp>
#include <laserseq/planning/cell_planning.hpp>
#include <laserseq/sequencing/check.hpp>

#include "callbacks.hpp"

namespace laserseq::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Config = io::CellSystem::Config;

// --- numpy conversions -------------------------------------------------------------------------------

py::array_t<double> vector_array(const double* data, py::ssize_t n) {
  py::array_t<double> a(n);
  if (n > 0) std::memcpy(a.mutable_data(), data, static_cast<std::size_t>(n) * sizeof(double));
  return a;
}
py::array_t<double> vector_array(const Eigen::VectorXd& v) { return vector_array(v.data(), v.size()); }

py::array_t<double> pose_array(const Pose& p) {
  py::array_t<double> a({4, 4});
  auto m = a.mutable_unchecked<2>();
  const Eigen::Matrix4d h = p.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = h(r, c);
  return a;
}

// A vector of `n` values from a 1-D array (or anything numpy turns into one); `what` names it in errors.
template <int N>
Eigen::Matrix<double, N, 1> fixed_vector(const Array& a, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != N)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(N) + " values, got shape " +
                          py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))).cast<std::string>());
  Eigen::Matrix<double, N, 1> v;
  std::memcpy(v.data(), a.data(), N * sizeof(double));
  return v;
}

Pose pose_from(const Array& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(std::string(what) + ": expected a 4×4 homogeneous transform");
  const auto m = a.unchecked<2>();
  Eigen::Matrix4d h;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) h(r, c) = m(r, c);
  if (!h.allFinite()) throw Error(std::string(what) + ": the transform must be finite");
  Pose p;
  p.matrix() = h;
  return p;
}

std::vector<Vec3> points_from(const Array& a, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == 3) return {Vec3(a.at(0), a.at(1), a.at(2))};
  if (a.ndim() != 2 || a.shape(1) != 3) throw py::value_error(std::string(what) + ": expected an (n, 3) array");
  const auto m = a.unchecked<2>();
  std::vector<Vec3> out(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = Vec3(m(i, 0), m(i, 1), m(i, 2));
  return out;
}

py::array_t<double> points_array(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = v[i][k];
  return a;
}

// The configurations of a trajectory as an (n, joints) array, and its times as (n,).
py::array_t<double> trajectory_array(const std::vector<io::TrajectoryPoint>& t, py::ssize_t joints) {
  py::array_t<double> a({static_cast<py::ssize_t>(t.size()), joints});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i].q.size() != joints) throw Error("plan: a trajectory sample without one value per joint");
    for (py::ssize_t j = 0; j < joints; ++j) m(static_cast<py::ssize_t>(i), j) = t[i].q[j];
  }
  return a;
}
py::array_t<double> times_array(const std::vector<io::TrajectoryPoint>& t) {
  py::array_t<double> a(static_cast<py::ssize_t>(t.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < t.size(); ++i) m(static_cast<py::ssize_t>(i)) = t[i].t;
  return a;
}

// --- files -------------------------------------------------------------------------------------------

std::filesystem::path path_of(const py::object& p) {
  return std::filesystem::path(py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>());
}

void warn_all(const io::Warnings& warnings) {
  for (const auto& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) != 0) throw py::error_already_set();
}

io::LengthUnit unit_of(const std::string& unit) {
  if (unit == "mm") return io::LengthUnit::kMillimetre;
  if (unit == "m") return io::LengthUnit::kMetre;
  throw py::value_error("unit: \"" + unit + "\" is neither \"mm\" nor \"m\"");
}
io::WriteOptions write_options(const std::string& unit, int decimals) {
  io::WriteOptions o;
  o.unit = unit_of(unit);
  o.decimals = decimals;
  return o;
}

// --- planning ----------------------------------------------------------------------------------------

// A cancellation token that Python may trigger from any thread (or from a callback).
struct Cancel {
  std::stop_source source;
};

const char* status_name(sequencing::PlanStatus s) {
  switch (s) {
    case sequencing::PlanStatus::kOk:
      return "ok";
    case sequencing::PlanStatus::kUnreachable:
      return "unreachable";
    case sequencing::PlanStatus::kInfeasible:
      return "infeasible";
    case sequencing::PlanStatus::kCancelled:
      return "cancelled";
    case sequencing::PlanStatus::kDeadline:
      return "deadline";
    case sequencing::PlanStatus::kError:
      return "error";
  }
  return "unknown";
}

// A planning run's result with what it was planned from (to check it and to write it).
struct Result {
  sequencing::PlanResult result;
  io::CellDescription cell;
  std::vector<geometry::Contour> contours;  // workpiece frame
  double interpolation_tolerance = 0;
  std::filesystem::path contours_file;  // the contour file planned, when plan() was given one (absolute)
};

// The plan file's metric names and values (those that are set, as the file holds them).
py::dict metrics_dict(const io::PlanMetrics& m) {
  py::dict d;
  auto put = [&](const char* key, double v) {
    if (std::isfinite(v)) d[key] = v;
  };
  put("objective", m.objective);
  put("process_time", m.process_time);
  put("intertask_time", m.intertask_time);
  put("reconfiguration_time", m.reconfiguration_time);
  put("intertask_share", m.intertask_share);
  put("flange_travel", m.flange_travel);
  put("intertask_flange_travel", m.intertask_flange_travel);
  put("cycle_time", m.cycle_time);
  return d;
}

py::list skipped_list(const io::PlanDescription& p) {
  py::list l;
  for (const auto& s : p.skipped) l.append(py::make_tuple(s.contour, s.reason));
  return l;
}

py::list trajectories_list(const io::PlanDescription& p) {
  const auto joints = static_cast<py::ssize_t>(io::plan_joints(p).size());
  py::list l;
  for (const auto& t : p.sequence) l.append(trajectory_array(t.trajectory, joints));
  return l;
}

sequencing::CheckReport check(const io::PlanDescription& plan, const std::vector<geometry::Contour>& contours,
                              const io::CellDescription& cell, const std::optional<double>& tolerance) {
  const sequencing::CheckOptions o =
      tolerance ? sequencing::check_options_for(*tolerance) : sequencing::check_options_for(plan);
  const py::gil_scoped_release release;
  return sequencing::check_plan(plan, contours, cell, o);
}

struct Inputs {
  io::CellDescription cell;
  std::vector<geometry::Contour> contours;
  std::filesystem::path folder = ".";
  std::filesystem::path contours_file;  // absolute, when read from a file
};

// The built-in reference workpiece, as `laserseq plan` makes it.
Inputs plateaus38() {
  geometry::Workpiece w = geometry::make_example_workpiece("plateaus38");
  return {io::example_cell(w), w.contours, ".", {}};
}

Inputs inputs_of(const py::object& contours, const py::object& cell) {
  if (contours.is_none() != cell.is_none())
    throw py::value_error("plan: give both contours and cell, or neither (the built-in reference workpiece)");
  if (contours.is_none()) return plateaus38();
  Inputs in;
  io::Warnings warnings;
  if (py::isinstance<io::CellDescription>(cell)) {
    in.cell = cell.cast<io::CellDescription>();
  } else {
    const auto file = path_of(cell);
    in.cell = io::read_cell(file, &warnings);
    in.folder = std::filesystem::absolute(file).parent_path();  // meshes are relative to the cell file
  }
  if (py::isinstance<py::str>(contours) || py::hasattr(contours, "__fspath__")) {
    in.contours_file = std::filesystem::absolute(path_of(contours));
    in.contours = io::read_contours(in.contours_file, &warnings);
  }
  else
    in.contours = contours.cast<std::vector<geometry::Contour>>();
  warn_all(warnings);
  return in;
}

// A Python metric's declaration: attribute `name` if it has one.
std::string attribute_or(const py::object& o, const char* attr, std::string fallback) {
  if (py::hasattr(o, attr)) return py::str(o.attr(attr)).cast<std::string>();
  return fallback;
}
bool flag_of(const py::object& o, const char* attr) { return py::hasattr(o, attr) && o.attr(attr).cast<bool>(); }

Result plan(const py::object& contours, const py::object& cell, std::uint64_t seed, unsigned threads,
            std::size_t samples, std::uint64_t max_draws, std::size_t entry_candidates, std::int64_t entry_stall,
            double standoff, double resolution, double layer_spacing, std::size_t samples_per_layer,
            bool skip_unreachable, std::size_t probe_pairs, double interpolation_tolerance, std::size_t verify_rounds,
            std::int64_t stall, int population, std::int64_t iterations, double time_limit,
            const std::string& sequencer, std::int64_t search_stall, std::int64_t kicks, std::size_t chains,
            std::size_t refine, std::size_t entry_rounds, std::size_t entry_alternatives,
            const std::string& entry_mode, const std::string& entry_ladders, std::size_t runs, bool pool,
            const py::object& metric,
            const py::object& sampler, const std::optional<double>& deadline, const Cancel* cancel,
            const py::object& progress) {
  Inputs in = inputs_of(contours, cell);
  sequencing::PlanOptions options;
  options.seed = seed;
  options.threads = threads;
  options.samples_per_point = samples;
  options.max_draws_per_point = max_draws;
  options.entry_candidates = entry_candidates;
  options.entry_stall = entry_stall;
  options.standoff = standoff;
  options.ladder.resolution = resolution;
  options.ladder.layer_spacing = layer_spacing;
  options.ladder.samples_per_layer = samples_per_layer;
  options.skip_unreachable = skip_unreachable;
  options.probe_pairs = probe_pairs;
  options.interpolation_tolerance = interpolation_tolerance;
  options.verify_rounds = verify_rounds;
  options.stall_limit = stall;
  options.population_size = population;
  options.iteration_limit = iterations;
  options.time_limit = time_limit;
  if (sequencer != "contours" && sequencer != "memetic")
    throw py::value_error("plan: sequencer \"" + sequencer + "\" is neither contours nor memetic");
  options.sequencer = sequencer == "memetic" ? sequencing::Sequencer::kMemetic : sequencing::Sequencer::kContourSearch;
  options.contour_search.stall = search_stall;
  options.contour_search.kicks = kicks;
  options.contour_search.chains = chains;
  options.refinement.rounds = refine;
  options.entry_choice.rounds = entry_rounds;
  options.entry_choice.alternatives = entry_alternatives;
  if (entry_mode != "joint" && entry_mode != "greedy")
    throw py::value_error("plan: entry_mode \"" + entry_mode + "\" is neither joint nor greedy");
  options.entry_choice.joint = entry_mode == "joint";
  if (entry_ladders != "own" && entry_ladders != "shared")
    throw py::value_error("plan: entry_ladders \"" + entry_ladders + "\" is neither own nor shared");
  options.entry_choice.share_pieces = entry_ladders == "shared";
  options.runs = runs;
  options.pool_runs = pool;
  if (deadline && !(*deadline > 0)) throw py::value_error("plan: deadline must be positive (seconds; None for none)");
  // As the tool and the C API: contours with points far closer than the trajectory step are refused.
  io::check_point_spacing(in.contours, options.ladder.resolution, contours.is_none() ? "plateaus38" : "plan: contours",
                          "resolution=");

  planning::CellPlanningOptions checks;
  checks.cell_folder = in.folder;
  std::shared_ptr<MetricSource> python_metric;
  bool monotone = true;
  auto errors = std::make_shared<CallbackErrors>();
  if (py::isinstance<py::str>(metric)) {
    const auto name = metric.cast<std::string>();
    if (name == "per-joint-time")
      checks.timing = cost::MoveTiming::kSpeed;
    else if (name == "synchronised")
      checks.timing = cost::MoveTiming::kAcceleration;
    else if (name != "auto")
      throw py::value_error("plan: metric \"" + name + "\" is none of auto, per-joint-time, synchronised (or give a callable)");
  } else if (PyCallable_Check(metric.ptr())) {
    python_metric = std::make_shared<MetricSource>();
    python_metric->fn = std::make_shared<SharedObject>(metric);
    python_metric->errors = errors;
    python_metric->symmetric = flag_of(metric, "symmetric");
    python_metric->name = attribute_or(metric, "name", attribute_or(metric, "__name__", "python metric"));
    monotone = flag_of(metric, "monotone");
  } else {
    throw py::type_error("plan: metric must be \"auto\", \"per-joint-time\", \"synchronised\" or a callable m(a, b)");
  }
  std::shared_ptr<SamplerSource> python_sampler;
  if (!sampler.is_none()) {
    if (!PyCallable_Check(sampler.ptr()))
      throw py::type_error("plan: sampler must be a callable factory(seed) whose objects have next(limits)");
    python_sampler = std::make_shared<SamplerSource>();
    python_sampler->factory = std::make_shared<SharedObject>(sampler);
    python_sampler->errors = errors;
  }
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("plan: progress must be a callable progress(step, done, total, detail)");

  sequencing::PlanControl control;
  control.stop = StopCondition(cancel ? cancel->source.get_token() : std::stop_token())
                     .with_timeout(deadline.value_or(std::numeric_limits<double>::infinity()));
  // Always a progress callback: it also lets Ctrl-C (a KeyboardInterrupt) end the run.
  control.progress = [fn = progress.is_none() ? nullptr : std::make_shared<SharedObject>(progress),
                      errors](const sequencing::PlanProgress& p) {
    errors->throw_if_failed();
    const CallbackGil gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (fn) fn->object(sequencing::to_string(p.step), p.done, p.total, std::string(p.detail));
    } catch (py::error_already_set& e) {
      errors->fail(e);
    }
  };

  Result out;
  out.interpolation_tolerance = options.interpolation_tolerance;
  {
    const py::gil_scoped_release release;
    if (python_metric || python_sampler) {
      if (!python_metric) {  // the built-in metric (as BasicCellPlanning makes it) behind the adapter
        python_metric = std::make_shared<MetricSource>();
        const auto limits = io::make_system(in.cell).limits();
        python_metric->builtin = checks.timing ? cost::MoveTime<9>(limits, *checks.timing) : cost::MoveTime<9>(limits);
        python_metric->name = std::string(python_metric->builtin->name());
        python_metric->errors = errors;
      }
      if (!python_sampler) {
        python_sampler = std::make_shared<SamplerSource>();
        python_sampler->errors = errors;
      }
      out.result = plan_custom(in.cell, in.contours, options, checks, python_metric, monotone, python_sampler, control);
    } else {
      const planning::CellPlanning planning(in.cell, in.contours, options, checks);
      out.result = planning.plan(control);
    }
    control = {};  // the callback's Python objects go while the GIL is taken for them
  }
  errors->raise_if_any();
  out.cell = std::move(in.cell);
  out.contours = std::move(in.contours);
  out.contours_file = std::move(in.contours_file);
  return out;
}

}  // namespace

void bind(py::module_& m) {
  m.doc() = "laserseq: processing-order planning for remote laser cells (C++ bindings; see the package laserseq)";
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  py::class_<Cancel>(m, "Cancel", "A cancellation token: cancel() from any thread or a callback stops a plan")
      .def(py::init<>())
      .def("cancel", [](Cancel& c) { c.source.request_stop(); }, "Asks the running plan to stop (thread-safe)")
      .def_property_readonly("cancelled", [](const Cancel& c) { return c.source.stop_requested(); });

  // --- geometry and files ---
  py::class_<geometry::Contour>(m, "Contour", "A contour in the workpiece frame (m)")
      .def(py::init([](std::string id, const Array& points, const Array& normals, std::optional<bool> closed) {
             const auto closure = !closed ? geometry::Closure::kDetect
                                          : (*closed ? geometry::Closure::kClosed : geometry::Closure::kOpen);
             return geometry::Contour(std::move(id), points_from(points, "Contour points"),
                                      points_from(normals, "Contour normals"), closure);
           }),
           py::arg("id"), py::arg("points"), py::arg("normals"), py::arg("closed") = py::none())
      .def_property_readonly("id", &geometry::Contour::id)
      .def_property_readonly("closed", &geometry::Contour::closed)
      .def_property_readonly("length", &geometry::Contour::length)
      .def_property_readonly("points", [](const geometry::Contour& c) { return points_array(c.points()); })
      .def_property_readonly("normals", [](const geometry::Contour& c) { return points_array(c.normals()); })
      .def("__repr__", [](const geometry::Contour& c) {
        return "<laserseq.Contour " + c.id() + (c.closed() ? " closed, " : " open, ") + std::to_string(c.size()) +
               " points>";
      });

  py::class_<io::CellDescription>(m, "Cell", "A cell: robot, scanner head, workpiece pose, collision geometry")
      .def_readwrite("name", &io::CellDescription::name)
      .def("to_json", [](const io::CellDescription& c, const std::string& unit, int decimals) {
             return io::format_cell(c, write_options(unit, decimals));
           },
           py::arg("unit") = "mm", py::arg("decimals") = -1)
      .def("with_default_accelerations", [](const io::CellDescription& c) { return io::with_default_accelerations(c); })
      .def("__repr__", [](const io::CellDescription& c) { return "<laserseq.Cell " + c.name + ">"; });

  m.def("read_cell", [](const py::object& file) {
    io::Warnings w;
    auto c = io::read_cell(path_of(file), &w);
    warn_all(w);
    return c;
  }, py::arg("file"), "Reads a cell file (laserseq/cell); raises laserseq.Error naming the file and field");
  m.def("parse_cell", [](const std::string& text, const std::string& source, const py::object& folder) {
    io::Warnings w;
    auto c = io::parse_cell(text, source, &w, folder.is_none() ? std::filesystem::path() : path_of(folder));
    warn_all(w);
    return c;
  }, py::arg("text"), py::arg("source") = "<cell>", py::arg("folder") = py::none(),
     "Reads a cell file's text; a URDF robot's file is relative to `folder` (the working directory when None)");
  m.def("write_cell", [](const py::object& file, const io::CellDescription& c, const std::string& unit, int decimals) {
    io::write_cell(path_of(file), c, write_options(unit, decimals));
  }, py::arg("file"), py::arg("cell"), py::arg("unit") = "mm", py::arg("decimals") = -1);
  m.def("default_cell", &io::default_cell, "The reference cell without a workpiece (KR 120 R2500 pro)");
  m.def("read_contours", [](const py::object& file) {
    io::Warnings w;
    auto c = io::read_contours(path_of(file), &w);
    warn_all(w);
    return c;
  }, py::arg("file"), "Reads a contour file (laserseq/contours) into a list of Contour");
  m.def("parse_contours", [](const std::string& text, const std::string& source) {
    io::Warnings w;
    auto c = io::parse_contours(text, source, &w);
    warn_all(w);
    return c;
  }, py::arg("text"), py::arg("source") = "<contours>");
  m.def("format_contours", [](const std::vector<geometry::Contour>& c, const std::string& unit, int decimals) {
    return io::format_contours(c, write_options(unit, decimals));
  }, py::arg("contours"), py::arg("unit") = "mm", py::arg("decimals") = -1);
  m.def("write_contours", [](const py::object& file, const std::vector<geometry::Contour>& c, const std::string& unit,
                             int decimals) { io::write_contours(path_of(file), c, write_options(unit, decimals)); },
        py::arg("file"), py::arg("contours"), py::arg("unit") = "mm", py::arg("decimals") = -1);
  m.def("example", [](const std::string& name) {
    geometry::Workpiece w;
    try {
      w = geometry::make_example_workpiece(name);  // the folders of examples/
    } catch (const Error& e) {
      throw py::value_error(std::string("example: ") + e.what());
    }
    return py::make_tuple(w.contours, io::example_cell(w));
  }, py::arg("name") = "plateaus38", "(contours, cell) of a built-in example workpiece");

  // --- plans ---
  py::class_<io::PlanTask>(m, "Task", "One contour processed: its direction, entry point and trajectory")
      .def_readonly("contour", &io::PlanTask::contour)
      .def_property_readonly("direction", [](const io::PlanTask& t) {
        return t.direction == geometry::Direction::kForward ? "forward" : "backward";
      })
      .def_readonly("entry_sigma", &io::PlanTask::entry_sigma)
      .def_property_readonly("entry", [](const io::PlanTask& t) { return vector_array(t.entry); })
      .def_property_readonly("exit", [](const io::PlanTask& t) { return vector_array(t.exit); })
      .def_property_readonly("times", [](const io::PlanTask& t) { return times_array(t.trajectory); })
      .def_property_readonly("trajectory", [](const io::PlanTask& t) {
        return trajectory_array(t.trajectory, t.entry.size());
      }, "(n, joints) float64 array of the configurations (rad, m)")
      .def("__repr__", [](const io::PlanTask& t) { return "<laserseq.Task " + t.contour + ">"; });
  py::class_<io::IntertaskMove>(m, "Move", "The idle move between two tasks")
      .def_readonly("from_contour", &io::IntertaskMove::from)
      .def_readonly("to_contour", &io::IntertaskMove::to)
      .def_readonly("time", &io::IntertaskMove::time)
      .def_property_readonly("times", [](const io::IntertaskMove& mv) { return times_array(mv.trajectory); })
      .def_property_readonly("trajectory", [](const io::IntertaskMove& mv) {
        return trajectory_array(mv.trajectory, mv.trajectory.empty() ? 0 : mv.trajectory.front().q.size());
      });

  py::class_<io::PlanDescription>(m, "Plan", "A plan (the plan file's content), SI units")
      .def_property_readonly("joints", [](const io::PlanDescription& p) {
        std::vector<std::string> names;
        for (const auto& j : io::plan_joints(p)) names.push_back(j.name);
        return names;
      })
      .def_readonly("complete", &io::PlanDescription::complete)
      .def_readonly("incomplete_reason", &io::PlanDescription::incomplete_reason)
      .def_readonly("sequence", &io::PlanDescription::sequence)
      .def_readonly("intertask", &io::PlanDescription::intertask)
      .def_property_readonly("metrics", [](const io::PlanDescription& p) { return metrics_dict(p.metrics); },
                             "The plan file's metrics by its names (objective, cycle_time, intertask_time, …)")
      .def_property_readonly("objective_metric", [](const io::PlanDescription& p) { return p.metrics.objective_metric; })
      .def_property_readonly("metrics_extra", [](const io::PlanDescription& p) { return p.metrics.extra; })
      .def_property_readonly("skipped", &skipped_list, "(contour id, reason) of the contours left out")
      .def_property_readonly("trajectories", &trajectories_list, "Per task an (n, joints) float64 array")
      .def("to_json", [](const io::PlanDescription& p, const std::string& unit, int decimals) {
             return io::format_plan(p, write_options(unit, decimals));
           },
           py::arg("unit") = "mm", py::arg("decimals") = -1)
      .def("write", [](const io::PlanDescription& p, const py::object& file, const std::string& unit, int decimals) {
             io::write_plan(path_of(file), p, write_options(unit, decimals));
           },
           py::arg("file"), py::arg("unit") = "mm", py::arg("decimals") = -1);
  m.def("read_plan", [](const py::object& file) {
    io::Warnings w;
    auto p = io::read_plan(path_of(file), &w);
    warn_all(w);
    return p;
  }, py::arg("file"), "Reads a plan file (laserseq/plan)");
  m.def("parse_plan", [](const std::string& text, const std::string& source) {
    io::Warnings w;
    auto p = io::parse_plan(text, source, &w);
    warn_all(w);
    return p;
  }, py::arg("text"), py::arg("source") = "<plan>");

  py::class_<sequencing::CheckReport>(m, "CheckReport", "The independent plan checker's verdict")
      .def_property_readonly("ok", &sequencing::CheckReport::ok)
      .def("summary", &sequencing::CheckReport::summary)
      .def_readonly("tasks", &sequencing::CheckReport::tasks)
      .def_readonly("samples", &sequencing::CheckReport::samples)
      .def_readonly("moves", &sequencing::CheckReport::moves)
      .def_readonly("max_position_error", &sequencing::CheckReport::max_position_error)
      .def_readonly("max_interpolation_error", &sequencing::CheckReport::max_interpolation_error)
      .def_readonly("max_speed_ratio", &sequencing::CheckReport::max_speed_ratio)
      .def_readonly("max_incidence", &sequencing::CheckReport::max_incidence)
      .def_property_readonly("violations", [](const sequencing::CheckReport& r) {
        py::list l;
        for (const auto& v : r.violations) {
          py::dict d;
          d["kind"] = std::string(sequencing::to_string(v.kind));
          d["what"] = v.what;
          d["task"] = v.task == sequencing::Violation::npos ? py::object(py::none()) : py::cast(v.task);
          d["sample"] = v.sample == sequencing::Violation::npos ? py::object(py::none()) : py::cast(v.sample);
          d["intertask"] = v.intertask;
          l.append(d);
        }
        return l;
      })
      .def("__repr__", [](const sequencing::CheckReport& r) {
        return std::string("<laserseq.CheckReport ") + (r.ok() ? "ok" : "FAILED") + ">";
      });
  m.def("check", [](const io::PlanDescription& p, const py::object& contours, const py::object& cell,
                    std::optional<double> tolerance) {
    const Inputs in = inputs_of(contours, cell);
    return check(p, in.contours, in.cell, tolerance);
  }, py::arg("plan"), py::arg("contours") = py::none(), py::arg("cell") = py::none(),
        py::arg("interpolation_tolerance") = py::none(),
        "Re-verifies a plan from scratch against its contours (workpiece frame) and cell (paths or objects; "
        "neither: plateaus38), as `laserseq check` does");

  // --- kinematics ---
  using Scanner = kinematics::TwoMirrorScanner;
  py::class_<Scanner>(m, "Scanner", "The two-mirror scanner head: joints φ1, φ2 (mechanical, rad), δ (m)")
      .def_property_readonly("mirror_spacing", &Scanner::mirror_spacing)
      .def_property_readonly("working_distance", &Scanner::working_distance)
      .def_property_readonly("mount", [](const Scanner& s) { return pose_array(s.mount()); })
      .def_property_readonly("lower", [](const Scanner& s) { return vector_array(s.limits().lower); })
      .def_property_readonly("upper", [](const Scanner& s) { return vector_array(s.limits().upper); })
      .def("beam", [](const Scanner& s, const Array& u) { return pose_array(s.beam(fixed_vector<3>(u, "beam u"))); },
           py::arg("u"), "The focal-spot frame in the flange frame (4×4)")
      .def("head_beam", [](const Scanner& s, const Array& u) {
        return pose_array(s.head_beam(fixed_vector<3>(u, "head_beam u")));
      }, py::arg("u"), "The focal-spot frame in the head frame (4×4)")
      .def("solve", [](const Scanner& s, const Array& p, bool flange) -> py::object {
        const Vec3 point = fixed_vector<3>(p, "solve point");
        const auto r = flange ? s.solve_flange(point) : s.solve(point);
        if (!r.ok()) return py::none();
        return vector_array(r.u.data(), 3);
      }, py::arg("point"), py::arg("flange") = false,
      "The joints (φ1, φ2, δ) that focus on a point of the head frame (flange=True: the flange frame), or None")
      .def("status", [](const Scanner& s, const Array& p, bool flange) {
        const Vec3 point = fixed_vector<3>(p, "status point");
        return std::string(kinematics::to_string((flange ? s.solve_flange(point) : s.solve(point)).status));
      }, py::arg("point"), py::arg("flange") = false, "Why solve(point) gives None (\"ok\" when it does not)");

  using System = io::CellSystem;
  py::class_<System>(m, "System", "A cell's 9-DOF system (io::make_system): a1…a6, φ1, φ2, δ")
      .def(py::init([](const io::CellDescription& c) { return io::make_system(c); }), py::arg("cell"))
      .def(py::init([](const py::object& file) {
             io::Warnings w;
             const io::CellDescription c = io::read_cell(path_of(file), &w);
             warn_all(w);
             return io::make_system(c);
           }),
           py::arg("cell_file"), "The system of a cell file (a path), as plan() takes one")
      .def_property_readonly("dof", [](const System&) { return System::kDof; })
      .def_property_readonly("joint_names", [](const System& s) {
        std::vector<std::string> names;
        for (const auto& j : kinematics::joint_info(s)) names.push_back(j.name);
        return names;
      })
      .def_property_readonly("lower", [](const System& s) { return vector_array(s.limits().lower); })
      .def_property_readonly("upper", [](const System& s) { return vector_array(s.limits().upper); })
      .def_property_readonly("max_velocity", [](const System& s) { return vector_array(s.limits().max_velocity); })
      .def_property_readonly("max_acceleration", [](const System& s) -> py::object {
        if (!s.limits().has_acceleration()) return py::none();
        return vector_array(s.limits().max_acceleration);
      })
      .def_property_readonly("base", [](const System& s) { return pose_array(s.base()); })
      .def_property_readonly("scanner", [](const System& s) { return s.scanner(); })
      .def("forward", [](const System& s, const Array& q) -> py::array_t<double> {
        if (q.ndim() == 2) {  // (n, 9) → (n, 4, 4)
          if (q.shape(1) != 9) throw py::value_error("forward q: expected (9,) or (n, 9)");
          const py::ssize_t n = q.shape(0);
          py::array_t<double> out({n, py::ssize_t{4}, py::ssize_t{4}});
          auto o = out.mutable_unchecked<3>();
          for (py::ssize_t i = 0; i < n; ++i) {
            Config c;
            std::memcpy(c.data(), q.data(i, 0), 9 * sizeof(double));
            const Eigen::Matrix4d h = s.forward(c).matrix();
            for (int r = 0; r < 4; ++r)
              for (int k = 0; k < 4; ++k) o(i, r, k) = h(r, k);
          }
          return out;
        }
        return pose_array(s.forward(fixed_vector<9>(q, "forward q")));
      }, py::arg("q"), "The focal-spot frame in the world (4×4; origin at the focus, z along the beam); (n, 9) → (n, 4, 4)")
      .def("flange", [](const System& s, const Array& q) { return pose_array(s.flange(fixed_vector<9>(q, "flange q"))); },
           py::arg("q"), "The flange pose in the world (4×4)")
      .def("inverse", [](const System& s, const Array& spot, const Array& u) {
        const Pose target = pose_from(spot, "inverse spot");
        const Eigen::Vector3d scanner = fixed_vector<3>(u, "inverse scanner joints");
        System::RobotSolutions sols;
        s.inverse(target, scanner, sols);
        py::array_t<double> out({static_cast<py::ssize_t>(sols.size()), py::ssize_t{9}});
        auto o = out.mutable_unchecked<2>();
        py::ssize_t i = 0;
        for (const auto& r : sols) {
          const Config c = System::compose(r, scanner);
          for (int j = 0; j < 9; ++j) o(i, j) = c[j];
          ++i;
        }
        return out;
      }, py::arg("spot"), py::arg("scanner_joints"),
      "Every robot solution that, with these scanner joints, puts the spot frame on `spot` (4×4, world): a (k, 9) array "
      "(joint limits not applied)")
      .def("incidence", [](const System& s, const Array& q, const Array& kerf) {
        const auto a = s.incidence(fixed_vector<9>(q, "incidence q"), pose_from(kerf, "incidence kerf"));
        return py::make_tuple(a.travel, a.work, a.rotation);
      }, py::arg("q"), py::arg("kerf"), "(travel α, work β, rotation Z_R) of q at a kerf frame, rad");
  m.def("make_system", [](const io::CellDescription& c) { return io::make_system(c); }, py::arg("cell"));

  py::class_<sampling::RedundancyLimits>(m, "RedundancyLimits",
                                         "Where a sampler's q_PS = [β, α, Z_R, φ1, φ2, δ] may lie (read-only)")
      .def_property_readonly("shape", [](const sampling::RedundancyLimits& l) {
        return l.incidence.shape == geometry::IncidenceLimits::Shape::kCone ? "cone" : "box";
      })
      .def_property_readonly("travel_min", [](const sampling::RedundancyLimits& l) { return l.incidence.travel_min; })
      .def_property_readonly("travel_max", [](const sampling::RedundancyLimits& l) { return l.incidence.travel_max; })
      .def_property_readonly("work_min", [](const sampling::RedundancyLimits& l) { return l.incidence.work_min; })
      .def_property_readonly("work_max", [](const sampling::RedundancyLimits& l) { return l.incidence.work_max; })
      .def_property_readonly("cone", [](const sampling::RedundancyLimits& l) { return l.incidence.cone; })
      .def_readonly("rotation_min", &sampling::RedundancyLimits::rotation_min)
      .def_readonly("rotation_max", &sampling::RedundancyLimits::rotation_max)
      .def_property_readonly("scanner_lower", [](const sampling::RedundancyLimits& l) { return vector_array(l.scanner_lower.data(), 3); })
      .def_property_readonly("scanner_upper", [](const sampling::RedundancyLimits& l) { return vector_array(l.scanner_upper.data(), 3); })
      .def("map_unit", [](const sampling::RedundancyLimits& l, const std::array<double, 6>& u) {
        const auto s = l.map_unit(u);
        return py::make_tuple(s.work, s.travel, s.rotation, s.scanner[0], s.scanner[1], s.scanner[2]);
      }, py::arg("u"), "The sample [β, α, Z_R, φ1, φ2, δ] of a point u of [0, 1)^6");

  // --- planning ---
  py::class_<Result>(m, "PlanResult", "A planning run's result: status, message, the plan and what it is made of")
      .def_property_readonly("status", [](const Result& r) { return status_name(r.result.status); },
                             "ok, unreachable, infeasible, cancelled, deadline or error")
      .def_property_readonly("ok", [](const Result& r) { return r.result.ok(); })
      .def_property_readonly("has_plan", [](const Result& r) { return r.result.has_plan(); })
      .def_property_readonly("message", [](const Result& r) { return r.result.message; })
      .def_property_readonly("plan", [](const Result& r) { return r.result.plan; })
      .def_property_readonly("metrics", [](const Result& r) { return metrics_dict(r.result.plan.metrics); },
                             "The plan file's metrics by its names (objective, cycle_time, intertask_time, …)")
      .def_property_readonly("objective_metric", [](const Result& r) { return r.result.plan.metrics.objective_metric; })
      .def_property_readonly("sequence", [](const Result& r) { return r.result.plan.sequence; })
      .def_property_readonly("order", [](const Result& r) {
        std::vector<std::string> ids;
        for (const auto& t : r.result.plan.sequence) ids.push_back(t.contour);
        return ids;
      }, "The contour ids in processing order")
      .def_property_readonly("trajectories", [](const Result& r) { return trajectories_list(r.result.plan); })
      .def_property_readonly("intertask", [](const Result& r) { return r.result.plan.intertask; })
      .def_property_readonly("skipped", [](const Result& r) { return skipped_list(r.result.plan); })
      .def_property_readonly("complete", [](const Result& r) { return r.result.plan.complete; })
      .def_property_readonly("interrupted_in", [](const Result& r) -> py::object {
        if (!r.result.interrupted_in) return py::none();
        return py::str(sequencing::to_string(*r.result.interrupted_in));
      })
      .def_property_readonly("step_times", [](const Result& r) {
        py::dict d;
        for (const auto s : sequencing::kSteps) d[sequencing::to_string(s)] = r.result.times[s];
        return d;
      })
      .def_property_readonly("tour", [](const Result& r) { return r.result.tour; })
      .def_property_readonly("graph", [](const Result& r) {
        py::dict d;
        d["nodes"] = r.result.graph.nodes;
        d["clusters"] = r.result.graph.clusters;
        d["metric"] = r.result.graph.metric;
        d["penalty"] = r.result.graph.penalty;
        return d;
      })
      .def_property_readonly("verification_rounds", [](const Result& r) { return r.result.verification.rounds; })
      .def_property_readonly(
          "refinement",
          [](const Result& r) {
            const auto& f = r.result.refinement;
            py::dict d;
            d["rounds"] = f.rounds;
            d["kept"] = f.kept;
            d["configurations"] = f.configurations;
            d["moves"] = f.moves;
            d["shortened"] = f.shortened;
            d["refined_cost"] = f.refined_cost;
            d["before"] = f.before;
            d["after"] = f.after;
            d["seconds"] = f.seconds;
            return d;
          },
          "Step 4c (refine=): rounds run and kept, configurations added, moves shortened in the last round and "
          "its tour with every move at its refined pair (refined_cost), the tour's cost before and after (NaN when "
          "no round ran), seconds")
      .def_property_readonly(
          "runs",
          [](const Result& r) {
            py::list l;
            for (const auto& run : r.result.runs) {
              py::dict d;
              d["seed"] = run.seed;
              d["status"] = sequencing::to_string(run.status);
              d["tasks"] = run.tasks;
              d["cost"] = run.cost;
              d["seconds"] = run.seconds;
              d["pooled"] = run.pooled;
              l.append(d);
            }
            return l;
          },
          "runs= (several independent runs): each run's seed, status, contours planned, cost (NaN without a plan) "
          "and seconds, in order (with pool=, the pool last, pooled True); empty for one run")
      .def_property_readonly("chosen_run", [](const Result& r) { return r.result.chosen_run; },
                             "The run whose plan this is (runs=)")
      .def_property_readonly(
          "pool",
          [](const Result& r) {
            const auto& f = r.result.pool;
            py::dict d;
            d["configurations"] = f.configurations;
            d["other_points"] = f.other_points;
            d["points"] = f.points;
            d["moved"] = f.moved;
            d["contours"] = f.contours;
            d["kept_as_were"] = f.kept_as_were;
            return d;
          },
          "pool= : configurations of the runs' plans added to the kept run's instance, those at other entry "
          "points, those points (each beside the kept one in the pooled E-GTSP) and the contours planned there, "
          "contours connected again and of them those that kept their old connectivity (its seconds: runs[-1])")
      .def_property_readonly(
          "entry_choice",
          [](const Result& r) {
            const auto& f = r.result.entry_choice;
            py::dict d;
            d["rounds"] = f.rounds;
            d["kept"] = f.kept;
            d["tried"] = f.tried;
            d["moved"] = f.moved;
            d["candidates"] = f.candidates;
            d["pieces"] = f.pieces;
            d["undone"] = f.undone;
            d["before"] = f.before;
            d["after"] = f.after;
            d["seconds"] = f.seconds;
            return d;
          },
          "Step 4b (entry_rounds=): rounds run and kept, contours tried, entry points moved, the entry points in "
          "the last joint E-GTSP (entry_mode=\"joint\"; 0 otherwise), the pieces built (entry_ladders=\"shared\"; 0 "
          "otherwise), the tour's cost before and after (NaN when "
          "no round ran), seconds")
      .def_property_readonly("draws", [](const Result& r) { return r.result.sampling.draws; }, "Draws of step 2")
      .def_property_readonly("cell", [](const Result& r) { return r.cell; })
      .def_property_readonly("contours", [](const Result& r) { return r.contours; }, "The planned contours (workpiece frame)")
      .def("check", [](const Result& r) {
        return check(r.result.plan, r.contours, r.cell, r.interpolation_tolerance);
      }, "The independent plan checker on the plan, its contours and cell")
      .def("write", [](const Result& r, const py::object& file, const std::string& unit, int decimals) {
        const std::filesystem::path out = path_of(file);
        io::PlanDescription plan = r.result.plan;
        if (!r.contours_file.empty()) {
          // As `laserseq plan` records it: relative to the plan's folder, with its digest (`laserseq check PLAN`).
          const auto folder = std::filesystem::absolute(out).parent_path();
          plan.contours_path = r.contours_file.lexically_relative(folder).generic_string();
          plan.contours_digest = io::file_digest(r.contours_file);
        }
        io::write_plan(out, plan, write_options(unit, decimals));
      }, py::arg("file"), py::arg("unit") = "mm", py::arg("decimals") = -1,
         "Writes the plan file (recording the contour file when plan() read one, as the tool does)")
      .def("__repr__", [](const Result& r) {
        return std::string("<laserseq.PlanResult ") + status_name(r.result.status) + ", " +
               std::to_string(r.result.plan.sequence.size()) + " tasks>";
      });

  const sequencing::PlanOptions d;
  m.def("plan", &plan, py::arg("contours") = py::none(), py::arg("cell") = py::none(), py::kw_only(),
        py::arg("seed") = d.seed, py::arg("threads") = d.threads, py::arg("samples") = d.samples_per_point,
        py::arg("max_draws") = d.max_draws_per_point, py::arg("entry_candidates") = d.entry_candidates,
        py::arg("entry_stall") = d.entry_stall, py::arg("standoff") = d.standoff,
        py::arg("resolution") = d.ladder.resolution, py::arg("layer_spacing") = d.ladder.layer_spacing,
        py::arg("samples_per_layer") = d.ladder.samples_per_layer, py::arg("skip_unreachable") = d.skip_unreachable,
        py::arg("probe_pairs") = d.probe_pairs, py::arg("interpolation_tolerance") = d.interpolation_tolerance,
        py::arg("verify_rounds") = d.verify_rounds, py::arg("stall") = d.stall_limit,
        py::arg("population") = d.population_size, py::arg("iterations") = d.iteration_limit,
        py::arg("time_limit") = d.time_limit, py::arg("sequencer") = "contours",
        py::arg("search_stall") = d.contour_search.stall, py::arg("kicks") = d.contour_search.kicks,
        py::arg("chains") = d.contour_search.chains,
        py::arg("refine") = d.refinement.rounds, py::arg("entry_rounds") = d.entry_choice.rounds,
        py::arg("entry_alternatives") = d.entry_choice.alternatives,
        py::arg("entry_mode") = d.entry_choice.joint ? "joint" : "greedy",
        py::arg("entry_ladders") = d.entry_choice.share_pieces ? "shared" : "own", py::arg("runs") = d.runs,
        py::arg("pool") = d.pool_runs,
        py::arg("metric") = "auto", py::arg("sampler") = py::none(),
        py::arg("deadline") = py::none(), py::arg("cancel") = py::none(), py::arg("progress") = py::none(),
        "Plans contours on a cell (paths, or Contour objects and a Cell; neither: the built-in plateaus38, as "
        "`laserseq plan` does). Keywords mirror the tool's flags. metric: \"auto\", \"per-joint-time\", "
        "\"synchronised\" or a callable m(a, b) of two (9,) arrays (attributes name, symmetric, monotone "
        "optional); sampler: a factory(seed) whose objects have next(limits) -> 6 floats; progress(step, done, "
        "total, detail); cancel: a Cancel; deadline: seconds. Raises what a callback raised.");
}

}  // namespace laserseq::python

PYBIND11_MODULE(_laserseq, m) { laserseq::python::bind(m); }
