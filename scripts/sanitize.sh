#!/usr/bin/env bash
# Builds laserseq with AddressSanitizer and UndefinedBehaviorSanitizer (the `sanitize` CMake preset:
# -Og -g1, build/sanitize, no benchmarks) and runs the whole test suite under them — the malformed-input
# cases too (the cli_hostile_* tool tests and test_fuzz_regressions). Any sanitizer report fails its test.
# A few tests plan smaller parts there (LASERSEQ_SANITIZED); the compile-failure tests and the install-tree
# test, which nothing sanitizes, are left to the other builds. Run it before every large change; it prints
# how long it took.
#   scripts/sanitize.sh [ctest arguments, e.g. -R hostile]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh --tests
start=$(date +%s)
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j "$jobs"
built=$(date +%s)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
ctest --preset sanitize -j "$jobs" "$@" || status=$?
end=$(date +%s)
echo "sanitize.sh: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s" >&2
exit $status
