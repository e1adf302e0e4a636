#!/usr/bin/env bash
# The compile cost of a consumer's translation unit that plans a cell: examples/embed_plan/main.cpp (the
# compiled facade, laserseq/planning.hpp) next to the same program written against the pipeline's template
# (BasicCellPlanning, instantiated in the unit), each compiled with g++ -O2 as a consumer would. Prints the
# wall time and the compiler's peak memory of each, best of N runs (default 3).
#
# Usage: benchmarks/compile/compile_cost.sh [runs]   (from the repository root; needs /usr/bin/time)
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-3}
cxx=${CXX:-g++}
eigen=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The template variant: embed_plan's program with the facade replaced by BasicCellPlanning<>.
sed -e 's|#include <laserseq/planning.hpp>|#include <laserseq/planning.hpp>\n#include <laserseq/planning/basic_cell_planning.hpp>|' \
    -e 's|const laserseq::planning::CellPlanning planning|const laserseq::planning::BasicCellPlanning<> planning|' \
    examples/embed_plan/main.cpp > "$work/template.cpp"
grep -q "BasicCellPlanning<> planning" "$work/template.cpp" || { echo "could not derive the template variant" >&2; exit 1; }
measure() {  # file → "seconds kB" of the best run
  local best_s="" best_kb=""
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$work/t" "$cxx" -std=c++20 -O2 -Iinclude $eigen -c "$1" -o "$work/o.o"
    read -r s kb < "$work/t"
    if [ -z "$best_s" ] || awk "BEGIN{exit !($s < $best_s)}"; then best_s=$s; best_kb=$kb; fi
  done
  echo "$best_s $best_kb"
}
printf "%-52s %10s %14s\n" "unit (g++ -O2, best of $runs)" "wall, s" "peak memory, MB"
for f in examples/embed_plan/main.cpp "$work/template.cpp"; do
  read -r s kb <<< "$(measure "$f")"
  name=$f
  [ "$f" = "$work/template.cpp" ] && name="the same with BasicCellPlanning<> (template)"
  printf "%-52s %10.1f %14.0f\n" "$name" "$s" "$(awk "BEGIN{print $kb/1024}")"
done
