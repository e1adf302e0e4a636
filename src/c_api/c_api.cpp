// The C API (include/laserseq/c_api.h) over CellPlanning: handles that own C++ objects, and a boundary at
// every function that turns each exception into a status and an ls_error (docs/design.md, "The C API").

#include "laserseq/c_api.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "laserseq/core/error.hpp"
#include "laserseq/geometry/workpiece.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/contours_file.hpp"
#include "laserseq/io/example_cell.hpp"
#include "laserseq/io/plan_file.hpp"
#include "laserseq/planning/cell_planning.hpp"
#include "laserseq/sequencing/check.hpp"

static_assert(LASERSEQ_C_API_VERSION_MAJOR == LASERSEQ_PROJECT_VERSION_MAJOR &&
                  LASERSEQ_C_API_VERSION_MINOR == LASERSEQ_PROJECT_VERSION_MINOR &&
                  LASERSEQ_C_API_VERSION_PATCH == LASERSEQ_PROJECT_VERSION_PATCH,
              "c_api.h's version is not the project's (CMakeLists.txt): update LASERSEQ_C_API_VERSION_*");

using namespace laserseq;

struct ls_error {
  ls_status status;
  std::string message;
};

struct ls_options {
  sequencing::PlanOptions plan;
  double deadline = std::numeric_limits<double>::infinity();
  ls_metric metric = LS_METRIC_AUTO;
};

namespace {

// What a planner and its plans share: the inputs as read, never changed after construction.
struct Inputs {
  io::CellDescription cell;
  std::vector<geometry::Contour> contours;                // the workpiece frame, as read
  std::map<std::string, std::size_t, std::less<>> index;  // contour id → input index
  std::filesystem::path contours_file;                    // absolute; empty unless planned from files
  double interpolation_tolerance = 0;                     // for the plan checker, as the tool passes it
};

}  // namespace

struct ls_planner {
  std::shared_ptr<const Inputs> inputs;
  std::vector<std::string> warnings;
  std::vector<std::string> mesh_warnings;  // filled while `planning` is built (it keeps the pointer)
  std::optional<planning::CellPlanning> planning;
  double deadline = std::numeric_limits<double>::infinity();
  ls_progress_fn progress = nullptr;
  void* progress_user = nullptr;
  std::atomic<bool> running{false};
  std::mutex mutex;                         // guards `current`
  std::optional<std::stop_source> current;  // the stop source of the run in progress
};

struct ls_plan {
  std::shared_ptr<const Inputs> inputs;
  io::PlanDescription plan;
  std::vector<std::string> joint_names;
  struct Samples {
    std::vector<double> times;
    std::vector<double> joints;  // rows × joint count, row-major
  };
  std::vector<Samples> tasks;
  std::vector<Samples> moves;
  std::vector<std::size_t> task_contour;                // input index per task
  std::vector<std::size_t> skipped_contour;             // input index per skipped contour (SIZE_MAX: not an input id)
  std::vector<std::pair<std::string, double>> metrics;  // as the plan file names them
};

namespace {

// A failure the API names itself (a bad argument, a busy planner): thrown inside a boundary, caught there.
struct Failure {
  ls_status status;
  std::string message;
};

[[noreturn]] void fail(ls_status status, std::string message) { throw Failure{status, std::move(message)}; }

ls_error* out_of_memory_error() noexcept {
  // Never freed (ls_error_free knows it); its message fits the short-string buffer, so making it allocates
  // nothing even when memory has run out.
  static ls_error e{LS_OUT_OF_MEMORY, "out of memory"};
  return &e;
}

void set_error(ls_error** error, ls_status status, std::string_view message) noexcept {
  if (error == nullptr) return;
  try {
    *error = new ls_error{status, std::string(message)};
  } catch (...) {
    *error = out_of_memory_error();
  }
}

// The boundary: runs `body` (which returns a status, LS_OK or an outcome it reports itself), and turns
// every exception into a status and an error. `on_error` is the status of a laserseq::Error (bad input).
template <class Body>
ls_status guarded(const char* function, ls_error** error, ls_status on_error, Body&& body) noexcept {
  if (error != nullptr) *error = nullptr;
  try {
    return body();
  } catch (const Failure& f) {
    set_error(error, f.status, std::string(function) + ": " + f.message);
    return f.status;
  } catch (const std::bad_alloc&) {
    set_error(error, LS_OUT_OF_MEMORY, std::string(function) + ": out of memory");
    return LS_OUT_OF_MEMORY;
  } catch (const Error& e) {
    set_error(error, on_error, std::string(function) + ": " + e.what());
    return on_error;
  } catch (const std::exception& e) {
    set_error(error, LS_INTERNAL_ERROR, std::string(function) + ": internal error: " + e.what());
    return LS_INTERNAL_ERROR;
  } catch (...) {
    set_error(error, LS_INTERNAL_ERROR, std::string(function) + ": internal error: an unknown exception");
    return LS_INTERNAL_ERROR;
  }
}

template <class T>
T& require(T* pointer, const char* name) {
  if (pointer == nullptr) fail(LS_INVALID_ARGUMENT, std::string(name) + " is NULL");
  return *pointer;
}

// A NUL-terminated string argument.
const char* require_text(const char* text, const char* name) {
  if (text == nullptr) fail(LS_INVALID_ARGUMENT, std::string(name) + " is NULL");
  return text;
}

std::size_t require_index(std::size_t index, std::size_t size, const char* what) {
  if (index >= size)
    fail(LS_INVALID_ARGUMENT, std::string(what) + " index " + std::to_string(index) + " is out of range (" +
                                  std::to_string(size) + (size == 1 ? " exists)" : " exist)"));
  return index;
}

std::int64_t require_range(std::int64_t value, std::int64_t lo, std::int64_t hi, const char* what) {
  if (value < lo || value > hi)
    fail(LS_INVALID_ARGUMENT, std::string(what) + " must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                  "] (value " + std::to_string(value) + ")");
  return value;
}

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return std::to_string(v);
}

// A positive number of seconds or infinity (NaN, zero, negative and −∞ are refused).
double require_seconds(double seconds, const char* what) {
  if (!(seconds > 0))
    fail(LS_INVALID_ARGUMENT,
         std::string(what) + " must be positive, s (INFINITY for none; value " + number(seconds) + ")");
  return seconds;
}

template <class Set>
ls_status set_option(const char* function, ls_options* options, ls_error** error, Set&& set) noexcept {
  return guarded(function, error, LS_INVALID_ARGUMENT, [&] {
    set(require(options, "options"));
    return LS_OK;
  });
}

// A planner from read inputs: options checked, CellPlanning built (the cell's system, its collision world).
void make_planner(Inputs inputs, std::vector<std::string> warnings, const std::filesystem::path& cell_folder,
                  const ls_options* options, ls_planner** out) {
  const ls_options defaults;
  const ls_options& o = options != nullptr ? *options : defaults;
  try {
    o.plan.validate("options");
  } catch (const Error& e) {
    fail(LS_INVALID_ARGUMENT, e.what());
  }
  inputs.interpolation_tolerance = o.plan.interpolation_tolerance;
  for (std::size_t i = 0; i < inputs.contours.size(); ++i) inputs.index.emplace(inputs.contours[i].id(), i);
  auto planner = std::make_unique<ls_planner>();
  planner->warnings = std::move(warnings);
  planner->deadline = o.deadline;
  planning::CellPlanningOptions checks;
  checks.cell_folder = cell_folder;
  checks.world.mesh_warnings = &planner->mesh_warnings;
  if (o.metric == LS_METRIC_PER_JOINT_TIME) checks.timing = cost::MoveTiming::kSpeed;
  if (o.metric == LS_METRIC_SYNCHRONISED) checks.timing = cost::MoveTiming::kAcceleration;
  auto shared = std::make_shared<const Inputs>(std::move(inputs));
  planner->planning.emplace(shared->cell, shared->contours, o.plan, checks);
  planner->inputs = std::move(shared);
  for (auto& w : planner->mesh_warnings) planner->warnings.push_back(std::move(w));
  planner->mesh_warnings.clear();
  *out = planner.release();
}

std::vector<double> flatten(const std::vector<io::TrajectoryPoint>& samples, std::size_t joints,
                            std::vector<double>* times) {
  std::vector<double> q;
  q.reserve(samples.size() * joints);
  times->reserve(samples.size());
  for (const auto& s : samples) {
    if (static_cast<std::size_t>(s.q.size()) != joints)
      throw std::logic_error("a trajectory sample has " + std::to_string(s.q.size()) + " joints, the plan " +
                             std::to_string(joints));
    times->push_back(s.t);
    q.insert(q.end(), s.q.data(), s.q.data() + s.q.size());
  }
  return q;
}

std::unique_ptr<ls_plan> make_plan(std::shared_ptr<const Inputs> inputs, io::PlanDescription description) {
  auto p = std::make_unique<ls_plan>();
  p->inputs = std::move(inputs);
  p->plan = std::move(description);
  for (const auto& j : io::plan_joints(p->plan)) p->joint_names.push_back(j.name);
  const std::size_t n = p->joint_names.size();
  auto input_index = [&](const std::string& id) {
    const auto it = p->inputs->index.find(id);
    return it == p->inputs->index.end() ? SIZE_MAX : it->second;
  };
  for (const auto& t : p->plan.sequence) {
    if (static_cast<std::size_t>(t.entry.size()) != n || static_cast<std::size_t>(t.exit.size()) != n)
      throw std::logic_error("task " + t.contour + ": its entry or exit is not of the plan's " + std::to_string(n) +
                             " joints");
    ls_plan::Samples s;
    s.joints = flatten(t.trajectory, n, &s.times);
    p->tasks.push_back(std::move(s));
    p->task_contour.push_back(input_index(t.contour));
  }
  for (const auto& m : p->plan.intertask) {
    ls_plan::Samples s;
    s.joints = flatten(m.trajectory, n, &s.times);
    p->moves.push_back(std::move(s));
  }
  for (const auto& s : p->plan.skipped) p->skipped_contour.push_back(input_index(s.contour));
  const auto& m = p->plan.metrics;
  const std::pair<const char*, double> named[] = {{"process_time", m.process_time},
                                                  {"intertask_time", m.intertask_time},
                                                  {"reconfiguration_time", m.reconfiguration_time},
                                                  {"intertask_share", m.intertask_share},
                                                  {"flange_travel", m.flange_travel},
                                                  {"intertask_flange_travel", m.intertask_flange_travel},
                                                  {"cycle_time", m.cycle_time},
                                                  {"objective", m.objective}};
  for (const auto& [name, value] : named)
    if (!std::isnan(value)) p->metrics.emplace_back(name, value);
  for (const auto& [name, value] : m.extra) p->metrics.emplace_back(name, value);
  return p;
}

ls_status status_of(sequencing::PlanStatus s) {
  switch (s) {
    case sequencing::PlanStatus::kOk:
      return LS_OK;
    case sequencing::PlanStatus::kUnreachable:
      return LS_UNREACHABLE;
    case sequencing::PlanStatus::kInfeasible:
      return LS_INFEASIBLE;
    case sequencing::PlanStatus::kCancelled:
      return LS_CANCELLED;
    case sequencing::PlanStatus::kDeadline:
      return LS_DEADLINE;
    case sequencing::PlanStatus::kError:
      return LS_INTERNAL_ERROR;
  }
  return LS_INTERNAL_ERROR;
}

io::WriteOptions write_options(ls_unit unit) {
  if (unit != LS_UNIT_MILLIMETRE && unit != LS_UNIT_METRE)
    fail(LS_INVALID_ARGUMENT,
         "unit " + std::to_string(static_cast<int>(unit)) + " is not LS_UNIT_MILLIMETRE (0) or LS_UNIT_METRE (1)");
  io::WriteOptions wo;
  wo.unit = unit == LS_UNIT_METRE ? io::LengthUnit::kMetre : io::LengthUnit::kMillimetre;
  return wo;
}

char* copy_string(const std::string& s) {
  auto* text = new char[s.size() + 1];
  std::memcpy(text, s.c_str(), s.size() + 1);
  return text;
}

}  // namespace

extern "C" {

// ---- Versions, statuses, errors, strings ----------------------------------------------------------------

const char* ls_version_string(void) { return LASERSEQ_PROJECT_VERSION; }

ls_status ls_version(int* major, int* minor, int* patch, ls_error** error) {
  return guarded("ls_version", error, LS_INVALID_ARGUMENT, [&] {
    require(major, "major");
    require(minor, "minor");
    require(patch, "patch");
    *major = LASERSEQ_PROJECT_VERSION_MAJOR;
    *minor = LASERSEQ_PROJECT_VERSION_MINOR;
    *patch = LASERSEQ_PROJECT_VERSION_PATCH;
    return LS_OK;
  });
}

const char* ls_status_name(ls_status status) {
  switch (status) {
    case LS_OK:
      return "ok";
    case LS_INVALID_ARGUMENT:
      return "invalid argument";
    case LS_BAD_INPUT:
      return "bad input";
    case LS_IO_ERROR:
      return "i/o error";
    case LS_BUSY:
      return "busy";
    case LS_UNREACHABLE:
      return "unreachable contour";
    case LS_INFEASIBLE:
      return "infeasible";
    case LS_CANCELLED:
      return "cancelled";
    case LS_DEADLINE:
      return "deadline";
    case LS_OUT_OF_MEMORY:
      return "out of memory";
    case LS_INTERNAL_ERROR:
      return "internal error";
  }
  return "unknown status";
}

ls_status ls_error_status(const ls_error* error) { return error != nullptr ? error->status : LS_OK; }

const char* ls_error_message(const ls_error* error) { return error != nullptr ? error->message.c_str() : ""; }

void ls_error_free(ls_error* error) {
  if (error != out_of_memory_error()) delete error;
}

void ls_string_free(char* text) { delete[] text; }

// ---- Options --------------------------------------------------------------------------------------------

ls_status ls_options_create(ls_options** out, ls_error** error) {
  return guarded("ls_options_create", error, LS_INVALID_ARGUMENT, [&] {
    require(out, "out");
    *out = new ls_options;
    return LS_OK;
  });
}

void ls_options_free(ls_options* options) { delete options; }

ls_status ls_options_set_seed(ls_options* options, uint64_t seed, ls_error** error) {
  return set_option("ls_options_set_seed", options, error, [&](ls_options& o) { o.plan.seed = seed; });
}

ls_status ls_options_set_runs(ls_options* options, int64_t runs, ls_error** error) {
  return set_option("ls_options_set_runs", options, error, [&](ls_options& o) {
    o.plan.runs = static_cast<std::size_t>(require_range(runs, 1, 64, "runs"));
  });
}

ls_status ls_options_set_pool_runs(ls_options* options, int pool, ls_error** error) {
  return set_option("ls_options_set_pool_runs", options, error, [&](ls_options& o) { o.plan.pool_runs = pool != 0; });
}

ls_status ls_options_set_threads(ls_options* options, int64_t threads, ls_error** error) {
  return set_option("ls_options_set_threads", options, error, [&](ls_options& o) {
    o.plan.threads = static_cast<unsigned>(require_range(threads, 0, 1024, "threads"));
  });
}

ls_status ls_options_set_samples_per_point(ls_options* options, int64_t samples, ls_error** error) {
  return set_option("ls_options_set_samples_per_point", options, error, [&](ls_options& o) {
    o.plan.samples_per_point = static_cast<std::size_t>(require_range(samples, 1, 10'000, "samples per point"));
  });
}

ls_status ls_options_set_max_draws(ls_options* options, int64_t draws, ls_error** error) {
  return set_option("ls_options_set_max_draws", options, error, [&](ls_options& o) {
    o.plan.max_draws_per_point = static_cast<std::uint64_t>(require_range(draws, 1, 10'000'000, "max draws"));
  });
}

ls_status ls_options_set_entry_candidates(ls_options* options, int64_t candidates, ls_error** error) {
  return set_option("ls_options_set_entry_candidates", options, error, [&](ls_options& o) {
    o.plan.entry_candidates = static_cast<std::size_t>(require_range(candidates, 1, 10'000, "entry candidates"));
  });
}

ls_status ls_options_set_deadline(ls_options* options, double seconds, ls_error** error) {
  return set_option("ls_options_set_deadline", options, error,
                    [&](ls_options& o) { o.deadline = require_seconds(seconds, "deadline"); });
}

ls_status ls_options_set_time_limit(ls_options* options, double seconds, ls_error** error) {
  return set_option("ls_options_set_time_limit", options, error,
                    [&](ls_options& o) { o.plan.time_limit = require_seconds(seconds, "time limit"); });
}

ls_status ls_options_set_sequencer(ls_options* options, ls_sequencer sequencer, ls_error** error) {
  return set_option("ls_options_set_sequencer", options, error, [&](ls_options& o) {
    if (sequencer != LS_SEQUENCER_CONTOURS && sequencer != LS_SEQUENCER_MEMETIC)
      fail(LS_INVALID_ARGUMENT, "sequencer " + std::to_string(static_cast<int>(sequencer)) +
                                    " is not LS_SEQUENCER_CONTOURS or LS_SEQUENCER_MEMETIC");
    o.plan.sequencer = sequencer == LS_SEQUENCER_MEMETIC ? sequencing::Sequencer::kMemetic
                                                          : sequencing::Sequencer::kContourSearch;
  });
}

ls_status ls_options_set_search_stall(ls_options* options, int64_t kicks, ls_error** error) {
  return set_option("ls_options_set_search_stall", options, error, [&](ls_options& o) {
    o.plan.contour_search.stall = require_range(kicks, 0, std::numeric_limits<std::int64_t>::max(), "search stall");
  });
}

ls_status ls_options_set_kicks(ls_options* options, int64_t kicks, ls_error** error) {
  return set_option("ls_options_set_kicks", options, error, [&](ls_options& o) {
    o.plan.contour_search.kicks = require_range(kicks, 0, std::numeric_limits<std::int64_t>::max(), "kicks");
  });
}

ls_status ls_options_set_chains(ls_options* options, int64_t chains, ls_error** error) {
  return set_option("ls_options_set_chains", options, error, [&](ls_options& o) {
    o.plan.contour_search.chains = static_cast<std::size_t>(require_range(chains, 1, 64, "chains"));
  });
}

ls_status ls_options_set_entry_choice(ls_options* options, int64_t rounds, int64_t alternatives, ls_error** error) {
  return set_option("ls_options_set_entry_choice", options, error, [&](ls_options& o) {
    const auto r = static_cast<std::size_t>(require_range(rounds, 0, 64, "entry choice rounds"));
    const auto a = static_cast<std::size_t>(require_range(alternatives, 0, 64, "entry alternatives"));
    o.plan.entry_choice.rounds = r;
    o.plan.entry_choice.alternatives = a;
  });
}

ls_status ls_options_set_entry_joint(ls_options* options, int joint, ls_error** error) {
  return set_option("ls_options_set_entry_joint", options, error,
                    [&](ls_options& o) { o.plan.entry_choice.joint = joint != 0; });
}

ls_status ls_options_set_entry_shared(ls_options* options, int shared, ls_error** error) {
  return set_option("ls_options_set_entry_shared", options, error,
                    [&](ls_options& o) { o.plan.entry_choice.share_pieces = shared != 0; });
}

ls_status ls_options_set_refine(ls_options* options, int64_t rounds, ls_error** error) {
  return set_option("ls_options_set_refine", options, error, [&](ls_options& o) {
    o.plan.refinement.rounds = static_cast<std::size_t>(require_range(rounds, 0, 64, "refinement rounds"));
  });
}

ls_status ls_options_set_stall(ls_options* options, int64_t generations, ls_error** error) {
  return set_option("ls_options_set_stall", options, error, [&](ls_options& o) {
    o.plan.stall_limit = require_range(generations, 0, std::numeric_limits<std::int64_t>::max(), "stall");
  });
}

ls_status ls_options_set_iterations(ls_options* options, int64_t generations, ls_error** error) {
  return set_option("ls_options_set_iterations", options, error, [&](ls_options& o) {
    o.plan.iteration_limit = require_range(generations, 0, std::numeric_limits<std::int64_t>::max(), "iterations");
  });
}

ls_status ls_options_set_population(ls_options* options, int64_t tours, ls_error** error) {
  return set_option("ls_options_set_population", options, error, [&](ls_options& o) {
    if (tours == 1) fail(LS_INVALID_ARGUMENT, "population must be 0 (automatic) or at least 2 (value 1)");
    o.plan.population_size = static_cast<int>(require_range(tours, 0, 10'000, "population"));
  });
}

ls_status ls_options_set_verify_rounds(ls_options* options, int64_t rounds, ls_error** error) {
  return set_option("ls_options_set_verify_rounds", options, error, [&](ls_options& o) {
    o.plan.verify_rounds = static_cast<std::size_t>(require_range(rounds, 1, 1000, "verify rounds"));
  });
}

ls_status ls_options_set_resolution(ls_options* options, double metres, ls_error** error) {
  return set_option("ls_options_set_resolution", options, error, [&](ls_options& o) {
    if (!(metres >= 1e-5 && metres <= 0.1))
      fail(LS_INVALID_ARGUMENT, "resolution must lie in [1e-5, 0.1] m (value " + number(metres) + ")");
    o.plan.ladder.resolution = metres;
  });
}

ls_status ls_options_set_interpolation_tolerance(ls_options* options, double metres, ls_error** error) {
  return set_option("ls_options_set_interpolation_tolerance", options, error, [&](ls_options& o) {
    if (!(metres >= 0) || !std::isfinite(metres))
      fail(LS_INVALID_ARGUMENT, "interpolation tolerance must be finite and >= 0 m (value " + number(metres) + ")");
    o.plan.interpolation_tolerance = metres;
  });
}

ls_status ls_options_set_skip_unreachable(ls_options* options, int skip, ls_error** error) {
  return set_option("ls_options_set_skip_unreachable", options, error,
                    [&](ls_options& o) { o.plan.skip_unreachable = skip != 0; });
}

ls_status ls_options_set_metric(ls_options* options, ls_metric metric, ls_error** error) {
  return set_option("ls_options_set_metric", options, error, [&](ls_options& o) {
    if (metric != LS_METRIC_AUTO && metric != LS_METRIC_PER_JOINT_TIME && metric != LS_METRIC_SYNCHRONISED)
      fail(LS_INVALID_ARGUMENT, "metric " + std::to_string(static_cast<int>(metric)) +
                                    " is not LS_METRIC_AUTO, LS_METRIC_PER_JOINT_TIME or LS_METRIC_SYNCHRONISED");
    o.metric = metric;
  });
}

// ---- Planners -------------------------------------------------------------------------------------------

ls_status ls_planner_create_builtin(const char* workpiece, const ls_options* options, ls_planner** out,
                                    ls_error** error) {
  return guarded("ls_planner_create_builtin", error, LS_BAD_INPUT, [&] {
    const std::string name = require_text(workpiece, "workpiece");
    require(out, "out");
    geometry::Workpiece w;
    try {
      w = geometry::make_example_workpiece(name);  // as `laserseq plan` makes plateaus38
    } catch (const Error& e) {
      fail(LS_INVALID_ARGUMENT, e.what());
    }
    Inputs inputs;
    inputs.cell = io::example_cell(w);
    inputs.contours = std::move(w.contours);
    make_planner(std::move(inputs), {}, ".", options, out);
    return LS_OK;
  });
}

ls_status ls_planner_create_from_files(const char* cell_path, const char* contours_path, const ls_options* options,
                                       ls_planner** out, ls_error** error) {
  return guarded("ls_planner_create_from_files", error, LS_BAD_INPUT, [&] {
    const std::filesystem::path cell_file = require_text(cell_path, "cell_path");
    const std::filesystem::path contours_file = require_text(contours_path, "contours_path");
    require(out, "out");
    io::Warnings warnings;
    Inputs inputs;
    inputs.contours = io::read_contours(contours_file, &warnings);
    inputs.cell = io::read_cell(cell_file, &warnings);
    const double resolution =
        options != nullptr ? options->plan.ladder.resolution : ls_options{}.plan.ladder.resolution;
    io::check_point_spacing(inputs.contours, resolution, contours_file.string(), "ls_options_set_resolution");
    inputs.contours_file = std::filesystem::absolute(contours_file);
    // Mesh paths in a cell are relative to the cell file's folder, not to the working directory.
    make_planner(std::move(inputs), std::move(warnings), std::filesystem::absolute(cell_file).parent_path(), options,
                 out);
    return LS_OK;
  });
}

ls_status ls_planner_create_from_json(const char* cell_json, const char* contours_json, const char* mesh_folder,
                                      const ls_options* options, ls_planner** out, ls_error** error) {
  return guarded("ls_planner_create_from_json", error, LS_BAD_INPUT, [&] {
    const std::string_view cell_text = require_text(cell_json, "cell_json");
    const std::string_view contours_text = require_text(contours_json, "contours_json");
    require(out, "out");
    io::Warnings warnings;
    Inputs inputs;
    inputs.contours = io::parse_contours(contours_text, "<contours>", &warnings);
    // A URDF robot's file, like the meshes, is relative to mesh_folder.
    inputs.cell = io::parse_cell(cell_text, "<cell>", &warnings, mesh_folder != nullptr ? mesh_folder : "");
    const double resolution =
        options != nullptr ? options->plan.ladder.resolution : ls_options{}.plan.ladder.resolution;
    io::check_point_spacing(inputs.contours, resolution, "<contours>", "ls_options_set_resolution");
    make_planner(std::move(inputs), std::move(warnings), mesh_folder != nullptr ? mesh_folder : ".", options, out);
    return LS_OK;
  });
}

void ls_planner_free(ls_planner* planner) { delete planner; }

ls_status ls_planner_contour_count(const ls_planner* planner, size_t* count, ls_error** error) {
  return guarded("ls_planner_contour_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(planner, "planner");
    require(count, "count") = p.inputs->contours.size();
    return LS_OK;
  });
}

ls_status ls_planner_contour_id(const ls_planner* planner, size_t index, const char** id, ls_error** error) {
  return guarded("ls_planner_contour_id", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(planner, "planner");
    require(id, "id");
    *id = p.inputs->contours[require_index(index, p.inputs->contours.size(), "contour")].id().c_str();
    return LS_OK;
  });
}

ls_status ls_planner_warning_count(const ls_planner* planner, size_t* count, ls_error** error) {
  return guarded("ls_planner_warning_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(planner, "planner");
    require(count, "count") = p.warnings.size();
    return LS_OK;
  });
}

ls_status ls_planner_warning(const ls_planner* planner, size_t index, const char** text, ls_error** error) {
  return guarded("ls_planner_warning", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(planner, "planner");
    require(text, "text");
    *text = p.warnings[require_index(index, p.warnings.size(), "warning")].c_str();
    return LS_OK;
  });
}

ls_status ls_planner_set_progress(ls_planner* planner, ls_progress_fn callback, void* user_data, ls_error** error) {
  return guarded("ls_planner_set_progress", error, LS_INVALID_ARGUMENT, [&] {
    auto& p = require(planner, "planner");
    bool idle = false;
    if (!p.running.compare_exchange_strong(idle, true))
      fail(LS_BUSY, "the planner is running a plan (set the callback before ls_planner_plan)");
    p.progress = callback;
    p.progress_user = user_data;
    p.running.store(false);
    return LS_OK;
  });
}

ls_status ls_planner_plan(ls_planner* planner, ls_plan** plan, ls_error** error) {
  if (plan != nullptr) *plan = nullptr;
  return guarded("ls_planner_plan", error, LS_BAD_INPUT, [&]() -> ls_status {
    auto& p = require(planner, "planner");
    require(plan, "plan");
    bool idle = false;
    if (!p.running.compare_exchange_strong(idle, true))
      fail(LS_BUSY, "the planner is running a plan already (one run per planner at a time)");
    struct Finish {  // on every path, exceptions included
      ls_planner& p;
      ~Finish() {
        const std::lock_guard lock(p.mutex);
        p.current.reset();
        p.running.store(false);
      }
    } finish{p};
    std::stop_source source;
    {
      const std::lock_guard lock(p.mutex);
      p.current = source;
    }
    sequencing::PlanControl control;
    control.stop = StopCondition(source.get_token()).with_timeout(p.deadline);
    if (p.progress != nullptr) {
      control.progress = [callback = p.progress, user = p.progress_user](const sequencing::PlanProgress& pr) {
        const std::string detail(pr.detail);
        callback(user, static_cast<ls_step>(pr.step), pr.done, pr.total, detail.c_str());
      };
    }
    sequencing::PlanResult r = p.planning->plan(control);
    const ls_status status = status_of(r.status);
    if (r.ok() || r.has_plan()) *plan = make_plan(p.inputs, std::move(r.plan)).release();
    if (status != LS_OK) {
      std::string message = std::string("ls_planner_plan: ") + sequencing::to_string(r.status);
      if (r.interrupted_in) message += std::string(" during the ") + sequencing::to_string(*r.interrupted_in) + " step";
      if (!r.message.empty()) message += ": " + r.message;
      if (status == LS_DEADLINE) message += " (deadline " + number(p.deadline) + " s)";
      set_error(error, status, message);
    }
    return status;
  });
}

ls_status ls_planner_cancel(ls_planner* planner, ls_error** error) {
  return guarded("ls_planner_cancel", error, LS_INVALID_ARGUMENT, [&] {
    auto& p = require(planner, "planner");
    const std::lock_guard lock(p.mutex);
    if (p.current) p.current->request_stop();
    return LS_OK;
  });
}

// ---- Plans ----------------------------------------------------------------------------------------------

void ls_plan_free(ls_plan* plan) { delete plan; }

ls_status ls_plan_complete(const ls_plan* plan, int* complete, ls_error** error) {
  return guarded("ls_plan_complete", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(complete, "complete") = p.plan.complete ? 1 : 0;
    return LS_OK;
  });
}

ls_status ls_plan_joint_count(const ls_plan* plan, size_t* count, ls_error** error) {
  return guarded("ls_plan_joint_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(count, "count") = p.joint_names.size();
    return LS_OK;
  });
}

ls_status ls_plan_joint_name(const ls_plan* plan, size_t index, const char** name, ls_error** error) {
  return guarded("ls_plan_joint_name", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(name, "name");
    *name = p.joint_names[require_index(index, p.joint_names.size(), "joint")].c_str();
    return LS_OK;
  });
}

ls_status ls_plan_task_count(const ls_plan* plan, size_t* count, ls_error** error) {
  return guarded("ls_plan_task_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(count, "count") = p.plan.sequence.size();
    return LS_OK;
  });
}

ls_status ls_plan_task(const ls_plan* plan, size_t index, ls_task_info* info, ls_error** error) {
  return guarded("ls_plan_task", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(info, "info");
    const auto& t = p.plan.sequence[require_index(index, p.plan.sequence.size(), "task")];
    info->contour_id = t.contour.c_str();
    info->contour_index = p.task_contour[index];
    info->reverse = t.direction == geometry::Direction::kReverse ? 1 : 0;
    info->entry_sigma = t.entry_sigma;
    info->sample_count = t.trajectory.size();
    info->duration = t.trajectory.empty() ? 0.0 : t.trajectory.back().t;
    return LS_OK;
  });
}

ls_status ls_plan_task_trajectory(const ls_plan* plan, size_t index, const double** times, const double** joints,
                                  size_t* rows, ls_error** error) {
  return guarded("ls_plan_task_trajectory", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(times, "times");
    require(joints, "joints");
    require(rows, "rows");
    const auto& s = p.tasks[require_index(index, p.tasks.size(), "task")];
    *times = s.times.data();
    *joints = s.joints.data();
    *rows = s.times.size();
    return LS_OK;
  });
}

ls_status ls_plan_move_count(const ls_plan* plan, size_t* count, ls_error** error) {
  return guarded("ls_plan_move_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(count, "count") = p.plan.intertask.size();
    return LS_OK;
  });
}

ls_status ls_plan_move(const ls_plan* plan, size_t index, ls_move_info* info, ls_error** error) {
  return guarded("ls_plan_move", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(info, "info");
    const auto& m = p.plan.intertask[require_index(index, p.plan.intertask.size(), "move")];
    // The plan file holds sequence.size() − 1 moves, move i joining tasks i and i + 1 (the reader and the
    // checker hold it to that).
    const auto& before = p.plan.sequence.at(index);
    const auto& after = p.plan.sequence.at(index + 1);
    info->from_task = index;
    info->to_task = index + 1;
    info->from_contour = m.from.c_str();
    info->to_contour = m.to.c_str();
    info->time = m.time;
    info->start = before.exit.data();
    info->end = after.entry.data();
    info->sample_count = m.trajectory.size();
    return LS_OK;
  });
}

ls_status ls_plan_move_path(const ls_plan* plan, size_t index, const double** times, const double** joints,
                            size_t* rows, ls_error** error) {
  return guarded("ls_plan_move_path", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(times, "times");
    require(joints, "joints");
    require(rows, "rows");
    const auto& s = p.moves[require_index(index, p.moves.size(), "move")];
    *times = s.times.data();
    *joints = s.joints.data();
    *rows = s.times.size();
    return LS_OK;
  });
}

ls_status ls_plan_skipped_count(const ls_plan* plan, size_t* count, ls_error** error) {
  return guarded("ls_plan_skipped_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(count, "count") = p.plan.skipped.size();
    return LS_OK;
  });
}

ls_status ls_plan_skipped(const ls_plan* plan, size_t index, const char** contour_id, size_t* contour_index,
                          const char** reason, ls_error** error) {
  return guarded("ls_plan_skipped", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(contour_id, "contour_id");
    require(contour_index, "contour_index");
    require(reason, "reason");
    const auto& s = p.plan.skipped[require_index(index, p.plan.skipped.size(), "skipped contour")];
    *contour_id = s.contour.c_str();
    *contour_index = p.skipped_contour[index];
    *reason = s.reason.c_str();
    return LS_OK;
  });
}

ls_status ls_plan_metrics(const ls_plan* plan, ls_metrics* metrics, ls_error** error) {
  return guarded("ls_plan_metrics", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    auto& out = require(metrics, "metrics");
    const auto& m = p.plan.metrics;
    out.process_time = m.process_time;
    out.intertask_time = m.intertask_time;
    out.reconfiguration_time = m.reconfiguration_time;
    out.intertask_share = m.intertask_share;
    out.flange_travel = m.flange_travel;
    out.intertask_flange_travel = m.intertask_flange_travel;
    out.cycle_time = m.cycle_time;
    out.objective = m.objective;
    out.objective_metric = m.objective_metric.c_str();
    return LS_OK;
  });
}

ls_status ls_plan_metric_count(const ls_plan* plan, size_t* count, ls_error** error) {
  return guarded("ls_plan_metric_count", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(count, "count") = p.metrics.size();
    return LS_OK;
  });
}

ls_status ls_plan_metric(const ls_plan* plan, size_t index, const char** name, double* value, ls_error** error) {
  return guarded("ls_plan_metric", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    require(name, "name");
    require(value, "value");
    const auto& [n, v] = p.metrics[require_index(index, p.metrics.size(), "metric")];
    *name = n.c_str();
    *value = v;
    return LS_OK;
  });
}

ls_status ls_plan_metric_by_name(const ls_plan* plan, const char* name, double* value, ls_error** error) {
  return guarded("ls_plan_metric_by_name", error, LS_INVALID_ARGUMENT, [&] {
    const auto& p = require(plan, "plan");
    const std::string_view wanted = require_text(name, "name");
    require(value, "value");
    for (const auto& [n, v] : p.metrics) {
      if (n == wanted) {
        *value = v;
        return LS_OK;
      }
    }
    std::string known;
    for (const auto& m : p.metrics) known += (known.empty() ? "" : ", ") + m.first;
    fail(LS_INVALID_ARGUMENT, "the plan has no metric \"" + std::string(wanted) + "\" (it has: " + known + ")");
  });
}

ls_status ls_plan_write(const ls_plan* plan, const char* path, ls_unit unit, ls_error** error) {
  return guarded("ls_plan_write", error, LS_IO_ERROR, [&] {
    const auto& p = require(plan, "plan");
    const std::filesystem::path file = require_text(path, "path");
    const io::WriteOptions wo = write_options(unit);
    if (p.inputs->contours_file.empty()) {
      io::write_plan(file, p.plan, wo);
    } else {
      // As `laserseq plan --out` records it: the contour file relative to the plan's folder, with its digest.
      io::PlanDescription described = p.plan;
      const auto folder = std::filesystem::absolute(file).parent_path();
      described.contours_path = p.inputs->contours_file.lexically_relative(folder).generic_string();
      described.contours_digest = io::file_digest(p.inputs->contours_file);
      io::write_plan(file, described, wo);
    }
    return LS_OK;
  });
}

ls_status ls_plan_to_json(const ls_plan* plan, ls_unit unit, char** text, ls_error** error) {
  return guarded("ls_plan_to_json", error, LS_INTERNAL_ERROR, [&] {
    const auto& p = require(plan, "plan");
    require(text, "text");
    *text = copy_string(io::format_plan(p.plan, write_options(unit)));
    return LS_OK;
  });
}

ls_status ls_plan_check(const ls_plan* plan, int* passed, size_t* violations, char** summary, ls_error** error) {
  if (summary != nullptr) *summary = nullptr;
  return guarded("ls_plan_check", error, LS_BAD_INPUT, [&] {
    const auto& p = require(plan, "plan");
    require(passed, "passed");
    const auto report = sequencing::check_plan(p.plan, p.inputs->contours, p.inputs->cell,
                                               sequencing::check_options_for(p.inputs->interpolation_tolerance));
    char* text = summary != nullptr ? copy_string(report.summary()) : nullptr;
    *passed = report.ok() ? 1 : 0;
    if (violations != nullptr) *violations = report.violations.size() + report.omitted;
    if (summary != nullptr) *summary = text;
    return LS_OK;
  });
}

}  // extern "C"
