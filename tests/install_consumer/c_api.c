/* A C99 program against the installed C API (laserseq::c_api): the header's version is the library's, and
 * a bad argument is a status with a message, not a crash. */
#include <laserseq/c_api.h>
#include <stdio.h>
#include <string.h>

int main(void) {
  int major = -1, minor = -1, patch = -1;
  if (ls_version(&major, &minor, &patch, NULL) != LS_OK || major != LASERSEQ_C_API_VERSION_MAJOR ||
      minor != LASERSEQ_C_API_VERSION_MINOR || patch != LASERSEQ_C_API_VERSION_PATCH) {
    fprintf(stderr, "consumer_c: the library's version %d.%d.%d is not the header's\n", major, minor, patch);
    return 1;
  }
  ls_planner* planner = NULL;
  ls_error* error = NULL;
  const ls_status status = ls_planner_create_builtin("no such workpiece", NULL, &planner, &error);
  const int ok = status == LS_INVALID_ARGUMENT && planner == NULL && strstr(ls_error_message(error), "no such") != NULL;
  if (!ok)
    fprintf(stderr, "consumer_c: an unknown workpiece gave %s: %s\n", ls_status_name(status), ls_error_message(error));
  ls_error_free(error);
  if (ok) printf("consumer_c: laserseq %s through the C API\n", ls_version_string());
  return ok ? 0 : 1;
}
