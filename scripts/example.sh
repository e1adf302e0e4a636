#!/usr/bin/env bash
# Installs what is missing, builds the laserseq tool in Release mode and runs its main job on the
# built-in example: `laserseq plan` on the reference workpiece (examples/plateaus38), which writes the plan
# and its picture and re-checks the plan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$jobs" --target laserseq_tool
build/release/bin/laserseq plan --out build/release/plateaus38-plan.json --svg build/release/plateaus38-plan.svg
