#ifndef LASERSEQ_C_API_H
#define LASERSEQ_C_API_H
/**
 * @file
 * The C API of laserseq (liblaserseq_c.so, CMake target laserseq::c_api): plan a cell's contours from
 * files, from the texts of the files or for a built-in workpiece, read the plan as plain arrays, write its
 * plan file and run the plan checker. C99 or later, and C++; usable from any language with a C FFI (C#
 * P/Invoke: bindings/csharp/Laserseq.cs). docs/design.md, "The C API", explains the design.
 *
 * Conventions
 * - Handles are opaque (ls_options, ls_planner, ls_plan, ls_error): created by the library, freed by the
 *   caller with their own free function, exactly once; every free function accepts NULL.
 * - Every function that can fail returns an ls_status; LS_OK (0) means it did what it says. Results come
 *   back through out-parameters, which are written only when the call succeeds (except ls_planner_plan,
 *   see there). A NULL handle or out-pointer, a NaN, a negative count, an out-of-range index or an
 *   unknown name is LS_INVALID_ARGUMENT, never a crash. Functions that cannot fail (the free functions,
 *   ls_error_status, ls_error_message, ls_status_name, ls_version_string) return their value.
 * - Errors: every fallible function takes `ls_error** error` as its last parameter. Pass NULL to ignore
 *   messages; otherwise the function sets *error to NULL when it returns LS_OK, and to a new ls_error
 *   (status + a message naming what failed and where) when it does not; free it with ls_error_free. The
 *   previous value of *error is overwritten, not freed. No global or thread-local error state exists.
 * - No C++ exception ever leaves the library: each one is caught at the boundary and returned as a status
 *   (std::bad_alloc as LS_OUT_OF_MEMORY).
 * - Strings are UTF-8 and NUL-terminated. Pointers a handle returns (ids, names, arrays) are owned by that
 *   handle and valid until it is freed; strings returned as `char**` are the caller's (ls_string_free).
 * - Units are SI: m, rad, s (plan files are written in mm or m, see ls_unit).
 *
 * Thread safety (also stated per function)
 * - ls_error and ls_plan are immutable: any number of threads may read one at once.
 * - ls_options: not synchronised; do not set options on one handle from two threads, or while a
 *   ls_planner_create_* call reads it.
 * - ls_planner: its queries may run concurrently; one ls_planner_plan runs at a time per planner (another
 *   returns LS_BUSY); ls_planner_cancel may be called from any thread at any time. Different planners are
 *   independent. Never free a handle while another call uses it.
 *
 * Example:
 * @code
 * ls_options* options = NULL;
 * ls_planner* planner = NULL;
 * ls_plan* plan = NULL;
 * ls_error* error = NULL;
 * if (ls_options_create(&options, &error) != LS_OK ||
 *     ls_options_set_seed(options, 1, &error) != LS_OK ||
 *     ls_planner_create_from_files("cell.json", "contours.json", options, &planner, &error) != LS_OK ||
 *     ls_planner_plan(planner, &plan, &error) != LS_OK) {
 *   fprintf(stderr, "laserseq: %s\n", ls_error_message(error));
 * } else {
 *   ls_metrics m;
 *   ls_plan_metrics(plan, &m, NULL);
 *   printf("cycle time %.3f s\n", m.cycle_time);
 *   ls_plan_write(plan, "plan.json", LS_UNIT_MILLIMETRE, NULL);
 * }
 * ls_plan_free(plan);
 * ls_planner_free(planner);
 * ls_options_free(options);
 * ls_error_free(error);
 * @endcode
 */

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#if defined(LASERSEQ_C_API_BUILD)
#define LS_API __declspec(dllexport)
#else
#define LS_API __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define LS_API __attribute__((visibility("default")))
#else
#define LS_API
#endif

/* In C++ the enums get int as their fixed underlying type, so that any int a C caller passes (an unknown
 * status, metric or unit) is a valid value there and can be refused, not undefined behaviour; in C they are
 * int-sized too (GCC: unsigned int), passed the same way. */
#ifdef __cplusplus
#define LS_ENUM_BASE : int
#else
#define LS_ENUM_BASE
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** The version this header belongs to; ls_version gives the library's (they must agree). */
#define LASERSEQ_C_API_VERSION_MAJOR 0
#define LASERSEQ_C_API_VERSION_MINOR 1
#define LASERSEQ_C_API_VERSION_PATCH 0

/** What a call did. */
typedef enum ls_status LS_ENUM_BASE {
  LS_OK = 0,               /**< success */
  LS_INVALID_ARGUMENT = 1, /**< a NULL handle or pointer, NaN, out-of-range value or index, unknown name */
  LS_BAD_INPUT = 2,        /**< a cell or contour file or text that cannot be read or is invalid, or a
                                cell that cannot be built (e.g. a missing mesh) */
  LS_IO_ERROR = 3,         /**< a file that cannot be written */
  LS_BUSY = 4,             /**< the planner is running a plan */
  LS_UNREACHABLE = 5,      /**< a contour cannot be processed (see ls_options_set_skip_unreachable) */
  LS_INFEASIBLE = 6,       /**< no plan passed the verification */
  LS_CANCELLED = 7,        /**< ls_planner_cancel stopped the run */
  LS_DEADLINE = 8,         /**< the deadline passed */
  LS_OUT_OF_MEMORY = 9,    /**< an allocation failed */
  LS_INTERNAL_ERROR = 10   /**< a failure inside the library (the message says what) */
} ls_status;

/** The steps of the pipeline, in order (progress reports). */
typedef enum ls_step LS_ENUM_BASE {
  LS_STEP_ENTRY_POINTS = 0,   /**< one entry point per closed contour */
  LS_STEP_CONFIGURATIONS = 1, /**< configurations at every entry and exit point */
  LS_STEP_CONNECTIVITY = 2,   /**< entry x exit reachability per contour */
  LS_STEP_SOLVE = 3,          /**< the configuration E-GTSP (done = generations) */
  LS_STEP_DECODE = 4          /**< the tour into a plan, verified */
} ls_step;

/** What the E-GTSP minimises (the tool's --metric). */
typedef enum ls_metric LS_ENUM_BASE {
  LS_METRIC_AUTO = 0,           /**< synchronised move time with the cell's accelerations, else per-joint time */
  LS_METRIC_PER_JOINT_TIME = 1, /**< per-joint (speed-only) time */
  LS_METRIC_SYNCHRONISED = 2    /**< the synchronised trapezoidal move time */
} ls_metric;

/** Step 4's search (--sequencer). */
typedef enum ls_sequencer LS_ENUM_BASE {
  LS_SEQUENCER_CONTOURS = 0, /**< the contour search: moves on the contours' order (the default) */
  LS_SEQUENCER_MEMETIC = 1   /**< the memetic E-GTSP solver on the configuration nodes */
} ls_sequencer;

/** Length unit of a written plan file (configurations: revolute joints in degrees, prismatic in this). */
typedef enum ls_unit LS_ENUM_BASE {
  LS_UNIT_MILLIMETRE = 0, /**< mm (the tool's default) */
  LS_UNIT_METRE = 1       /**< m */
} ls_unit;

typedef struct ls_error ls_error;     /**< a failure: status and message */
typedef struct ls_options ls_options; /**< planning options */
typedef struct ls_planner ls_planner; /**< a cell and its contours, ready to plan */
typedef struct ls_plan ls_plan;       /**< a plan: sequence, trajectories, metrics */

/**
 * Progress callback: the running step, `done` of `total` units of it (points, contours; generations in
 * LS_STEP_SOLVE, where `total` is 0) and a short detail (valid during the call only). Called on the thread
 * that runs ls_planner_plan, never concurrently; keep it cheap. It may call ls_planner_cancel, but no other
 * function on the same planner. It must not unwind (no C++ exception, no longjmp) through the library.
 */
typedef void (*ls_progress_fn)(void* user_data, ls_step step, size_t done, size_t total, const char* detail);

/* ---- Versions, statuses, errors, strings -------------------------------------------------------------- */

/** The library's version, "0.1.0". Thread-safe. */
LS_API const char* ls_version_string(void);
/** The library's version numbers. Thread-safe. */
LS_API ls_status ls_version(int* major, int* minor, int* patch, ls_error** error);
/** A short name of a status ("ok", "invalid argument", ...; "unknown status" for another value). Thread-safe. */
LS_API const char* ls_status_name(ls_status status);

/** The status an error carries; LS_OK for NULL. Thread-safe. */
LS_API ls_status ls_error_status(const ls_error* error);
/** The message of an error (owned by it); "" for NULL. Thread-safe. */
LS_API const char* ls_error_message(const ls_error* error);
/** Frees an error; NULL is ignored. Once, and not while another thread reads it. */
LS_API void ls_error_free(ls_error* error);
/** Frees a string the library returned as `char**`; NULL is ignored. Once. */
LS_API void ls_string_free(char* text);

/* ---- Options ------------------------------------------------------------------------------------------ */

/**
 * New options with the defaults of `laserseq plan` (sequencing::PlanOptions: seed 1, 100 samples per
 * point, ...). Each setter checks its value (the tool's ranges) and leaves the options unchanged when it is
 * invalid; ls_planner_create_* checks them together. ls_options_create is thread-safe; the setters are not
 * synchronised: one thread at a time sets options on a handle, and not while a ls_planner_create_* reads it.
 */
LS_API ls_status ls_options_create(ls_options** out, ls_error** error);
/** Frees options; NULL is ignored. Planners made from them keep their own copy. Not while another call uses them. */
LS_API void ls_options_free(ls_options* options);
/** Seed of every randomised step (--seed). */
LS_API ls_status ls_options_set_seed(ls_options* options, uint64_t seed, ls_error** error);
/** Worker threads of the sampling and connectivity steps, 0 … 1024; 0 = all cores (--threads). */
LS_API ls_status ls_options_set_threads(ls_options* options, int64_t threads, ls_error** error);
/**
 * Independent runs of the whole pipeline, 1 … 64, each with its own seed derived from the seed; the best plan is
 * kept (--runs; default 1).
 */
LS_API ls_status ls_options_set_runs(ls_options* options, int64_t runs, ls_error** error);
/**
 * With runs above 1: pools the runs (`pool` non-zero) — their plans' configurations added to the best run's
 * instance, searched again, the pooled plan kept where it is better (--pool; default 0). A planner created with
 * a pool and one run is refused (LS_INVALID_ARGUMENT).
 */
LS_API ls_status ls_options_set_pool_runs(ls_options* options, int pool, ls_error** error);
/** Configurations per entry and exit point, 1 … 10000 (--samples). */
LS_API ls_status ls_options_set_samples_per_point(ls_options* options, int64_t samples, ls_error** error);
/** Draws per point before it is called unreachable, 1 … 10^7, at least the samples (--max-draws). */
LS_API ls_status ls_options_set_max_draws(ls_options* options, int64_t draws, ls_error** error);
/** Candidate entry points per closed contour, 1 … 10000 (--entry-candidates). */
LS_API ls_status ls_options_set_entry_candidates(ls_options* options, int64_t candidates, ls_error** error);
/**
 * Wall-clock bound of a whole ls_planner_plan call, s from its start, > 0; INFINITY for none (the default;
 * --deadline). The best checked plan found by then is returned with LS_DEADLINE.
 */
LS_API ls_status ls_options_set_deadline(ls_options* options, double seconds, ls_error** error);
/** Wall-clock safety net per E-GTSP solve, s, > 0; INFINITY for none (--time-limit). */
LS_API ls_status ls_options_set_time_limit(ls_options* options, double seconds, ls_error** error);
/** Step 4's search: the contour search (the default) or the memetic solver (--sequencer). */
LS_API ls_status ls_options_set_sequencer(ls_options* options, ls_sequencer sequencer, ls_error** error);
/** Contour search: kicks without improvement before a chain stops, >= 0; 0 never (--search-stall). */
LS_API ls_status ls_options_set_search_stall(ls_options* options, int64_t kicks, ls_error** error);
/** Contour search: kicks per chain at most, >= 0; 0 none (--kicks). */
LS_API ls_status ls_options_set_kicks(ls_options* options, int64_t kicks, ls_error** error);
/** Contour search: independent chains, 1 … 64; the best wins, whatever the thread count (--chains). */
LS_API ls_status ls_options_set_chains(ls_options* options, int64_t chains, ls_error** error);
/**
 * Step 4b: rounds of choosing closed contours' entry points again after the first search, 0 … 64 (0: step 1's
 * points; --entry-rounds; default 0), and the other points tried per contour and round, 0 … 64
 * (--entry-alternatives; default 3).
 */
LS_API ls_status ls_options_set_entry_choice(ls_options* options, int64_t rounds, int64_t alternatives,
                                             ls_error** error);
/**
 * Step 4b: non-zero, every contour's entry points side by side in one E-GTSP that the search chooses from
 * (--entry-mode joint); 0, per contour the cheapest between its neighbours in the tour (--entry-mode greedy).
 */
LS_API ls_status ls_options_set_entry_joint(ls_options* options, int joint, ls_error** error);
/**
 * Step 4b, the joint choice with 2 or more alternatives: non-zero, a contour's alternatives connected together
 * (cut at its points into pieces, each built once; --entry-ladders shared); 0 (the default), a ladder from
 * each alternative (--entry-ladders own).
 */
LS_API ls_status ls_options_set_entry_shared(ls_options* options, int shared, ls_error** error);
/**
 * Step 4c: rounds of refining the tour's configurations within their redundancy, connecting them and searching
 * again, 0 … 64; 0 none (--refine; default 2).
 */
LS_API ls_status ls_options_set_refine(ls_options* options, int64_t rounds, ls_error** error);
/** Memetic solver: generations without improvement before it stops, >= 0; 0 never (--stall). */
LS_API ls_status ls_options_set_stall(ls_options* options, int64_t generations, ls_error** error);
/** Memetic solver: generation limit per solve, >= 0; 0 none (--iterations). */
LS_API ls_status ls_options_set_iterations(ls_options* options, int64_t generations, ls_error** error);
/** Memetic solver: tours in its population: 0 (automatic) or 2 … 10000 (--population). */
LS_API ls_status ls_options_set_population(ls_options* options, int64_t tours, ls_error** error);
/** Rounds of solve, verify, remove what failed, 1 … 1000 (--verify-rounds). */
LS_API ls_status ls_options_set_verify_rounds(ls_options* options, int64_t rounds, ls_error** error);
/** Trajectory and motion-check step along a contour, m, 1e-5 … 0.1 (--resolution). */
LS_API ls_status ls_options_set_resolution(ls_options* options, double metres, ls_error** error);
/** Largest spot-to-contour distance between samples, m, finite and >= 0 (--interpolation-tolerance). */
LS_API ls_status ls_options_set_interpolation_tolerance(ls_options* options, double metres, ls_error** error);
/** Non-zero: leave out contours that cannot be processed, listed as skipped (--skip-unreachable). */
LS_API ls_status ls_options_set_skip_unreachable(ls_options* options, int skip, ls_error** error);
/** What the E-GTSP minimises (--metric). */
LS_API ls_status ls_options_set_metric(ls_options* options, ls_metric metric, ls_error** error);

/* ---- Planners ----------------------------------------------------------------------------------------- */

/**
 * A planner for a built-in workpiece with its example cell, as `laserseq plan` plans it without --contours
 * and --cell: "plateaus38" (the reference workpiece), or "sheet", "walls", "pipe" (`laserseq
 * make-workpiece`). `options` may be NULL (the defaults). Builds the cell and its collision world (the
 * slow part). Thread-safe (reads `options`).
 */
LS_API ls_status ls_planner_create_builtin(const char* workpiece, const ls_options* options, ls_planner** out,
                                           ls_error** error);
/**
 * A planner for a cell file and a contour file (paths; mesh and URDF paths in the cell are relative to its
 * folder).
 * LS_BAD_INPUT names the file and the JSON path of what is wrong. Thread-safe.
 */
LS_API ls_status ls_planner_create_from_files(const char* cell_path, const char* contours_path,
                                              const ls_options* options, ls_planner** out, ls_error** error);
/**
 * A planner for the texts of a cell file and a contour file; `mesh_folder` is what the cell's relative
 * paths (meshes, a URDF robot's file) are relative to (NULL: the working directory). Messages name the texts "<cell>" and "<contours>".
 * Thread-safe.
 */
LS_API ls_status ls_planner_create_from_json(const char* cell_json, const char* contours_json, const char* mesh_folder,
                                             const ls_options* options, ls_planner** out, ls_error** error);
/** Frees a planner; NULL is ignored. Not while a call on it runs (cancel the run and let it return first). */
LS_API void ls_planner_free(ls_planner* planner);
/** The number of contours. Thread-safe. */
LS_API ls_status ls_planner_contour_count(const ls_planner* planner, size_t* count, ls_error** error);
/** The id of contour `index` (input order; owned by the planner). Thread-safe. */
LS_API ls_status ls_planner_contour_id(const ls_planner* planner, size_t index, const char** id, ls_error** error);
/** The warnings of reading the inputs (unknown fields, mesh fixes). Thread-safe. */
LS_API ls_status ls_planner_warning_count(const ls_planner* planner, size_t* count, ls_error** error);
/** Warning `index` (owned by the planner). Thread-safe. */
LS_API ls_status ls_planner_warning(const ls_planner* planner, size_t index, const char** text, ls_error** error);
/**
 * Sets the progress callback of the next runs (`callback` NULL: none); `user_data` is passed to it.
 * LS_BUSY while a plan runs. It holds the planner as a run does while it sets the callback, so an
 * ls_planner_plan on another thread at that moment returns LS_BUSY: set the callback before planning.
 */
LS_API ls_status ls_planner_set_progress(ls_planner* planner, ls_progress_fn callback, void* user_data,
                                         ls_error** error);
/**
 * Runs the whole pipeline (entry points, configurations, connectivity, E-GTSP, decode, verification) on
 * the calling thread, with the planner's worker threads. Deterministic: the same inputs, options and seed
 * give the same plan (unless a deadline or time limit bites).
 *
 * Returns LS_OK with a checked plan of every contour (less those skipped as unreachable on request) in
 * *plan. LS_CANCELLED or LS_DEADLINE: *plan is the best checked plan found by then (ls_plan_complete says
 * whether it leaves contours out), or NULL when there was none. LS_UNREACHABLE, LS_INFEASIBLE, LS_BUSY and
 * errors: *plan is NULL. *error says why whenever the status is not LS_OK.
 *
 * Thread safety: one run per planner at a time (another call returns LS_BUSY at once); runs of different
 * planners may overlap.
 */
LS_API ls_status ls_planner_plan(ls_planner* planner, ls_plan** plan, ls_error** error);
/**
 * Asks the run in progress to stop; it returns within tens of milliseconds with LS_CANCELLED (and the best
 * checked plan so far, if any). Does nothing when no run is in progress: a run that starts afterwards is
 * not cancelled. Thread-safe: meant to be called from another thread (or the progress callback).
 */
LS_API ls_status ls_planner_cancel(ls_planner* planner, ls_error** error);

/* ---- Plans -------------------------------------------------------------------------------------------- */

/** One task: a contour processed. */
typedef struct ls_task_info {
  const char* contour_id; /**< contour id (owned by the plan) */
  size_t contour_index;   /**< index of the contour in the planner's input order */
  int reverse;            /**< 0: processed in its point order; 1: reversed (open contours) */
  double entry_sigma;     /**< where processing starts along the contour, [0, 1] */
  size_t sample_count;    /**< trajectory samples (rows of ls_plan_task_trajectory) */
  double duration;        /**< s, the last sample's time */
} ls_task_info;

/** One intertask move: from task `from_task`'s exit to task `from_task + 1`'s entry. */
typedef struct ls_move_info {
  size_t from_task;         /**< index of the task before */
  size_t to_task;           /**< index of the task after (from_task + 1) */
  const char* from_contour; /**< its contour id (owned by the plan) */
  const char* to_contour;   /**< its contour id (owned by the plan) */
  double time;              /**< duration, s */
  const double* start;      /**< the configuration it starts from (joint count values: the exit of from_task) */
  const double* end;        /**< the configuration it ends at (the entry of to_task) */
  size_t sample_count;      /**< samples of its joint-linear path (rows of ls_plan_move_path; may be 0) */
} ls_move_info;

/**
 * The plan's metrics (the reference paper's Table 2 and the objective), SI units; NaN where not computed.
 * ls_plan_metric gives the same under the names of the plan file.
 */
typedef struct ls_metrics {
  double process_time;            /**< s, laser on */
  double intertask_time;          /**< s, idle moves between tasks */
  double reconfiguration_time;    /**< s, all reconfiguration time */
  double intertask_share;         /**< intertask_time / reconfiguration_time */
  double flange_travel;           /**< m, Cartesian flange travel in all */
  double intertask_flange_travel; /**< m, of it between tasks */
  double cycle_time;              /**< s, process + intertask */
  double objective;               /**< the tour's cost under the metric it minimised */
  const char* objective_metric;   /**< that metric's name (owned by the plan) */
} ls_metrics;

/** Frees a plan; NULL is ignored. A plan does not depend on its planner (either may be freed first). Not
 * while another call uses it. */
LS_API void ls_plan_free(ls_plan* plan);
/**
 * 1 when the plan covers every contour it could (0 after a cancellation or deadline that left some out).
 * Thread-safe.
 */
LS_API ls_status ls_plan_complete(const ls_plan* plan, int* complete, ls_error** error);
/** The number of joints of every configuration (9 for the reference cell: a1…a6, phi1, phi2, delta). Thread-safe. */
LS_API ls_status ls_plan_joint_count(const ls_plan* plan, size_t* count, ls_error** error);
/** The name of joint `index` (owned by the plan). Thread-safe. */
LS_API ls_status ls_plan_joint_name(const ls_plan* plan, size_t index, const char** name, ls_error** error);
/** The number of tasks, in processing order. Thread-safe. */
LS_API ls_status ls_plan_task_count(const ls_plan* plan, size_t* count, ls_error** error);
/** Task `index`. Thread-safe. */
LS_API ls_status ls_plan_task(const ls_plan* plan, size_t index, ls_task_info* info, ls_error** error);
/**
 * The trajectory of task `index`: `rows` samples, their times (s from the task's start) and their
 * configurations as a row-major rows × joint-count array (rad, m). Arrays owned by the plan. Thread-safe.
 */
LS_API ls_status ls_plan_task_trajectory(const ls_plan* plan, size_t index, const double** times, const double** joints,
                                         size_t* rows, ls_error** error);
/** The number of intertask moves (task count − 1, or 0). Thread-safe. */
LS_API ls_status ls_plan_move_count(const ls_plan* plan, size_t* count, ls_error** error);
/** Move `index`. Thread-safe. */
LS_API ls_status ls_plan_move(const ls_plan* plan, size_t index, ls_move_info* info, ls_error** error);
/** The joint-linear path of move `index`, as ls_plan_task_trajectory (rows may be 0). Thread-safe. */
LS_API ls_status ls_plan_move_path(const ls_plan* plan, size_t index, const double** times, const double** joints,
                                   size_t* rows, ls_error** error);
/** The number of contours the plan leaves out. Thread-safe. */
LS_API ls_status ls_plan_skipped_count(const ls_plan* plan, size_t* count, ls_error** error);
/** Skipped contour `index`: its id, its input index and why (owned by the plan). Thread-safe. */
LS_API ls_status ls_plan_skipped(const ls_plan* plan, size_t index, const char** contour_id, size_t* contour_index,
                                 const char** reason, ls_error** error);
/** The metrics as a struct. Thread-safe. */
LS_API ls_status ls_plan_metrics(const ls_plan* plan, ls_metrics* metrics, ls_error** error);
/**
 * The number of named metrics: those the plan file's "metrics" holds ("process_time", "intertask_time",
 * "reconfiguration_time", "intertask_share", "flange_travel", "intertask_flange_travel", "cycle_time",
 * "objective", then its "extra" figures by name), computed ones only. Thread-safe.
 */
LS_API ls_status ls_plan_metric_count(const ls_plan* plan, size_t* count, ls_error** error);
/** Named metric `index`: name (owned by the plan) and value (SI). Thread-safe. */
LS_API ls_status ls_plan_metric(const ls_plan* plan, size_t index, const char** name, double* value, ls_error** error);
/** The metric called `name`; LS_INVALID_ARGUMENT when the plan has none of that name. Thread-safe. */
LS_API ls_status ls_plan_metric_by_name(const ls_plan* plan, const char* name, double* value, ls_error** error);
/**
 * Writes the plan file (io::write_plan, as `laserseq plan --out`): the cell embedded, and for a planner
 * made from files the contour file relative to the plan's folder with its digest, so that `laserseq check
 * PLAN` finds it. LS_IO_ERROR when it cannot be written. Thread-safe.
 */
LS_API ls_status ls_plan_write(const ls_plan* plan, const char* path, ls_unit unit, ls_error** error);
/** The text of the plan file (as ls_plan_write, no contour file reference); free with ls_string_free. Thread-safe. */
LS_API ls_status ls_plan_to_json(const ls_plan* plan, ls_unit unit, char** text, ls_error** error);
/**
 * Re-verifies the plan with the independent plan checker (sequencing::check_plan, as `laserseq plan` does
 * after planning) against the planner's contours and cell: *passed 1 when it passes, 0 when not (the call
 * still returns LS_OK), *violations the number of violations; `violations` and `summary` may be NULL, else
 * *summary is the checker's multi-line verdict (free with ls_string_free). Runs on the calling thread.
 * Thread-safe.
 */
LS_API ls_status ls_plan_check(const ls_plan* plan, int* passed, size_t* violations, char** summary, ls_error** error);

#ifdef __cplusplus
}
#endif

#endif /* LASERSEQ_C_API_H */
