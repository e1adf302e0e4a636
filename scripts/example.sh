#!/usr/bin/env bash
# Installs what is missing, builds the laserseq tool in Release mode and runs its main job on the
# built-in examples: until the planning pipeline lands, that is the E-GTSP solver on a shipped GTSPLIB
# instance, and a drawing of the built-in reference workpiece (examples/plateaus38).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$jobs" --target laserseq_tool
build/release/bin/laserseq gtsp examples/gtsp/40d198.gtsp --optimum 10557 --time-limit 2 --seed 1
build/release/bin/laserseq draw --contours examples/plateaus38/contours.json --svg build/release/plateaus38.svg
