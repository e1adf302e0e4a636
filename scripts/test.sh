#!/usr/bin/env bash
# Installs what is missing, builds laserseq in Release mode and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh --tests
jobs=$(nproc 2>/dev/null || echo 2)
# The benchmarks are not needed by the tests; leaving them out keeps CI well inside its time.
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DLASERSEQ_BUILD_BENCHMARKS=OFF
# One job more than cores: a job's link or I/O overlaps the others' compiles.
cmake --build build/release -j "$((jobs + 1))"
ctest --test-dir build/release --output-on-failure -j "$jobs"
