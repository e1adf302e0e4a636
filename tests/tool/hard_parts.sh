#!/usr/bin/env bash
# The hard parts through the tool: make-workpiece walls, plan it skipping what cannot be processed (20,000
# draws per point: T9 under the clamp is called unreachable in a tenth of the default's time), check the
# plan with --collision; then a corrupted copy (one intertask move bent down through the cell, by bend_plan) must fail
# `check --collision` naming the move and the bodies.
set -euo pipefail
tool=$1
bend=$2
dir=$3
rm -rf "$dir" && mkdir -p "$dir"
"$tool" make-workpiece walls --out "$dir/walls" > /dev/null
"$tool" plan --contours "$dir/walls/contours.json" --cell "$dir/walls/cell.json" --skip-unreachable \
  --samples 40 --samples-per-layer 30 --max-draws 20000 --threads 2 -q --out "$dir/plan.json" > "$dir/plan.txt"
grep -q "T9: .*beam blocked by clamp" "$dir/plan.txt" || { cat "$dir/plan.txt"; echo "FAIL: T9 not skipped for the clamp"; exit 1; }
"$tool" check "$dir/plan.json" --collision -q > "$dir/check.txt" || { cat "$dir/check.txt"; echo "FAIL: check --collision"; exit 1; }
grep -q "^collision: OK" "$dir/check.txt" || { cat "$dir/check.txt"; echo "FAIL: no collision verdict"; exit 1; }
# A move through the cell: a2 and a3 turned far down half way along the first move.
"$bend" "$dir/plan.json" "$dir/bent.json"
set +e
"$tool" check "$dir/bent.json" --collision -q > "$dir/bent.txt"
rc=$?
set -e
[ $rc -eq 1 ] || { cat "$dir/bent.txt"; echo "FAIL: exit $rc for a move through an obstacle"; exit 1; }
grep -q "the move from .*collision of .* and " "$dir/bent.txt" || { cat "$dir/bent.txt"; echo "FAIL: the colliding move is not named"; exit 1; }
echo "PASS: hard parts"
