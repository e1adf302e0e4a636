/* The C API (include/laserseq/c_api.h) from C11: every function with NULL handles and bad arguments, a
 * plan of the sheet workpiece from files and from JSON texts (the same plan), a small workpiece with an
 * unreachable contour (refused, then skipped), the progress callback, a cancellation from another thread
 * and a deadline. Run with a test name as its argument (ctest registers one test per name), or none for
 * all of them. Exits 1 when a check fails, naming it. */
#define _POSIX_C_SOURCE 200809L

#include <laserseq/c_api.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef LASERSEQ_SOURCE_DIR
#error "LASERSEQ_SOURCE_DIR must name the source tree (examples/sheet)"
#endif
#ifndef LASERSEQ_TEST_OUTPUT_DIR
#error "LASERSEQ_TEST_OUTPUT_DIR must name a folder the test may write to"
#endif

/* Under the sanitizers every step is 25-45x slower: the plans are smaller there, the same code paths. */
#ifdef LASERSEQ_SANITIZED
#define SHEET_SAMPLES 6
#define SLOW_FACTOR 40.0
#define DEADLINE 3.0
#else
#define SHEET_SAMPLES 16
#define SLOW_FACTOR 1.0
#define DEADLINE 0.5
#endif

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

/* Checks that a call returned `expected`; on another status prints the error's message. Frees the error.
 * With `fragment`, the message must contain it (the error names what is wrong). */
static int expect_status(const char* where, int line, ls_status got, ls_status expected, ls_error* error,
                         const char* fragment) {
  int ok = 1;
  if (got != expected) {
    fprintf(stderr, "%s:%d: %s: status %s (%d), expected %s (%d): %s\n", __FILE__, line, where, ls_status_name(got),
            (int)got, ls_status_name(expected), (int)expected, ls_error_message(error));
    ok = 0;
  } else if (expected == LS_OK && error != NULL) {
    fprintf(stderr, "%s:%d: %s: LS_OK left an error object\n", __FILE__, line, where);
    ok = 0;
  } else if (expected != LS_OK) {
    if (error == NULL || ls_error_status(error) != expected || ls_error_message(error)[0] == '\0') {
      fprintf(stderr, "%s:%d: %s: no error object with status and message\n", __FILE__, line, where);
      ok = 0;
    } else if (fragment != NULL && strstr(ls_error_message(error), fragment) == NULL) {
      fprintf(stderr, "%s:%d: %s: the message \"%s\" does not name \"%s\"\n", __FILE__, line, where,
              ls_error_message(error), fragment);
      ok = 0;
    }
  }
  ls_error_free(error);
  if (!ok) ++failures;
  return ok;
}

/* EXPECT(call, status, fragment): `call` takes `&error` as its last argument. */
#define EXPECT(call, status, fragment)                                 \
  do {                                                                 \
    ls_error* error = NULL;                                            \
    const ls_status got_ = (call);                                     \
    expect_status(#call, __LINE__, got_, (status), error, (fragment)); \
  } while (0)
#define EXPECT_OK(call) EXPECT(call, LS_OK, NULL)
#define EXPECT_INVALID(call) EXPECT(call, LS_INVALID_ARGUMENT, NULL)

static double now_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static char* read_text(const char* path) {
  FILE* f = fopen(path, "rb");
  if (f == NULL) return NULL;
  fseek(f, 0, SEEK_END);
  const long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* text = malloc((size_t)size + 1);
  if (text != NULL && fread(text, 1, (size_t)size, f) != (size_t)size) {
    free(text);
    text = NULL;
  }
  if (text != NULL) text[size] = '\0';
  fclose(f);
  return text;
}

#define SHEET_CELL LASERSEQ_SOURCE_DIR "/examples/sheet/cell.json"
#define SHEET_CONTOURS LASERSEQ_SOURCE_DIR "/examples/sheet/contours.json"

static ls_options* small_options(int64_t samples) {
  ls_options* o = NULL;
  EXPECT_OK(ls_options_create(&o, &error));
  EXPECT_OK(ls_options_set_seed(o, 7, &error));
  EXPECT_OK(ls_options_set_samples_per_point(o, samples, &error));
  EXPECT_OK(ls_options_set_threads(o, 2, &error));
  return o;
}

/* ---- Versions, statuses, errors ------------------------------------------------------------------------ */

static void test_version(void) {
  int major = -1, minor = -1, patch = -1;
  EXPECT_OK(ls_version(&major, &minor, &patch, &error));
  CHECK(major == LASERSEQ_C_API_VERSION_MAJOR && minor == LASERSEQ_C_API_VERSION_MINOR &&
        patch == LASERSEQ_C_API_VERSION_PATCH);
  char text[64];
  snprintf(text, sizeof text, "%d.%d.%d", major, minor, patch);
  CHECK(strcmp(ls_version_string(), text) == 0);
  EXPECT(ls_version(NULL, &minor, &patch, &error), LS_INVALID_ARGUMENT, "major");
  EXPECT(ls_version(&major, NULL, &patch, &error), LS_INVALID_ARGUMENT, "minor");
  EXPECT(ls_version(&major, &minor, NULL, &error), LS_INVALID_ARGUMENT, "patch");
  CHECK(ls_version(NULL, NULL, NULL, NULL) == LS_INVALID_ARGUMENT); /* no error object asked for */
}

static void test_statuses(void) {
  const ls_status all[] = {LS_OK,       LS_INVALID_ARGUMENT, LS_BAD_INPUT,     LS_IO_ERROR,
                           LS_BUSY,     LS_UNREACHABLE,      LS_INFEASIBLE,    LS_CANCELLED,
                           LS_DEADLINE, LS_OUT_OF_MEMORY,    LS_INTERNAL_ERROR};
  const size_t n = sizeof all / sizeof all[0];
  for (size_t i = 0; i < n; ++i) {
    CHECK(strcmp(ls_status_name(all[i]), "unknown status") != 0);
    for (size_t j = 0; j < i; ++j) CHECK(strcmp(ls_status_name(all[i]), ls_status_name(all[j])) != 0);
  }
  CHECK(strcmp(ls_status_name((ls_status)99), "unknown status") == 0);
  CHECK(strcmp(ls_status_name((ls_status)-1), "unknown status") == 0);
  CHECK(ls_error_status(NULL) == LS_OK);
  CHECK(strcmp(ls_error_message(NULL), "") == 0);
  ls_error_free(NULL);
  ls_string_free(NULL);
  ls_options_free(NULL);
  ls_planner_free(NULL);
  ls_plan_free(NULL);
  /* An error's message names the function. */
  ls_error* seed_error = NULL;
  CHECK(ls_options_set_seed(NULL, 1, &seed_error) == LS_INVALID_ARGUMENT);
  CHECK(seed_error != NULL && strstr(ls_error_message(seed_error), "ls_options_set_seed") != NULL);
  CHECK(seed_error != NULL && strstr(ls_error_message(seed_error), "options is NULL") != NULL);
  ls_error_free(seed_error);
}

/* ---- Options ------------------------------------------------------------------------------------------- */

static void test_options(void) {
  EXPECT_INVALID(ls_options_create(NULL, &error));
  /* Every setter with a NULL handle. */
  EXPECT_INVALID(ls_options_set_seed(NULL, 1, &error));
  EXPECT_INVALID(ls_options_set_threads(NULL, 1, &error));
  EXPECT_INVALID(ls_options_set_samples_per_point(NULL, 10, &error));
  EXPECT_INVALID(ls_options_set_max_draws(NULL, 10, &error));
  EXPECT_INVALID(ls_options_set_entry_candidates(NULL, 10, &error));
  EXPECT_INVALID(ls_options_set_deadline(NULL, 1.0, &error));
  EXPECT_INVALID(ls_options_set_time_limit(NULL, 1.0, &error));
  EXPECT_INVALID(ls_options_set_stall(NULL, 3, &error));
  EXPECT_INVALID(ls_options_set_iterations(NULL, 3, &error));
  EXPECT_INVALID(ls_options_set_population(NULL, 4, &error));
  EXPECT_INVALID(ls_options_set_verify_rounds(NULL, 4, &error));
  EXPECT_INVALID(ls_options_set_resolution(NULL, 1e-3, &error));
  EXPECT_INVALID(ls_options_set_interpolation_tolerance(NULL, 1e-5, &error));
  EXPECT_INVALID(ls_options_set_skip_unreachable(NULL, 1, &error));
  EXPECT_INVALID(ls_options_set_pool_runs(NULL, 1, &error));
  EXPECT_INVALID(ls_options_set_entry_joint(NULL, 1, &error));
  EXPECT_INVALID(ls_options_set_entry_shared(NULL, 1, &error));
  EXPECT_INVALID(ls_options_set_metric(NULL, LS_METRIC_AUTO, &error));

  ls_options* o = NULL;
  EXPECT_OK(ls_options_create(&o, &error));
  CHECK(o != NULL);
  /* Values out of range: refused, naming the field. */
  EXPECT(ls_options_set_threads(o, -1, &error), LS_INVALID_ARGUMENT, "threads");
  EXPECT(ls_options_set_threads(o, 1025, &error), LS_INVALID_ARGUMENT, "threads");
  EXPECT(ls_options_set_samples_per_point(o, 0, &error), LS_INVALID_ARGUMENT, "samples");
  EXPECT(ls_options_set_samples_per_point(o, -5, &error), LS_INVALID_ARGUMENT, "samples");
  EXPECT(ls_options_set_samples_per_point(o, 10001, &error), LS_INVALID_ARGUMENT, "samples");
  EXPECT(ls_options_set_max_draws(o, 0, &error), LS_INVALID_ARGUMENT, "draws");
  EXPECT(ls_options_set_max_draws(o, -1, &error), LS_INVALID_ARGUMENT, "draws");
  EXPECT(ls_options_set_max_draws(o, 10000001, &error), LS_INVALID_ARGUMENT, "draws");
  EXPECT(ls_options_set_entry_candidates(o, 0, &error), LS_INVALID_ARGUMENT, "entry candidates");
  EXPECT(ls_options_set_entry_candidates(o, -3, &error), LS_INVALID_ARGUMENT, "entry candidates");
  EXPECT(ls_options_set_deadline(o, NAN, &error), LS_INVALID_ARGUMENT, "deadline");
  EXPECT(ls_options_set_deadline(o, 0.0, &error), LS_INVALID_ARGUMENT, "deadline");
  EXPECT(ls_options_set_deadline(o, -1.0, &error), LS_INVALID_ARGUMENT, "deadline");
  EXPECT(ls_options_set_deadline(o, -INFINITY, &error), LS_INVALID_ARGUMENT, "deadline");
  EXPECT(ls_options_set_time_limit(o, NAN, &error), LS_INVALID_ARGUMENT, "time limit");
  EXPECT(ls_options_set_time_limit(o, -2.0, &error), LS_INVALID_ARGUMENT, "time limit");
  EXPECT(ls_options_set_stall(o, -1, &error), LS_INVALID_ARGUMENT, "stall");
  EXPECT(ls_options_set_iterations(o, -1, &error), LS_INVALID_ARGUMENT, "iterations");
  EXPECT(ls_options_set_population(o, 1, &error), LS_INVALID_ARGUMENT, "population");
  EXPECT(ls_options_set_population(o, -1, &error), LS_INVALID_ARGUMENT, "population");
  EXPECT(ls_options_set_population(o, 10001, &error), LS_INVALID_ARGUMENT, "population");
  EXPECT(ls_options_set_verify_rounds(o, 0, &error), LS_INVALID_ARGUMENT, "verify rounds");
  EXPECT(ls_options_set_verify_rounds(o, 1001, &error), LS_INVALID_ARGUMENT, "verify rounds");
  EXPECT(ls_options_set_resolution(o, NAN, &error), LS_INVALID_ARGUMENT, "resolution");
  EXPECT(ls_options_set_resolution(o, 0.0, &error), LS_INVALID_ARGUMENT, "resolution");
  EXPECT(ls_options_set_resolution(o, 1.0, &error), LS_INVALID_ARGUMENT, "resolution");
  EXPECT(ls_options_set_interpolation_tolerance(o, NAN, &error), LS_INVALID_ARGUMENT, "interpolation tolerance");
  EXPECT(ls_options_set_interpolation_tolerance(o, -1e-5, &error), LS_INVALID_ARGUMENT, "interpolation tolerance");
  EXPECT(ls_options_set_interpolation_tolerance(o, INFINITY, &error), LS_INVALID_ARGUMENT, "interpolation tolerance");
  EXPECT(ls_options_set_metric(o, (ls_metric)7, &error), LS_INVALID_ARGUMENT, "metric 7");
  EXPECT(ls_options_set_metric(o, (ls_metric)-1, &error), LS_INVALID_ARGUMENT, "metric");
  /* Values in range. */
  EXPECT_OK(ls_options_set_seed(o, UINT64_MAX, &error));
  EXPECT_OK(ls_options_set_threads(o, 0, &error));
  EXPECT_OK(ls_options_set_threads(o, 1024, &error));
  EXPECT_OK(ls_options_set_samples_per_point(o, 10000, &error));
  EXPECT_OK(ls_options_set_max_draws(o, 10000000, &error));
  EXPECT_OK(ls_options_set_entry_candidates(o, 1, &error));
  EXPECT_OK(ls_options_set_deadline(o, INFINITY, &error));
  EXPECT_OK(ls_options_set_deadline(o, 1e-3, &error));
  EXPECT_OK(ls_options_set_time_limit(o, INFINITY, &error));
  EXPECT_OK(ls_options_set_stall(o, 0, &error));
  EXPECT_OK(ls_options_set_iterations(o, 100, &error));
  EXPECT_OK(ls_options_set_population(o, 0, &error));
  EXPECT_OK(ls_options_set_population(o, 2, &error));
  EXPECT_OK(ls_options_set_verify_rounds(o, 1, &error));
  EXPECT_OK(ls_options_set_resolution(o, 1e-5, &error));
  EXPECT_OK(ls_options_set_interpolation_tolerance(o, 0.0, &error));
  EXPECT_OK(ls_options_set_skip_unreachable(o, 1, &error));
  EXPECT_OK(ls_options_set_metric(o, LS_METRIC_SYNCHRONISED, &error));
  ls_options_free(o);

  /* Options valid one by one but not together: refused when a planner is made, naming the fields. */
  o = NULL;
  EXPECT_OK(ls_options_create(&o, &error));
  EXPECT_OK(ls_options_set_samples_per_point(o, 50, &error));
  EXPECT_OK(ls_options_set_max_draws(o, 10, &error));
  ls_planner* planner = NULL;
  EXPECT(ls_planner_create_builtin("sheet", o, &planner, &error), LS_INVALID_ARGUMENT, "max_draws_per_point");
  CHECK(planner == NULL);
  EXPECT_OK(ls_options_set_max_draws(o, 1000, &error));
  EXPECT_OK(ls_options_set_search_stall(o, 0, &error));
  EXPECT_OK(ls_options_set_kicks(o, 0, &error)); /* with no time limit the contour search would never stop */
  EXPECT(ls_planner_create_builtin("sheet", o, &planner, &error), LS_INVALID_ARGUMENT, "never stops");
  CHECK(planner == NULL);
  EXPECT(ls_options_set_chains(o, 0, &error), LS_INVALID_ARGUMENT, "chains");
  EXPECT(ls_options_set_entry_choice(o, 65, 3, &error), LS_INVALID_ARGUMENT, "entry choice rounds");
  EXPECT(ls_options_set_entry_choice(o, 1, -1, &error), LS_INVALID_ARGUMENT, "entry alternatives");
  EXPECT_OK(ls_options_set_entry_choice(o, 0, 3, &error));
  EXPECT_OK(ls_options_set_entry_joint(o, 0, &error));
  EXPECT_OK(ls_options_set_entry_joint(o, 1, &error));
  EXPECT_OK(ls_options_set_entry_shared(o, 1, &error));
  EXPECT_OK(ls_options_set_entry_shared(o, 0, &error));
  EXPECT(ls_options_set_refine(o, -1, &error), LS_INVALID_ARGUMENT, "refinement rounds");
  EXPECT(ls_options_set_refine(o, 65, &error), LS_INVALID_ARGUMENT, "refinement rounds");
  EXPECT_OK(ls_options_set_refine(o, 1, &error));
  EXPECT(ls_options_set_runs(o, 0, &error), LS_INVALID_ARGUMENT, "runs");
  EXPECT(ls_options_set_runs(o, 65, &error), LS_INVALID_ARGUMENT, "runs");
  EXPECT_OK(ls_options_set_runs(o, 1, &error));
  {
    ls_options* pool = NULL; /* the defaults (one run) and a pool: nothing to pool */
    EXPECT_OK(ls_options_create(&pool, &error));
    EXPECT_OK(ls_options_set_pool_runs(pool, 1, &error));
    EXPECT(ls_planner_create_builtin("sheet", pool, &planner, &error), LS_INVALID_ARGUMENT, "pool_runs");
    CHECK(planner == NULL);
    EXPECT_OK(ls_options_set_runs(pool, 2, &error));
    EXPECT_OK(ls_planner_create_builtin("sheet", pool, &planner, &error));
    ls_planner_free(planner);
    planner = NULL;
    ls_options_free(pool);
  }
  EXPECT(ls_options_set_sequencer(o, (ls_sequencer)7, &error), LS_INVALID_ARGUMENT, "LS_SEQUENCER_MEMETIC");
  EXPECT_OK(ls_options_set_sequencer(o, LS_SEQUENCER_MEMETIC, &error)); /* its own limits apply */
  EXPECT_OK(ls_options_set_stall(o, 0, &error));
  EXPECT_OK(ls_options_set_iterations(o, 0, &error)); /* with no time limit the solver would never stop */
  EXPECT(ls_planner_create_builtin("sheet", o, &planner, &error), LS_INVALID_ARGUMENT, "never stops");
  CHECK(planner == NULL);
  ls_options_free(o);
}

/* ---- Planners: creation and queries -------------------------------------------------------------------- */

static void test_planner_arguments(void) {
  ls_planner* planner = NULL;
  EXPECT_INVALID(ls_planner_create_builtin(NULL, NULL, &planner, &error));
  EXPECT_INVALID(ls_planner_create_builtin("sheet", NULL, NULL, &error));
  EXPECT(ls_planner_create_builtin("no-such-part", NULL, &planner, &error), LS_INVALID_ARGUMENT, "no-such-part");
  EXPECT(ls_planner_create_from_files(NULL, SHEET_CONTOURS, NULL, &planner, &error), LS_INVALID_ARGUMENT, "cell_path");
  EXPECT(ls_planner_create_from_files(SHEET_CELL, NULL, NULL, &planner, &error), LS_INVALID_ARGUMENT, "contours_path");
  EXPECT_INVALID(ls_planner_create_from_files(SHEET_CELL, SHEET_CONTOURS, NULL, NULL, &error));
  EXPECT(ls_planner_create_from_files(SHEET_CELL, "/nonexistent/contours.json", NULL, &planner, &error), LS_BAD_INPUT,
         "/nonexistent/contours.json");
  EXPECT(ls_planner_create_from_files("/nonexistent/cell.json", SHEET_CONTOURS, NULL, &planner, &error), LS_BAD_INPUT,
         "/nonexistent/cell.json");
  /* A directory is not a file. */
  EXPECT(ls_planner_create_from_files(LASERSEQ_SOURCE_DIR, SHEET_CONTOURS, NULL, &planner, &error), LS_BAD_INPUT, NULL);
  EXPECT(ls_planner_create_from_json(NULL, "{}", NULL, NULL, &planner, &error), LS_INVALID_ARGUMENT, "cell_json");
  EXPECT(ls_planner_create_from_json("{}", NULL, NULL, NULL, &planner, &error), LS_INVALID_ARGUMENT, "contours_json");
  EXPECT_INVALID(ls_planner_create_from_json("{}", "{}", NULL, NULL, NULL, &error));
  EXPECT(ls_planner_create_from_json("{}", "{ not json", NULL, NULL, &planner, &error), LS_BAD_INPUT, "<contours>");
  char* contours = read_text(SHEET_CONTOURS);
  CHECK(contours != NULL);
  if (contours != NULL) {
    EXPECT(ls_planner_create_from_json("{\"format\": \"laserseq/cell\", \"version\": 99}", contours, NULL, NULL,
                                       &planner, &error),
           LS_BAD_INPUT, "<cell>");
    EXPECT(ls_planner_create_from_json("", contours, NULL, NULL, &planner, &error), LS_BAD_INPUT, "<cell>");
  }
  free(contours);
  CHECK(planner == NULL);

  /* Queries of a NULL planner, and bad indices and pointers on a real one. */
  size_t count = 99;
  const char* text = NULL;
  ls_plan* plan = NULL;
  EXPECT_INVALID(ls_planner_contour_count(NULL, &count, &error));
  EXPECT_INVALID(ls_planner_contour_id(NULL, 0, &text, &error));
  EXPECT_INVALID(ls_planner_warning_count(NULL, &count, &error));
  EXPECT_INVALID(ls_planner_warning(NULL, 0, &text, &error));
  EXPECT_INVALID(ls_planner_set_progress(NULL, NULL, NULL, &error));
  EXPECT_INVALID(ls_planner_plan(NULL, &plan, &error));
  CHECK(plan == NULL);
  EXPECT_INVALID(ls_planner_cancel(NULL, &error));
  EXPECT_OK(ls_planner_create_builtin("sheet", NULL, &planner, &error));
  CHECK(planner != NULL);
  if (planner == NULL) return;
  EXPECT_OK(ls_planner_contour_count(planner, &count, &error));
  CHECK(count == 8);
  EXPECT_OK(ls_planner_contour_id(planner, 0, &text, &error));
  CHECK(text != NULL && strcmp(text, "c01") == 0);
  EXPECT(ls_planner_contour_id(planner, count, &text, &error), LS_INVALID_ARGUMENT, "out of range");
  EXPECT(ls_planner_contour_id(planner, (size_t)-1, &text, &error), LS_INVALID_ARGUMENT, "out of range");
  EXPECT_INVALID(ls_planner_contour_id(planner, 0, NULL, &error));
  EXPECT_INVALID(ls_planner_contour_count(planner, NULL, &error));
  EXPECT_OK(ls_planner_warning_count(planner, &count, &error));
  CHECK(count == 0);
  EXPECT_INVALID(ls_planner_warning(planner, 0, &text, &error));
  EXPECT_INVALID(ls_planner_warning_count(planner, NULL, &error));
  EXPECT(ls_planner_plan(planner, NULL, &error), LS_INVALID_ARGUMENT, "plan");
  EXPECT_OK(ls_planner_cancel(planner, &error)); /* nothing runs: nothing to do */
  EXPECT_OK(ls_planner_set_progress(planner, NULL, NULL, &error));
  ls_planner_free(planner);

  /* An unknown field in a file is a warning, not an error. */
  char* cell = read_text(SHEET_CELL);
  contours = read_text(SHEET_CONTOURS);
  CHECK(cell != NULL && contours != NULL);
  if (cell != NULL && contours != NULL) {
    char* with_unknown = malloc(strlen(cell) + 64);
    CHECK(with_unknown != NULL);
    if (with_unknown != NULL) {
      const char* brace = strchr(cell, '{');
      CHECK(brace != NULL);
      snprintf(with_unknown, strlen(cell) + 64, "{\"colour\": \"red\",%s", brace + 1);
      planner = NULL;
      EXPECT_OK(ls_planner_create_from_json(with_unknown, contours, LASERSEQ_SOURCE_DIR "/examples/sheet", NULL,
                                            &planner, &error));
      EXPECT_OK(ls_planner_warning_count(planner, &count, &error));
      CHECK(count == 1);
      EXPECT_OK(ls_planner_warning(planner, 0, &text, &error));
      CHECK(text != NULL && strstr(text, "colour") != NULL);
      ls_planner_free(planner);
      free(with_unknown);
    }
  }
  free(cell);
  free(contours);
}

/* ---- A plan: every accessor ---------------------------------------------------------------------------- */

struct progress_log {
  size_t calls;
  int last_step;
  int steps_seen[5];
  int out_of_order;
  int bad_counts;
};

static void log_progress(void* user_data, ls_step step, size_t done, size_t total, const char* detail) {
  struct progress_log* log = user_data;
  ++log->calls;
  if ((int)step < log->last_step || (int)step < 0 || (int)step > 4) log->out_of_order = 1;
  if (step != LS_STEP_SOLVE && total > 0 && done > total) log->bad_counts = 1;
  if (detail == NULL) log->bad_counts = 1;
  if ((int)step >= 0 && (int)step <= 4) log->steps_seen[step] = 1;
  log->last_step = (int)step;
}

static int finite_array(const double* values, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(values[i])) return 0;
  return 1;
}

/* Checks every accessor of a complete plan of `planner`'s contours, and bad indices and NULLs. */
static void check_plan_accessors(const ls_planner* planner, const ls_plan* plan) {
  size_t contours = 0, joints = 0, tasks = 0, moves = 0, skipped = 0;
  EXPECT_OK(ls_planner_contour_count(planner, &contours, &error));
  int complete = -1;
  EXPECT_OK(ls_plan_complete(plan, &complete, &error));
  CHECK(complete == 1);
  EXPECT_OK(ls_plan_joint_count(plan, &joints, &error));
  CHECK(joints == 9);
  const char* name = NULL;
  EXPECT_OK(ls_plan_joint_name(plan, 0, &name, &error));
  CHECK(name != NULL && strcmp(name, "a1") == 0);
  EXPECT_OK(ls_plan_joint_name(plan, 8, &name, &error));
  CHECK(name != NULL && name[0] != '\0');
  EXPECT(ls_plan_joint_name(plan, 9, &name, &error), LS_INVALID_ARGUMENT, "joint index 9");
  EXPECT_OK(ls_plan_task_count(plan, &tasks, &error));
  EXPECT_OK(ls_plan_skipped_count(plan, &skipped, &error));
  CHECK(tasks + skipped == contours);
  CHECK(tasks > 0);
  EXPECT_OK(ls_plan_move_count(plan, &moves, &error));
  CHECK(moves + 1 == tasks);

  int seen[64] = {0};
  double process_time = 0;
  for (size_t i = 0; i < tasks; ++i) {
    ls_task_info t;
    memset(&t, 0, sizeof t);
    EXPECT_OK(ls_plan_task(plan, i, &t, &error));
    CHECK(t.contour_index < contours && t.contour_index < 64);
    if (t.contour_index < contours && t.contour_index < 64) {
      const char* id = NULL;
      EXPECT_OK(ls_planner_contour_id(planner, t.contour_index, &id, &error));
      CHECK(id != NULL && t.contour_id != NULL && strcmp(id, t.contour_id) == 0);
      CHECK(!seen[t.contour_index]);
      seen[t.contour_index] = 1;
    }
    CHECK(t.reverse == 0 || t.reverse == 1);
    CHECK(t.entry_sigma >= 0 && t.entry_sigma <= 1);
    const double* times = NULL;
    const double* q = NULL;
    size_t rows = 0;
    EXPECT_OK(ls_plan_task_trajectory(plan, i, &times, &q, &rows, &error));
    CHECK(rows == t.sample_count && rows >= 2 && times != NULL && q != NULL);
    if (rows >= 2 && times != NULL && q != NULL) {
      CHECK(times[0] == 0.0);
      for (size_t r = 1; r < rows; ++r) CHECK(times[r] >= times[r - 1]);
      CHECK(t.duration == times[rows - 1]);
      CHECK(finite_array(q, rows * joints));
      process_time += t.duration;
    }
  }
  for (size_t i = 0; i < moves; ++i) {
    ls_move_info m;
    memset(&m, 0, sizeof m);
    EXPECT_OK(ls_plan_move(plan, i, &m, &error));
    CHECK(m.from_task == i && m.to_task == i + 1);
    CHECK(m.time >= 0 && isfinite(m.time));
    CHECK(m.start != NULL && m.end != NULL);
    ls_task_info before, after;
    EXPECT_OK(ls_plan_task(plan, i, &before, &error));
    EXPECT_OK(ls_plan_task(plan, i + 1, &after, &error));
    CHECK(strcmp(m.from_contour, before.contour_id) == 0 && strcmp(m.to_contour, after.contour_id) == 0);
    /* The move starts at the last sample of the task before and ends at the first of the task after. */
    const double *times = NULL, *q = NULL;
    size_t rows = 0;
    EXPECT_OK(ls_plan_task_trajectory(plan, i, &times, &q, &rows, &error));
    if (m.start != NULL && q != NULL && rows > 0)
      for (size_t j = 0; j < joints; ++j) CHECK(fabs(m.start[j] - q[(rows - 1) * joints + j]) < 1e-9);
    EXPECT_OK(ls_plan_task_trajectory(plan, i + 1, &times, &q, &rows, &error));
    if (m.end != NULL && q != NULL && rows > 0)
      for (size_t j = 0; j < joints; ++j) CHECK(fabs(m.end[j] - q[j]) < 1e-9);
    size_t path_rows = 0;
    EXPECT_OK(ls_plan_move_path(plan, i, &times, &q, &path_rows, &error));
    CHECK(path_rows == m.sample_count);
    if (path_rows > 0) CHECK(finite_array(q, path_rows * joints));
  }
  /* Bad indices and NULL out-pointers. */
  ls_task_info t;
  ls_move_info m;
  const double *times = NULL, *q = NULL;
  size_t rows = 0;
  const char *id = NULL, *reason = NULL;
  size_t index = 0;
  EXPECT(ls_plan_task(plan, tasks, &t, &error), LS_INVALID_ARGUMENT, "task index");
  EXPECT(ls_plan_task(plan, (size_t)-1, &t, &error), LS_INVALID_ARGUMENT, "task index");
  EXPECT_INVALID(ls_plan_task(plan, 0, NULL, &error));
  EXPECT_INVALID(ls_plan_task_trajectory(plan, tasks, &times, &q, &rows, &error));
  EXPECT_INVALID(ls_plan_task_trajectory(plan, 0, NULL, &q, &rows, &error));
  EXPECT_INVALID(ls_plan_task_trajectory(plan, 0, &times, NULL, &rows, &error));
  EXPECT_INVALID(ls_plan_task_trajectory(plan, 0, &times, &q, NULL, &error));
  EXPECT(ls_plan_move(plan, moves, &m, &error), LS_INVALID_ARGUMENT, "move index");
  EXPECT_INVALID(ls_plan_move(plan, 0, NULL, &error));
  EXPECT_INVALID(ls_plan_move_path(plan, moves, &times, &q, &rows, &error));
  EXPECT_INVALID(ls_plan_move_path(plan, 0, &times, &q, NULL, &error));
  EXPECT_INVALID(ls_plan_skipped(plan, skipped, &id, &index, &reason, &error));
  EXPECT_INVALID(ls_plan_task_count(plan, NULL, &error));
  EXPECT_INVALID(ls_plan_move_count(plan, NULL, &error));
  EXPECT_INVALID(ls_plan_skipped_count(plan, NULL, &error));
  EXPECT_INVALID(ls_plan_joint_count(plan, NULL, &error));
  EXPECT_INVALID(ls_plan_joint_name(plan, 0, NULL, &error));
  EXPECT_INVALID(ls_plan_complete(plan, NULL, &error));

  /* Metrics: the struct, the named list and the look-up agree; they add up. */
  ls_metrics metrics;
  EXPECT_OK(ls_plan_metrics(plan, &metrics, &error));
  CHECK(isfinite(metrics.cycle_time) && metrics.cycle_time > 0);
  CHECK(fabs(metrics.cycle_time - (metrics.process_time + metrics.intertask_time)) < 1e-9 * metrics.cycle_time);
  CHECK(fabs(metrics.process_time - process_time) < 1e-6 * process_time);
  CHECK(metrics.intertask_flange_travel <= metrics.flange_travel);
  CHECK(metrics.objective_metric != NULL && metrics.objective_metric[0] != '\0');
  size_t named = 0;
  EXPECT_OK(ls_plan_metric_count(plan, &named, &error));
  CHECK(named >= 8);
  const char* expected[] = {"process_time",  "intertask_time",          "reconfiguration_time", "intertask_share",
                            "flange_travel", "intertask_flange_travel", "cycle_time",           "objective"};
  const double values[] = {metrics.process_time,    metrics.intertask_time, metrics.reconfiguration_time,
                           metrics.intertask_share, metrics.flange_travel,  metrics.intertask_flange_travel,
                           metrics.cycle_time,      metrics.objective};
  for (size_t i = 0; i < 8 && i < named; ++i) {
    double value = NAN;
    EXPECT_OK(ls_plan_metric(plan, i, &name, &value, &error));
    CHECK(name != NULL && strcmp(name, expected[i]) == 0);
    CHECK(value == values[i]);
    double by_name = NAN;
    EXPECT_OK(ls_plan_metric_by_name(plan, expected[i], &by_name, &error));
    CHECK(by_name == values[i]);
  }
  double value = 0;
  EXPECT_OK(ls_plan_metric_by_name(plan, "interpolation_tolerance", &value, &error)); /* an "extra" figure */
  CHECK(value > 0);
  EXPECT(ls_plan_metric_by_name(plan, "no_such_metric", &value, &error), LS_INVALID_ARGUMENT, "no_such_metric");
  EXPECT_INVALID(ls_plan_metric_by_name(plan, NULL, &value, &error));
  EXPECT_INVALID(ls_plan_metric_by_name(plan, "cycle_time", NULL, &error));
  EXPECT_INVALID(ls_plan_metric(plan, named, &name, &value, &error));
  EXPECT_INVALID(ls_plan_metric(plan, 0, NULL, &value, &error));
  EXPECT_INVALID(ls_plan_metric(plan, 0, &name, NULL, &error));
  EXPECT_INVALID(ls_plan_metric_count(plan, NULL, &error));
  EXPECT_INVALID(ls_plan_metrics(plan, NULL, &error));

  /* The checker passes it. */
  int passed = -1;
  size_t violations = 99;
  char* summary = NULL;
  EXPECT_OK(ls_plan_check(plan, &passed, &violations, &summary, &error));
  CHECK(passed == 1 && violations == 0);
  CHECK(summary != NULL && strstr(summary, "plan OK") != NULL);
  if (passed != 1 && summary != NULL) fprintf(stderr, "%s\n", summary);
  ls_string_free(summary);
  EXPECT_OK(ls_plan_check(plan, &passed, NULL, NULL, &error));
  CHECK(passed == 1);
  EXPECT_INVALID(ls_plan_check(plan, NULL, NULL, NULL, &error));

  /* The plan file and its text. */
  char* json = NULL;
  EXPECT_OK(ls_plan_to_json(plan, LS_UNIT_METRE, &json, &error));
  CHECK(json != NULL && strstr(json, "\"laserseq/plan\"") != NULL && strstr(json, "\"cycle_time\"") != NULL);
  CHECK(json != NULL && strstr(json, "\"contours_file\"") == NULL);
  ls_string_free(json);
  EXPECT(ls_plan_to_json(plan, (ls_unit)5, &json, &error), LS_INVALID_ARGUMENT, "unit 5");
  EXPECT_INVALID(ls_plan_to_json(plan, LS_UNIT_METRE, NULL, &error));
  const char* file = LASERSEQ_TEST_OUTPUT_DIR "/c_api_sheet_plan.json";
  remove(file);
  EXPECT_OK(ls_plan_write(plan, file, LS_UNIT_MILLIMETRE, &error));
  char* written = read_text(file);
  CHECK(written != NULL && strstr(written, "\"laserseq/plan\"") != NULL);
  /* A plan of a contour file names it relative to the plan, with its digest, so `laserseq check` finds it. */
  CHECK(written != NULL && strstr(written, "\"contours_file\"") != NULL &&
        strstr(written, "examples/sheet/contours.json") != NULL);
  free(written);
  EXPECT(ls_plan_write(plan, "/nonexistent/folder/plan.json", LS_UNIT_MILLIMETRE, &error), LS_IO_ERROR,
         "/nonexistent/folder/plan.json");
  EXPECT_INVALID(ls_plan_write(plan, NULL, LS_UNIT_MILLIMETRE, &error));
  EXPECT_INVALID(ls_plan_write(plan, file, (ls_unit)-1, &error));
}

/* Every plan accessor with a NULL plan. */
static void test_plan_null(void) {
  size_t count = 0;
  int flag = 0;
  const char* text = NULL;
  const double *times = NULL, *q = NULL;
  double value = 0;
  ls_task_info t;
  ls_move_info m;
  ls_metrics metrics;
  char* owned = NULL;
  EXPECT_INVALID(ls_plan_complete(NULL, &flag, &error));
  EXPECT_INVALID(ls_plan_joint_count(NULL, &count, &error));
  EXPECT_INVALID(ls_plan_joint_name(NULL, 0, &text, &error));
  EXPECT_INVALID(ls_plan_task_count(NULL, &count, &error));
  EXPECT_INVALID(ls_plan_task(NULL, 0, &t, &error));
  EXPECT_INVALID(ls_plan_task_trajectory(NULL, 0, &times, &q, &count, &error));
  EXPECT_INVALID(ls_plan_move_count(NULL, &count, &error));
  EXPECT_INVALID(ls_plan_move(NULL, 0, &m, &error));
  EXPECT_INVALID(ls_plan_move_path(NULL, 0, &times, &q, &count, &error));
  EXPECT_INVALID(ls_plan_skipped_count(NULL, &count, &error));
  EXPECT_INVALID(ls_plan_skipped(NULL, 0, &text, &count, &text, &error));
  EXPECT_INVALID(ls_plan_metrics(NULL, &metrics, &error));
  EXPECT_INVALID(ls_plan_metric_count(NULL, &count, &error));
  EXPECT_INVALID(ls_plan_metric(NULL, 0, &text, &value, &error));
  EXPECT_INVALID(ls_plan_metric_by_name(NULL, "cycle_time", &value, &error));
  EXPECT_INVALID(ls_plan_write(NULL, "x.json", LS_UNIT_METRE, &error));
  EXPECT_INVALID(ls_plan_to_json(NULL, LS_UNIT_METRE, &owned, &error));
  CHECK(owned == NULL);
  EXPECT_INVALID(ls_plan_check(NULL, &flag, &count, &owned, &error));
  CHECK(owned == NULL);
}

/* The sheet from its files and from their texts: the same plan, every accessor, the progress reports. */
static void test_plan_sheet(void) {
  ls_options* options = small_options(SHEET_SAMPLES);
  ls_planner* from_files = NULL;
  EXPECT_OK(ls_planner_create_from_files(SHEET_CELL, SHEET_CONTOURS, options, &from_files, &error));
  CHECK(from_files != NULL);
  if (from_files == NULL) {
    ls_options_free(options);
    return;
  }
  struct progress_log log;
  memset(&log, 0, sizeof log);
  EXPECT_OK(ls_planner_set_progress(from_files, log_progress, &log, &error));
  ls_plan* plan = NULL;
  const double t0 = now_seconds();
  EXPECT_OK(ls_planner_plan(from_files, &plan, &error));
  fprintf(stderr, "sheet (%d samples per point) planned in %.2f s\n", SHEET_SAMPLES, now_seconds() - t0);
  CHECK(plan != NULL);
  CHECK(log.calls > 0 && !log.out_of_order && !log.bad_counts);
  for (int s = 0; s < 5; ++s) CHECK(log.steps_seen[s]);
  if (plan != NULL) check_plan_accessors(from_files, plan);

  /* The same inputs as texts: the same plan. */
  char* cell = read_text(SHEET_CELL);
  char* contours = read_text(SHEET_CONTOURS);
  CHECK(cell != NULL && contours != NULL);
  ls_planner* from_json = NULL;
  if (cell != NULL && contours != NULL)
    EXPECT_OK(ls_planner_create_from_json(cell, contours, LASERSEQ_SOURCE_DIR "/examples/sheet", options, &from_json,
                                          &error));
  free(cell);
  free(contours);
  ls_options_free(options); /* planners keep their own copy */
  ls_plan* again = NULL;
  if (from_json != NULL) EXPECT_OK(ls_planner_plan(from_json, &again, &error));
  ls_planner_free(from_json); /* a plan outlives its planner */
  if (plan != NULL && again != NULL) {
    ls_metrics a, b;
    EXPECT_OK(ls_plan_metrics(plan, &a, &error));
    EXPECT_OK(ls_plan_metrics(again, &b, &error));
    CHECK(a.cycle_time == b.cycle_time && a.flange_travel == b.flange_travel && a.objective == b.objective);
    size_t tasks_a = 0, tasks_b = 0;
    EXPECT_OK(ls_plan_task_count(plan, &tasks_a, &error));
    EXPECT_OK(ls_plan_task_count(again, &tasks_b, &error));
    CHECK(tasks_a == tasks_b);
    for (size_t i = 0; i < tasks_a && i < tasks_b; ++i) {
      ls_task_info x, y;
      EXPECT_OK(ls_plan_task(plan, i, &x, &error));
      EXPECT_OK(ls_plan_task(again, i, &y, &error));
      CHECK(strcmp(x.contour_id, y.contour_id) == 0 && x.reverse == y.reverse && x.sample_count == y.sample_count);
    }
    int passed = 0;
    EXPECT_OK(ls_plan_check(again, &passed, NULL, NULL, &error));
    CHECK(passed == 1);
  }
  ls_plan_free(again);
  ls_plan_free(plan);
  ls_planner_free(from_files);
}

/* A URDF robot's cell (the IRB 2400 of tests/data/urdf): from its file, and from its text with the folder
 * its URDF is relative to; both plan, the same plan, checked; a URDF that is not there is LS_BAD_INPUT naming
 * the field. */
static void test_urdf(void) {
  const char* cell_file = LASERSEQ_SOURCE_DIR "/tests/data/urdf/irb2400_sheet_cell.json";
  ls_options* options = small_options(SHEET_SAMPLES);
  ls_planner* from_file = NULL;
  ls_planner* from_text = NULL;
  EXPECT_OK(ls_planner_create_from_files(cell_file, SHEET_CONTOURS, options, &from_file, &error));
  char* cell = read_text(cell_file);
  char* contours = read_text(SHEET_CONTOURS);
  CHECK(cell != NULL && contours != NULL);
  if (cell != NULL && contours != NULL) {
    EXPECT_OK(ls_planner_create_from_json(cell, contours, LASERSEQ_SOURCE_DIR "/tests/data/urdf", options, &from_text,
                                          &error));
    /* Relative to another folder the URDF is not found. */
    ls_planner* wrong = NULL;
    EXPECT(ls_planner_create_from_json(cell, contours, LASERSEQ_SOURCE_DIR "/examples/sheet", options, &wrong, &error),
           LS_BAD_INPUT, "robot.urdf");
    CHECK(wrong == NULL);
  }
  free(cell);
  free(contours);
  ls_options_free(options);
  ls_plan* a = NULL;
  ls_plan* b = NULL;
  if (from_file != NULL) EXPECT_OK(ls_planner_plan(from_file, &a, &error));
  if (from_text != NULL) EXPECT_OK(ls_planner_plan(from_text, &b, &error));
  if (a != NULL && b != NULL) {
    ls_metrics ma, mb;
    EXPECT_OK(ls_plan_metrics(a, &ma, &error));
    EXPECT_OK(ls_plan_metrics(b, &mb, &error));
    CHECK(ma.cycle_time == mb.cycle_time && ma.intertask_time == mb.intertask_time);
    int passed = 0;
    EXPECT_OK(ls_plan_check(a, &passed, NULL, NULL, &error));
    CHECK(passed == 1);
  }
  ls_plan_free(a);
  ls_plan_free(b);
  ls_planner_free(from_file);
  ls_planner_free(from_text);
}

/* A contour out of reach: refused (naming it), then skipped on request and listed. */
static void test_unreachable(void) {
  char* cell = read_text(SHEET_CELL);
  CHECK(cell != NULL);
  if (cell == NULL) return;
  const char* contours =
      "{\"format\": \"laserseq/contours\", \"version\": 1, \"unit\": \"mm\","
      " \"process\": {\"speed\": 100.0, \"max_travel_deg\": 6.0, \"max_work_deg\": 6.0},"
      " \"contours\": ["
      "  {\"id\": \"near\", \"closed\": false, \"points\": [[300, 200, 0], [340, 200, 0]], \"normal\": [0, 0, 1]},"
      "  {\"id\": \"far\", \"closed\": false, \"points\": [[9000, 200, 0], [9040, 200, 0]], \"normal\": [0, 0, 1]}"
      " ]}";
  ls_options* options = small_options(SHEET_SAMPLES);
  EXPECT_OK(ls_options_set_max_draws(options, 500, &error));
  ls_planner* planner = NULL;
  EXPECT_OK(ls_planner_create_from_json(cell, contours, NULL, options, &planner, &error));
  ls_plan* plan = NULL;
  if (planner != NULL) EXPECT(ls_planner_plan(planner, &plan, &error), LS_UNREACHABLE, "far");
  CHECK(plan == NULL);
  ls_planner_free(planner);

  EXPECT_OK(ls_options_set_skip_unreachable(options, 1, &error));
  planner = NULL;
  EXPECT_OK(ls_planner_create_from_json(cell, contours, NULL, options, &planner, &error));
  if (planner != NULL) EXPECT_OK(ls_planner_plan(planner, &plan, &error));
  CHECK(plan != NULL);
  if (plan != NULL) {
    size_t tasks = 0, skipped = 0, index = 99;
    const char *id = NULL, *reason = NULL;
    EXPECT_OK(ls_plan_task_count(plan, &tasks, &error));
    EXPECT_OK(ls_plan_skipped_count(plan, &skipped, &error));
    CHECK(tasks == 1 && skipped == 1);
    EXPECT_OK(ls_plan_skipped(plan, 0, &id, &index, &reason, &error));
    CHECK(id != NULL && strcmp(id, "far") == 0 && index == 1);
    CHECK(reason != NULL && reason[0] != '\0');
    EXPECT_INVALID(ls_plan_skipped(plan, 0, NULL, &index, &reason, &error));
    EXPECT_INVALID(ls_plan_skipped(plan, 0, &id, NULL, &reason, &error));
    EXPECT_INVALID(ls_plan_skipped(plan, 0, &id, &index, NULL, &error));
    ls_task_info t;
    EXPECT_OK(ls_plan_task(plan, 0, &t, &error));
    CHECK(strcmp(t.contour_id, "near") == 0 && t.contour_index == 0);
    size_t moves = 99;
    EXPECT_OK(ls_plan_move_count(plan, &moves, &error));
    CHECK(moves == 0);
    int passed = 0;
    EXPECT_OK(ls_plan_check(plan, &passed, NULL, NULL, &error));
    CHECK(passed == 1);
  }
  ls_plan_free(plan);
  ls_planner_free(planner);
  ls_options_free(options);
  free(cell);
}

/* ---- Cancel from another thread, and a deadline -------------------------------------------------------- */

struct cancel_state {
  ls_planner* planner;
  pthread_mutex_t mutex;
  pthread_cond_t started;
  int running;         /* a progress report of a step past the entry points arrived */
  ls_status busy;      /* a second ls_planner_plan while the first runs */
  ls_status set_busy;  /* ls_planner_set_progress while it runs */
  ls_status cancelled; /* ls_planner_cancel */
  double cancel_time;
};

static void signal_running(void* user_data, ls_step step, size_t done, size_t total, const char* detail) {
  (void)done;
  (void)total;
  (void)detail;
  struct cancel_state* s = user_data;
  if (step < LS_STEP_CONFIGURATIONS) return;
  pthread_mutex_lock(&s->mutex);
  if (!s->running) {
    s->running = 1;
    pthread_cond_signal(&s->started);
  }
  pthread_mutex_unlock(&s->mutex);
}

static void* cancel_when_running(void* arg) {
  struct cancel_state* s = arg;
  pthread_mutex_lock(&s->mutex);
  while (!s->running) pthread_cond_wait(&s->started, &s->mutex);
  pthread_mutex_unlock(&s->mutex);
  ls_plan* second = NULL;
  ls_error* busy_error = NULL;
  s->busy = ls_planner_plan(s->planner, &second, &busy_error);
  if (second != NULL || ls_error_status(busy_error) != LS_BUSY) s->busy = LS_INTERNAL_ERROR; /* no plan, an error */
  ls_error_free(busy_error);
  s->set_busy = ls_planner_set_progress(s->planner, NULL, NULL, NULL);
  s->cancel_time = now_seconds();
  s->cancelled = ls_planner_cancel(s->planner, NULL);
  return NULL;
}

static void test_cancel(void) {
  ls_options* options = NULL;
  EXPECT_OK(ls_options_create(&options, &error));
  EXPECT_OK(ls_options_set_threads(options, 2, &error));
  ls_planner* planner = NULL;
  EXPECT_OK(ls_planner_create_builtin("plateaus38", options, &planner, &error));
  ls_options_free(options);
  CHECK(planner != NULL);
  if (planner == NULL) return;
  struct cancel_state s;
  memset(&s, 0, sizeof s);
  s.planner = planner;
  s.busy = s.set_busy = s.cancelled = LS_OK;
  pthread_mutex_init(&s.mutex, NULL);
  pthread_cond_init(&s.started, NULL);
  EXPECT_OK(ls_planner_set_progress(planner, signal_running, &s, &error));
  pthread_t thread;
  CHECK(pthread_create(&thread, NULL, cancel_when_running, &s) == 0);
  ls_plan* plan = NULL;
  ls_error* plan_error = NULL;
  const ls_status status = ls_planner_plan(planner, &plan, &plan_error);
  const double returned = now_seconds();
  pthread_join(thread, NULL);
  expect_status("ls_planner_plan (cancelled)", __LINE__, status, LS_CANCELLED, plan_error, "cancelled");
  CHECK(s.busy == LS_BUSY);
  CHECK(s.set_busy == LS_BUSY);
  CHECK(s.cancelled == LS_OK);
  fprintf(stderr, "plateaus38 cancelled: returned %.3f s after ls_planner_cancel\n", returned - s.cancel_time);
  CHECK(returned - s.cancel_time < 2.0 * SLOW_FACTOR);
  if (plan != NULL) { /* a best plan so far, if there was one: it leaves contours out */
    int complete = 1;
    EXPECT_OK(ls_plan_complete(plan, &complete, &error));
    CHECK(complete == 0);
  }
  ls_plan_free(plan);
  /* Cancelling affects only the run in progress: the planner is idle and usable again. */
  EXPECT_OK(ls_planner_cancel(planner, &error));
  EXPECT_OK(ls_planner_set_progress(planner, NULL, NULL, &error));
  ls_planner_free(planner);
  pthread_cond_destroy(&s.started);
  pthread_mutex_destroy(&s.mutex);
}

static void test_deadline(void) {
  const double deadline = DEADLINE;
  ls_options* options = NULL;
  EXPECT_OK(ls_options_create(&options, &error));
  EXPECT_OK(ls_options_set_threads(options, 2, &error));
  EXPECT_OK(ls_options_set_deadline(options, deadline, &error));
  ls_planner* planner = NULL;
  EXPECT_OK(ls_planner_create_builtin("plateaus38", options, &planner, &error));
  ls_options_free(options);
  CHECK(planner != NULL);
  if (planner == NULL) return;
  ls_plan* plan = NULL;
  ls_error* plan_error = NULL;
  const double t0 = now_seconds();
  const ls_status status = ls_planner_plan(planner, &plan, &plan_error);
  const double took = now_seconds() - t0;
  fprintf(stderr, "plateaus38 with a deadline of %.1f s returned after %.2f s: %s\n", deadline, took,
          ls_status_name(status));
  expect_status("ls_planner_plan (deadline)", __LINE__, status, LS_DEADLINE, plan_error, "deadline");
  /* The pipeline keeps a share of the time for decoding what it found; allow for a loaded machine. */
  CHECK(took < 2.0 * deadline + 2.0 * SLOW_FACTOR);
  if (plan != NULL) {
    int complete = 1;
    EXPECT_OK(ls_plan_complete(plan, &complete, &error));
    size_t tasks = 0, skipped = 0;
    EXPECT_OK(ls_plan_task_count(plan, &tasks, &error));
    EXPECT_OK(ls_plan_skipped_count(plan, &skipped, &error));
    CHECK(tasks + skipped == 38);
    CHECK(complete == (skipped == 0));
  }
  ls_plan_free(plan);
  ls_planner_free(planner);
}

/* ---- Driver -------------------------------------------------------------------------------------------- */

struct test_case {
  const char* name;
  void (*run)(void);
};

static const struct test_case tests[] = {
    {"version", test_version},         {"statuses", test_statuses},
    {"options", test_options},         {"planner_arguments", test_planner_arguments},
    {"plan_null", test_plan_null},     {"plan_sheet", test_plan_sheet},     {"urdf", test_urdf},
    {"unreachable", test_unreachable}, {"cancel", test_cancel},
    {"deadline", test_deadline},
};

int main(int argc, char** argv) {
  const size_t n = sizeof tests / sizeof tests[0];
  int ran = 0;
  for (size_t i = 0; i < n; ++i) {
    if (argc > 1 && strcmp(argv[1], tests[i].name) != 0) continue;
    const int before = failures;
    const double t0 = now_seconds();
    tests[i].run();
    fprintf(stderr, "[%s] %s (%.2f s)\n", failures == before ? "  OK  " : "FAILED", tests[i].name, now_seconds() - t0);
    ++ran;
  }
  if (ran == 0) {
    fprintf(stderr, "no test named \"%s\"\n", argc > 1 ? argv[1] : "");
    return 2;
  }
  if (failures > 0) fprintf(stderr, "%d check%s failed\n", failures, failures == 1 ? "" : "s");
  return failures == 0 ? 0 : 1;
}
