#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the readers (clang, ASan + UBSan) in build/fuzz and runs each for
# SECONDS (default 60), or only the harnesses named:
#   scripts/fuzz.sh [SECONDS] [contours|cell|plan|tsplib|stl ...]
# Corpora grow in build/fuzz/corpus/<harness> (seeded from fuzz/seeds, examples/ and ../shared/data);
# crashing inputs land in build/fuzz/artifacts/<harness>/. Keep each as a regression test: copy it to
# tests/fuzz/regressions/<harness>/ (tests/fuzz/test_fuzz_regressions.cpp replays them in every test run).
# Exit code 1 when a harness found something. Needs clang-14 and libclang-rt-14-dev (installed if missing,
# as root). Run it under `nice` on a shared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(contours cell plan tsplib stl)

need=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then echo "fuzz.sh: install ${need[*]} (as root)" >&2; exit 1; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
scripts/deps.sh

build=build/fuzz
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DLASERSEQ_BUILD_FUZZERS=ON -DLASERSEQ_BUILD_TESTS=OFF -DLASERSEQ_BUILD_BENCHMARKS=OFF \
  -DLASERSEQ_BUILD_EXAMPLES=OFF -DLASERSEQ_BUILD_TOOL=OFF >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target "${harnesses[@]/#/fuzz_}"

shared=../shared/data
seed() {  # seed HARNESS FILE...: copies the small files (< 1 MB) into the harness's corpus
  local dir=$build/corpus/$1
  shift
  mkdir -p "$dir"
  for f in "$@"; do
    [ -f "$f" ] && [ "$(stat -c %s "$f")" -lt 1000000 ] && cp -n "$f" "$dir/$(basename "$(dirname "$f")")_$(basename "$f")"
  done
  return 0
}
regressions=tests/fuzz/regressions
seed contours examples/*/contours.json $regressions/contours/*
seed cell examples/*/cell.json $regressions/cell/*
seed plan fuzz/seeds/plan/* $regressions/plan/*
seed tsplib examples/gtsp/*.gtsp fuzz/seeds/tsplib/* $regressions/tsplib/* \
  $(ls "$shared"/gtsplib/*.gtsp 2>/dev/null | head -20)
seed stl fuzz/seeds/stl/* $regressions/stl/* $(ls "$shared"/robots/*/collision/link_6.stl 2>/dev/null)

found=0
for h in "${harnesses[@]}"; do
  mkdir -p "$build/artifacts/$h" "$build/logs"
  dict=()
  case $h in contours|cell|plan) dict=(-dict=fuzz/json.dict) ;; esac
  log=$build/logs/$h.log
  echo "fuzz.sh: fuzz_$h for $seconds s" >&2
  set +e
  "$build/fuzz/fuzz_$h" "$build/corpus/$h" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/artifacts/$h/" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  artifacts=$(find "$build/artifacts/$h" -type f | wc -l)
  printf '%-9s %6s s  %10s execs  cov %6s  exit %d  artifacts %d  (log %s)\n' "$h" "$seconds" "${execs:-?}" \
    "${cov:-?}" "$rc" "$artifacts" "$log"
  if [ "$rc" -ne 0 ] || [ "$artifacts" -gt 0 ]; then found=1; fi
done
exit $found
