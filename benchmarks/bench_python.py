#!/usr/bin/env python3
"""Times planning plateaus38 through the Python bindings against the C++ tool, and a Python metric and
sampler against the built-in ones (the same seed and options, so the same plan where the costs are the
same). Run it on an idle machine, from the repository root after building (Release):

    PYTHONPATH=build/release/python /usr/bin/python3 benchmarks/bench_python.py --reps 3

Prints per case the wall times of the repetitions (min and median), the plan's order checked against the
tool's, and how many times the Python metric / sampler was called.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import laserseq


def timed(reps, fn):
    times, result = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return times, result


def row(name, times, note=""):
    print("%-44s min %7.3f s  median %7.3f s  %s" % (name, min(times), statistics.median(times), note), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tool", default="build/release/bin/laserseq", help="the built laserseq tool")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--samples", type=int, default=100, help="configurations per point (the tool's default)")
    ap.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    ap.add_argument("--metric-samples", type=int, default=20,
                    help="configurations per point of the metric cases (the E-GTSP solver calls the metric "
                         "~75 million times at 100: 5 min in Python)")
    a = ap.parse_args()
    common = dict(seed=a.seed, samples=a.samples, threads=a.threads)
    print("plateaus38, seed %d, %d samples, threads %d, %d repetitions, laserseq %s (%s)"
          % (a.seed, a.samples, a.threads, a.reps, laserseq.__version__, laserseq._laserseq.__file__))

    # 1. The C++ tool: the process's wall time, and the planning time it reports itself.
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "plan.json")
        cmd = [a.tool, "plan", "-q", "--seed", str(a.seed), "--samples", str(a.samples), "--threads",
               str(a.threads), "--out", out, "--svg", ""]
        planning = []

        def tool():
            run = subprocess.run(cmd, capture_output=True, text=True, check=True)
            planning.append(float(re.search(r"total\s+([0-9.]+)", run.stdout).group(1)))
            return laserseq.read_plan(out)

        times, tool_plan = timed(a.reps, tool)
    order = [t.contour for t in tool_plan.sequence]
    row("C++ tool (process, check included)", times)
    row("C++ tool (its planning steps)", planning)

    # 2. The same plan through Python (CellPlanning, no Python in the loop).
    times, r = timed(a.reps, lambda: laserseq.plan(**common))
    steps = [sum(r.step_times.values())]
    row("Python laserseq.plan()", times, "same plan as the tool: %s" % (r.order == order))
    row("Python laserseq.plan() (its planning steps)", steps, "(last run)")

    # 3. A Python metric against the built-in one it reproduces (per-joint time: the same costs, the same plan).
    velocity = laserseq.System(r.cell).max_velocity
    common = dict(common, samples=a.metric_samples)
    times, builtin = timed(a.reps, lambda: laserseq.plan(metric="per-joint-time", **common))
    row("built-in per-joint time, %d samples" % a.metric_samples, times)
    calls = [0]

    @laserseq.metric(name="python per-joint time", symmetric=True, monotone=True)
    def per_joint(qa, qb):
        calls[0] += 1
        return float(np.max(np.abs(qb - qa) / velocity))

    times, mine = timed(a.reps, lambda: laserseq.plan(metric=per_joint, **common))
    row("Python per-joint time (numpy), %d samples" % a.metric_samples, times, "same plan: %s, %d calls per run" % (mine.order == builtin.order,
                                                                                   calls[0] // a.reps))
    calls[0] = 0
    times, single = timed(a.reps, lambda: laserseq.plan(metric=per_joint, **dict(common, threads=1)))
    row("... the same on 1 thread", times, "same plan: %s" % (single.order == builtin.order))

    # 4. A Python sampler (numpy's generator) against the built-in uniform sampler.
    draws = [0]

    class Uniform:
        def __init__(self, seed):
            self.rng = np.random.default_rng(seed)

        def next(self, limits):
            draws[0] += 1
            return limits.map_unit(self.rng.random(6))

    common = dict(common, samples=a.samples)
    times, sampled = timed(a.reps, lambda: laserseq.plan(sampler=Uniform, **common))
    row("Python uniform sampler (numpy)", times, "%s, %d draws per run" % (sampled.status, draws[0] // a.reps))
    return 0


if __name__ == "__main__":
    sys.exit(main())
